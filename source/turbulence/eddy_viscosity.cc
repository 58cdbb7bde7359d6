// Algebraic eddy-viscosity turbulence (`subsection Turbulence`): Prandtl's mixing length and
// Smagorinsky's subgrid model (with van Driest's wall damping or without). Both give
// mu_t = rho l^2 |S|, |S| = sqrt(2 S:S), per cell from the fluid's last solution, and add it
// to the fluid's viscosity (mu_eff = mu_f + mu_t, seed eq. 5) through a coefficient source.
#include <deal.II/base/function_parser.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>

#include <deal.II/lac/trilinos_vector.h>

#include <deal.II/numerics/data_out.h>

#include <vofdem/core/function.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/physics_registry.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/core/statistics.h>
#include <vofdem/core/time_state.h>
#include <vofdem/fluid/fluid_solver.h>

#include "turbulence_tools.h"
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace vofdem
{
  using namespace dealii;

  /**
   * `Model = mixing-length`: l = `Mixing length`, a function of x and t (m) that the scene
   * gives from its walls (Prandtl: l = kappa y near a wall; over a rough bed
   * l = kappa (y + k_s / 30); an open channel of depth h: l = kappa y sqrt(1 - y / h), with
   * which the mean velocity is the log law over the whole depth). `Model = smagorinsky`:
   * l = C_s Delta, Delta = the cell's volume^(1/dim); with `Wall damping = van Driest`
   * l = C_s Delta (1 - exp(-y+ / A+)), y+ = y u_tau / nu, y the distance of the cell centre to
   * the nearest wall face and u_tau = sqrt(tau_w / rho) of that face (tau_w = mu |du_t/dn|,
   * the mean over the face). nu_t = l^2 |S| is taken per cell, |S| averaged over the cell's
   * Gauss points, from the solution of the last step (lagged: the fluid's Newton iteration
   * sees a fixed viscosity, and in `Method = steady` the cycles iterate it to the steady
   * state); so is tau_w.
   */
  template <int dim>
  class EddyViscosity : public Physics<dim>
  {
  public:
    static constexpr bool has_steady_state = true;

    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Turbulence");
      prm.declare_entry("Model",
                        "none",
                        Patterns::Selection("none|mixing-length|smagorinsky|k-omega-sst"),
                        "`none`: mu_t = 0 (no work, no fields). `mixing-length`: Prandtl's "
                        "mu_t = rho l^2 |S| with l = `Mixing length`. `smagorinsky`: the "
                        "same with l = `Smagorinsky constant` times the cell size. |S| = "
                        "sqrt(2 S:S) per cell from the last step's velocity. `k-omega-sst`: "
                        "Menter's 2003 SST, two transported fields (subsection k-omega SST). "
                        "mu_eff = mu + mu_t enters the fluid's viscous term (needs `Viscous "
                        "term = stress`).");
      prm.declare_entry("Smagorinsky constant",
                        "0.17",
                        Patterns::Double(0.),
                        "C_s of `Model = smagorinsky` (> 0; 0.1-0.2 is usual).");
      prm.declare_entry("Wall damping",
                        "none",
                        Patterns::Selection("none|van Driest"),
                        "Of `Model = smagorinsky`. `none`: l = C_s Delta. `van Driest`: l = "
                        "C_s Delta (1 - exp(-y+/A+)), y+ = y u_tau / nu, y the cell centre's "
                        "distance to the nearest wall (the fluid's `no-slip` and `weak "
                        "no-slip` boundaries), u_tau = sqrt(tau_w / rho) of that wall face "
                        "from the last step's velocity (a fluid of constant density and "
                        "viscosity).");
      prm.declare_entry("Van Driest constant",
                        "26",
                        Patterns::Double(0.),
                        "A+ of `Wall damping = van Driest` (> 0; 26 is van Driest's value).");
      prm.enter_subsection("Mixing length");
      declare_function(prm,
                       "0",
                       "The mixing length l(x, t) (m) of `Model = mixing-length`; negative "
                       "values count as 0 (inside a bed, above a lid).");
      prm.leave_subsection();
      prm.leave_subsection();
    }

    static bool
    enabled(ParameterHandler &prm)
    {
      prm.enter_subsection("Turbulence");
      const std::string model = prm.get("Model");
      prm.leave_subsection();
      return model == "mixing-length" || model == "smagorinsky";
    }

    EddyViscosity(const SimulationContext<dim> &context)
        : context(context)
    {}

    void
    parse_parameters(ParameterHandler &prm)
    {
      const std::string where = "subsection Turbulence";
      prm.enter_subsection("Turbulence");
      smagorinsky = prm.get("Model") == "smagorinsky";
      c_s         = prm.get_double("Smagorinsky constant");
      check_input(!smagorinsky || c_s > 0,
                  "`Smagorinsky constant` in `" + where + "` must be > 0 (0.1-0.2 is usual).");
      van_driest = prm.get("Wall damping") == "van Driest";
      a_plus     = prm.get_double("Van Driest constant");
      check_input(!van_driest || smagorinsky,
                  "`Wall damping = van Driest` in `" + where +
                    "` damps `Model = smagorinsky` only: write the damping into `subsection "
                    "Mixing length` of `Model = mixing-length` (or set `Wall damping = none`).");
      check_input(!van_driest || a_plus > 0,
                  "`Van Driest constant` in `" + where + "` must be > 0 (26 is usual).");
      prm.enter_subsection("Mixing length");
      length = parse_function<dim>(prm, 1, where + " / subsection Mixing length");
      prm.leave_subsection();
      prm.leave_subsection();
    }

    std::string
    name() const override
    {
      return "turbulence";
    }

    std::vector<Stage>
    stages() const override
    {
      return {Stage::turbulence};
    }

    void
    connect() override
    {
      fluid = context.template find<FluidSolver<dim>>();
      check_input(fluid != nullptr,
                  "`Model` in `subsection Turbulence` needs the fluid: set `Enabled = true` in "
                  "`subsection Fluid` (or `Model = none`).");
      check_input(fluid->constants().stress_form,
                  "`Model` in `subsection Turbulence` makes the viscosity vary, which `Viscous "
                  "term = laplacian` of `subsection Fluid` cannot take: use `Viscous term = "
                  "stress`.");
      if (van_driest)
        {
          const auto c = fluid->constants();
          check_input(c.has_constant_density && c.has_constant_viscosity,
                      "`Wall damping = van Driest` in `subsection Turbulence` takes a fluid of "
                      "constant density and viscosity for now (`Function expression` of "
                      "`subsection Fluid / subsection Density` and `Viscosity` plain numbers; "
                      "not with the free surface yet), or set `Wall damping = none`.");
          nu_f  = c.viscosity / c.density;
          walls = c.walls;
        }
      fluid->add_coefficient_source(std::make_shared<internal::CellEddyViscosity<dim>>(nu_t));
    }

    void
    setup_dofs() override
    {
      nu_t.assign(context.triangulation.n_active_cells(), 0.);
      if (van_driest)
        find_nearest_walls();
    }

    void
    advance(const Stage) override
    {
      update();
    }

    void
    finish_mesh_change() override
    {
      setup_dofs();
      relax_from_last = false;
      update();
    }

    void
    deserialize() override
    {
      setup_dofs();
    }

    void
    add_statistics(Statistics &statistics) override
    {
      double largest = 0;
      for (const auto &cell : context.triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          largest = std::max(largest, nu_t[cell->active_cell_index()]);
      statistics.add("eddy_viscosity_max", Utilities::MPI::max(largest, context.mpi_communicator));
    }

    void
    add_data_vectors(DataOut<dim, dim> &data_out) const override
    {
      output.reinit(nu_t.size());
      for (unsigned int k = 0; k < nu_t.size(); ++k)
        output[k] = nu_t[k];
      data_out.add_data_vector(output, "eddy_viscosity", DataOut<dim, dim>::type_cell_data);
    }

  private:
    /** Is face f of the cell on one of the fluid's walls? */
    template <typename Cell>
    bool
    is_wall(const Cell &cell, const unsigned int f) const
    {
      return internal::on_boundary(cell, f, walls);
    }

    /** The wall faces of every rank (all gathered, in rank order and each rank's order of
        its owned cells), and for each owned cell the nearest one and its distance to the
        cell centre (once per mesh: O(cells x wall faces)). */
    void
    find_nearest_walls()
    {
      const unsigned int            nv = GeometryInfo<dim>::vertices_per_face;
      const std::vector<Point<dim>> vertices =
        internal::gather_wall_faces(context.triangulation, walls, context.mpi_communicator);
      const unsigned int n_faces = vertices.size() / nv;
      check_input(n_faces > 0,
                  "`Wall damping = van Driest` in `subsection Turbulence` needs a wall, a "
                  "boundary with `Fluid = no-slip` or `weak no-slip` (`subsection Boundary "
                  "conditions`); without one, set `Wall damping = none`.");
      nearest_face.assign(context.triangulation.n_active_cells(), 0);
      wall_distance.assign(context.triangulation.n_active_cells(), 0.);
      for (const auto &cell : context.triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            const Point<dim> p    = cell->center();
            double           best = std::numeric_limits<double>::max();
            unsigned int     near = 0;
            for (unsigned int face = 0; face < n_faces; ++face)
              {
                const double d = internal::face_distance(p, &vertices[face * nv]);
                if (d < best)
                  {
                    best = d;
                    near = face;
                  }
              }
            nearest_face[cell->active_cell_index()]  = near;
            wall_distance[cell->active_cell_index()] = best;
          }
    }

    /** u_tau = sqrt(tau_w / rho) = sqrt(nu |du_t/dn|) of every wall face (all ranks, in
        find_nearest_walls()' order): du_t/dn the wall-tangential part of (grad u) n, its mean
        over the face's Gauss points, from the last step's velocity. */
    std::vector<double>
    friction_velocities() const
    {
      const DoFHandler<dim, dim>      &dofs = fluid->get_dof_handler();
      const FiniteElement<dim, dim>   &fe   = dofs.get_fe();
      const QGauss<dim - 1>            quadrature(fe.degree + 1);
      FEFaceValues<dim>                values(context.mapping,
                               fe,
                               quadrature,
                               update_gradients | update_normal_vectors | update_JxW_values);
      const FEValuesExtractors::Vector velocity(0);
      std::vector<Tensor<2, dim>>      grad(quadrature.size());
      std::vector<double>              mine;
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned() && cell->at_boundary())
          for (const auto f : cell->face_indices())
            if (is_wall(cell, f))
              {
                values.reinit(cell, f);
                values[velocity].get_function_gradients(fluid->get_solution(), grad);
                Tensor<1, dim> shear;
                double         area = 0;
                for (unsigned int q = 0; q < quadrature.size(); ++q)
                  {
                    const Tensor<1, dim> n     = values.normal_vector(q);
                    const Tensor<1, dim> du_dn = grad[q] * n;
                    shear += (du_dn - (du_dn * n) * n) * values.JxW(q);
                    area += values.JxW(q);
                  }
                mine.push_back(std::sqrt(nu_f * shear.norm() / area));
              }
      std::vector<double> all;
      for (const auto &part : Utilities::MPI::all_gather(context.mpi_communicator, mine))
        all.insert(all.end(), part.begin(), part.end());
      return all;
    }

    void
    update()
    {
      SectionTimer::Scope            scope(context.timer, "turbulence");
      const DoFHandler<dim, dim>    &dofs = fluid->get_dof_handler();
      const auto                    &u    = fluid->get_solution();
      const FiniteElement<dim, dim> &fe   = dofs.get_fe();
      const QGauss<dim>              quadrature(fe.degree + 1);
      FEValues<dim> values(context.mapping, fe, quadrature, update_gradients | update_JxW_values);
      const FEValuesExtractors::Vector velocity(0);
      std::vector<Tensor<2, dim>>      grad(quadrature.size());
      length->set_time(context.time.time);
      // Steady cycles: nu_t = l^2 tau / nu_t alternates about the fixed point (the
      // linearised map has the eigenvalue -1 where nu_t dominates nu); the mean of the new
      // and the last value takes that mode out. (Not on the first cycle, nor after a mesh
      // change, which starts anew.)
      const bool                relax = context.time.steady && relax_from_last;
      const std::vector<double> u_tau = van_driest ? friction_velocities() : std::vector<double>();
      nu_t.resize(context.triangulation.n_active_cells(), 0.);
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            values.reinit(cell);
            values[velocity].get_function_gradients(u, grad);
            double rate = 0, volume = 0;
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              {
                const Tensor<2, dim> S = 0.5 * (grad[q] + transpose(grad[q]));
                rate += std::sqrt(2 * scalar_product(S, S)) * values.JxW(q);
                volume += values.JxW(q);
              }
            rate /= volume;
            const unsigned int index = cell->active_cell_index();
            double             l     = smagorinsky ? c_s * std::pow(volume, 1. / dim) :
                                                     std::max(0., length->value(cell->center()));
            if (van_driest)
              l *=
                1 - std::exp(-wall_distance[index] * u_tau[nearest_face[index]] / (nu_f * a_plus));
            double &value = nu_t[index];
            value         = relax ? 0.5 * (value + l * l * rate) : l * l * rate;
          }
      relax_from_last = true;
    }

    SimulationContext<dim> context;
    FluidSolver<dim>      *fluid       = nullptr;
    bool                   smagorinsky = false;
    double                 c_s         = 0.17;
    /** `Wall damping = van Driest`, A+, the fluid's nu_f = mu / rho and its walls' ids. */
    bool                      van_driest = false;
    double                    a_plus     = 26;
    double                    nu_f       = 0;
    std::vector<unsigned int> walls;
    /** Per active cell (owned ones): the nearest wall face (an index into the faces of
        find_nearest_walls()) and the distance y of the cell centre to it. */
    std::vector<unsigned int>            nearest_face;
    std::vector<double>                  wall_distance;
    std::unique_ptr<FunctionParser<dim>> length;
    /** nu_t (m^2/s) per active cell (owned cells; 0 elsewhere). */
    std::vector<double>   nu_t;
    mutable Vector<float> output;
    /** Does nu_t hold the last cycle's values on this mesh (steady relaxation)? */
    bool relax_from_last = false;
  };
} // namespace vofdem

VOFDEM_REGISTER_PHYSICS(vofdem::EddyViscosity, "turbulence", 45)
