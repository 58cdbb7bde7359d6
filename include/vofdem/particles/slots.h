// The names of the slots of a grain's property array, and the slots through which the fluid
// acts on the grains: the one place that DEM, coupling and output agree on.
#pragma once

#include <limits>

namespace vofdem
{
  /** Slot names (also the names of the particle output's fields). */
  namespace slots
  {
    // the grains (ParticleSystem)
    inline constexpr const char *velocity = "velocity";
    inline constexpr const char *diameter = "diameter";
    // the DEM
    inline constexpr const char *angular_velocity = "angular_velocity";
    inline constexpr const char *force            = "force";
    inline constexpr const char *torque           = "torque";
    inline constexpr const char *quiet_time       = "quiet_time";
    inline constexpr const char *material         = "material";
    // the coupling
    inline constexpr const char *fluid_force             = "fluid_force";
    inline constexpr const char *drag_coefficient        = "drag_coefficient";
    inline constexpr const char *drag_fluid_velocity     = "drag_fluid_velocity";
    inline constexpr const char *exchange_coefficient    = "exchange_coefficient";
    inline constexpr const char *added_mass              = "added_mass";
    inline constexpr const char *previous_fluid_velocity = "previous_fluid_velocity";
    // the coupling, with a lift model: the force the fluid feels minus of (reaction_force),
    // and 1 on the grains of the bed surface that feel the bed's turbulence (bed_surface)
    inline constexpr const char *reaction_force = "reaction_force";
    inline constexpr const char *bed_surface    = "bed_surface";
  } // namespace slots

  /**
   * How the fluid acts on a grain between two coupling updates, as the DEM integrates it:
   * the force F held over the sub-steps, plus gamma (u_f - u_p) at the grain's velocity of
   * each sub-step where gamma > 0 (`Fluid forces in sub-steps = updated`), with the
   * virtual mass m_a added to the grain's inertia. The coupling adds the slots and hands
   * them to the ParticleSystem; the DEM reads them there, and knows no drag law.
   */
  struct FluidForceSlots
  {
    static constexpr unsigned int none = std::numeric_limits<unsigned int>::max();
    /** F (N), 3 components. */
    unsigned int force = none;
    /** gamma (kg/s): 0 where the drag is in F. */
    unsigned int drag_coefficient = none;
    /** u_f at the grain (m/s), 3 components. */
    unsigned int drag_velocity = none;
    /** m_a = C rho V_p (kg). */
    unsigned int added_mass = none;
  };
} // namespace vofdem
