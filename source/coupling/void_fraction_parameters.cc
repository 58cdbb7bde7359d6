// VoidFraction<dim>: the entries of `subsection Coupling`, declared and parsed (kernel,
// filter length, the force models of `Forces`).

#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>
#include <vofdem/particles/particle_system.h>
#include <vofdem/particles/slots.h>

#include "void_fraction_data.h"
#include <sstream>

namespace vofdem
{
  using namespace dealii;
  using namespace Coupling::internal;

  template <int dim>
  void
  VoidFraction<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Coupling");
    prm.declare_entry("Enabled",
                      "false",
                      Patterns::Bool(),
                      "Couple the grains to the fluid mesh (needs `subsection DEM`): the void "
                      "fraction alpha_f from the grains (doc/models.md).");
    prm.declare_entry("Filter length",
                      "0",
                      Patterns::Double(0.),
                      "Radius L of the kernel that spreads a grain's volume (m); 0: 2.5 times "
                      "the largest grain diameter. At most the smallest cell.");
    prm.declare_entry("Minimum void fraction",
                      "0.35",
                      Patterns::Double(0., 1.),
                      "alpha_min in (0, 1): the fluid and the forces see max(alpha_f, alpha_min).");
    prm.declare_entry("Drag model",
                      "koch-hill",
                      Patterns::Selection(DragModelRegistry<dim>::instance().pattern()),
                      "Drag on each grain (doc/models.md): " +
                        DragModelRegistry<dim>::instance().documentation());
    const std::string lift = LiftModelRegistry<dim>::instance().pattern();
    prm.declare_entry("Lift model",
                      "none",
                      Patterns::Selection(lift.empty() ? "none" : "none|" + lift),
                      "Lift on each grain (doc/models.md): `none`, or " +
                        LiftModelRegistry<dim>::instance().documentation());
    prm.declare_entry("Forces",
                      "pressure gradient, viscous",
                      Patterns::MultipleSelection(GrainForceRegistry<dim>::instance().pattern()),
                      "The fluid's forces on each grain besides drag and lift, summed in a "
                      "fixed order whatever the order of the list (doc/models.md): " +
                        GrainForceRegistry<dim>::instance().documentation());
    ZankeTurbulence<dim>::declare_parameters(prm);
    prm.enter_subsection("Bed surface");
    prm.declare_entry("Bed surface grains",
                      "all",
                      Patterns::Selection("all|void fraction band"),
                      "The grains that feel the bed's turbulence (`Drag fluctuation`, the "
                      "`chepil` and `zanke` lift; particle output `bed_surface`): `all`, or "
                      "`void fraction band`, those whose alpha_f at the centre lies in "
                      "[`Minimum void fraction`, `Maximum void fraction`] (above the packed "
                      "bed's, below a carried grain's) and grows upwards (grad alpha_f . "
                      "(-g) > 0: the bed's top, not its underside at a plate); local, so it "
                      "works on a flat bed and in a scour hole.");
    prm.declare_entry("Minimum void fraction",
                      "0.5",
                      Patterns::Double(0., 1.),
                      "The band's lower end: grains deeper in the bed (lower alpha_f) are not "
                      "at its surface.");
    prm.declare_entry("Maximum void fraction",
                      "0.9",
                      Patterns::Double(0., 1.),
                      "The band's upper end: grains in nearly clear fluid are carried, not at "
                      "the bed surface.");
    prm.declare_entry("Drag void fraction",
                      "0",
                      Patterns::Double(0., 1.),
                      "If > 0, the mean drag of a bed-surface grain takes this alpha_f in place "
                      "of its own (the seed takes 0.5, its workaround for a smeared alpha_f); 0: "
                      "its own alpha_f (the default: the kernel's alpha_f conserves the grains' "
                      "volume and matches the fluid's).");
    prm.leave_subsection();
    // each model's own subsection
    DragModelRegistry<dim>::instance().declare_all_parameters(prm);
    LiftModelRegistry<dim>::instance().declare_all_parameters(prm);
    GrainForceRegistry<dim>::instance().declare_all_parameters(prm);
    prm.declare_entry("Two-way",
                      "true",
                      Patterns::Bool(),
                      "Put the drag's reaction into the fluid (implicit K_pf (u_f - <u_p>)).");
    prm.declare_entry("Coupling interval",
                      "1",
                      Patterns::Integer(1),
                      "DEM sub-steps per fluid step: the simulation's step is at most `Time "
                      "step` of `subsection DEM` times this; the fluid force on the grains is "
                      "held over the sub-steps.");
    prm.declare_entry("Fluid velocity at grains",
                      "filtered",
                      Patterns::Selection("filtered|interpolated"),
                      "The fluid velocity u_f in a grain's drag: `filtered` the FE velocity "
                      "projected onto the void fraction's Q1 field and averaged with the "
                      "grain's kernel (the same weights that spread its volume and its "
                      "exchange, so the exchange the fluid feels is exactly minus the drag); "
                      "`interpolated` its value at the grain's centre.");
    prm.declare_entry("Fluid forces in sub-steps",
                      "held",
                      Patterns::Selection("held|updated"),
                      "`held`: the fluid force of the last coupling update acts unchanged in "
                      "every DEM sub-step; `updated`: the drag is recomputed in every "
                      "sub-step from the grain's velocity then, gamma (u_f - u_p(t)), with "
                      "gamma and u_f of the last update (stable for longer `Coupling "
                      "interval`s).");
    prm.declare_entry("Cell size factor",
                      "3",
                      Patterns::Double(0.),
                      "The unresolved assumption: every cell must be at least this many "
                      "largest grain diameters wide.");
    prm.leave_subsection();
  }



  template <int dim>
  void
  VoidFraction<dim>::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Coupling");
    data->filter_length = prm.get_double("Filter length");
    data->alpha_min     = prm.get_double("Minimum void fraction");
    data->cell_factor   = prm.get_double("Cell size factor");
    data->two_way       = prm.get_bool("Two-way");
    data->filtered      = prm.get("Fluid velocity at grains") == "filtered";
    {
      // The force models, each parsing its own subsection (inside this one).
      auto &forces = data->forces;
      forces.clear();
      forces.push_back(
        DragModelRegistry<dim>::instance().create(prm.get("Drag model"), "Drag model"));
      if (prm.get("Lift model") != "none")
        forces.push_back(
          LiftModelRegistry<dim>::instance().create(prm.get("Lift model"), "Lift model"));
      const auto chosen = Utilities::split_string_list(prm.get("Forces"));
      for (const auto &name : GrainForceRegistry<dim>::instance().names())
        if (std::find(chosen.begin(), chosen.end(), name) != chosen.end())
          forces.push_back(GrainForceRegistry<dim>::instance().create(name, "Forces"));
      data->needs = GrainForceNeeds();
      data->reacts.clear();
      for (auto &f : forces)
        {
          f->parse_parameters(prm);
          f->set_slots(data->added_mass_slot, data->previous_velocity_slot);
          data->needs |= f->needs();
          data->reacts.push_back(f->reacts_on_fluid());
        }
      data->turbulence.parse_parameters(prm);
      if (data->turbulence.fluctuates_drag())
        data->needs.bed_turbulence = true;
    }
    // The reaction of the lift models on the fluid (seed eq. 6), the forces of their last
    // computation in a slot; the bed-surface flag of the bed's models, for the output.
    data->reaction =
      data->two_way && std::find(data->reacts.begin(), data->reacts.end(), 1) != data->reacts.end();
    if (data->reaction && !particles->layout().has(slots::reaction_force))
      data->reaction_slot = particles->layout().add(slots::reaction_force, dim, true);
    if ((data->needs.bed_turbulence || data->needs.fluid_fraction_gradient) &&
        !particles->layout().has(slots::bed_surface))
      data->bed_surface_slot = particles->layout().add(slots::bed_surface, 1, false);
    prm.enter_subsection("Bed surface");
    data->bed_band           = prm.get("Bed surface grains") == "void fraction band";
    data->bed_alpha_range[0] = prm.get_double("Minimum void fraction");
    data->bed_alpha_range[1] = prm.get_double("Maximum void fraction");
    data->bed_drag_alpha     = prm.get_double("Drag void fraction");
    prm.leave_subsection();
    // the band looks at grad alpha_f too (the top of the bed, where it grows upwards)
    if (data->bed_band && data->needs.bed_turbulence)
      data->needs.fluid_fraction_gradient = true;
    check_input(data->bed_alpha_range[0] <= data->bed_alpha_range[1],
                "`Minimum void fraction` exceeds `Maximum void fraction` in `" + where +
                  " / subsection Bed surface`.");
    data->updated           = prm.get("Fluid forces in sub-steps") == "updated";
    data->coupling_interval = prm.get_integer("Coupling interval");
    prm.leave_subsection();
    check_input(data->alpha_min > 0 && data->alpha_min < 1,
                "`Minimum void fraction` in `" + where + "` must lie in (0, 1).");
  }



  template void
  VoidFraction<2>::declare_parameters(ParameterHandler &);
  template void
  VoidFraction<3>::declare_parameters(ParameterHandler &);
  template void
  VoidFraction<2>::parse_parameters(ParameterHandler &);
  template void
  VoidFraction<3>::parse_parameters(ParameterHandler &);
} // namespace vofdem
