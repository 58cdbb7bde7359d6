// The distance of a point to a wall face (a segment in 2D, a quadrilateral as two triangles in
// 3D), for the turbulence models' wall distance: k-omega SST's y, the van Driest damping's y+.
#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <algorithm>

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
  } // namespace internal
} // namespace vofdem
