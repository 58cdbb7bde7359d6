// The incompressible, volume-averaged Navier-Stokes solver (seed eqs. 4-5): its interface.
// The implementation (source/fluid/navier_stokes.cc) is hidden so that this header stays light.
#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <vofdem/core/physics.h>

#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
  template <typename Number>
  class Vector;
  template <int dim, int spacedim>
  class DoFHandler;
  namespace TrilinosWrappers
  {
    namespace MPI
    {
      class Vector;
    }
  } // namespace TrilinosWrappers
} // namespace dealii

namespace vofdem
{
  /**
   * Coefficients of the momentum and continuity equations at the quadrature
   * points of one cell. The defaults come from functions in `subsection
   * Fluid`; VOF (density, viscosity), turbulence (eddy viscosity) and the
   * grains (void fraction, exchange) add to them through
   * FluidSolver::add_coefficient_source() without touching the solver.
   */
  template <int dim>
  struct FluidCoefficients
  {
    /** Mixture density rho (kg/m^3) and dynamic viscosity mu (Pa s). */
    std::vector<double> density, viscosity;
    /** Gradient of mu (for the strong residual of the stabilisation). */
    std::vector<dealii::Tensor<1, dim>> viscosity_gradient;
    /** Fluid volume fraction alpha_f and its time derivative (1/s). */
    std::vector<double> void_fraction, void_fraction_rate;
    /** Gradient of alpha_f (for the continuity and pressure terms). */
    std::vector<dealii::Tensor<1, dim>> void_fraction_gradient;
    /** Implicit exchange coefficient K_pf (kg/m^3/s) and the grain velocity <u_p> of eq. 6. */
    std::vector<double>                 exchange_coefficient;
    std::vector<dealii::Tensor<1, dim>> particle_velocity;
    /** Explicit force per volume (N/m^3): body force, explicit part of R_pf, surface tension. */
    std::vector<dealii::Tensor<1, dim>> force;

    void
    resize(const unsigned int n);
  };

  /**
   * A provider of coefficients (VOF, turbulence, grains). Sources run in the
   * order they were added, after the prm functions, and overwrite or add to
   * what they own; `points` are the quadrature points of the cell with
   * index `active_cell_index`.
   */
  template <int dim>
  class CoefficientSource
  {
  public:
    virtual ~CoefficientSource() = default;

    virtual void
    fill(const unsigned int                     active_cell_index,
         const std::vector<dealii::Point<dim>> &points,
         FluidCoefficients<dim>                &coefficients) const = 0;
  };

  /** The fluid as the other physics see it. */
  template <int dim>
  class FluidSolver : public Physics<dim>
  {
  public:
    virtual void
    add_coefficient_source(std::shared_ptr<const CoefficientSource<dim>> source) = 0;

    /** `subsection Fluid`. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** `Fluid = ...` and its data in `subsection Boundary conditions / subsection <name>`. */
    static void
    declare_boundary_parameters(dealii::ParameterHandler &prm);

    static bool
    enabled(dealii::ParameterHandler &prm);

    /** The solver of `subsection Fluid`; parses (and checks) its parameters. */
    static std::unique_ptr<FluidSolver<dim>>
    create(const SimulationContext<dim> &context, dealii::ParameterHandler &prm);

    std::vector<Stage>
    stages() const override
    {
      return {Stage::fluid};
    }

    /** It can take part in `Method = steady` (one steady solve a step). */
    static constexpr bool has_steady_state = true;

    /**
     * The fluid's material constants as the models beside it read them (the coupling's
     * grain forces): density and viscosity if they are constants (`has_constant_*`),
     * rho_ref of p* = p - rho_ref g.(x - x_ref), g, whether the viscous term is the
     * stress form div(mu (grad u + grad u^T)), and whether alpha_f of its own is 1.
     */
    struct Constants
    {
      bool                   has_constant_density   = false;
      bool                   has_constant_viscosity = false;
      double                 density                = 0;
      double                 viscosity              = 0;
      double                 reference_density      = 0;
      dealii::Tensor<1, dim> gravity;
      bool                   stress_form = true;
      /** `subsection Void fraction` of the fluid is the constant 1 (no prescribed alpha_f). */
      bool unit_void_fraction = true;
      /** The boundaries where the velocity is zero (`no-slip`, `weak no-slip`) and where it is
          prescribed (`velocity`, `superficial velocity`), for the turbulence's walls and
          inlets. */
      std::vector<unsigned int> walls, inflows;
    };

    virtual Constants
    constants() const = 0;

    /** Kelly error estimate of the velocity, one value per active cell (locally owned entries). */
    virtual void
    velocity_error_estimate(dealii::Vector<float> &indicator) const = 0;

    virtual const dealii::DoFHandler<dim, dim> &
    get_dof_handler() const = 0;

    /** Velocity and reduced pressure p* = p - rho_ref g.(x - x_ref), with ghosts. */
    virtual const dealii::TrilinosWrappers::MPI::Vector &
    get_solution() const = 0;

    // What the postprocessors measure (source/postprocess/): each query is collective and
    // gives every rank the same numbers.

    /**
     * Measure the force on the boundary `id` after every solve, on the mesh and with the
     * coefficients of the step just solved: minus the weak momentum residual tested with
     * the boundary's shape functions (a volume integral, accurate to the solution's order).
     * Before setup_dofs() (Postprocessor::connect()). InputError, naming `Boundary` in
     * `where`, if the boundary's condition leaves the residual there zero (`weak no-slip`).
     */
    virtual void
    measure_force(const dealii::types::boundary_id id, const std::string &where) = 0;

    /** The force of the last solve on the boundary of measure_force() (0 before the first). */
    virtual dealii::Tensor<1, dim>
    boundary_force() const = 0;

    /** p* at each point, from the rank owning the cell around it; InputError, naming
        `entry`, for a point outside the mesh. */
    virtual std::vector<double>
    pressure_at(const std::vector<dealii::Point<dim>> &points, const std::string &entry) const = 0;

    /** The mean of p* over each boundary (0 for one without faces). */
    virtual std::vector<double>
    mean_boundary_pressure(const std::vector<dealii::types::boundary_id> &ids) const = 0;

    /** The `Body force` f(x, t) of `subsection Fluid` (N/m^3) at a point: the driving of a
        periodic flow (its mean pressure gradient), without the coupling's or the surface
        tension's forces. */
    virtual dealii::Tensor<1, dim>
    body_force_at(const dealii::Point<dim> &point, const double time) const = 0;

    /** The flow rate int alpha_f u.n through each boundary (m^3/s, per unit depth in 2D),
        with alpha_f of the prm and of the grains. */
    virtual std::vector<double>
    flow_rates(const std::vector<dealii::types::boundary_id> &ids) = 0;
  };
} // namespace vofdem
