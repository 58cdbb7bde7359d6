// The DEM's per-grain kicks and drift (a private header of source/dem/): defined here, so
// that step(), the ghost exchange and the move prediction of the statistics, in three
// files, inline the same operations (and give the same bits).
#pragma once

#include <deal.II/base/numbers.h>

#include <vofdem/dem/dem_solver.h>
#include <vofdem/particles/grain_geometry.h>

#include "dem_solver_tools.h"

namespace vofdem
{
  template <int dim>
  inline double
  DEMSolver<dim>::half_spin_kick(const unsigned int k, const double dt) const
  {
    // dt / 2I of a solid sphere, I = m d^2 / 10 (m_ and r_ from the last rebuild)
    const double m = m_[k];
    const double d = 2 * r_[k];
    const double I = grain::sphere_moment_of_inertia(m, d);
    return 0.5 * dt / I;
  }



  template <int dim>
  inline double
  DEMSolver<dim>::half_kick(const unsigned int k, const double *props, const double dt) const
  {
    // with the coupling's virtual mass, the fluid carried along adds to the inertia
    const double m = m_[k];
    const double m_translation =
      added_mass != dealii::numbers::invalid_unsigned_int ? m + props[added_mass] : m;
    return 0.5 * dt / m_translation;
  }



  template <int dim>
  inline DEM::Vector3
  DEMSolver<dim>::next_location(const unsigned int k, const double *props, DEM::Vector3 &v) const
  {
    // step()'s first half kick and drift, in its operations (so in its bits)
    const double h = half_kick(k, props, dt_step);
    DEM::Vector3 x = DEM::internal::to3<dim>(*location_of[k]);
    for (unsigned int c = 0; c < 3; ++c)
      {
        v[c] = props[velocity + c] + h * props[force + c];
        x[c] += dt_step * v[c];
      }
    return x;
  }



} // namespace vofdem
