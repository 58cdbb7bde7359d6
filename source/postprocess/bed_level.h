// The surface of a bed of grains lying on a floor, for the bed postprocessors.
#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/tensor.h>

#include <deal.II/particles/particle_handler.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/particles/particle_system.h>

#include <vector>

namespace vofdem
{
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
