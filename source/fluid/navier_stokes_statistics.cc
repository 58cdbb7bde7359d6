// NavierStokes<dim>: the fluid's statistics (iterations, energy, divergence, errors against
// an exact solution) and what the postprocessors ask of it (the force on a boundary, p* at
// points and its mean over boundaries, flow rates).

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>

#include <deal.II/grid/grid_tools.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/point_values.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/core/statistics.h>

#include "navier_stokes.h"
#include <cmath>
#include <limits>
#include <map>

namespace vofdem
{
  using namespace dealii;

  template <int dim>
  void
  NavierStokes<dim>::find_force_dofs()
  {
    // The owned, unconstrained velocity dofs on the force boundary, with their component.
    // Faces of ghost cells count too: an owned dof may lie on a face only a ghost has.
    force_dofs.clear();
    if (force_boundary == numbers::invalid_boundary_id)
      return;
    std::map<types::global_dof_index, unsigned int> found;
    std::vector<types::global_dof_index>            face_dofs(fe->n_dofs_per_face());
    for (const auto &cell : dof_handler.active_cell_iterators())
      if ((cell->is_locally_owned() || cell->is_ghost()) && cell->at_boundary())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == force_boundary)
            {
              cell->face(f)->get_dof_indices(face_dofs);
              for (unsigned int i = 0; i < face_dofs.size(); ++i)
                {
                  const unsigned int c = fe->face_system_to_component_index(i).first;
                  if (c < dim && owned.is_element(face_dofs[i]) &&
                      !hanging_constraints.is_constrained(face_dofs[i]))
                    found[face_dofs[i]] = c;
                }
            }
    force_dofs.assign(found.begin(), found.end());
  }



  template <int dim>
  void
  NavierStokes<dim>::compute_force()
  {
    // Force on a boundary: minus the weak momentum residual tested with the
    // boundary's shape functions (a volume integral that converges at the order
    // of the solution, unlike surface quadrature of gradients).
    last_force = 0;
    if (force_boundary == numbers::invalid_boundary_id)
      return;
    SectionTimer::Scope scope(context.timer, "fluid postprocessing");
    // The residual condensed with the hanging-node constraints only: the sum over the
    // boundary's unconstrained dofs is then the residual of a conforming v_Gamma (whose
    // value at a hanging node next to the boundary interpolates its masters).
    VectorType residual(owned, comm);
    assemble_into(false, hanging_constraints, residual);
    // residual = -F: the force on the body is -F(v), v = e_c on the boundary.
    std::vector<ExactSum> f(dim);
    for (const auto &[dof, component] : force_dofs)
      f[component] += residual[dof];
    ExactSum::reduce(f, comm);
    for (unsigned int d = 0; d < dim; ++d)
      last_force[d] = f[d].value();
  }



  template <int dim>
  void
  NavierStokes<dim>::add_statistics(Statistics &statistics)
  {
    SectionTimer::Scope scope(context.timer, "fluid postprocessing");
    const TimeState    &t = context.time;
    statistics.add_integer("newton_iterations", last_newton_iterations);
    statistics.add_integer("linear_iterations", last_linear_iterations);
    statistics.add_integer("jacobian_updates", last_jacobian_updates);
    statistics.add("fluid_residual", last_residual);
    statistics.add_integer("fluid_dofs", solved_dofs);

    // Volume integrals: kinetic energy, divergence, max |u|, CFL, errors.
    const QGauss<dim>           quadrature(velocity_degree + 2);
    FEValues<dim>               fe_values(context.mapping,
                            *fe,
                            quadrature,
                            update_values | update_gradients | update_quadrature_points |
                              update_JxW_values);
    const unsigned int          n_q = quadrature.size();
    std::vector<Tensor<1, dim>> u(n_q);
    std::vector<Tensor<2, dim>> grad_u(n_q);
    std::vector<double>         div_u(n_q), p(n_q);
    std::vector<ExactSum>       sums(6); // energy, div^2, e_u^2, e_gradu^2, e_p, p_exact (mean)
    double                      max_u = 0, rate = 0;
    ExactSum                    volume;
    if (has_exact_solution)
      exact_solution.set_time(t.time);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fill_coefficients(cell, fe_values.get_quadrature_points());
          fe_values[velocities].get_function_values(present, u);
          fe_values[velocities].get_function_gradients(present, grad_u);
          fe_values[velocities].get_function_divergences(present, div_u);
          fe_values[pressure].get_function_values(present, p);
          double umax = 0;
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double JxW   = fe_values.JxW(q);
              const double alpha = coefficients.void_fraction[q];
              sums[0] += 0.5 * coefficients.density[q] * alpha * u[q].norm_square() * JxW;
              const double R_c = alpha * div_u[q] + coefficients.void_fraction_gradient[q] * u[q] +
                                 coefficients.void_fraction_rate[q];
              sums[1] += R_c * R_c * JxW;
              umax = std::max(umax, u[q].norm());
              if (has_exact_solution)
                {
                  const Point<dim> &x = fe_values.quadrature_point(q);
                  Tensor<1, dim>    e;
                  Tensor<2, dim>    ge;
                  for (unsigned int d = 0; d < dim; ++d)
                    {
                      e[d]  = u[q][d] - exact_solution.value(x, d);
                      ge[d] = grad_u[q][d] - exact_solution.parser()->gradient(x, d);
                    }
                  sums[2] += e.norm_square() * JxW;
                  sums[3] += ge.norm_square() * JxW;
                  sums[4] += (p[q] - exact_solution.value(x, dim)) * JxW;
                  sums[5] += std::pow(p[q] - exact_solution.value(x, dim), 2) * JxW;
                  volume += JxW;
                }
            }
          max_u = std::max(max_u, umax);
          rate  = std::max(rate, umax / cell->minimum_vertex_distance());
        }
    ExactSum::reduce(sums, comm);
    statistics.add("fluid_kinetic_energy", sums[0].value());
    statistics.add("divergence_l2", std::sqrt(sums[1].value()));
    statistics.add("max_velocity", dealii::Utilities::MPI::max(max_u, comm));
    statistics.add("cfl", t.steady ? 0. : dealii::Utilities::MPI::max(rate, comm) * t.dt);
    if (has_exact_solution)
      {
        std::vector<ExactSum> v{volume};
        ExactSum::reduce(v, comm);
        // || p - p_exact - c ||^2 = int (p - p_exact)^2 - (int (p - p_exact))^2 / |Omega|, with c
        // the mean difference when p* is only fixed up to a constant.
        double e_p2 = sums[5].value();
        if (pin_pressure)
          e_p2 -= sums[4].value() * sums[4].value() / v[0].value();
        statistics.add("velocity_error_l2", std::sqrt(sums[2].value()));
        statistics.add("velocity_error_h1", std::sqrt(sums[3].value()));
        statistics.add("pressure_error_l2", std::sqrt(std::max(e_p2, 0.)));
      }
  }



  template <int dim>
  void
  NavierStokes<dim>::measure_force(const types::boundary_id id, const std::string &where)
  {
    // The force is the residual at the boundary's velocity dofs, which a weakly imposed
    // tangential velocity leaves zero.
    const auto type = boundary_types.find(id);
    if (type != boundary_types.end() && type->second == FluidBoundary::weak_no_slip)
      {
        const std::string name = context.boundaries.names.at(id);
        throw InputError("Boundary '" + name + "' (`" + where +
                         "`) has `Fluid = weak no-slip`: forces are measured on `no-slip` "
                         "boundaries only; set `Fluid = no-slip` in `subsection Boundary "
                         "conditions / subsection " +
                         name + "`.");
      }
    // One boundary's force is kept (its dofs with each mesh): two postprocessors asking for
    // two boundaries would read one's force as the other's.
    if (force_boundary != numbers::invalid_boundary_id && force_boundary != id)
      throw InputError("The force is measured on one boundary per scene: '" +
                       context.boundaries.names.at(force_boundary) + "' is measured already, '" +
                       context.boundaries.names.at(id) + "' of `" + where +
                       "` cannot be too; name the same boundary.");
    force_boundary = id;
  }



  template <int dim>
  std::vector<double>
  NavierStokes<dim>::pressure_at(const std::vector<Point<dim>> &points,
                                 const std::string             &entry) const
  {
    // p* at points: found by the rank that owns the cell around the point.
    std::vector<unsigned int> cells;
    std::vector<double>       field;
    owned_point_values(context.mapping, dof_handler, present, points, cells, field);
    const unsigned int  nc = field.size() / std::max<std::size_t>(points.size(), 1);
    std::vector<double> values;
    for (unsigned int i = 0; i < points.size(); ++i)
      {
        const int          found = cells[i] != numbers::invalid_unsigned_int;
        const double       value = found ? field[i * nc + dim] : 0.;
        const unsigned int me    = dealii::Utilities::MPI::this_mpi_process(comm);
        const unsigned int owner =
          dealii::Utilities::MPI::min(found ? me : std::numeric_limits<unsigned int>::max(), comm);
        check_input(owner != std::numeric_limits<unsigned int>::max(),
                    "A point of " + entry +
                      " lies outside the mesh; give points inside the domain.");
        values.push_back(dealii::Utilities::MPI::broadcast(comm, value, owner));
      }
    return values;
  }



  template <int dim>
  std::vector<double>
  NavierStokes<dim>::mean_boundary_pressure(const std::vector<types::boundary_id> &ids) const
  {
    const unsigned int    n = ids.size();
    const QGauss<dim - 1> q_face(velocity_degree + 1);
    FEFaceValues<dim> face_values(context.mapping, *fe, q_face, update_values | update_JxW_values);
    std::vector<double>   pf(q_face.size());
    std::vector<ExactSum> sums(2 * n); // int p* and area, of each boundary
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && cell->at_boundary())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            for (unsigned int b = 0; b < n; ++b)
              if (cell->face(f)->boundary_id() == ids[b])
                {
                  face_values.reinit(cell, f);
                  face_values[pressure].get_function_values(present, pf);
                  for (unsigned int q = 0; q < q_face.size(); ++q)
                    {
                      sums[2 * b] += pf[q] * face_values.JxW(q);
                      sums[2 * b + 1] += face_values.JxW(q);
                    }
                }
    ExactSum::reduce(sums, comm);
    std::vector<double> means(n);
    for (unsigned int b = 0; b < n; ++b)
      {
        const double area = sums[2 * b + 1].value();
        means[b]          = area > 0 ? sums[2 * b].value() / area : 0.;
      }
    return means;
  }



  template <int dim>
  std::vector<double>
  NavierStokes<dim>::flow_rates(const std::vector<types::boundary_id> &ids)
  {
    const QGauss<dim - 1>       q_face(velocity_degree + 1);
    FEFaceValues<dim>           face_values(context.mapping,
                                  *fe,
                                  q_face,
                                  update_values | update_normal_vectors | update_quadrature_points |
                                    update_JxW_values);
    std::vector<Tensor<1, dim>> uf(q_face.size());
    std::vector<ExactSum>       rates(ids.size());
    void_fraction.set_time(context.time.time);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && cell->at_boundary())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            for (unsigned int b = 0; b < ids.size(); ++b)
              if (cell->face(f)->boundary_id() == ids[b])
                {
                  face_values.reinit(cell, f);
                  face_values[velocities].get_function_values(present, uf);
                  // alpha_f of the prm and of the grains
                  fill_coefficients(cell, face_values.get_quadrature_points());
                  for (unsigned int q = 0; q < q_face.size(); ++q)
                    rates[b] += coefficients.void_fraction[q] *
                                (uf[q] * face_values.normal_vector(q)) * face_values.JxW(q);
                }
    ExactSum::reduce(rates, comm);
    std::vector<double> values(ids.size());
    for (unsigned int b = 0; b < ids.size(); ++b)
      values[b] = rates[b].value();
    return values;
  }



  template void
  NavierStokes<2>::find_force_dofs();
  template void
  NavierStokes<2>::compute_force();
  template void
  NavierStokes<2>::add_statistics(Statistics &);
  template void
  NavierStokes<2>::measure_force(const types::boundary_id, const std::string &);
  template std::vector<double>
  NavierStokes<2>::pressure_at(const std::vector<Point<2>> &, const std::string &) const;
  template std::vector<double>
  NavierStokes<2>::mean_boundary_pressure(const std::vector<types::boundary_id> &) const;
  template std::vector<double>
  NavierStokes<2>::flow_rates(const std::vector<types::boundary_id> &);
  template void
  NavierStokes<3>::find_force_dofs();
  template void
  NavierStokes<3>::compute_force();
  template void
  NavierStokes<3>::add_statistics(Statistics &);
  template void
  NavierStokes<3>::measure_force(const types::boundary_id, const std::string &);
  template std::vector<double>
  NavierStokes<3>::pressure_at(const std::vector<Point<3>> &, const std::string &) const;
  template std::vector<double>
  NavierStokes<3>::mean_boundary_pressure(const std::vector<types::boundary_id> &) const;
  template std::vector<double>
  NavierStokes<3>::flow_rates(const std::vector<types::boundary_id> &);
} // namespace vofdem
