// The fields that the VOF and the CFD-DEM coupling hand each other in a three-phase scene
// (grains, water, air): the coupling's fluid fraction alpha_f for the VOF's transport
// (seed eq. 3), the VOF's water fraction alpha_1 for the mixture at each grain. Light
// interfaces in the fluid module, which both may include (neither includes the other).
#pragma once

#include <deal.II/lac/la_parallel_vector.h>

#include <vector>

namespace dealii
{
  template <int dim, int spacedim>
  class DoFHandler;
} // namespace dealii

namespace vofdem
{
  /**
   * alpha_f as the coupling computes it from the grains: a continuous Q1 field (with ghosts)
   * at two time levels of the grains. The VOF takes its cell fluid volumes and face fluxes
   * from it (clipped to `minimum` as the fluid does); the fields are those of the coupling's
   * last `void_fraction` stage, which runs before the VOF's `free_surface` stage.
   */
  template <int dim>
  class FluidFractionSource
  {
  public:
    virtual ~FluidFractionSource() = default;

    virtual const dealii::DoFHandler<dim, dim> &
    fluid_fraction_dofs() const = 0;

    /** alpha_f of the grains now (the fluid's next step uses it). */
    virtual const dealii::LinearAlgebra::distributed::Vector<double> &
    fluid_fraction() const = 0;

    /** `Minimum void fraction`: the fluid and the VOF use max(alpha_f, minimum). */
    virtual double
    minimum_fluid_fraction() const = 0;
  };

  /**
   * alpha_1 of the VOF, one value per active cell (by active cell index; owned and ghost
   * cells), and the densities and viscosities of the two fluids: the mixture
   * rho = alpha_1 rho_w + (1 - alpha_1) rho_a, mu likewise, that the fluid sees in the cell.
   */
  template <int dim>
  class MixtureSource
  {
  public:
    virtual ~MixtureSource() = default;

    virtual const std::vector<double> &
    cell_phase_fraction() const = 0;

    struct Phases
    {
      double rho_water = 0, rho_air = 0, mu_water = 0, mu_air = 0;
    };

    virtual Phases
    phases() const = 0;
  };
} // namespace vofdem
