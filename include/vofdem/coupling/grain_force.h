// The fluid forces on the grains (seed Table 1, eqs. 7-13): one model a file, chosen by name.
#pragma once

#include <deal.II/base/tensor.h>

#include <vofdem/core/registry.h>

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace vofdem
{
  /** The fluid's constants that the force models read (from the fluid, parsed there). */
  template <int dim>
  struct FluidAtGrains
  {
    double density   = 0;
    double viscosity = 0;
    /** rho_ref of the reduced pressure p* = p - rho_ref g.(x - x_ref). */
    double                 reference_density = 0;
    dealii::Tensor<1, dim> gravity;
    /** The time of the fluid solution the forces use (s), and the number of its step. */
    double       time = 0;
    unsigned int step = 0;
  };

  /**
   * The grains of one cell, as arrays (one entry per grain), for one call of each model:
   * what the coupling knows of the fluid at them, and where the models write. No virtual
   * call per grain: a model loops over the arrays itself.
   */
  template <int dim>
  struct GrainBatch
  {
    unsigned int n = 0;
    /** d (m) and V_p (m^3) */
    const double *diameter = nullptr;
    const double *volume   = nullptr;
    /** alpha_f at the grain, clipped to `Minimum void fraction` */
    const double *void_fraction = nullptr;
    /** With the VOF: rho, mu of the mixture at the grain (alpha_1 of its cell), kg/m^3 and
        Pa s; nullptr with one constant fluid (then FluidAtGrains' density, viscosity). */
    const double *density   = nullptr;
    const double *viscosity = nullptr;
    /** u_p and u_f at the grain (m/s) */
    const dealii::Tensor<1, dim> *velocity       = nullptr;
    const dealii::Tensor<1, dim> *fluid_velocity = nullptr;
    /** grad p* and div tau at the grain (Pa/m), if a model asked for them */
    const dealii::Tensor<1, dim> *pressure_gradient = nullptr;
    const dealii::Tensor<1, dim> *stress_divergence = nullptr;
    /** grad alpha_f at the grain (1/m), of the coupling's Q1 fluid fraction, if a model
        asked for it (GrainForceNeeds::fluid_fraction_gradient) */
    const dealii::Tensor<1, dim> *fluid_fraction_gradient = nullptr;
    /** grad u_f at the grain (1/s), of the FE velocity, if a model asked for it */
    const dealii::Tensor<2, dim> *velocity_gradient = nullptr;
    /** Zanke's bed turbulence at the grain (seed eqs. 8-10), if a model asked for it
        (GrainForceNeeds::bed_turbulence): the normal random number n of this fluctuation
        interval, u'_rms/u* (eq. 10) and 1 where the grain is one of the bed's surface that
        feels the turbulence (else 0: no fluctuation, no turbulent lift) */
    const double *random_normal = nullptr;
    const double *rms_ratio     = nullptr;
    const double *bed_surface   = nullptr;
    /** Each grain's property array (for models with a state of their own in a slot). */
    double *const *properties = nullptr;
    /** The drag model's gamma (kg/s) of F_D = gamma (u_f - u_p); set before the other
        models run, so that lift models may use |F_D|. */
    double *drag_coefficient = nullptr;
    /** Where a model writes its force on each grain (N); zeroed before each model. */
    dealii::Tensor<1, dim> *force = nullptr;
  };

  /** What a model needs the coupling to evaluate at the grains (the rest costs nothing). */
  struct GrainForceNeeds
  {
    bool pressure_gradient       = false;
    bool stress_divergence       = false;
    bool fluid_fraction_gradient = false;
    bool velocity_gradient       = false;
    bool bed_turbulence          = false;

    GrainForceNeeds &
    operator|=(const GrainForceNeeds &other)
    {
      pressure_gradient |= other.pressure_gradient;
      stress_divergence |= other.stress_divergence;
      fluid_fraction_gradient |= other.fluid_fraction_gradient;
      velocity_gradient |= other.velocity_gradient;
      bed_turbulence |= other.bed_turbulence;
      return *this;
    }
  };

  /**
   * A force of the fluid on each grain, other than the drag, and the base of the drag and
   * lift models. A model declares its own `subsection` inside `subsection Coupling` (a
   * static declare_parameters(prm), called there) and parses it in parse_parameters().
   */
  template <int dim>
  class GrainForce
  {
  public:
    virtual ~GrainForce() = default;

    virtual void
    parse_parameters(dealii::ParameterHandler &)
    {}

    virtual GrainForceNeeds
    needs() const
    {
      return {};
    }

    /** The slots of its state (see slots.h), once the coupling has added them. */
    virtual void
    set_slots(const unsigned int /*added_mass*/, const unsigned int /*previous_fluid_velocity*/)
    {}

    /** True if the fluid feels minus this force (seed eq. 6: R_pf holds the drag and the
        lift, not the pressure-gradient and viscous forces, whose reaction is in the fluid's
        own -alpha_f grad p and div(alpha_f tau)). The coupling spreads it with the grain's
        kernel as an explicit force on the fluid. */
    virtual bool
    reacts_on_fluid() const
    {
      return false;
    }

    /** The statistics column that sums this force over the grains, or "" for none. */
    virtual std::string
    statistics_column() const
    {
      return "";
    }

    /** Write the force on each grain of the batch into batch.force. */
    virtual void
    compute(const FluidAtGrains<dim> &fluid, const GrainBatch<dim> &batch) const = 0;
  };

  /** A drag law: gamma per grain into batch.drag_coefficient (the coupling writes
      gamma (u_f - u_p) as the force, and spreads gamma into the fluid's exchange). */
  template <int dim>
  class DragModel : public GrainForce<dim>
  {
  public:
    std::string
    statistics_column() const override
    {
      return "total_drag_force";
    }

    /** gamma of every grain of the batch; writes batch.drag_coefficient only. */
    virtual void
    drag_coefficients(const FluidAtGrains<dim> &fluid, const GrainBatch<dim> &batch) const = 0;

    void
    compute(const FluidAtGrains<dim> &fluid, const GrainBatch<dim> &batch) const override
    {
      drag_coefficients(fluid, batch);
      for (unsigned int k = 0; k < batch.n; ++k)
        batch.force[k] = batch.drag_coefficient[k] * (batch.fluid_velocity[k] - batch.velocity[k]);
    }
  };

  /** A drag model from a law gamma(eps, |u_f - u_p|, d, rho, mu) of drag_laws.h. */
  template <int dim, double (*law)(double, double, double, double, double)>
  class DragLaw : public DragModel<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &)
    {}

    void
    drag_coefficients(const FluidAtGrains<dim> &fluid, const GrainBatch<dim> &b) const override
    {
      if (b.density == nullptr)
        for (unsigned int k = 0; k < b.n; ++k)
          b.drag_coefficient[k] = law(b.void_fraction[k],
                                      (b.fluid_velocity[k] - b.velocity[k]).norm(),
                                      b.diameter[k],
                                      fluid.density,
                                      fluid.viscosity);
      else
        for (unsigned int k = 0; k < b.n; ++k)
          b.drag_coefficient[k] = law(b.void_fraction[k],
                                      (b.fluid_velocity[k] - b.velocity[k]).norm(),
                                      b.diameter[k],
                                      b.density[k],
                                      b.viscosity[k]);
    }
  };

  /** A lift force (seed eqs. 12-13): `Lift model` selects one (`none` by default). Its
      reaction goes into the fluid's exchange (seed eq. 6). */
  template <int dim>
  class LiftModel : public GrainForce<dim>
  {
  public:
    bool
    reacts_on_fluid() const override
    {
      return true;
    }

    std::string
    statistics_column() const override
    {
      return "total_lift_force";
    }
  };

  /**
   * The direction e of a bed's lift (seed, before eq. 12): grad alpha_f / |grad alpha_f|, out
   * of the bed, where alpha_f changes by at least 1e-3 over the grain's diameter
   * (|grad alpha_f| d >= 1e-3); elsewhere (inside a uniform bed, a lone grain) against
   * gravity, -g/|g| (the coupling refuses a bed lift without gravity).
   */
  template <int dim>
  inline dealii::Tensor<1, dim>
  bed_lift_direction(const dealii::Tensor<1, dim> &fluid_fraction_gradient,
                     const double                  diameter,
                     const dealii::Tensor<1, dim> &gravity)
  {
    const double g = fluid_fraction_gradient.norm();
    if (g * diameter >= 1e-3)
      return fluid_fraction_gradient / g;
    const double gn = gravity.norm();
    return gn > 0 ? -gravity / gn : dealii::Tensor<1, dim>();
  }

  /**
   * |F_D| of the bed's lifts (seed eqs. 12-13): gamma |u_r - (u_r . e) e|, the drag of the
   * relative velocity u_r = u_f - u_p along the bed (normal to the lift's direction e). The
   * lifts are measured on bed grains in a flow along the bed; a grain's own motion along e
   * (lifted off, or falling back) must not add to them: with the whole |u_r| the lift, a
   * multiple of the drag that opposes the motion it causes, grew with that motion (a grain
   * at 63 m/s after 2.5 s in prm/bedload.prm on 3 mm cells, doc/models.md).
   */
  template <int dim>
  inline double
  bed_parallel_drag(const double                  drag_coefficient,
                    const dealii::Tensor<1, dim> &relative_velocity,
                    const dealii::Tensor<1, dim> &e)
  {
    return drag_coefficient * (relative_velocity - (relative_velocity * e) * e).norm();
  }

  template <int dim>
  using DragModelRegistry = Registry<DragModel<dim>>;
  template <int dim>
  using LiftModelRegistry = Registry<LiftModel<dim>>;
  template <int dim>
  using GrainForceRegistry = Registry<GrainForce<dim>>;
} // namespace vofdem
