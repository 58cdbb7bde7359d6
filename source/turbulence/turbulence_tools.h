// What the turbulence models share: the distance of a point to a wall face (a segment in 2D, a
// quadrilateral as two triangles in 3D) and the wall faces of every rank, for k-omega SST's y
// and the van Driest damping's y+; the per-cell eddy viscosity as the fluid's coefficient.
#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <deal.II/grid/tria.h>

#include <vofdem/fluid/fluid_solver.h>

#include <algorithm>
#include <vector>

namespace vofdem
{
  namespace internal
  {
    /** Distance from p to the segment [a, b]. */
    template <int dim>
    inline double
    segment_distance(const dealii::Point<dim> &p,
                     const dealii::Point<dim> &a,
                     const dealii::Point<dim> &b)
    {
      const dealii::Tensor<1, dim> ab = b - a;
      const double                 l2 = ab * ab;
      const double                 s  = l2 > 0 ? std::clamp(((p - a) * ab) / l2, 0., 1.) : 0.;
      return (p - (a + s * ab)).norm();
    }

    /** Distance from p to the triangle (a, b, c) in 3D (the closest point by regions). */
    inline double
    triangle_distance(const dealii::Point<3> &p,
                      const dealii::Point<3> &a,
                      const dealii::Point<3> &b,
                      const dealii::Point<3> &c)
    {
      const dealii::Tensor<1, 3> n  = cross_product_3d(b - a, c - a);
      const double               n2 = n * n;
      if (n2 > 0)
        {
          // The projection onto the plane, if it lies inside (barycentric coordinates >= 0).
          const dealii::Point<3> q = p - ((p - a) * n / n2) * n;
          const double           u = (cross_product_3d(c - b, q - b) * n) / n2;
          const double           v = (cross_product_3d(a - c, q - c) * n) / n2;
          const double           w = 1 - u - v;
          if (u >= 0 && v >= 0 && w >= 0)
            return (p - q).norm();
        }
      return std::min(
        {segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)});
    }

    /** Distance from p to the boundary face of the vertices v[0], v[1] (2D) or v[0] ... v[3]
        (3D, deal.II's order: the triangles (0, 1, 3) and (0, 3, 2)). */
    template <int dim>
    inline double
    face_distance(const dealii::Point<dim> &p, const dealii::Point<dim> *v)
    {
      if constexpr (dim == 1)
        return p.distance(v[0]);
      else if constexpr (dim == 2)
        return segment_distance(p, v[0], v[1]);
      else
        return std::min(triangle_distance(p, v[0], v[1], v[3]),
                        triangle_distance(p, v[0], v[3], v[2]));
    }

    /** Is face f of the cell on one of the boundaries `ids` (the fluid's walls, inflows)? */
    template <typename Cell>
    inline bool
    on_boundary(const Cell &cell, const unsigned int f, const std::vector<unsigned int> &ids)
    {
      return cell->face(f)->at_boundary() &&
             std::find(ids.begin(), ids.end(), cell->face(f)->boundary_id()) != ids.end();
    }

    /** The vertices of the faces on the boundaries `walls` of every rank's owned cells, all
        gathered (rank order, then each rank's order of its cells), vertices_per_face a face:
        face i is the vertices [i nv, (i + 1) nv), for face_distance(). */
    template <int dim>
    std::vector<dealii::Point<dim>>
    gather_wall_faces(const dealii::Triangulation<dim> &triangulation,
                      const std::vector<unsigned int>  &walls,
                      const MPI_Comm                    comm)
    {
      const unsigned int  nv = dealii::GeometryInfo<dim>::vertices_per_face;
      std::vector<double> mine;
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned() && cell->at_boundary())
          for (const auto f : cell->face_indices())
            if (on_boundary(cell, f, walls))
              for (unsigned int v = 0; v < nv; ++v)
                for (unsigned int d = 0; d < dim; ++d)
                  mine.push_back(cell->face(f)->vertex(v)[d]);
      std::vector<dealii::Point<dim>> vertices;
      for (const auto &part : dealii::Utilities::MPI::all_gather(comm, mine))
        for (unsigned int i = 0; i < part.size() / dim; ++i)
          {
            dealii::Point<dim> p;
            for (unsigned int d = 0; d < dim; ++d)
              p[d] = part[i * dim + d];
            vertices.push_back(p);
          }
      return vertices;
    }

    /** mu_t = rho nu_t of the cell added to the viscosity at the cell's points (after the
        mixture's density, which the phase fraction's source sets before); nu_t is the
        model's vector, one value per active cell. */
    template <int dim>
    class CellEddyViscosity : public CoefficientSource<dim>
    {
    public:
      CellEddyViscosity(const std::vector<double> &nu_t)
          : nu_t(nu_t)
      {}

      void
      fill(const unsigned int                     active_cell_index,
           const std::vector<dealii::Point<dim>> &points,
           FluidCoefficients<dim>                &coefficients) const override
      {
        const double nu = nu_t[active_cell_index];
        for (unsigned int q = 0; q < points.size(); ++q)
          coefficients.viscosity[q] += coefficients.density[q] * nu;
      }

    private:
      const std::vector<double> &nu_t;
    };
  } // namespace internal
} // namespace vofdem
