// DEMSolver<dim>: the walls the grains touch, found on the mesh: the planes of its flat
// wall boundaries and the cylinders of its curved ones.

#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/particles/particle_system.h>

#include "dem_solver_tools.h"
#include <cmath>
#include <string>
#include <vector>

namespace vofdem
{
  using namespace dealii;
  using namespace DEM::internal;
  using DEM::Vector3;

  template <int dim>
  void
  DEMSolver<dim>::find_walls()
  {
    // A boundary where grains are kept in is a set of planes (each an infinite
    // wall, so the domain must lie on the inner side of each: convex walls) or
    // a cylinder whose exact shape the mesh generator gives (the weir).
    walls.clear();
    const double size = [&] {
      double s = 0;
      for (const auto &cell : context.triangulation.active_cell_iterators())
        if (!cell->is_artificial())
          s = std::max(s, cell->diameter());
      return Utilities::MPI::max(s, context.mpi_communicator);
    }();
    const double tolerance = 1e-9 * size;
    for (const auto &[id, type] : particles.boundary_conditions())
      {
        if (type == ParticleBoundary::outflow || type == ParticleBoundary::periodic)
          continue;
        const std::string &name     = context.boundaries.names.at(id);
        const bool         friction = type == ParticleBoundary::wall;
        const auto         shape    = context.boundaries.cylinders.find(id);
        if (shape != context.boundaries.cylinders.end())
          {
            Wall wall;
            wall.point = Vector3({shape->second.point_on_axis[0],
                                  shape->second.point_on_axis[1],
                                  shape->second.point_on_axis[2]});
            wall.axis =
              Vector3({shape->second.axis[0], shape->second.axis[1], shape->second.axis[2]});
            wall.radius   = shape->second.radius;
            wall.friction = friction;
            wall.boundary = id;
            // Which side are the grains on? Ask a cell next to the boundary.
            wall.side = 1;
            int side  = 0;
            for (const auto &cell : context.triangulation.active_cell_iterators())
              if (cell->is_locally_owned())
                for (const auto &face : cell->face_iterators())
                  if (face->at_boundary() && face->boundary_id() == id)
                    {
                      Vector3 n;
                      side = wall.distance(to3<dim>(cell->center()), n) > 0 ? 1 : -1;
                    }
            const int outside = Utilities::MPI::max(side, context.mpi_communicator);
            const int inside  = Utilities::MPI::min(side, context.mpi_communicator);
            if (outside == 0 && inside == 0)
              continue; // the mesh has no face of it
            wall.side = outside == 1 ? 1 : -1;
            walls.push_back(wall);
            continue;
          }

        // The distinct planes of the boundary's faces, from all ranks.
        std::vector<std::array<double, 6>> planes;
        for (const auto &cell : context.triangulation.active_cell_iterators())
          if (cell->is_locally_owned())
            for (const auto &face : cell->face_iterators())
              if (face->at_boundary() && face->boundary_id() == id)
                {
                  const Vector3 c = to3<dim>(face->center());
                  Vector3       n;
                  if constexpr (dim == 3)
                    n = cross_product_3d(to3<dim>(face->vertex(3)) - to3<dim>(face->vertex(0)),
                                         to3<dim>(face->vertex(2)) - to3<dim>(face->vertex(1)));
                  n /= n.norm();
                  if ((to3<dim>(cell->center()) - c) * n < 0)
                    n *= -1;
                  planes.push_back({{c[0], c[1], c[2], n[0], n[1], n[2]}});
                }
        std::vector<Wall> found;
        for (const auto &part : Utilities::MPI::all_gather(context.mpi_communicator, planes))
          for (const auto &q : part)
            {
              const Vector3 c({q[0], q[1], q[2]}), n({q[3], q[4], q[5]});
              bool          known = false;
              for (const auto &w : found)
                known = known || (std::abs((c - w.point) * w.normal) < tolerance &&
                                  (n - w.normal).norm() < 1e-9);
              if (!known)
                {
                  Wall wall;
                  wall.point    = c;
                  wall.normal   = n;
                  wall.friction = friction;
                  wall.boundary = id;
                  found.push_back(wall);
                }
            }
        // Each plane is infinite: no vertex of the mesh may lie behind it.
        bool convex = true;
        for (const auto &w : found)
          for (const auto &cell : context.triangulation.active_cell_iterators())
            if (cell->is_locally_owned())
              for (const unsigned int v : cell->vertex_indices())
                convex = convex && (to3<dim>(cell->vertex(v)) - w.point) * w.normal > -tolerance;
        convex = !Utilities::MPI::logical_or(!convex, context.mpi_communicator);
        check_input(convex,
                    "Boundary '" + name +
                      "' has a face whose plane cuts through the domain: "
                      "the DEM treats flat walls as infinite planes, so a wall boundary must be "
                      "convex (a curved one needs its exact shape, which only the `weir` and "
                      "`channel with cylinder` meshes give). Make it `Particles = outflow`, or "
                      "use a mesh whose wall planes all have the whole domain on one side.");
        check_input(walls.size() + found.size() <= 64,
                    "The DEM supports at most 64 wall planes; boundary '" + name +
                      "' brings the count to " + std::to_string(walls.size() + found.size()) + ".");
        walls.insert(walls.end(), found.begin(), found.end());
      }
    // The planes of `Planes`: walls with friction, not tied to a boundary.
    for (const auto &[point, normal] : extra_planes)
      {
        Wall wall;
        wall.point    = point;
        wall.normal   = normal;
        wall.friction = true;
        wall.boundary = numbers::invalid_unsigned_int;
        walls.push_back(wall);
      }
    check_input(walls.size() <= 64,
                "The DEM supports at most 64 walls; with `Planes` of `" + where + "` there are " +
                  std::to_string(walls.size()) + ".");
  }



  template void
  DEMSolver<2>::find_walls();
  template void
  DEMSolver<3>::find_walls();
} // namespace vofdem
