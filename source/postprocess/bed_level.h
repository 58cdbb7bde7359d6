// The surface of a bed of grains lying on a floor, for the bed postprocessors.
#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/particles/particle_handler.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/particles/particle_system.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

namespace vofdem
{
  /** Declare `Bed bottom` in the current (a bed postprocessor's) subsection. */
  inline void
  declare_bed_bottom(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Bed bottom",
                      "auto",
                      dealii::Patterns::Anything(),
                      "Height (along -g, m) of the floor the bed lies on; `auto`: the lowest "
                      "point of the mesh.");
  }

  /** `Bed bottom` of the current subsection: true with `height` set for a number, false for
      `auto`; InputError naming `where` for anything else. */
  inline bool
  parse_bed_bottom(dealii::ParameterHandler &prm, const std::string &where, double &height)
  {
    const std::string text = prm.get("Bed bottom");
    if (text == "auto")
      return false;
    check_input(parse_number(text, height),
                "`Bed bottom` in `" + where + "` must be `auto` or a height in m (it is '" + text +
                  "').");
    return true;
  }

  /** Up: -g / |g| of the fluid, or the last axis without a fluid or gravity. */
  template <int dim>
  dealii::Tensor<1, dim>
  upward(const FluidSolver<dim> *fluid)
  {
    dealii::Tensor<1, dim> up;
    up[dim - 1] = 1;
    if (fluid != nullptr)
      {
        const dealii::Tensor<1, dim> g = fluid->constants().gravity;
        if (g.norm() > 0)
          up = -g / g.norm();
      }
    return up;
  }

  /** The lowest height along `up` of the mesh (collective). */
  template <int dim>
  double
  lowest_height(const dealii::parallel::distributed::Triangulation<dim, dim> &triangulation,
                const dealii::Tensor<1, dim>                                 &up,
                const MPI_Comm                                                comm)
  {
    double low = std::numeric_limits<double>::max();
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto v : cell->vertex_indices())
          low = std::min(low, up * cell->vertex(v));
    return dealii::Utilities::MPI::min(low, comm);
  }

  /** The bed's surface height and the grains' mean diameter. */
  struct BedLevel
  {
    double level         = 0;
    double mean_diameter = 0;
  };

  /**
   * The top of a bed of uniform density with the grains' mean centre height:
   * z_b = z_0 + 2 mean(z_centre - z_0), heights along `up` (-g), z_0 the floor. The same on
   * every rank (exact sums).
   */
  template <int dim>
  BedLevel
  bed_level(const ParticleSystem<dim>    &particles,
            const dealii::Tensor<1, dim> &up,
            const double                  floor,
            const MPI_Comm                comm)
  {
    const unsigned int    slot = particles.diameter_slot();
    std::vector<ExactSum> sums(2);
    for (const auto &particle : particles.handler())
      {
        sums[0] += up * particle.get_location() - floor;
        sums[1] += particle.get_properties()[slot];
      }
    ExactSum::reduce(sums, comm);
    const double n = particles.handler().n_global_particles();
    BedLevel     b;
    b.level         = floor + (n > 0 ? 2 * sums[0].value() / n : 0.);
    b.mean_diameter = n > 0 ? sums[1].value() / n : 0.;
    return b;
  }
} // namespace vofdem
