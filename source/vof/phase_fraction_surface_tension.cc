// What the phase fraction gives the fluid: the mixture density and viscosity, and the
// surface tension (CSF: curvature of the smoothed alpha_1, the capillary time step).

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>

#include "lumped_projection.h"
#include "phase_fraction_data.h"
#include <algorithm>
#include <cmath>
#include <limits>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    /** The fluid's coefficients from alpha_1: mixture density and viscosity (cell values). */
    template <int dim, typename Data>
    class MixtureCoefficients : public CoefficientSource<dim>
    {
    public:
      MixtureCoefficients(const Data &data)
          : data(data)
      {}

      void
      fill(const unsigned int             active_cell_index,
           const std::vector<Point<dim>> &points,
           FluidCoefficients<dim>        &coefficients) const override
      {
        const double a   = std::clamp(data.alpha[active_cell_index], 0., 1.);
        const double rho = data.density(a), mu = data.viscosity(a);
        for (unsigned int q = 0; q < coefficients.density.size(); ++q)
          {
            coefficients.density[q]            = rho;
            coefficients.viscosity[q]          = mu;
            coefficients.viscosity_gradient[q] = Tensor<1, dim>();
          }
        if (data.sigma > 0)
          add_capillary_force(active_cell_index, points, coefficients);
      }

    private:
      /**
       * sigma kappa_K grad(alpha~)(x_q): with grad alpha~ of the continuous alpha~ at the
       * points (the fluid's Gauss points, recognised by their number and position), the
       * force is a gradient of a field in the pressure space where kappa is uniform, so
       * the pressure can balance it (balanced force). At other points: the centre value.
       */
      void
      add_capillary_force(const unsigned int             k,
                          const std::vector<Point<dim>> &points,
                          FluidCoefficients<dim>        &coefficients) const
      {
        const unsigned int n = points.size();
        const unsigned int m = std::lround(std::pow(double(n), 1. / dim));
        if (!data.force_values || data.force_values->n_quadrature_points != n)
          {
            data.force_values.reset();
            if (Utilities::fixed_power<dim>(m) == n)
              data.force_values =
                std::make_unique<FEValues<dim>>(*data.mapping,
                                                data.fe_smooth,
                                                QGauss<dim>(m),
                                                update_gradients | update_quadrature_points);
            data.force_gradient.resize(n);
          }
        bool at_gauss_points = false;
        if (data.force_values)
          {
            const auto                                          &c = data.cells[k];
            const typename DoFHandler<dim>::active_cell_iterator cell(
              &data.smooth_dofs.get_triangulation(),
              c->level(),
              c->index(),
              &data.smooth_dofs);
            data.force_values->reinit(cell);
            at_gauss_points =
              (data.force_values->quadrature_point(0) - points[0]).norm() <= 1e-10 * data.h_min;
            if (at_gauss_points)
              data.force_values->get_function_gradients(data.smooth, data.force_gradient);
          }
        for (unsigned int q = 0; q < n; ++q)
          coefficients.force[q] += at_gauss_points ?
                                     data.sigma * data.curvature[k] * data.force_gradient[q] :
                                     data.capillary_force[k];
      }

    private:
      const Data &data;
    };
  } // namespace



  template <int dim>
  void
  PhaseFraction<dim>::attach_fluid(FluidSolver<dim> &fluid)
  {
    data->fluid = &fluid;
    fluid.add_coefficient_source(std::make_shared<MixtureCoefficients<dim, Data>>(*data));
  }



  /**
   * The continuum surface force sigma kappa grad(alpha~) of each owned cell at its
   * centre: alpha~ the lumped Q1 projection of the cell values (repeated `Curvature
   * smoothing` times through cell averages), n = grad alpha~ / |grad alpha~| projected
   * the same way per component, kappa = -div n.
   */
  template <int dim, typename Data>
  void
  compute_capillary_force(Data &d, const Mapping<dim> &mapping)
  {
    if (d.sigma <= 0)
      return;
    using Cell                     = typename DoFHandler<dim>::active_cell_iterator;
    std::vector<double> cell_value = d.alpha;
    for (unsigned int pass = 0; pass < d.smoothing; ++pass)
      {
        if (pass > 0)
          {
            // cell averages of the previous alpha~ (owned cells; ghosts exchanged)
            const QGauss<dim>   quadrature(2);
            FEValues<dim>       fe_values(mapping,
                                    d.fe_smooth,
                                    quadrature,
                                    update_values | update_JxW_values);
            std::vector<double> at_q(quadrature.size());
            for (const unsigned int k : d.owned_cells)
              {
                const Cell cell(&d.smooth_dofs.get_triangulation(),
                                d.cells[k]->level(),
                                d.cells[k]->index(),
                                &d.smooth_dofs);
                fe_values.reinit(cell);
                fe_values.get_function_values(d.smooth, at_q);
                double sum = 0;
                for (unsigned int q = 0; q < quadrature.size(); ++q)
                  sum += at_q[q] * fe_values.JxW(q);
                cell_value[k] = sum / d.cell_volume[k];
              }
          }
        project_lumped<dim>(
          d,
          mapping,
          [&](const Cell &cell, const FEValues<dim> &, std::vector<double> &at_q) {
            std::fill(at_q.begin(), at_q.end(), cell_value[cell->active_cell_index()]);
          },
          d.smooth,
          update_default);
      }
    const double                eps = 1e-8 / d.h_min;
    std::vector<Tensor<1, dim>> gradient(QGauss<dim>(2).size());
    for (unsigned int c = 0; c < dim; ++c)
      project_lumped<dim>(
        d,
        mapping,
        [&](const Cell &, const FEValues<dim> &fe_values, std::vector<double> &at_q) {
          fe_values.get_function_gradients(d.smooth, gradient);
          for (unsigned int q = 0; q < at_q.size(); ++q)
            {
              const double norm = gradient[q].norm();
              at_q[q]           = norm > eps ? gradient[q][c] / norm : 0.;
            }
        },
        d.normal[c],
        update_gradients);
    const QMidpoint<dim>        centre;
    FEValues<dim>               fe_values(mapping, d.fe_smooth, centre, update_gradients);
    std::vector<Tensor<1, dim>> at_centre(1);
    for (const auto &cell : d.smooth_dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          double divergence = 0;
          for (unsigned int c = 0; c < dim; ++c)
            {
              fe_values.get_function_gradients(d.normal[c], at_centre);
              divergence += at_centre[0][c];
            }
          fe_values.get_function_gradients(d.smooth, at_centre);
          const unsigned int k = cell->active_cell_index();
          d.curvature[k]       = -divergence;
          d.capillary_force[k] = d.sigma * d.curvature[k] * at_centre[0];
        }
  }



  template <int dim>
  double
  PhaseFraction<dim>::maximum_time_step() const
  {
    // The transport sub-cycles to its own Courant limit; surface tension limits the step
    // to the capillary wave time of the smallest cell (Brackbill, Kothe & Zemach 1992).
    const auto &d = *data;
    if (d.sigma <= 0)
      return std::numeric_limits<double>::max();
    return std::sqrt((d.rho_water + d.rho_air) * std::pow(d.h_min, 3) / (4 * M_PI * d.sigma));
  }



  template void
  PhaseFraction<2>::attach_fluid(FluidSolver<2> &);
  template void
  compute_capillary_force<2>(PhaseFraction<2>::Data &, const Mapping<2> &);
  template double
  PhaseFraction<2>::maximum_time_step() const;
  template void
  PhaseFraction<3>::attach_fluid(FluidSolver<3> &);
  template void
  compute_capillary_force<3>(PhaseFraction<3>::Data &, const Mapping<3> &);
  template double
  PhaseFraction<3>::maximum_time_step() const;
} // namespace vofdem
