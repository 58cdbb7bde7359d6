// The registry of physics, and the names of the stages of the coupled step.
#include <vofdem/core/physics_registry.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>

namespace vofdem
{
  const char *
  stage_name(const Stage stage)
  {
    switch (stage)
      {
        case Stage::void_fraction:
          return "void fraction";
        case Stage::free_surface:
          return "free surface";
        case Stage::turbulence:
          return "turbulence";
        case Stage::fluid:
          return "fluid";
        case Stage::grain_forces:
          return "grain forces";
        case Stage::grain_motion:
          return "grain motion";
      }
    return "?";
  }



  template <int dim>
  PhysicsRegistry<dim> &
  PhysicsRegistry<dim>::instance()
  {
    static PhysicsRegistry registry;
    return registry;
  }



  template <int dim>
  bool
  PhysicsRegistry<dim>::add(PhysicsEntry<dim> entry)
  {
    for (const auto &e : list)
      if (e.name == entry.name || e.order == entry.order)
        {
          std::cerr << "vofdem: the physics '" << entry.name << "' and '" << e.name
                    << "' are registered with one name or one order" << std::endl;
          std::abort();
        }
    const auto at = std::find_if(list.begin(), list.end(), [&](const auto &e) {
      return e.order > entry.order;
    });
    list.insert(at, std::move(entry));
    return true;
  }



  template class PhysicsRegistry<2>;
  template class PhysicsRegistry<3>;
} // namespace vofdem
