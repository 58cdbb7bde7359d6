#include <deal.II/base/bounding_box.h>
#include <deal.II/base/geometry_info.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe.h>
#include <deal.II/fe/mapping.h>

#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <deal.II/numerics/rtree.h>

#include <vofdem/core/point_values.h>

#include <algorithm>

namespace vofdem
{
  using namespace dealii;

  template <int dim>
  void
  owned_point_values(const Mapping<dim, dim>             &mapping,
                     const DoFHandler<dim, dim>          &dofs,
                     const TrilinosWrappers::MPI::Vector &solution,
                     const std::vector<Point<dim>>       &points,
                     std::vector<unsigned int>           &cells,
                     std::vector<double>                 &values)
  {
    using Iterator               = typename DoFHandler<dim, dim>::active_cell_iterator;
    const FiniteElement<dim> &fe = dofs.get_fe();
    const unsigned int        nc = fe.n_components();
    cells.assign(points.size(), numbers::invalid_unsigned_int);
    values.assign(points.size() * nc, 0.);

    std::vector<std::pair<BoundingBox<dim>, Iterator>> boxes;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          BoundingBox<dim> box  = mapping.get_bounding_box(cell);
          double           side = 0;
          for (unsigned int d = 0; d < dim; ++d)
            side = std::max(side, box.side_length(d));
          box.extend(0.05 * side);
          boxes.emplace_back(box, cell);
        }
    const auto tree = pack_rtree(boxes);

    std::vector<std::pair<BoundingBox<dim>, Iterator>> hits;
    Vector<double>                                     local(fe.n_dofs_per_cell());
    for (unsigned int i = 0; i < points.size(); ++i)
      {
        hits.clear();
        tree.query(boost::geometry::index::intersects(points[i]), std::back_inserter(hits));
        for (const auto &[box, cell] : hits)
          {
            Point<dim> xi;
            try
              {
                xi = mapping.transform_real_to_unit_cell(cell, points[i]);
              }
            catch (const typename Mapping<dim>::ExcTransformationFailed &)
              {
                continue;
              }
            if (!GeometryInfo<dim>::is_inside_unit_cell(xi, 1e-10))
              continue;
            xi = GeometryInfo<dim>::project_to_unit_cell(xi);
            cell->get_dof_values(solution, local);
            for (unsigned int k = 0; k < fe.n_dofs_per_cell(); ++k)
              {
                const unsigned int c = fe.system_to_component_index(k).first;
                values[i * nc + c] += local[k] * fe.shape_value_component(k, xi, c);
              }
            cells[i] = cell->active_cell_index();
            break;
          }
      }
  }

  template void
  owned_point_values<2>(const Mapping<2, 2> &,
                        const DoFHandler<2, 2> &,
                        const TrilinosWrappers::MPI::Vector &,
                        const std::vector<Point<2>> &,
                        std::vector<unsigned int> &,
                        std::vector<double> &);
  template void
  owned_point_values<3>(const Mapping<3, 3> &,
                        const DoFHandler<3, 3> &,
                        const TrilinosWrappers::MPI::Vector &,
                        const std::vector<Point<3>> &,
                        std::vector<unsigned int> &,
                        std::vector<double> &);
} // namespace vofdem
