// The water phase fraction alpha_1 of the free surface (seed eq. 3): conservative, bounded VOF.
#pragma once

#include <vofdem/core/physics.h>
#include <vofdem/fluid/phase_fields.h>

#include <memory>
#include <string>

namespace dealii
{
  class ParameterHandler;
  template <typename Number>
  class Vector;
} // namespace dealii

namespace vofdem
{
  template <int dim>
  class FluidSolver;

  /**
   * `subsection VOF`: alpha_1 as a cell average (one value per cell, a finite volume
   * field on the fluid mesh) transported in the conservative form of eq. 3,
   *
   *   d(alpha_f alpha_1)/dt + div(alpha_f alpha_1 u) + div(alpha_f alpha_1 (1 - alpha_1) u_c) = 0,
   *
   * with face fluxes of the velocity (of the fluid, or a prescribed function) that are first
   * made to satisfy discrete continuity cell by cell (a graph-Laplacian correction, solved
   * with CG-AMG), then an upwind low-order flux plus a limited (Zalesak FCT) central and
   * compression flux. The update is exactly flux-conservative, and bounded in [0, 1] for a
   * Courant number below 1 (doc/models.md, "Free surface"). It gives the mixture density
   * and viscosity to the fluid through a CoefficientSource. With the CFD-DEM coupling in the
   * scene, alpha_f is the coupling's field (FluidFractionSource), and alpha_1 gives the
   * coupling the mixture at the grains (MixtureSource).
   */
  template <int dim>
  class PhaseFraction : public Physics<dim>, public MixtureSource<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** `Phase fraction` of the water entering through a boundary. */
    static void
    declare_boundary_parameters(dealii::ParameterHandler &prm);

    static bool
    enabled(dealii::ParameterHandler &prm);

    PhaseFraction(const SimulationContext<dim> &context);

    ~PhaseFraction() override;

    void
    parse_parameters(dealii::ParameterHandler &prm);

    std::string
    name() const override
    {
      return "phase fraction";
    }

    void
    setup_dofs() override;

    void
    set_initial_conditions() override;

    double
    maximum_time_step() const override;

    std::vector<Stage>
    stages() const override
    {
      return {Stage::free_surface};
    }

    /** alpha_1 from time.time - time.dt to time.time (eq. 3). */
    void
    advance(const Stage stage) override;

    /** attach_fluid() to the scene's fluid, if it has one. */
    void
    connect() override;

    void
    prepare_for_mesh_change() override;

    void
    finish_mesh_change() override;

    void
    prepare_for_serialization() override;

    void
    deserialize() override;

    std::string
    save_state() const override;

    void
    load_state(const std::string &state) override;

    void
    add_statistics(Statistics &statistics) override;

    void
    add_data_vectors(dealii::DataOut<dim, dim> &data_out) const override;

    dealii::types::global_dof_index
    n_dofs() const override;

    /** Transport with the fluid's velocity and hand it the mixture density and viscosity. */
    void
    attach_fluid(FluidSolver<dim> &fluid);

    /**
     * 1 on the cells within `band` cells (face neighbours, repeated) of a cell holding the
     * interface (1e-3 < alpha_1 < 1 - 1e-3, or a jump of more than 0.5 to a neighbour),
     * 0 elsewhere; locally owned entries.
     */
    void
    interface_band(const unsigned int band, dealii::Vector<float> &indicator) const;

    /** alpha_1 by active cell index (owned and ghost cells). */
    const std::vector<double> &
    cell_phase_fraction() const override;

    typename MixtureSource<dim>::Phases
    phases() const override;

  private:
    /** bubble_area, bubble_center_y, rise_velocity, circularity. */
    void
    add_bubble_statistics(Statistics &statistics);

    struct Data;
    SimulationContext<dim> context;
    std::unique_ptr<Data>  data;
  };
} // namespace vofdem
