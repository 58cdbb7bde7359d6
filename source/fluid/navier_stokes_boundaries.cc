// NavierStokes<dim>: the boundary conditions as constraints (no-slip, velocity, slip, the
// superficial velocity of an inlet into a bed) and the pinned pressure of an enclosed flow.

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/numerics/vector_tools.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/mesh.h>

#include "navier_stokes.h"
#include <map>
#include <set>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    /** The velocity of a boundary, as a (dim + 1)-component function for the FESystem. */
    template <int dim>
    class BoundaryVelocity : public Function<dim>
    {
    public:
      BoundaryVelocity(FunctionParser<dim> &velocity, const double time)
          : Function<dim>(dim + 1)
          , velocity(velocity)
      {
        velocity.set_time(time);
      }

      double
      value(const Point<dim> &p, const unsigned int component) const override
      {
        return component < dim ? velocity.value(p, component) : 0.;
      }

    private:
      FunctionParser<dim> &velocity;
    };
  } // namespace



  template <int dim>
  void
  NavierStokes<dim>::make_constraints(const double time,
                                      const bool   homogeneous_too,
                                      const bool   with_void_fraction)
  {
    // A `superficial velocity` boundary divides by alpha_f, which the coefficient sources
    // (the grains) give only once they are set up: before the first solve (setup,
    // initial conditions) it takes alpha_f = 1.
    const ComponentMask velocity_mask = fe->component_mask(velocities);
    for (const bool homogeneous : {true, false})
      {
        if (homogeneous && !homogeneous_too)
          continue;
        AffineConstraints<double> &c = homogeneous ? zero_constraints : nonzero_constraints;
        c.clear();
        c.reinit(relevant);
        DoFTools::make_hanging_node_constraints(dof_handler, c);
        // (before the boundary values: a dof on a periodic face and a wall keeps its
        // periodic constraint, and its partner the wall's)
        add_periodicity_constraints(dof_handler, context.boundaries, c);
        std::set<types::boundary_id> slip;
        for (const auto &[id, type] : boundary_types)
          {
            const bool prescribed =
              type == FluidBoundary::velocity || type == FluidBoundary::superficial;
            if (type == FluidBoundary::no_slip || (prescribed && homogeneous))
              VectorTools::interpolate_boundary_values(context.mapping,
                                                       dof_handler,
                                                       id,
                                                       Functions::ZeroFunction<dim>(dim + 1),
                                                       c,
                                                       velocity_mask);
            else if (type == FluidBoundary::superficial && with_void_fraction)
              add_superficial_velocity(id, time, c);
            else if (prescribed)
              VectorTools::interpolate_boundary_values(
                context.mapping,
                dof_handler,
                id,
                BoundaryVelocity<dim>(*boundary_velocity.at(id), time),
                c,
                velocity_mask);
            else if (type == FluidBoundary::slip || type == FluidBoundary::weak_no_slip)
              slip.insert(id);
          }
        if (!slip.empty())
          VectorTools::compute_no_normal_flux_constraints(dof_handler, 0, slip, c, context.mapping);
        if (pin_pressure)
          {
            // Enclosed flow: p* is fixed at one pressure dof (and its mean set to zero
            // after each solve).
            types::global_dof_index pin = numbers::invalid_dof_index;
            for (const auto i : pressure_dofs)
              if (!c.is_constrained(i))
                {
                  pin = i;
                  break;
                }
            pin = dealii::Utilities::MPI::min(pin, comm);
            if (relevant.is_element(pin) && !c.is_constrained(pin))
              c.add_line(pin);
          }
        c.close();
      }
  }



  template <int dim>
  void
  NavierStokes<dim>::add_superficial_velocity(const types::boundary_id   id,
                                              const double               time,
                                              AffineConstraints<double> &constraints)
  {
    // Seed eq. 4 carries the flux alpha_f u: an inlet into a bed that starts at the boundary
    // prescribes the superficial velocity U = alpha_f u, i.e. the interstitial u = U / alpha_f
    // at each velocity dof. The product of the two interpolants differs from U between the
    // dofs; one factor per boundary makes the discrete inflow exactly that of U (else the
    // continuity equation, with all other boundaries prescribed, would be incompatible).
    FunctionParser<dim> &velocity = *boundary_velocity.at(id);
    velocity.set_time(time);
    const Quadrature<dim> at_support(fe->get_unit_support_points());
    FEValues<dim> support_values(context.mapping, *fe, at_support, update_quadrature_points);
    const QGauss<dim - 1>                     q_face(velocity_degree + 1);
    FEFaceValues<dim>                         face_values(context.mapping,
                                  *fe,
                                  q_face,
                                  update_values | update_normal_vectors | update_quadrature_points |
                                    update_JxW_values);
    const unsigned int                        n_dofs = fe->n_dofs_per_cell();
    std::vector<types::global_dof_index>      dofs(n_dofs);
    std::vector<double>                       alpha(n_dofs), local(n_dofs);
    std::map<types::global_dof_index, double> values;
    ExactSum                                  wanted, carried;
    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        if (!(cell->is_locally_owned() || cell->is_ghost()) || !cell->at_boundary())
          continue;
        bool on_boundary = false;
        for (const auto f : cell->face_indices())
          on_boundary |= cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == id;
        if (!on_boundary)
          continue;
        support_values.reinit(cell);
        fill_coefficients(cell, support_values.get_quadrature_points());
        alpha = coefficients.void_fraction;
        cell->get_dof_indices(dofs);
        for (const auto f : cell->face_indices())
          {
            if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != id)
              continue;
            std::fill(local.begin(), local.end(), 0.);
            for (unsigned int i = 0; i < n_dofs; ++i)
              if (shape_component[i] < dim && fe->has_support_on_face(i, f))
                {
                  AssertThrow(alpha[i] > 0, ExcInternalError());
                  local[i] =
                    velocity.value(support_values.quadrature_point(i), shape_component[i]) /
                    alpha[i];
                  values[dofs[i]] = local[i];
                }
            if (!cell->is_locally_owned())
              continue;
            face_values.reinit(cell, f);
            fill_coefficients(cell, face_values.get_quadrature_points());
            for (unsigned int q = 0; q < q_face.size(); ++q)
              {
                const Point<dim>     &x   = face_values.quadrature_point(q);
                const Tensor<1, dim> &n   = face_values.normal_vector(q);
                double                u_n = 0, big_u_n = 0;
                for (unsigned int i = 0; i < n_dofs; ++i)
                  if (local[i] != 0)
                    u_n += local[i] * face_values.shape_value(i, q) * n[shape_component[i]];
                for (unsigned int c = 0; c < dim; ++c)
                  big_u_n += velocity.value(x, c) * n[c];
                wanted += big_u_n * face_values.JxW(q);
                carried += coefficients.void_fraction[q] * u_n * face_values.JxW(q);
              }
          }
      }
    std::vector<ExactSum> sums{wanted, carried};
    ExactSum::reduce(sums, comm);
    const double factor = sums[1].value() != 0 ? sums[0].value() / sums[1].value() : 1.;
    for (const auto &[dof, value] : values)
      if (!constraints.is_constrained(dof))
        {
          constraints.add_line(dof);
          constraints.set_inhomogeneity(dof, factor * value);
        }
  }



  template void
  NavierStokes<2>::make_constraints(const double, const bool, const bool);
  template void
  NavierStokes<2>::add_superficial_velocity(const types::boundary_id,
                                            const double,
                                            AffineConstraints<double> &);
  template void
  NavierStokes<3>::make_constraints(const double, const bool, const bool);
  template void
  NavierStokes<3>::add_superficial_velocity(const types::boundary_id,
                                            const double,
                                            AffineConstraints<double> &);
} // namespace vofdem
