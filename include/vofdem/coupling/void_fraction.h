// The void fraction alpha_f of the unresolved CFD-DEM coupling (seed eqs. 3-6), from the grains.
#pragma once

#include <deal.II/base/tensor.h>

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
  template <int dim>
  class ParticleSystem;

  /**
   * `subsection Coupling`: alpha_f = 1 - alpha_s on a continuous Q1 field. Each grain's
   * volume V_p is spread with a compact kernel w(r) = (1 - r^2/L^2)^2 (L = `Filter length`)
   * over the quadrature points of its cell and the cells around it, normalised by the
   * kernel's discrete integral over the points inside the domain (so the kernel is
   * truncated and renormalised at walls and at the weir), and projected with the lumped
   * mass matrix: the integral of alpha_s equals the grains' volume to round-off, alpha_s
   * is never negative, and nothing is solved. alpha_f is recomputed from the grains after
   * every step and mesh change; it is clipped to `Minimum void fraction` only where the
   * fluid and the forces use it (the clipped volume is reported). With the VOF, alpha_f is
   * the VOF's too (FluidFractionSource), and the forces on each grain use the mixture at it.
   */
  template <int dim>
  class VoidFraction : public Physics<dim>, public FluidFractionSource<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    static bool
    enabled(dealii::ParameterHandler &prm);

    VoidFraction(const SimulationContext<dim> &context);

    ~VoidFraction() override;

    void
    parse_parameters(dealii::ParameterHandler &prm);

    std::string
    name() const override
    {
      return "void fraction";
    }

    void
    setup_dofs() override;

    void
    set_initial_conditions() override;

    /** The grains, which it needs: an InputError without the DEM. */
    static std::unique_ptr<VoidFraction<dim>>
    create(const SimulationContext<dim> &context, dealii::ParameterHandler &prm);

    std::vector<Stage>
    stages() const override
    {
      return {Stage::void_fraction, Stage::grain_forces};
    }

    /** `void_fraction`: alpha_f and the exchange from the grains where they are;
        `grain_forces`: the fluid forces on the grains from the fluid just solved. */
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

    /**
     * With a fluid: the forces on the grains (drag of `Drag model`, and -V_p grad p,
     * buoyancy included) in their `fluid_force` slot, and the void fraction, its rate
     * and the implicit exchange K_pf (u_f - <u_p>) (drag only, model type II) for the
     * fluid through a CoefficientSource.
     */
    void
    attach_fluid(FluidSolver<dim> &fluid);

    /**
     * The `void fraction` refinement indicator: per locally owned cell, the range
     * max - min of alpha_f over its vertices (large at the surface of a bed or the edge of
     * a fluidised one, zero inside a packed bed and in clear fluid).
     */
    void
    indicator(dealii::Vector<float> &values) const;

    /** The column that the `bed statistics` postprocessor measures: up (along -g, the
        DEM's), and from the mesh of the run's start the lowest point along it and the
        cross-section (the volume over the height: a prismatic column). */
    struct BedColumn
    {
      dealii::Tensor<1, dim> up;
      double                 bottom = 0, cross_section = 0;
    };

    BedColumn
    bed_column() const;

    const dealii::DoFHandler<dim, dim> &
    fluid_fraction_dofs() const override;

    const dealii::LinearAlgebra::distributed::Vector<double> &
    fluid_fraction() const override;

    double
    minimum_fluid_fraction() const override;

  private:
    /** The largest grain, the filter length, the unresolved checks and the bed's geometry
        (at the start and on resume). */
    void
    prepare();

    /** alpha_f from the grains, whose state is that of `grain_time`. */
    void
    compute(const double grain_time);

    void
    compute_forces();

    /** The exchange K_pf, K_pf <u_p> for the next fluid step, from the grains where they are. */
    void
    spread_exchange();

    struct Data;
    SimulationContext<dim> context;
    ParticleSystem<dim>   *particles;
    std::unique_ptr<Data>  data;
  };
} // namespace vofdem
