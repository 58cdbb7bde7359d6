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
  std::vector<typename DEMSolver<dim>::Wall>
  DEMSolver<dim>::bounded_patches(const types::boundary_id id,
                                  const bool               friction,
                                  const double             tolerance,
                                  std::string             &why) const
  {
    // The coarse mesh is the same on every rank, and its flat faces are the boundary's
    // shape: group them by plane, in each plane merge the faces' rectangles (in the frame
    // of the plane's first face) while two of them make one.
    struct Rectangle
    {
      double lo[2], hi[2];
    };
    struct Plane
    {
      Vector3                point, normal, t1, t2;
      std::vector<Rectangle> rectangles;
    };
    std::vector<Plane> planes;
    for (const auto &cell : context.triangulation.cell_iterators_on_level(0))
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == id)
          {
            const auto    face = cell->face(f);
            const Vector3 c    = to3<dim>(face->center());
            Vector3       n, t;
            if constexpr (dim == 3)
              {
                n = cross_product_3d(to3<dim>(face->vertex(3)) - to3<dim>(face->vertex(0)),
                                     to3<dim>(face->vertex(2)) - to3<dim>(face->vertex(1)));
                t = to3<dim>(face->vertex(1)) - to3<dim>(face->vertex(0));
              }
            else
              {
                t = to3<dim>(face->vertex(1)) - to3<dim>(face->vertex(0));
                n = Vector3({-t[1], t[0], 0.});
              }
            n /= n.norm();
            t /= t.norm();
            if ((to3<dim>(cell->center()) - c) * n < 0)
              n *= -1;
            Plane *plane = nullptr;
            for (auto &p : planes)
              if (std::abs((c - p.point) * p.normal) < tolerance && (n - p.normal).norm() < 1e-9)
                plane = &p;
            if (plane == nullptr)
              {
                planes.push_back(Plane{c, n, t, cross_product_3d(n, t), {}});
                plane = &planes.back();
              }
            Rectangle r{{1e300, 1e300}, {-1e300, -1e300}};
            for (const unsigned int v : face->vertex_indices())
              {
                const Vector3 q    = to3<dim>(face->vertex(v)) - plane->point;
                const double  u[2] = {q * plane->t1, q * plane->t2};
                for (unsigned int a = 0; a < 2; ++a)
                  {
                    r.lo[a] = std::min(r.lo[a], u[a]);
                    r.hi[a] = std::max(r.hi[a], u[a]);
                  }
              }
            // the face must be its rectangle: a quadrilateral aligned with the frame
            const double area = face->measure();
            const double box  = (r.hi[0] - r.lo[0]) * (dim == 3 ? r.hi[1] - r.lo[1] : 1.);
            if (std::abs(area - box) > 1e-9 * box)
              {
                why = "the face at " + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " +
                      std::to_string(c[2]) + " is not a rectangle aligned with its plane's";
                return {};
              }
            if (dim == 2)
              r.lo[1] = -1e300, r.hi[1] = 1e300;
            plane->rectangles.push_back(r);
          }

    std::vector<Wall> patches;
    for (auto &p : planes)
      {
        auto &rs = p.rectangles;
        // two rectangles make one when they share an edge, or one holds the other
        const auto same = [&](const double a, const double b) {
          return std::abs(a - b) < tolerance;
        };
        for (bool merged = true; merged;)
          {
            merged = false;
            for (std::size_t i = 0; i < rs.size() && !merged; ++i)
              for (std::size_t j = i + 1; j < rs.size() && !merged; ++j)
                for (unsigned int a = 0; a < 2 && !merged; ++a)
                  {
                    const unsigned int b = 1 - a;
                    if (same(rs[i].lo[b], rs[j].lo[b]) && same(rs[i].hi[b], rs[j].hi[b]) &&
                        rs[i].lo[a] <= rs[j].hi[a] + tolerance &&
                        rs[j].lo[a] <= rs[i].hi[a] + tolerance)
                      {
                        rs[i].lo[a] = std::min(rs[i].lo[a], rs[j].lo[a]);
                        rs[i].hi[a] = std::max(rs[i].hi[a], rs[j].hi[a]);
                        rs.erase(rs.begin() + j);
                        merged = true;
                      }
                  }
          }
        for (const auto &r : rs)
          {
            Wall wall;
            wall.bounded = true;
            wall.normal  = p.normal;
            wall.t1      = p.t1;
            wall.t2      = p.t2;
            wall.e1      = 0.5 * (r.hi[0] - r.lo[0]);
            wall.e2      = dim == 3 ? 0.5 * (r.hi[1] - r.lo[1]) : 1e300;
            wall.point   = p.point + (0.5 * (r.lo[0] + r.hi[0])) * p.t1 +
                         (dim == 3 ? 0.5 * (r.lo[1] + r.hi[1]) : 0.) * p.t2;
            wall.friction = friction;
            wall.boundary = id;
            patches.push_back(wall);
          }
      }
    return patches;
  }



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
        if (!convex)
          {
            // Not convex (a pit in a floor): each plane of the boundary becomes the
            // rectangles its coarse faces tile, bounded planes with edge contacts.
            std::string why;
            found = bounded_patches(id, friction, tolerance, why);
            check_input(why.empty(),
                        "Boundary '" + name +
                          "' is not convex (a face's plane cuts through the domain), and the "
                          "DEM can make it of bounded walls only when each of its planes is "
                          "tiled by rectangles: " +
                          why +
                          ". Make it `Particles = outflow`, or use a mesh whose wall planes all "
                          "have the whole domain on one side.");
          }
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



  template std::vector<DEMSolver<2>::Wall>
  DEMSolver<2>::bounded_patches(const types::boundary_id,
                                const bool,
                                const double,
                                std::string &) const;
  template std::vector<DEMSolver<3>::Wall>
  DEMSolver<3>::bounded_patches(const types::boundary_id,
                                const bool,
                                const double,
                                std::string &) const;
  template void
  DEMSolver<2>::find_walls();
  template void
  DEMSolver<3>::find_walls();
} // namespace vofdem
