// The raw face fluxes of the phase fraction (the fluid's velocity or a function, times
// alpha_f) with the inflow's alpha_1, and integrals of a function over the cells.

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values_extractors.h>

#include <deal.II/lac/vector.h>

#include "phase_fraction_data.h"
#include <algorithm>
#include <cmath>

namespace vofdem
{
  using namespace dealii;

  /**
   * Raw face fluxes F = int alpha_f u.n (K to L) of the fluid velocity (or the
   * function at time t), and for boundary faces the phase fraction of the inflow.
   */
  template <int dim, typename Data>
  void
  compute_fluxes(Data &d, const SimulationContext<dim> &context, const double t)
  {
    const auto &tria = context.triangulation;
    for (auto &[id, f] : d.boundary_alpha)
      f->set_time(t);
    d.velocity->set_time(t);
    d.void_fraction->set_time(t);
    std::unique_ptr<FEFaceValues<dim>> fluid_values;
    const FEValuesExtractors::Vector   velocities(0);
    const DoFHandler<dim>             *fluid_dofs = nullptr;
    unsigned int                       n_q        = 3;
    if (d.use_fluid)
      {
        fluid_dofs = &d.fluid->get_dof_handler();
        n_q        = fluid_dofs->get_fe().degree + 1;
      }
    const QGauss<dim - 1> quadrature(n_q);
    if (d.use_fluid)
      fluid_values =
        std::make_unique<FEFaceValues<dim>>(context.mapping,
                                            fluid_dofs->get_fe(),
                                            quadrature,
                                            update_values | update_JxW_values |
                                              update_normal_vectors | update_quadrature_points);
    FEFaceValues<dim> geometry(context.mapping,
                               d.fe,
                               quadrature,
                               update_JxW_values | update_normal_vectors |
                                 update_quadrature_points);
    // With the coupling: alpha_f of its Q1 field (the grains now) at the same face points.
    std::unique_ptr<FEFaceValues<dim>> coupled_values;
    std::vector<double>                coupled_alpha(quadrature.size(), 1.);
    if (d.coupled != nullptr)
      coupled_values =
        std::make_unique<FEFaceValues<dim>>(context.mapping,
                                            d.coupled->fluid_fraction_dofs().get_fe(),
                                            quadrature,
                                            update_values);
    std::vector<Tensor<1, dim>> u(quadrature.size());
    Vector<double>              value(dim);
    for (unsigned int r = 0; r < d.faces.size(); ++r)
      {
        const auto &face = d.faces[r];
        d.alpha_in[r]    = 0;
        if (face.kind == FaceKind::wall)
          {
            d.flux[r] = 0;
            continue;
          }
        FEFaceValuesBase<dim> *values   = nullptr;
        const auto            &dof_cell = d.cells[face.K];
        if (d.use_fluid)
          {
            const typename DoFHandler<dim>::active_cell_iterator fluid_cell(&tria,
                                                                            dof_cell->level(),
                                                                            dof_cell->index(),
                                                                            fluid_dofs);
            fluid_values->reinit(fluid_cell, face.face_no);
            (*fluid_values)[velocities].get_function_values(d.fluid->get_solution(), u);
            values = fluid_values.get();
          }
        else
          {
            geometry.reinit(dof_cell, face.face_no);
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              {
                d.velocity->vector_value(geometry.quadrature_point(q), value);
                for (unsigned int c = 0; c < dim; ++c)
                  u[q][c] = value[c];
              }
            values = &geometry;
          }
        if (coupled_values)
          {
            const typename DoFHandler<dim>::active_cell_iterator
              cell(&tria, dof_cell->level(), dof_cell->index(), &d.coupled->fluid_fraction_dofs());
            coupled_values->reinit(cell, face.face_no);
            coupled_values->get_function_values(d.coupled->fluid_fraction(), coupled_alpha);
            const double minimum = d.coupled->minimum_fluid_fraction();
            for (double &a : coupled_alpha)
              a = std::max(a, minimum);
          }
        double flux = 0, water = 0;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            const Point<dim> &p  = values->quadrature_point(q);
            const double      af = coupled_values           ? coupled_alpha[q] :
                                   d.constant_void_fraction ? d.void_fraction_value :
                                                              d.void_fraction->value(p);
            const double      dF = af * (u[q] * values->normal_vector(q)) * values->JxW(q);
            flux += dF;
            if (face.L == none)
              water += std::clamp(face.inflow->value(p), 0., 1.) * dF;
          }
        d.flux[r] = flux;
        if (face.L == none)
          d.alpha_in[r] = std::abs(flux) > 0 ?
                            std::clamp(water / flux, 0., 1.) :
                            std::clamp(face.inflow->value(values->quadrature_point(0)), 0., 1.);
      }
  }



  /** int_K max(alpha_f, alpha_min) of the coupling's field for every locally owned cell K. */
  template <int dim, typename Data>
  void
  coupled_cell_integrals(const Data            &d,
                         const Mapping<dim>    &mapping,
                         const Quadrature<dim> &quadrature,
                         std::vector<double>   &integral)
  {
    const auto   &dofs    = d.coupled->fluid_fraction_dofs();
    const auto   &field   = d.coupled->fluid_fraction();
    const double  minimum = d.coupled->minimum_fluid_fraction();
    FEValues<dim> fe_values(mapping, dofs.get_fe(), quadrature, update_values | update_JxW_values);
    std::vector<double> alpha(quadrature.size());
    integral.assign(d.cell_volume.size(), 0.);
    for (const unsigned int k : d.owned_cells)
      {
        const typename DoFHandler<dim>::active_cell_iterator cell(&dofs.get_triangulation(),
                                                                  d.cells[k]->level(),
                                                                  d.cells[k]->index(),
                                                                  &dofs);
        fe_values.reinit(cell);
        fe_values.get_function_values(field, alpha);
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          integral[k] += std::max(alpha[q], minimum) * fe_values.JxW(q);
      }
  }



  /** int_K f for every locally owned cell K, by `quadrature` with the scene's mapping. */
  template <int dim, typename Data>
  void
  cell_integrals(const Data            &d,
                 const Mapping<dim>    &mapping,
                 const Function<dim>   &f,
                 const Quadrature<dim> &quadrature,
                 std::vector<double>   &integral)
  {
    FEValues<dim> fe_values(mapping,
                            d.fe,
                            quadrature,
                            update_JxW_values | update_quadrature_points);
    integral.assign(d.cell_volume.size(), 0.);
    for (const unsigned int k : d.owned_cells)
      {
        fe_values.reinit(d.cells[k]);
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          integral[k] += f.value(fe_values.quadrature_point(q)) * fe_values.JxW(q);
      }
  }



  template void
  compute_fluxes<2>(PhaseFraction<2>::Data &, const SimulationContext<2> &, const double);
  template void
  coupled_cell_integrals<2>(const PhaseFraction<2>::Data &,
                            const Mapping<2> &,
                            const Quadrature<2> &,
                            std::vector<double> &);
  template void
  cell_integrals<2>(const PhaseFraction<2>::Data &,
                    const Mapping<2> &,
                    const Function<2> &,
                    const Quadrature<2> &,
                    std::vector<double> &);
  template void
  compute_fluxes<3>(PhaseFraction<3>::Data &, const SimulationContext<3> &, const double);
  template void
  coupled_cell_integrals<3>(const PhaseFraction<3>::Data &,
                            const Mapping<3> &,
                            const Quadrature<3> &,
                            std::vector<double> &);
  template void
  cell_integrals<3>(const PhaseFraction<3>::Data &,
                    const Mapping<3> &,
                    const Function<3> &,
                    const Quadrature<3> &,
                    std::vector<double> &);
} // namespace vofdem
