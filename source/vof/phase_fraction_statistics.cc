// The phase fraction's statistics (water volume and its error, bounds, the error against an
// exact solution) and what the postprocessors ask of it (bubble, front, surface elevation).

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>

#include <deal.II/fe/fe_values_extractors.h>

#include <deal.II/lac/vector.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/statistics.h>

#include "lumped_projection.h"
#include "phase_fraction_data.h"
#include <algorithm>
#include <cmath>
#include <limits>

namespace vofdem
{
  using namespace dealii;

  template <int dim>
  void
  PhaseFraction<dim>::add_statistics(Statistics &statistics)
  {
    auto                 &d = *data;
    std::vector<ExactSum> sums(1);
    double                a_min = 1, a_max = 0;
    for (const unsigned int k : d.owned_cells)
      {
        sums[0] += d.alpha[k] * d.fluid_volume[k];
        a_min = std::min(a_min, d.alpha[k]);
        a_max = std::max(a_max, d.alpha[k]);
      }
    ExactSum::reduce(sums, context.mpi_communicator);
    const double water = sums[0].value();
    if (d.initial_water < 0)
      d.initial_water = water;
    statistics.add("water_volume", water);
    statistics.add("water_volume_error",
                   (water + d.boundary_outflow - d.initial_water) /
                     std::max(d.initial_water, std::numeric_limits<double>::min()));
    statistics.add("alpha_min", Utilities::MPI::min(a_min, context.mpi_communicator));
    statistics.add("alpha_max", Utilities::MPI::max(a_max, context.mpi_communicator));
    statistics.add("vof_continuity_error", d.continuity_error);
    statistics.add_integer("vof_subcycles", d.subcycles);
    statistics.add_integer("vof_correction_iterations", d.correction_iterations);

    if (d.exact)
      {
        // Cell averages of the exact phase fraction (kept per mesh if it does not depend on t).
        if (!d.exact_steady || d.exact_mean.empty())
          {
            d.exact->set_time(context.time.time);
            cell_integrals<dim>(d,
                                context.mapping,
                                *d.exact,
                                QIterated<dim>(QGauss<1>(2), 5),
                                d.exact_mean);
          }
        std::vector<ExactSum> error(1);
        for (const unsigned int k : d.owned_cells)
          error[0] += std::abs(d.alpha[k] * d.cell_volume[k] - d.exact_mean[k]);
        ExactSum::reduce(error, context.mpi_communicator);
        statistics.add("phase_fraction_error_l1", error[0].value());
      }
  }



  template <int dim>
  void
  PhaseFraction<dim>::measure_bubble()
  {
    data->bubble = true;
  }



  template <int dim>
  void
  PhaseFraction<dim>::measure_front(const types::boundary_id boundary)
  {
    data->front_boundary = boundary;
  }



  template <int dim>
  void
  PhaseFraction<dim>::measure_surface_elevation(const std::vector<std::array<double, 2>> &lines,
                                                const std::string                        &entry)
  {
    data->elevation_points = lines;
    data->elevation_entry  = entry;
  }



  template <int dim>
  double
  PhaseFraction<dim>::front_position() const
  {
    const auto &d = *data;
    // The farthest alpha_1 = 0.5 crossing in +x between cells along the boundary.
    double front = -std::numeric_limits<double>::max();
    for (const unsigned int k : d.owned_cells)
      if (d.on_front[k] && d.alpha[k] >= 0.5)
        front = std::max(front, d.centroid[k][0]);
    for (const auto &face : d.faces)
      if (face.L != none && face.K_owned && d.on_front[face.K] && d.on_front[face.L] &&
          std::abs(face.normal[0]) > 0.7)
        {
          unsigned int left = face.K, right = face.L;
          if (d.centroid[left][0] > d.centroid[right][0])
            std::swap(left, right);
          const double a0 = d.alpha[left], a1 = d.alpha[right];
          if (a0 >= 0.5 && a1 < 0.5)
            front = std::max(front,
                             d.centroid[left][0] + (a0 - 0.5) / (a0 - a1) *
                                                     (d.centroid[right][0] - d.centroid[left][0]));
        }
    return Utilities::MPI::max(front, context.mpi_communicator);
  }



  template <int dim>
  std::vector<double>
  PhaseFraction<dim>::surface_elevations() const
  {
    const auto         &d = *data;
    std::vector<double> elevations;
    for (unsigned int e = 0; e < d.elevation_points.size(); ++e)
      {
        // The column of cells on the line, from all ranks, by height of the centres.
        std::vector<std::pair<double, double>> mine;
        for (const unsigned int k : d.elevation_cells[e])
          mine.emplace_back(d.centroid[k][dim - 1], d.alpha[k]);
        std::vector<std::pair<double, double>> column;
        for (const auto &part : Utilities::MPI::all_gather(context.mpi_communicator, mine))
          column.insert(column.end(), part.begin(), part.end());
        std::sort(column.begin(), column.end());
        // The highest crossing from water (>= 0.5) below to air above; a column all of
        // water gives its highest centre, one without water its lowest.
        double elevation = column.empty() ? 0. : column.front().first;
        if (!column.empty() && column.back().second >= 0.5)
          elevation = column.back().first;
        else
          for (std::size_t i = column.size(); i-- > 1;)
            {
              const auto &[y0, a0] = column[i - 1];
              const auto &[y1, a1] = column[i];
              if (a0 >= 0.5 && a1 < 0.5)
                {
                  elevation = y0 + (a0 - 0.5) / (a0 - a1) * (y1 - y0);
                  break;
                }
            }
        elevations.push_back(elevation);
      }
    return elevations;
  }



  namespace
  {
    /**
     * 2D: the length of the alpha~ = 0.5 contour in a cell, by marching squares on the
     * vertex values of the Q1 field (straight edges, linear interpolation on each edge; a
     * saddle pairs the crossings in the order around the cell). 3D: 0 (not used).
     */
    template <int dim, typename VectorType>
    double
    contour_length(const typename DoFHandler<dim>::active_cell_iterator &cell,
                   const VectorType                                     &field)
    {
      if constexpr (dim != 2)
        return 0;
      else
        {
          dealii::Vector<double> a(4);
          cell->get_dof_values(field, a);
          // vertices 0 1 3 2 go around the cell
          constexpr unsigned int around[5] = {0, 1, 3, 2, 0};
          Point<dim>             crossing[4];
          unsigned int           n = 0;
          for (unsigned int e = 0; e < 4; ++e)
            {
              const unsigned int i = around[e], j = around[e + 1];
              if ((a[i] - 0.5) * (a[j] - 0.5) < 0)
                crossing[n++] = cell->vertex(i) +
                                (0.5 - a[i]) / (a[j] - a[i]) * (cell->vertex(j) - cell->vertex(i));
            }
          if (n == 2)
            return crossing[0].distance(crossing[1]);
          if (n == 4)
            return crossing[0].distance(crossing[1]) + crossing[2].distance(crossing[3]);
          return 0;
        }
    }
  } // namespace



  template <int dim>
  typename PhaseFraction<dim>::BubbleMetrics
  PhaseFraction<dim>::bubble_metrics()
  {
    auto &d    = *data;
    using Cell = typename DoFHandler<dim>::active_cell_iterator;
    // alpha~: one lumped projection of the cell values (not the smoothed field of the
    // surface tension, whose 0.5 contour the smoothing moves)
    project_lumped<dim>(
      d,
      context.mapping,
      [&](const Cell &cell, const FEValues<dim> &, std::vector<double> &at_q) {
        std::fill(at_q.begin(), at_q.end(), d.alpha[cell->active_cell_index()]);
      },
      d.work,
      update_default);
    const QGauss<dim>              quadrature(2);
    FEValues<dim>                  fe_values(context.mapping,
                            d.fe_smooth,
                            quadrature,
                            update_gradients | update_JxW_values | update_quadrature_points);
    std::unique_ptr<FEValues<dim>> fluid_values;
    if (d.fluid)
      fluid_values = std::make_unique<FEValues<dim>>(context.mapping,
                                                     d.fluid->get_dof_handler().get_fe(),
                                                     quadrature,
                                                     update_values);
    std::vector<Tensor<1, dim>>      gradient(quadrature.size()), u(quadrature.size());
    std::vector<ExactSum>            sums(4); // area, int y, int u_y, perimeter
    const FEValuesExtractors::Vector velocities(0);
    for (const unsigned int k : d.owned_cells)
      {
        const auto &c = d.cells[k];
        const Cell  cell(&context.triangulation, c->level(), c->index(), &d.smooth_dofs);
        fe_values.reinit(cell);
        fe_values.get_function_gradients(d.work, gradient);
        const double air = 1 - d.alpha[k];
        if (fluid_values)
          {
            const Cell fluid_cell(&context.triangulation,
                                  c->level(),
                                  c->index(),
                                  &d.fluid->get_dof_handler());
            fluid_values->reinit(fluid_cell);
            (*fluid_values)[velocities].get_function_values(d.fluid->get_solution(), u);
          }
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            const double JxW = fe_values.JxW(q);
            sums[0] += air * JxW;
            sums[1] += air * fe_values.quadrature_point(q)[dim - 1] * JxW;
            sums[2] += air * u[q][dim - 1] * JxW;
            if (dim == 3)
              sums[3] += gradient[q].norm() * JxW;
          }
        if (dim == 2)
          sums[3] += contour_length<dim>(cell, d.work);
      }
    ExactSum::reduce(sums, context.mpi_communicator);
    const double area = sums[0].value(), perimeter = sums[3].value();
    const double equal =
      dim == 2 ? 2 * std::sqrt(M_PI * area) : std::pow(M_PI, 1. / 3) * std::pow(6 * area, 2. / 3);
    BubbleMetrics bubble;
    bubble.area          = area;
    bubble.center_y      = area > 0 ? sums[1].value() / area : 0.;
    bubble.rise_velocity = area > 0 ? sums[2].value() / area : 0.;
    bubble.circularity   = perimeter > 0 ? equal / perimeter : 0.;
    return bubble;
  }



  template void
  PhaseFraction<2>::add_statistics(Statistics &);
  template PhaseFraction<2>::BubbleMetrics
  PhaseFraction<2>::bubble_metrics();
  template void
  PhaseFraction<2>::measure_bubble();
  template void
  PhaseFraction<2>::measure_front(const types::boundary_id);
  template void
  PhaseFraction<2>::measure_surface_elevation(const std::vector<std::array<double, 2>> &,
                                              const std::string &);
  template double
  PhaseFraction<2>::front_position() const;
  template std::vector<double>
  PhaseFraction<2>::surface_elevations() const;
  template void
  PhaseFraction<3>::add_statistics(Statistics &);
  template PhaseFraction<3>::BubbleMetrics
  PhaseFraction<3>::bubble_metrics();
  template void
  PhaseFraction<3>::measure_bubble();
  template void
  PhaseFraction<3>::measure_front(const types::boundary_id);
  template void
  PhaseFraction<3>::measure_surface_elevation(const std::vector<std::array<double, 2>> &,
                                              const std::string &);
  template double
  PhaseFraction<3>::front_position() const;
  template std::vector<double>
  PhaseFraction<3>::surface_elevations() const;
} // namespace vofdem
