// NavierStokes<dim>: the residual -F and the Jacobian of the discrete momentum and
// continuity equations (the coefficients at the quadrature points, the cell terms, the loop).

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <vofdem/core/fault_injection.h>
#include <vofdem/core/section_timer.h>

#include "navier_stokes.h"
#include <cmath>
#include <limits>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    /** Diameter of the circle/sphere of the cell's measure, divided by the degree. */
    template <int dim>
    double
    element_size(const double measure, const unsigned int degree)
    {
      const double d = dim == 2 ? std::sqrt(4. * measure / M_PI) : std::cbrt(6. * measure / M_PI);
      return d / degree;
    }
  } // namespace



  template <int dim>
  void
  NavierStokes<dim>::fill_coefficients(const typename DoFHandler<dim>::active_cell_iterator &cell,
                                       const std::vector<Point<dim>>                        &points)
  {
    const unsigned int n = points.size();
    coefficients.resize(n);
    const TimeState &t           = context.time;
    const double     t_new       = t.time;
    const bool       alpha_fixed = void_fraction.is_constant();
    density.set_time(t_new);
    viscosity.set_time(t_new);
    exchange.set_time(t_new);
    particle_velocity.set_time(t_new);
    body_force.set_time(t_new);
    void_fraction.set_time(t_new);
    for (unsigned int q = 0; q < n; ++q)
      {
        const Point<dim> &p                    = points[q];
        coefficients.density[q]                = density.value(p);
        coefficients.viscosity[q]              = viscosity.value(p);
        coefficients.viscosity_gradient[q]     = viscosity.gradient(p);
        coefficients.void_fraction[q]          = void_fraction.value(p);
        coefficients.void_fraction_gradient[q] = void_fraction.gradient(p);
        coefficients.exchange_coefficient[q]   = exchange.value(p);
        coefficients.particle_velocity[q]      = particle_velocity.vector_value(p);
        coefficients.force[q]                  = body_force.vector_value(p);
        coefficients.void_fraction_rate[q]     = 0;
      }
    // (tests of the run-time checks: VOFDEM_INJECT_NAN=fluid:<step>:<point>)
    if (const auto &fault = NanInjection::get(); fault.at("fluid", t.step))
      {
        Point<dim> p;
        for (unsigned int d = 0; d < dim && d < fault.point.size(); ++d)
          p[d] = fault.point[d];
        if (cell->point_inside(p))
          for (unsigned int q = 0; q < n; ++q)
            coefficients.force[q][0] = std::numeric_limits<double>::quiet_NaN();
      }
    if (!alpha_fixed && !t.steady)
      {
        // d(alpha)/dt with the weights of the time scheme, so that the discrete
        // continuity equation matches the discrete momentum equation.
        alpha_old.resize(n);
        alpha_older.resize(n);
        void_fraction.set_time(t_new - t.dt);
        for (unsigned int q = 0; q < n; ++q)
          alpha_old[q] = void_fraction.value(points[q]);
        if (a2 != 0)
          {
            void_fraction.set_time(t_new - t.dt - t.dt_old);
            for (unsigned int q = 0; q < n; ++q)
              alpha_older[q] = void_fraction.value(points[q]);
          }
        for (unsigned int q = 0; q < n; ++q)
          coefficients.void_fraction_rate[q] = a0 * coefficients.void_fraction[q] +
                                               a1 * alpha_old[q] +
                                               (a2 != 0 ? a2 * alpha_older[q] : 0.);
        void_fraction.set_time(t_new);
      }
    for (const auto &source : sources)
      source->fill(cell->active_cell_index(), points, coefficients);
  }



  template <int dim>
  void
  NavierStokes<dim>::local_system(const typename DoFHandler<dim>::active_cell_iterator &cell,
                                  FEValues<dim>                                        &fe_values,
                                  FEFaceValues<dim>  &fe_face_values,
                                  const bool          matrix,
                                  FullMatrix<double> &local_matrix,
                                  Vector<double>     &local_rhs)
  {
    const unsigned int n_dofs             = fe->n_dofs_per_cell();
    const unsigned int n_q                = fe_values.n_quadrature_points;
    const bool         second_derivatives = equal_order && velocity_degree > 1;
    fe_values.reinit(cell);
    fill_coefficients(cell, fe_values.get_quadrature_points());

    // Present state and history at the quadrature points (scratch kept between cells:
    // no allocation in the cell loop).
    ScratchData &sd = scratch;
    sd.resize(n_q, n_dofs);
    auto &u = sd.u, &u_old = sd.u_old, &u_older = sd.u_older, &grad_p = sd.grad_p;
    auto &hess_u = sd.hess_u;
    auto &grad_u = sd.grad_u;
    auto &p = sd.p, &div_u = sd.div_u;
    // The cell's dof values, read once per vector, and the fields at the quadrature
    // points summed over the shape functions (one component each).
    const bool transient = !context.time.steady;
    cell->get_dof_values(present, sd.local_present);
    if (transient)
      {
        cell->get_dof_values(old_solution, sd.local_old);
        if (a2 != 0)
          cell->get_dof_values(older_solution, sd.local_older);
      }
    for (unsigned int q = 0; q < n_q; ++q)
      {
        u[q]       = 0;
        u_old[q]   = 0;
        u_older[q] = 0;
        grad_u[q]  = 0;
        grad_p[q]  = 0;
        p[q]       = 0;
        hess_u[q]  = 0;
        for (unsigned int i = 0; i < n_dofs; ++i)
          {
            const unsigned int    c  = shape_component[i];
            const double          N  = fe_values.shape_value(i, q);
            const Tensor<1, dim> &gN = fe_values.shape_grad(i, q);
            const double          U  = sd.local_present(i);
            if (c < dim)
              {
                u[q][c] += U * N;
                grad_u[q][c] += U * gN;
                if (transient)
                  {
                    u_old[q][c] += sd.local_old(i) * N;
                    if (a2 != 0)
                      u_older[q][c] += sd.local_older(i) * N;
                  }
                if (second_derivatives)
                  hess_u[q][c] += U * fe_values.shape_hessian(i, q);
              }
            else
              {
                p[q] += U * N;
                grad_p[q] += U * gN;
              }
          }
        div_u[q] = trace(grad_u[q]);
      }

    // (the Jacobian's per-shape-function values: N_i, grad N_i, grad N_i . u, and the
    // Laplacian and grad div of a velocity function)
    auto &lap_phi = sd.lap_phi, &grad_div_phi = sd.grad_div_phi;
    auto &shape_value = sd.shape_value, &shape_grad_u = sd.shape_grad_u;
    auto &shape_grad = sd.shape_grad;

    const double h  = element_size<dim>(cell->measure(), velocity_degree);
    const double dt = context.time.dt;
    local_matrix    = 0;
    local_rhs       = 0;

    for (unsigned int q = 0; q < n_q; ++q)
      {
        const double          rho    = coefficients.density[q];
        const double          mu     = coefficients.viscosity[q];
        const double          alpha  = coefficients.void_fraction[q];
        const Tensor<1, dim> &galpha = coefficients.void_fraction_gradient[q];
        const double          K      = coefficients.exchange_coefficient[q];
        const Tensor<1, dim> &gmu    = coefficients.viscosity_gradient[q];
        const double          JxW    = fe_values.JxW(q);

        Tensor<1, dim> u_t;
        if (transient)
          u_t = a0 * u[q] + a1 * u_old[q] + (a2 != 0 ? a2 * u_older[q] : Tensor<1, dim>());
        const Tensor<1, dim> convection = grad_u[q] * u[q];
        const Tensor<1, dim> f          = alpha * (rho - reference_density) * gravity +
                                 coefficients.force[q] + K * coefficients.particle_velocity[q];
        const Tensor<2, dim> sym_grad = grad_u[q] + transpose(grad_u[q]);
        Tensor<2, dim>       tau      = laplacian_form ? mu * grad_u[q] : mu * sym_grad;
        if (!laplacian_form)
          for (unsigned int d = 0; d < dim; ++d)
            tau[d][d] -= 2. / 3. * mu * div_u[q];

        // div(alpha tau(v)) in strong form, from the Laplacian, grad div, gradient and
        // divergence of v (equal order: SUPG/PSPG need the whole strong residual to be
        // consistent, with variable mu and alpha too).
        const auto div_alpha_tau = [&](const Tensor<1, dim> &lap,
                                       const Tensor<1, dim> &grad_div,
                                       const Tensor<2, dim> &g,
                                       const double          div) {
          if (laplacian_form)
            return Tensor<1, dim>(alpha * mu * lap);
          const Tensor<2, dim> S = g + transpose(g);
          Tensor<2, dim>       t = mu * S;
          for (unsigned int d = 0; d < dim; ++d)
            t[d][d] -= 2. / 3. * mu * div;
          return Tensor<1, dim>(
            alpha * (mu * (lap + grad_div) + S * gmu - 2. / 3. * (mu * grad_div + div * gmu)) +
            t * galpha);
        };

        // Strong residuals (momentum per volume, continuity).
        const Tensor<1, dim> inertia = alpha * rho * (u_t + convection);
        Tensor<1, dim>       R_m     = inertia + alpha * grad_p[q] + K * u[q] - f;
        if (equal_order)
          {
            Tensor<1, dim> lap, grad_div;
            if (second_derivatives)
              for (unsigned int c = 0; c < dim; ++c)
                for (unsigned int i = 0; i < dim; ++i)
                  {
                    lap[c] += hess_u[q][c][i][i];
                    grad_div[i] += hess_u[q][c][i][c];
                  }
            R_m -= div_alpha_tau(lap, grad_div, grad_u[q], div_u[q]);
          }
        const double R_c = alpha * div_u[q] + galpha * u[q] + coefficients.void_fraction_rate[q];

        // Stabilisation parameters.
        double tau_m = 0, tau_c = grad_div;
        if (equal_order)
          {
            const double nu = mu / rho;
            const double U  = u[q].norm();
            tau_m = 1. / std::sqrt((transient ? 4. / (dt * dt) : 0.) + 4. * U * U / (h * h) +
                                   9. * 16. * nu * nu / (h * h * h * h));
            tau_c += rho * U * h / 2.;
          }

        // The residual: each shape function of the FESystem has one non-zero
        // component c (N e_c for the velocity, N for the pressure).
        for (unsigned int i = 0; i < n_dofs; ++i)
          {
            const unsigned int    c  = shape_component[i];
            const double          N  = fe_values.shape_value(i, q);
            const Tensor<1, dim> &gN = fe_values.shape_grad(i, q);
            double                r;
            if (c < dim)
              {
                r = (inertia[c] + K * u[q][c] - f[c] - p[q] * galpha[c]) * N +
                    alpha * (tau[c] * gN) + (tau_c * R_c - p[q] * alpha) * gN[c];
                if (equal_order)
                  r += tau_m * (gN * u[q]) * R_m[c];
              }
            else
              {
                r = N * R_c;
                if (equal_order)
                  r += tau_m / rho * (gN * R_m);
              }
            local_rhs(i) -= r * JxW;
          }

        if (!matrix)
          continue;
        // The Jacobian. Each shape function i of the FESystem has one non-zero component
        // c_i: a velocity function is phi_i = N_i e_c, grad phi_i = e_c (x) grad N_i; a
        // pressure function is psi_i = N_i. The j side is built as tensors (the strong
        // residuals' derivatives); the i side is written out per component, which
        // leaves out the products with zeros of the tensor forms.
        for (unsigned int i = 0; i < n_dofs; ++i)
          {
            const unsigned int c = shape_component[i];
            shape_value[i]       = fe_values.shape_value(i, q);
            shape_grad[i]        = fe_values.shape_grad(i, q);
            shape_grad_u[i]      = shape_grad[i] * u[q];
            if (second_derivatives && c < dim)
              {
                const Tensor<2, dim> hess = fe_values.shape_hessian(i, q);
                lap_phi[i]                = Tensor<1, dim>();
                grad_div_phi[i]           = Tensor<1, dim>();
                lap_phi[i][c]             = trace(hess);
                for (unsigned int d = 0; d < dim; ++d)
                  grad_div_phi[i][d] = hess[d][c];
              }
          }

        for (unsigned int j = 0; j < n_dofs; ++j)
          {
            // Derivatives of the strong residuals in direction of shape function j.
            const unsigned int    cj  = shape_component[j];
            const bool            vj  = cj < dim;
            const double          Nj  = shape_value[j];
            const Tensor<1, dim> &gNj = shape_grad[j];
            Tensor<1, dim>        phi_j;
            Tensor<2, dim>        grad_phi_j;
            double                div_phi_j = 0, psi_j = 0;
            Tensor<1, dim>        grad_psi_j;
            if (vj)
              {
                phi_j[cj]      = Nj;
                grad_phi_j[cj] = gNj;
                div_phi_j      = gNj[cj];
              }
            else
              {
                psi_j      = Nj;
                grad_psi_j = gNj;
              }
            Tensor<1, dim> dinertia = alpha * rho * (a0 * phi_j + grad_phi_j * u[q]);
            if (newton)
              dinertia += alpha * rho * (grad_u[q] * phi_j);
            Tensor<2, dim> dtau;
            if (laplacian_form)
              dtau = mu * grad_phi_j;
            else
              {
                dtau = mu * (grad_phi_j + transpose(grad_phi_j));
                for (unsigned int d = 0; d < dim; ++d)
                  dtau[d][d] -= 2. / 3. * mu * div_phi_j;
              }
            const double   dR_c = alpha * div_phi_j + galpha * phi_j;
            Tensor<1, dim> dR_m;
            if (equal_order)
              {
                const Tensor<1, dim> zero;
                dR_m = dinertia -
                       div_alpha_tau(vj ? lap_phi[j] : zero,
                                     vj ? grad_div_phi[j] : zero,
                                     grad_phi_j,
                                     div_phi_j) +
                       alpha * grad_psi_j + K * phi_j;
              }
            const double KN_j = K * Nj;
            for (unsigned int i = 0; i < n_dofs; ++i)
              {
                const unsigned int    c  = shape_component[i];
                const double          N  = shape_value[i];
                const Tensor<1, dim> &gN = shape_grad[i];
                double                a;
                if (c < dim)
                  {
                    a = dinertia[c] * N + alpha * (dtau[c] * gN) -
                        psi_j * (alpha * gN[c] + galpha[c] * N) + (c == cj ? KN_j * N : 0.) +
                        tau_c * dR_c * gN[c];
                    if (equal_order)
                      {
                        a += tau_m * shape_grad_u[i] * dR_m[c];
                        if (newton && vj)
                          a += tau_m * gN[cj] * Nj * R_m[c];
                      }
                  }
                else
                  {
                    a = N * dR_c;
                    if (equal_order)
                      a += tau_m / rho * (gN * dR_m);
                  }
                local_matrix(i, j) += a * JxW;
              }
          }
      }

    // Traction of `pressure` boundaries: alpha (tau - p* I) n = -p0 alpha n.
    if (!boundary_pressure.empty() && cell->at_boundary())
      for (const auto face : cell->face_indices())
        if (cell->face(face)->at_boundary() &&
            boundary_pressure.count(cell->face(face)->boundary_id()) == 1)
          {
            auto &p_function = *boundary_pressure.at(cell->face(face)->boundary_id());
            fe_face_values.reinit(cell, face);
            void_fraction.set_time(context.time.time);
            p_function.set_time(context.time.time);
            for (unsigned int q = 0; q < fe_face_values.n_quadrature_points; ++q)
              {
                const double alpha = void_fraction.value(fe_face_values.quadrature_point(q));
                const double p0    = p_function.value(fe_face_values.quadrature_point(q));
                for (unsigned int i = 0; i < n_dofs; ++i)
                  local_rhs(i) -=
                    p0 * alpha *
                    (fe_face_values[velocities].value(i, q) * fe_face_values.normal_vector(q)) *
                    fe_face_values.JxW(q);
              }
          }

    // Backflow term of `pressure` and `outflow` faces (Esmaily-Moghadam et al. 2011): the
    // traction gets beta rho alpha m u with m = min(u.n, 0), so the residual -beta rho alpha
    // m (u . v); its exact Jacobian -beta rho alpha (m phi_j + [m < 0] (phi_j . n) u) . phi_i.
    if (backflow > 0 && cell->at_boundary())
      for (const auto face : cell->face_indices())
        {
          if (!cell->face(face)->at_boundary())
            continue;
          const auto type = boundary_types.find(cell->face(face)->boundary_id());
          if (type == boundary_types.end() ||
              (type->second != FluidBoundary::pressure && type->second != FluidBoundary::outflow))
            continue;
          fe_face_values.reinit(cell, face);
          auto &phi    = sd.phi;
          bool  filled = false; // the face's coefficients, once, at its first inflow point
          for (unsigned int q = 0; q < fe_face_values.n_quadrature_points; ++q)
            {
              Tensor<1, dim> uq;
              for (unsigned int i = 0; i < n_dofs; ++i)
                {
                  phi[i] = fe_face_values[velocities].value(i, q);
                  uq += sd.local_present(i) * phi[i];
                }
              const Tensor<1, dim> &n = fe_face_values.normal_vector(q);
              const double          m = std::min(uq * n, 0.);
              if (m == 0)
                continue;
              if (!filled)
                fill_coefficients(cell, fe_face_values.get_quadrature_points());
              filled         = true;
              const double c = backflow * coefficients.density[q] * coefficients.void_fraction[q] *
                               fe_face_values.JxW(q);
              for (unsigned int i = 0; i < n_dofs; ++i)
                {
                  local_rhs(i) += c * m * (uq * phi[i]);
                  if (!matrix)
                    continue;
                  for (unsigned int j = 0; j < n_dofs; ++j)
                    local_matrix(i, j) -=
                      c * (m * (phi[j] * phi[i]) + (phi[j] * n) * (uq * phi[i]));
                }
            }
        }

    // `weak no-slip` faces (Nitsche): u.n = 0 is a constraint, so the test functions are
    // tangential there and the terms act on the tangential velocity. Residual
    //   - alpha (tau(u) - p* I) n . v  - alpha (tau(v) n) . u  + beta u . v,
    // beta = gamma k^2 alpha mu / h_n: consistent (the exact u = 0 makes the last two
    // vanish and the first is the boundary term of the integration by parts) and
    // symmetric, so the Jacobian below is exact (the terms are linear in u and p*).
    if (has_weak_walls && cell->at_boundary())
      for (const auto face : cell->face_indices())
        {
          if (!cell->face(face)->at_boundary())
            continue;
          const auto type = boundary_types.find(cell->face(face)->boundary_id());
          if (type == boundary_types.end() || type->second != FluidBoundary::weak_no_slip)
            continue;
          fe_face_values.reinit(cell, face);
          fill_coefficients(cell, fe_face_values.get_quadrature_points());
          const double h_n  = cell->measure() / cell->face(face)->measure();
          const double k2   = double(velocity_degree) * velocity_degree;
          auto        &phi  = sd.phi;
          auto        &gphi = sd.grad_phi;
          auto        &psi  = sd.psi;
          for (unsigned int q = 0; q < fe_face_values.n_quadrature_points; ++q)
            {
              const double          mu    = coefficients.viscosity[q];
              const double          alpha = coefficients.void_fraction[q];
              const Tensor<1, dim> &n     = fe_face_values.normal_vector(q);
              const double          beta  = nitsche_penalty * k2 * alpha * mu / h_n;
              const double          JxW   = fe_face_values.JxW(q);
              // Viscous traction tau(w) n of a velocity field w with gradient g.
              const auto traction = [&](const Tensor<2, dim> &g) {
                if (laplacian_form)
                  return Tensor<1, dim>(mu * (g * n));
                Tensor<1, dim> t = mu * ((g + transpose(g)) * n);
                t -= 2. / 3. * mu * trace(g) * n;
                return t;
              };
              Tensor<1, dim> uq;
              Tensor<2, dim> gu;
              double         pq = 0;
              for (unsigned int i = 0; i < n_dofs; ++i)
                {
                  phi[i]  = fe_face_values[velocities].value(i, q);
                  gphi[i] = fe_face_values[velocities].gradient(i, q);
                  psi[i]  = fe_face_values[pressure].value(i, q);
                  uq += sd.local_present(i) * phi[i];
                  gu += sd.local_present(i) * gphi[i];
                  pq += sd.local_present(i) * psi[i];
                }
              const Tensor<1, dim> t_u = alpha * (traction(gu) - pq * n);
              // tau(phi_j) n once per shape function (not per pair in the Jacobian)
              auto &tr = sd.face_traction;
              for (unsigned int j = 0; j < n_dofs; ++j)
                tr[j] = traction(gphi[j]);
              for (unsigned int i = 0; i < n_dofs; ++i)
                {
                  const Tensor<1, dim> t_v = alpha * tr[i];
                  local_rhs(i) -= (-(t_u * phi[i]) - t_v * uq + beta * (uq * phi[i])) * JxW;
                  if (!matrix)
                    continue;
                  for (unsigned int j = 0; j < n_dofs; ++j)
                    {
                      const Tensor<1, dim> t_w = alpha * (tr[j] - psi[j] * n);
                      local_matrix(i, j) +=
                        (-(t_w * phi[i]) - t_v * phi[j] + beta * (phi[j] * phi[i])) * JxW;
                    }
                }
            }
        }
  }



  template <int dim>
  double
  NavierStokes<dim>::assemble(const bool matrix)
  {
    SectionTimer::Scope scope(context.timer, matrix ? "fluid assembly" : "fluid residual");
    assemble_into(matrix, zero_constraints, system_rhs);
    return system_rhs.l2_norm();
  }



  template <int dim>
  void
  NavierStokes<dim>::assemble_into(const bool                       matrix,
                                   const AffineConstraints<double> &constraints,
                                   VectorType                      &rhs)
  {
    const QGauss<dim>     quadrature(velocity_degree + 1);
    const QGauss<dim - 1> face_quadrature(velocity_degree + 1);
    UpdateFlags           flags =
      update_values | update_gradients | update_quadrature_points | update_JxW_values;
    if (equal_order && velocity_degree > 1)
      flags |= update_hessians;
    FEValues<dim>                        fe_values(context.mapping, *fe, quadrature, flags);
    FEFaceValues<dim>                    fe_face_values(context.mapping,
                                     *fe,
                                     face_quadrature,
                                     update_values | update_normal_vectors |
                                       update_quadrature_points | update_JxW_values |
                                       (has_weak_walls ? update_gradients : update_default));
    const unsigned int                   n_dofs = fe->n_dofs_per_cell();
    FullMatrix<double>                   local_matrix(n_dofs, n_dofs);
    Vector<double>                       local_rhs(n_dofs);
    std::vector<types::global_dof_index> dof_indices(n_dofs);
    if (matrix)
      system_matrix = 0;
    rhs = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          local_system(cell, fe_values, fe_face_values, matrix, local_matrix, local_rhs);
          cell->get_dof_indices(dof_indices);
          if (matrix)
            constraints.distribute_local_to_global(local_matrix,
                                                   local_rhs,
                                                   dof_indices,
                                                   system_matrix,
                                                   rhs);
          else
            constraints.distribute_local_to_global(local_rhs, dof_indices, rhs);
        }
    if (matrix)
      system_matrix.compress(VectorOperation::add);
    rhs.compress(VectorOperation::add);
  }



  template void
  NavierStokes<2>::fill_coefficients(const DoFHandler<2>::active_cell_iterator &,
                                     const std::vector<Point<2>> &);
  template void
  NavierStokes<2>::local_system(const DoFHandler<2>::active_cell_iterator &,
                                FEValues<2> &,
                                FEFaceValues<2> &,
                                const bool,
                                FullMatrix<double> &,
                                Vector<double> &);
  template double
  NavierStokes<2>::assemble(const bool);
  template void
  NavierStokes<2>::assemble_into(const bool,
                                 const AffineConstraints<double> &,
                                 TrilinosWrappers::MPI::Vector &);
  template void
  NavierStokes<3>::fill_coefficients(const DoFHandler<3>::active_cell_iterator &,
                                     const std::vector<Point<3>> &);
  template void
  NavierStokes<3>::local_system(const DoFHandler<3>::active_cell_iterator &,
                                FEValues<3> &,
                                FEFaceValues<3> &,
                                const bool,
                                FullMatrix<double> &,
                                Vector<double> &);
  template double
  NavierStokes<3>::assemble(const bool);
  template void
  NavierStokes<3>::assemble_into(const bool,
                                 const AffineConstraints<double> &,
                                 TrilinosWrappers::MPI::Vector &);
} // namespace vofdem
