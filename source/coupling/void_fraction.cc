// VoidFraction<dim>, the CFD-DEM coupling of `subsection Coupling`: construction, its
// stages, mesh changes and checkpoints, the output fields, the class instances.

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>

#include <deal.II/numerics/data_out.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/physics_registry.h>
#include <vofdem/dem/dem_solver.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/particles/particle_system.h>

#include "void_fraction_data.h"
#include <sstream>

namespace vofdem
{
  using namespace dealii;
  using namespace Coupling::internal;

  template <int dim>
  bool
  VoidFraction<dim>::enabled(ParameterHandler &prm)
  {
    return subsection_enabled(prm, "Coupling");
  }



  template <int dim>
  VoidFraction<dim>::VoidFraction(const SimulationContext<dim> &context)
      : context(context)
      , particles(context.template find<ParticleSystem<dim>>())
      , data(std::make_unique<Data>(context))
  {
    check_input(particles != nullptr,
                "`subsection Coupling` is enabled, but the scene has no grains: enable "
                "`subsection Particles` and `subsection DEM`.");
    data->fluid_force = particles->layout().add(slots::fluid_force, dim, true);
    // For `Fluid forces in sub-steps = updated`: the drag's gamma and u_f of the last update.
    data->drag_coefficient_slot = particles->layout().add(slots::drag_coefficient, 1, false);
    data->drag_velocity_slot    = particles->layout().add(slots::drag_fluid_velocity, dim, false);
    data->exchange_coefficient_slot =
      particles->layout().add(slots::exchange_coefficient, 1, false);
    // The virtual mass C rho V_p, and u_f and the time of the last update (for du_f/dt).
    data->added_mass_slot = particles->layout().add(slots::added_mass, 1, false);
    data->previous_velocity_slot =
      particles->layout().add(slots::previous_fluid_velocity, dim + 1, false);
    // What the DEM integrates between two updates.
    FluidForceSlots fluid_slots;
    fluid_slots.force            = data->fluid_force;
    fluid_slots.drag_coefficient = data->drag_coefficient_slot;
    fluid_slots.drag_velocity    = data->drag_velocity_slot;
    fluid_slots.added_mass       = data->added_mass_slot;
    particles->set_fluid_force_slots(fluid_slots);
  }



  template <int dim>
  VoidFraction<dim>::~VoidFraction() = default;



  template <int dim>
  void
  VoidFraction<dim>::set_initial_conditions()
  {
    prepare();
    compute(context.time.time);
    compute_forces();
  }



  template <int dim>
  std::unique_ptr<VoidFraction<dim>>
  VoidFraction<dim>::create(const SimulationContext<dim> &context, ParameterHandler &prm)
  {
    check_input(context.template find<DEMSolver<dim>>() != nullptr,
                "`subsection Coupling` is enabled, but `subsection DEM` is not: the "
                "coupling needs the grains of the DEM.");
    auto coupling = std::make_unique<VoidFraction<dim>>(context);
    coupling->parse_parameters(prm);
    return coupling;
  }



  template <int dim>
  void
  VoidFraction<dim>::connect()
  {
    auto &d        = *data;
    d.finest_level = context.finest_level;

    // The DEM sub-cycles in the fluid's step; its gravity points down into the bed and its
    // `Planes` bound the kernels too.
    auto *dem = context.template find<DEMSolver<dim>>();
    dem->set_steps_per_fluid_step(d.coupling_interval);
    const Tensor<1, 3> up = dem->up();
    for (unsigned int c = 0; c < dim; ++c)
      d.up[c] = up[c];
    d.planes.clear();
    for (const auto &[x, n] : dem->planes())
      {
        Point<dim>     point;
        Tensor<1, dim> normal;
        for (unsigned int c = 0; c < dim; ++c)
          {
            point[c]  = x[c];
            normal[c] = n[c];
          }
        d.planes.emplace_back(point, normal);
      }

    auto      *fluid = context.template find<FluidSolver<dim>>();
    const bool bed_models =
      d.needs.fluid_fraction_gradient || d.needs.bed_turbulence || d.needs.velocity_gradient;
    check_input(fluid != nullptr || !bed_models,
                "`Lift model`, `Drag fluctuation = zanke` and `saffman-mei` in `Forces` of "
                "`subsection Coupling` act through the fluid's flow at the grains: the scene "
                "has no fluid (enable `subsection Fluid`) or set them to `none`.");
    if (fluid == nullptr)
      return;
    // The forces read the fluid's constants (a constant density and viscosity), or with
    // the VOF the mixture at each grain (the VOF overwrites the fluid's density and
    // viscosity, so those of `subsection Fluid` do not matter then).
    const auto constants = fluid->constants();
    d.mixture            = context.template find<MixtureSource<dim>>();
    d.batch.mixture      = d.mixture != nullptr;
    if (d.mixture != nullptr)
      d.phases = d.mixture->phases();
    check_input(d.mixture != nullptr || constants.has_constant_density,
                "`subsection Coupling` needs a constant `Density` in `subsection Fluid` (a "
                "number in its `Function expression`).");
    check_input(d.mixture != nullptr || constants.has_constant_viscosity,
                "`subsection Coupling` needs a constant `Viscosity` in `subsection Fluid` (a "
                "number in its `Function expression`).");
    d.rho                               = constants.density;
    d.mu                                = constants.viscosity;
    d.rho_ref                           = constants.reference_density;
    d.gravity                           = constants.gravity;
    d.fluid_constants.density           = d.rho;
    d.fluid_constants.viscosity         = d.mu;
    d.fluid_constants.reference_density = d.rho_ref;
    d.fluid_constants.gravity           = d.gravity;
    check_input(!d.needs.fluid_fraction_gradient || d.gravity.norm() > 0,
                "The bed's lift of `Lift model` in `subsection Coupling` points out of the bed, "
                "along grad alpha_f, and against gravity where alpha_f is uniform: it needs a "
                "`Gravity` (in `subsection Fluid` and `subsection DEM`) that is not zero.");
    check_input(constants.stress_form,
                "`subsection Coupling` makes the void fraction vary: set `Viscous term = "
                "stress` in `subsection Fluid` (the `laplacian` form needs a constant one).");
    // The grains and the fluid must feel the same gravity (buoyancy comes from the
    // fluid's pressure).
    const Tensor<1, 3> &g_dem = dem->gravity_vector();
    bool                same  = true;
    for (unsigned int c = 0; c < dim; ++c)
      same = same && std::abs(g_dem[c] - d.gravity[c]) <= 1e-12 * (1 + std::abs(g_dem[c]));
    check_input(same,
                "`Gravity` differs between `subsection DEM` and `subsection Fluid`: with "
                "`subsection Coupling` both must be the same vector (the buoyancy of the "
                "grains comes from the fluid's pressure).");
    attach_fluid(*fluid);
  }



  template <int dim>
  void
  VoidFraction<dim>::advance(const Stage stage)
  {
    if (stage == Stage::void_fraction)
      {
        // the grains are those of the start of the step
        compute(context.time.time - context.time.dt);
        spread_exchange();
      }
    else if (stage == Stage::grain_forces)
      compute_forces();
  }



  template <int dim>
  void
  VoidFraction<dim>::prepare_for_mesh_change()
  {
    auto &d    = *data;
    d.transfer = std::make_unique<
      parallel::distributed::SolutionTransfer<dim, LinearAlgebra::distributed::Vector<double>>>(
      d.dof_handler);
    d.fluid_fraction.update_ghost_values();
    d.transfer->prepare_for_coarsening_and_refinement(d.fluid_fraction);
  }



  template <int dim>
  void
  VoidFraction<dim>::finish_mesh_change()
  {
    // alpha_f of the grains before, on the new mesh, becomes the old one when compute()
    // gives that of the grains now. The forces and the exchange wait for the next step
    // (the fluid's solution is transferred after this physics); the grains keep their
    // fluid force until then.
    auto &d = *data;
    setup_dofs();
    d.fluid_fraction.zero_out_ghost_values();
    d.transfer->interpolate(d.fluid_fraction);
    d.transfer.reset();
    d.constraints.distribute(d.fluid_fraction);
    d.fluid_fraction.update_ghost_values();
    compute(context.time.time);
  }



  template <int dim>
  void
  VoidFraction<dim>::prepare_for_serialization()
  {
    auto &d    = *data;
    d.transfer = std::make_unique<
      parallel::distributed::SolutionTransfer<dim, LinearAlgebra::distributed::Vector<double>>>(
      d.dof_handler);
    // both time levels: after a mesh change at the checkpoint's step, alpha_f of the grains
    // now is computed already, and the old one is what the next fluid step's rate needs
    d.fluid_fraction.update_ghost_values();
    d.fluid_fraction_old.update_ghost_values();
    d.transfer->prepare_for_serialization(
      std::vector<const LinearAlgebra::distributed::Vector<double> *>{&d.fluid_fraction,
                                                                      &d.fluid_fraction_old});
  }



  template <int dim>
  std::string
  VoidFraction<dim>::save_state() const
  {
    std::ostringstream out;
    out << std::setprecision(17) << data->d_max << ' ' << data->filter_length << ' '
        << data->time_of_new << ' ' << data->time_of_old;
    return out.str();
  }



  template <int dim>
  void
  VoidFraction<dim>::load_state(const std::string &state)
  {
    std::istringstream in(state);
    in >> data->restored_d_max >> data->restored_filter_length >> data->time_of_new >>
      data->time_of_old;
    AssertThrow(!in.fail(),
                ExcMessage("The checkpoint has no state of `subsection Coupling` (it was written "
                           "by an older vofdem): start the run again."));
  }



  template <int dim>
  void
  VoidFraction<dim>::deserialize()
  {
    // alpha_f of the grains before the checkpoint's step (the rate of the next fluid step
    // needs it); the grains' fluid forces come with their checkpointed properties, the
    // exchange is spread again in the next step before the fluid solves.
    auto &d = *data;
    setup_dofs();
    d.transfer = std::make_unique<
      parallel::distributed::SolutionTransfer<dim, LinearAlgebra::distributed::Vector<double>>>(
      d.dof_handler);
    d.fluid_fraction.zero_out_ghost_values();
    d.fluid_fraction_old.zero_out_ghost_values();
    std::vector<LinearAlgebra::distributed::Vector<double> *> levels{&d.fluid_fraction,
                                                                     &d.fluid_fraction_old};
    d.transfer->deserialize(levels);
    d.transfer.reset();
    for (auto *v : {&d.fluid_fraction, &d.fluid_fraction_old})
      {
        d.constraints.distribute(*v);
        v->update_ghost_values();
      }
    prepare();
    compute(context.time.time);
  }



  template <int dim>
  const DoFHandler<dim, dim> &
  VoidFraction<dim>::fluid_fraction_dofs() const
  {
    return data->dof_handler;
  }



  template <int dim>
  const LinearAlgebra::distributed::Vector<double> &
  VoidFraction<dim>::fluid_fraction() const
  {
    return data->fluid_fraction;
  }



  template <int dim>
  double
  VoidFraction<dim>::minimum_fluid_fraction() const
  {
    return data->alpha_min;
  }



  template <int dim>
  void
  VoidFraction<dim>::add_data_vectors(DataOut<dim, dim> &data_out) const
  {
    data_out.add_data_vector(data->dof_handler, data->fluid_fraction, "void_fraction");
  }

  template class VoidFraction<2>;
  template class VoidFraction<3>;
} // namespace vofdem

VOFDEM_REGISTER_PHYSICS(vofdem::VoidFraction, "coupling", 20)
