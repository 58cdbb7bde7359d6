// DEMSolver<dim>: the bed writer, the settled grains as a LIGGGHTS data file (`Bed file`),
// written at the end of the settle stage.

#include <deal.II/base/mpi.h>

#include <deal.II/particles/particle_handler.h>

#include <vofdem/particles/particle_system.h>

#include "dem_solver_tools.h"
#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <vector>

namespace vofdem
{
  using namespace dealii;
  using namespace DEM::internal;
  using DEM::Vector3;

  template <int dim>
  void
  DEMSolver<dim>::write_bed_file() const
  {
    // id, diameter, x, v, omega of every grain, to rank 0
    std::vector<std::array<double, 11>> mine;
    for (unsigned int k = 0; k < n_local; ++k)
      {
        const auto    props = grains[k]->get_properties();
        const Vector3 x     = to3<dim>(grains[k]->get_location());
        mine.push_back({{double(grains[k]->get_id()),
                         props[diameter],
                         x[0],
                         x[1],
                         x[2],
                         props[velocity],
                         props[velocity + 1],
                         props[velocity + 2],
                         props[omega],
                         props[omega + 1],
                         props[omega + 2]}});
      }
    const auto all = Utilities::MPI::gather(context.mpi_communicator, mine, 0);
    if (Utilities::MPI::this_mpi_process(context.mpi_communicator) != 0)
      return;
    std::vector<std::array<double, 11>> bed;
    for (const auto &part : all)
      bed.insert(bed.end(), part.begin(), part.end());
    std::sort(bed.begin(), bed.end());
    Vector3 lo, hi;
    for (unsigned int d = 0; d < 3; ++d)
      {
        lo[d] = std::numeric_limits<double>::max();
        hi[d] = -lo[d];
      }
    for (const auto &g : bed)
      for (unsigned int d = 0; d < 3; ++d)
        {
          lo[d] = std::min(lo[d], g[2 + d] - 0.5 * g[1]);
          hi[d] = std::max(hi[d], g[2 + d] + 0.5 * g[1]);
        }
    const std::string name = context.output_directory + "/" + bed_file;
    std::ofstream     out(name + ".tmp");
    out << std::setprecision(17);
    out << "LIGGGHTS data file: the settled bed of a vofdem settle stage at t = "
        << context.time.time << " s (step " << context.time.step << ")\n\n"
        << bed.size() << " atoms\n1 atom types\n\n"
        << lo[0] << ' ' << hi[0] << " xlo xhi\n"
        << lo[1] << ' ' << hi[1] << " ylo yhi\n"
        << lo[2] << ' ' << hi[2] << " zlo zhi\n\nAtoms # granular: id type diameter "
        << "density x y z\n\n";
    for (const auto &g : bed)
      out << static_cast<unsigned long>(g[0]) + 1 << " 1 " << g[1] << ' ' << material.density << ' '
          << g[2] << ' ' << g[3] << ' ' << g[4] << '\n';
    out << "\nVelocities # id vx vy vz wx wy wz\n\n";
    for (const auto &g : bed)
      out << static_cast<unsigned long>(g[0]) + 1 << ' ' << g[5] << ' ' << g[6] << ' ' << g[7]
          << ' ' << g[8] << ' ' << g[9] << ' ' << g[10] << '\n';
    out.close();
    std::rename((name + ".tmp").c_str(), name.c_str());
  }



  template void
  DEMSolver<2>::write_bed_file() const;
  template void
  DEMSolver<3>::write_bed_file() const;
} // namespace vofdem
