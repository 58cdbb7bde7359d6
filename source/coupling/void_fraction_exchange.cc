// VoidFraction<dim>: the exchange with the fluid, R_pf spread by the kernels and the
// CouplingCoefficients (alpha_f, its rate, K and K <u_p>) fed to the fluid's assembly.

#include <deal.II/fe/fe_values.h>

#include <vofdem/core/section_timer.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/particles/particle_system.h>

#include "void_fraction_data.h"
#include <cmath>

namespace vofdem
{
  using namespace dealii;
  using namespace Coupling::internal;

  namespace
  {
    /** alpha_f, its rate and the exchange for the fluid, at its quadrature points. */
    template <int dim, typename DataType>
    class CouplingCoefficients : public CoefficientSource<dim>
    {
    public:
      CouplingCoefficients(const SimulationContext<dim> &context, const DataType &data)
          : context(context)
          , data(data)
      {}

      void
      fill(const unsigned int             active_cell_index,
           const std::vector<Point<dim>> &points,
           FluidCoefficients<dim>        &coefficients) const override
      {
        const auto                                          &d = data;
        const typename DoFHandler<dim>::active_cell_iterator cell(
          &context.triangulation,
          d.cell_of_active[active_cell_index].first,
          d.cell_of_active[active_cell_index].second,
          &d.dof_handler);
        // The fluid asks at the points of a few fixed quadratures (its assembly's, the faces'
        // of `weak no-slip` and backflow boundaries, its statistics', its support points)
        // mapped into each cell: one FEValues per quadrature, kept in a small cache and
        // reused while it maps onto the points asked for (checked). A miss costs the inverse
        // mapping of the first point, which picks the quadrature; only a quadrature never
        // seen is made anew (Newton inversion of the mapping at every point). With one
        // FEValues, every wall face and the cell after it made one anew: the coupled weir's
        // residuals cost 3 times the uncoupled ones.
        const unsigned int n         = points.size();
        const double       tolerance = 1e-10 * cell->diameter();
        const auto         matches   = [&](Cached &c) {
          if (c.unit.size() != n)
            return false;
          c.values->reinit(cell);
          for (unsigned int q = 0; q < n; ++q)
            if (c.values->quadrature_point(q).distance(points[q]) > tolerance)
              return false;
          return true;
        };
        bool found = !cache.empty() && matches(cache[last]);
        if (!found)
          {
            const Point<dim> unit0 = context.mapping.transform_real_to_unit_cell(cell, points[0]);
            for (unsigned int k = 0; k < cache.size() && !found; ++k)
              if (k != last && cache[k].unit.size() == n &&
                  cache[k].unit[0].distance(unit0) < 1e-8 && matches(cache[k]))
                {
                  found = true;
                  last  = k;
                }
            if (!found)
              {
                if (cache.size() >= 16)
                  cache.erase(cache.begin());
                // The unit points rounded to 1e-12: the quadrature's own points whichever
                // cell they were inverted in (its round-off would otherwise make the cache's
                // contents, and the last bits of the coefficients, depend on the history,
                // and a restart, which starts with an empty cache, would not repeat a run).
                Cached c;
                c.unit.resize(n);
                c.unit[0] = unit0;
                for (unsigned int q = 1; q < n; ++q)
                  c.unit[q] = context.mapping.transform_real_to_unit_cell(cell, points[q]);
                for (auto &x : c.unit)
                  for (unsigned int e = 0; e < dim; ++e)
                    x[e] = std::round(x[e] * 1e12) * 1e-12;
                c.values = std::make_unique<FEValues<dim>>(context.mapping,
                                                           d.fe,
                                                           Quadrature<dim>(c.unit),
                                                           update_values | update_gradients |
                                                             update_quadrature_points);
                c.values->reinit(cell);
                cache.push_back(std::move(c));
                last = cache.size() - 1;
              }
          }
        FEValues<dim> &fe_values = *cache[last].values;
        alpha.resize(n);
        alpha_old.resize(n);
        grad.resize(n);
        fe_values.get_function_values(d.fluid_fraction, alpha);
        fe_values.get_function_gradients(d.fluid_fraction, grad);
        const bool rate = d.time_of_old >= 0 && d.time_of_new > d.time_of_old;
        if (rate)
          fe_values.get_function_values(d.fluid_fraction_old, alpha_old);
        k.resize(n);
        if (d.two_way)
          {
            fe_values.get_function_values(d.exchange, k);
            for (unsigned int c = 0; c < dim; ++c)
              {
                ku[c].resize(n);
                fe_values.get_function_values(d.exchange_velocity[c], ku[c]);
              }
          }
        if (d.reaction)
          for (unsigned int c = 0; c < dim; ++c)
            {
              kf[c].resize(n);
              fe_values.get_function_values(d.exchange_force[c], kf[c]);
            }
        for (unsigned int q = 0; q < points.size(); ++q)
          {
            const bool clipped = alpha[q] < d.alpha_min;
            coefficients.void_fraction[q] *= std::max(alpha[q], d.alpha_min);
            if (!clipped)
              coefficients.void_fraction_gradient[q] += grad[q];
            if (rate)
              coefficients.void_fraction_rate[q] +=
                (std::max(alpha[q], d.alpha_min) - std::max(alpha_old[q], d.alpha_min)) /
                (d.time_of_new - d.time_of_old);
            if (d.two_way && k[q] > 0)
              {
                // K_pf and K_pf <u_p> are spread with the same kernels: <u_p> = their ratio.
                coefficients.exchange_coefficient[q] += k[q];
                for (unsigned int c = 0; c < dim; ++c)
                  coefficients.particle_velocity[q][c] += ku[c][q] / k[q];
              }
            // the reaction of the lift models (seed eq. 6), explicit
            if (d.reaction)
              for (unsigned int c = 0; c < dim; ++c)
                coefficients.force[q][c] -= kf[c][q];
          }
      }

    private:
      const SimulationContext<dim> context;
      const DataType              &data;
      // (the fluid's assembly is serial: one cache, reused from cell to cell, no
      // allocation once the sizes are set)
      struct Cached
      {
        std::vector<Point<dim>>        unit;
        std::unique_ptr<FEValues<dim>> values;
      };
      mutable std::vector<Cached>                  cache;
      mutable unsigned int                         last = 0;
      mutable std::vector<double>                  alpha, alpha_old, k;
      mutable std::vector<Tensor<1, dim>>          grad;
      mutable std::array<std::vector<double>, dim> ku, kf;
    };
  } // namespace



  template <int dim>
  void
  VoidFraction<dim>::attach_fluid(FluidSolver<dim> &fluid)
  {
    data->fluid = &fluid;
    fluid.add_coefficient_source(std::make_shared<CouplingCoefficients<dim, Data>>(context, *data));
  }



  template <int dim>
  void
  VoidFraction<dim>::spread_exchange()
  {
    // K_pf = sum of gamma_p b_i and K_pf <u_p> for the fluid step that follows, where the
    // grains are now and with their velocities now; gamma_p is that of their last force
    // computation (explicit in the coupling, as the force on the grain is).
    auto &d = *data;
    if (d.fluid == nullptr || !d.two_way)
      return;
    SectionTimer::Scope scope(context.timer, "coupling: exchange");
    const auto         &handler  = particles->handler();
    const unsigned int  velocity = particles->velocity_slot();
    unsigned int        g        = 0; // grain, in the order of compute()
    for (const auto &cell : context.triangulation.active_cell_iterators())
      {
        if (!cell->is_locally_owned() || handler.n_particles_in_cell(cell) == 0)
          continue;
        for (const auto &particle : handler.particles_in_cell(cell))
          {
            const auto     props = particle.get_properties();
            Tensor<1, dim> up;
            for (unsigned int c = 0; c < dim; ++c)
              up[c] = props[velocity + c];
            d.accumulate_exchange(g, props[d.exchange_coefficient_slot], up);
            if (d.reaction)
              {
                Tensor<1, dim> f;
                for (unsigned int c = 0; c < dim; ++c)
                  f[c] = props[d.reaction_slot + c];
                d.accumulate_reaction(g, f);
              }
            ++g;
          }
      }
    AssertDimension(g + 1, d.grain_offset.size());
    d.assemble_exchange();
  }



  template void
  VoidFraction<2>::attach_fluid(FluidSolver<2> &);
  template void
  VoidFraction<3>::attach_fluid(FluidSolver<3> &);
  template void
  VoidFraction<2>::spread_exchange();
  template void
  VoidFraction<3>::spread_exchange();
} // namespace vofdem
