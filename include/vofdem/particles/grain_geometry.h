// The size of a grain, in one place: its volume, mass and moment of inertia.
#pragma once

#include <cmath>

namespace vofdem
{
  namespace grain
  {
    /** Volume of a sphere of diameter d: pi d^3 / 6. */
    inline double
    sphere_volume(const double d)
    {
      return M_PI * d * d * d / 6;
    }

    /** Mass of a sphere of density rho and diameter d (the DEM's grains are spheres in 2D
        too: a 2D scene is a slice through spheres whose centres lie in the plane). */
    inline double
    sphere_mass(const double rho, const double d)
    {
      return rho * M_PI * d * d * d / 6;
    }

    /** Moment of inertia of a solid sphere of mass m and diameter d: m d^2 / 10. */
    inline double
    sphere_moment_of_inertia(const double m, const double d)
    {
      return 0.1 * m * d * d;
    }

    /**
     * The volume a grain takes from the fluid in the coupling (the solid fraction, the
     * exchange, the bed statistics): pi d^3 / 6 in 3D; in 2D the area of the disc,
     * pi d^2 / 4, per unit depth (the 2D fluid is per unit depth).
     */
    template <int dim>
    inline double
    coupled_volume(const double d)
    {
      return dim == 3 ? M_PI * d * d * d / 6 : M_PI * d * d / 4;
    }
  } // namespace grain
} // namespace vofdem
