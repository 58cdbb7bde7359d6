// The fluid as a physics of the scene.
#include <vofdem/core/physics_registry.h>
#include <vofdem/fluid/fluid_solver.h>

VOFDEM_REGISTER_PHYSICS(vofdem::FluidSolver, "fluid", 40)
