// Menter's k-omega SST turbulence model (2003 form; `subsection Turbulence`, `Model =
// k-omega-sst`): two continuous Q1 fields k and omega transported with the fluid's
// velocity, their eddy viscosity nu_t = a1 k / max(a1 omega, S F2) added to the fluid's
// viscosity (mu_eff = mu_f + rho nu_t, seed eq. 5) through a coefficient source. With grains
// (the coupling's alpha_f) the equations are volume-averaged as the fluid's: every term
// carries alpha_f, alpha_f (dk/dt + u . grad k) = div(alpha_f (nu + sigma nu_t) grad k) +
// alpha_f (P - D).
//
// Positivity by construction: each equation is a linear system whose matrix is an M-matrix
// (lumped mass, the destruction terms implicit in Patankar's way, the element's convection
// and diffusion with discrete upwinding, so that every off-diagonal entry is <= 0 and every
// row sums to >= 0), and whose right-hand side is >= 0 (the production and the positive
// part of the cross diffusion explicit, the negative part implicit): k >= 0 and omega > 0
// follow for any time step, mesh and velocity. What breaks it (the condensation of hanging
// nodes) is caught by a floor whose use is counted in `turbulence_clipped_nodes`.
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>

#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_bicgstab.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>

#include <vofdem/core/function.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/physics_registry.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/core/statistics.h>
#include <vofdem/core/time_state.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/fluid/phase_fields.h>

#include "turbulence_tools.h"
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    const std::string where = "subsection Turbulence / subsection k-omega SST";
  } // namespace

  /**
   * The SST's constants (Menter, Kuntz & Langtry 2003, "Ten years of industrial experience
   * with the SST turbulence model"; the NASA Turbulence Modeling Resource's SST-2003).
   * Set 1 (index 0) is the inner (k-omega) set, set 2 the outer (k-epsilon) set; phi =
   * F1 phi_1 + (1 - F1) phi_2.
   */
  struct SSTConstants
  {
    double sigma_k[2]     = {0.85, 1.0};
    double sigma_omega[2] = {0.5, 0.856};
    double beta[2]        = {0.075, 0.0828};
    double gamma[2]       = {5. / 9., 0.44};
    double beta_star      = 0.09;
    double a1             = 0.31;
  };

  template <int dim>
  class KOmegaSST : public Physics<dim>
  {
  public:
    static constexpr bool has_steady_state = true;

    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Turbulence");
      prm.enter_subsection("k-omega SST");
      prm.declare_entry("Inlet turbulence intensity",
                        "0.05",
                        Patterns::Double(0.),
                        "I at the fluid's `velocity` boundaries: k = 1.5 (I |u|)^2 there.");
      prm.declare_entry("Inlet length scale",
                        "0.01",
                        Patterns::Double(0.),
                        "l (m) at the fluid's `velocity` boundaries: omega = sqrt(k) / "
                        "(beta*^(1/4) l) there (e.g. 0.07 times the inlet's height).");
      prm.declare_entry("Eddy viscosity ratio limit",
                        "1e5",
                        Patterns::Double(0.),
                        "The largest nu_t / nu (a guard where omega is tiny; the cells where it "
                        "acts are counted in `turbulence_limited_cells`).");
      prm.declare_entry("Steady iterations",
                        "4",
                        Patterns::Integer(1, 1000),
                        "`Method = steady`: solves of the k and omega equations (velocity "
                        "fixed) per steady cycle of the fluid.");
      prm.declare_entry("Steady pseudo time step",
                        "10",
                        Patterns::Double(0.),
                        "`Method = steady`: each solve of k and omega is a backward-Euler step "
                        "of the local pseudo time step c / omega (c this factor; large is "
                        "Picard's iteration, which can fall to the laminar k = 0; 1-100).");
      prm.declare_entry("Interface damping factor",
                        "10",
                        Patterns::Double(0.),
                        "B of Egorov's damping at a free surface (with `subsection VOF`): in "
                        "a cell where alpha_1 jumps by da to a face neighbour, omega gets the "
                        "source da beta1 omega_i^2, omega_i = 6 B nu / (beta1 dn^2), dn the "
                        "cell's size: omega is held near the value of a wall at dn, so that "
                        "the surface does not make turbulence of its velocity jump. 0 turns it "
                        "off.");
      prm.declare_entry("Linear solver tolerance",
                        "1e-10",
                        Patterns::Double(0.),
                        "Relative residual of the k and omega solves (BiCGStab, ILU).");
      prm.enter_subsection("Initial turbulent kinetic energy");
      declare_function(prm, "1e-4", "k(x) at t = 0 (m^2/s^2, >= 0).");
      prm.leave_subsection();
      prm.enter_subsection("Initial specific dissipation rate");
      declare_function(prm, "1", "omega(x) at t = 0 (1/s, > 0).");
      prm.leave_subsection();
      prm.enter_subsection("Model constants");
      const SSTConstants c;
      const auto         constant = [&](const std::string &name, const double value) {
        std::ostringstream s;
        s.precision(16);
        s << value;
        prm.declare_entry(name, s.str(), Patterns::Double(), "(> 0; Menter 2003's value)");
      };
      constant("sigma_k1", c.sigma_k[0]);
      constant("sigma_k2", c.sigma_k[1]);
      constant("sigma_omega1", c.sigma_omega[0]);
      constant("sigma_omega2", c.sigma_omega[1]);
      constant("beta1", c.beta[0]);
      constant("beta2", c.beta[1]);
      constant("gamma1", c.gamma[0]);
      constant("gamma2", c.gamma[1]);
      constant("beta_star", c.beta_star);
      constant("a1", c.a1);
      prm.leave_subsection();
      prm.leave_subsection();
      prm.leave_subsection();
    }

    static bool
    enabled(ParameterHandler &prm)
    {
      prm.enter_subsection("Turbulence");
      const bool on = prm.get("Model") == "k-omega-sst";
      prm.leave_subsection();
      return on;
    }

    KOmegaSST(const SimulationContext<dim> &context)
        : context(context)
        , fe(1)
        , dof_handler(context.triangulation)
    {}

    void
    parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Turbulence");
      prm.enter_subsection("k-omega SST");
      intensity         = prm.get_double("Inlet turbulence intensity");
      length_scale      = prm.get_double("Inlet length scale");
      ratio_limit       = prm.get_double("Eddy viscosity ratio limit");
      steady_iterations = prm.get_integer("Steady iterations");
      tolerance         = prm.get_double("Linear solver tolerance");
      pseudo_factor     = prm.get_double("Steady pseudo time step");
      damping_factor    = prm.get_double("Interface damping factor");
      check_input(pseudo_factor > 0, "`Steady pseudo time step` in `" + where + "` must be > 0.");
      check_input(length_scale > 0, "`Inlet length scale` in `" + where + "` must be > 0 (m).");
      check_input(ratio_limit > 0, "`Eddy viscosity ratio limit` in `" + where + "` must be > 0.");
      check_input(tolerance > 0 && tolerance < 1,
                  "`Linear solver tolerance` in `" + where + "` must lie in (0, 1).");
      prm.enter_subsection("Initial turbulent kinetic energy");
      initial_k =
        parse_function<dim>(prm, 1, where + " / subsection Initial turbulent kinetic energy");
      prm.leave_subsection();
      prm.enter_subsection("Initial specific dissipation rate");
      initial_omega =
        parse_function<dim>(prm, 1, where + " / subsection Initial specific dissipation rate");
      prm.leave_subsection();
      prm.enter_subsection("Model constants");
      const auto get = [&](const std::string &name) {
        const double v = prm.get_double(name);
        check_input(v > 0,
                    "`" + name + "` in `" + where +
                      " / subsection Model constants` must be > 0 (remove it for Menter's "
                      "value).");
        return v;
      };
      sst.sigma_k[0]     = get("sigma_k1");
      sst.sigma_k[1]     = get("sigma_k2");
      sst.sigma_omega[0] = get("sigma_omega1");
      sst.sigma_omega[1] = get("sigma_omega2");
      sst.beta[0]        = get("beta1");
      sst.beta[1]        = get("beta2");
      sst.gamma[0]       = get("gamma1");
      sst.gamma[1]       = get("gamma2");
      sst.beta_star      = get("beta_star");
      sst.a1             = get("a1");
      prm.leave_subsection();
      prm.leave_subsection();
      prm.leave_subsection();
    }

    std::string
    name() const override
    {
      return "k-omega SST";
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
                  "`Model = k-omega-sst` in `subsection Turbulence` needs the fluid: set "
                  "`Enabled = true` in `subsection Fluid` (or `Model = none`).");
      const auto c = fluid->constants();
      check_input(c.stress_form,
                  "`Model = k-omega-sst` in `subsection Turbulence` makes the viscosity vary, "
                  "which `Viscous term = laplacian` of `subsection Fluid` cannot take: use "
                  "`Viscous term = stress`.");
      mixture = context.template find<MixtureSource<dim>>();
      check_input(mixture != nullptr || (c.has_constant_density && c.has_constant_viscosity),
                  "`Model = k-omega-sst` in `subsection Turbulence` takes a fluid of constant "
                  "density and viscosity, or the water and air of `subsection VOF` "
                  "(`Function expression` of `subsection Fluid / subsection Density` and "
                  "`Viscosity` plain numbers).");
      grains = context.template find<FluidFractionSource<dim>>();
      check_input(c.unit_void_fraction,
                  "`Model = k-omega-sst` in `subsection Turbulence` does not take a prescribed "
                  "`subsection Void fraction` of the fluid yet.");
      if (mixture != nullptr)
        {
          phases = mixture->phases();
          nu     = phases.mu_water / phases.rho_water;
        }
      else
        nu = c.viscosity / c.density;
      walls   = c.walls;
      inflows = c.inflows;
      fluid->add_coefficient_source(std::make_shared<internal::CellEddyViscosity<dim>>(nu_t_cell));
    }

    void
    setup_dofs() override
    {
      dof_handler.distribute_dofs(fe);
      owned = dof_handler.locally_owned_dofs();
      DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
      const MPI_Comm comm = context.mpi_communicator;
      for (auto *v : {&k, &omega, &distance})
        v->reinit(owned, relevant, comm);
      for (auto *v : {&k_owned, &omega_owned, &rhs, &lumped_mass})
        v->reinit(owned, comm);
      base_constraints.clear();
      base_constraints.reinit(relevant);
      DoFTools::make_hanging_node_constraints(dof_handler, base_constraints);
      add_periodicity_constraints(dof_handler, context.boundaries, base_constraints);
      base_constraints.close();
      DynamicSparsityPattern dsp(relevant);
      DoFTools::make_sparsity_pattern(dof_handler, dsp, base_constraints, true);
      SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
      matrix.reinit(owned, owned, dsp, comm);
      nu_t_cell.assign(context.triangulation.n_active_cells(), 0.);
      compute_wall_distance();
      compute_wall_omega();
      relax_from_last = false;
    }

    void
    set_initial_conditions() override
    {
      initial_k->set_time(0);
      initial_omega->set_time(0);
      VectorTools::interpolate(context.mapping, dof_handler, *initial_k, k_owned);
      VectorTools::interpolate(context.mapping, dof_handler, *initial_omega, omega_owned);
      bool bad_k = false, bad_omega = false;
      for (const auto i : owned)
        {
          bad_k     = bad_k || !(k_owned[i] >= 0);
          bad_omega = bad_omega || !(omega_owned[i] > 0);
        }
      bad_k     = Utilities::MPI::logical_or(bad_k, context.mpi_communicator);
      bad_omega = Utilities::MPI::logical_or(bad_omega, context.mpi_communicator);
      check_input(!bad_k,
                  "`subsection Initial turbulent kinetic energy` in `" + where +
                    "` must be >= 0 everywhere in the mesh.");
      check_input(!bad_omega,
                  "`subsection Initial specific dissipation rate` in `" + where +
                    "` must be > 0 everywhere in the mesh.");
      base_constraints.distribute(k_owned);
      base_constraints.distribute(omega_owned);
      k     = k_owned;
      omega = omega_owned;
      update_eddy_viscosity();
    }

    void
    advance(const Stage) override
    {
      SectionTimer::Scope scope(context.timer, "turbulence");
      clipped              = 0;
      limited              = 0;
      iterations           = 0;
      const unsigned int n = context.time.steady ? steady_iterations : 1;
      update_cell_properties();
      for (unsigned int i = 0; i < n; ++i)
        {
          solve(true);
          solve(false);
        }
      clipped = Utilities::MPI::sum(clipped, context.mpi_communicator);
      update_eddy_viscosity();
    }

    void
    prepare_for_mesh_change() override
    {
      transfer = std::make_unique<Transfer>(dof_handler);
      transfer->prepare_for_coarsening_and_refinement(std::vector<const Vector *>{&k, &omega});
    }

    void
    finish_mesh_change() override
    {
      setup_dofs();
      std::vector<Vector *> targets{&k_owned, &omega_owned};
      transfer->interpolate(targets);
      transfer.reset();
      after_transfer();
    }

    void
    prepare_for_serialization() override
    {
      transfer = std::make_unique<Transfer>(dof_handler);
      transfer->prepare_for_serialization(std::vector<const Vector *>{&k, &omega});
    }

    void
    deserialize() override
    {
      setup_dofs();
      transfer = std::make_unique<Transfer>(dof_handler);
      std::vector<Vector *> targets{&k_owned, &omega_owned};
      transfer->deserialize(targets);
      transfer.reset();
      after_transfer();
    }

    void
    add_statistics(Statistics &statistics) override
    {
      double largest = 0;
      for (const auto &cell : context.triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          largest = std::max(largest, nu_t_cell[cell->active_cell_index()]);
      double k_max = 0, k_min = std::numeric_limits<double>::max(), omega_min = k_min;
      for (const auto i : owned)
        {
          k_max     = std::max(k_max, static_cast<double>(k_owned[i]));
          k_min     = std::min(k_min, static_cast<double>(k_owned[i]));
          omega_min = std::min(omega_min, static_cast<double>(omega_owned[i]));
        }
      const MPI_Comm comm = context.mpi_communicator;
      statistics.add("eddy_viscosity_max", Utilities::MPI::max(largest, comm));
      statistics.add("turbulent_kinetic_energy_max", Utilities::MPI::max(k_max, comm));
      statistics.add("turbulent_kinetic_energy_min", Utilities::MPI::min(k_min, comm));
      statistics.add("specific_dissipation_rate_min", Utilities::MPI::min(omega_min, comm));
      statistics.add("turbulence_clipped_nodes", clipped);
      statistics.add("turbulence_limited_cells",
                     Utilities::MPI::sum(static_cast<double>(limited), comm));
      statistics.add("turbulence_iterations", iterations);
      if (mixture != nullptr)
        {
          // nu_t in the cells at the free surface (alpha_1 jumps by more than 1/2 to a face
          // neighbour): what the interface damping acts on
          double surface = 0;
          for (unsigned int c = 0; c < interface_jump.size(); ++c)
            if (interface_jump[c] > 0.5)
              surface = std::max(surface, nu_t_cell[c]);
          statistics.add("eddy_viscosity_surface_max", Utilities::MPI::max(surface, comm));
        }
    }

    void
    add_data_vectors(DataOut<dim, dim> &data_out) const override
    {
      data_out.add_data_vector(dof_handler, k, "turbulent_kinetic_energy");
      data_out.add_data_vector(dof_handler, omega, "specific_dissipation_rate");
      data_out.add_data_vector(dof_handler, distance, "wall_distance");
      output.reinit(nu_t_cell.size());
      for (unsigned int c = 0; c < nu_t_cell.size(); ++c)
        output[c] = nu_t_cell[c];
      data_out.add_data_vector(output, "eddy_viscosity", DataOut<dim, dim>::type_cell_data);
    }

    types::global_dof_index
    n_dofs() const override
    {
      return 2 * dof_handler.n_dofs();
    }

  private:
    using Vector   = TrilinosWrappers::MPI::Vector;
    using Transfer = parallel::distributed::SolutionTransfer<dim, Vector>;

    /** What the SST needs at one point of a cell. */
    struct PointState
    {
      double k, omega, y, S2, F1, nu_t, cross;
    };

    /** The SST's blending, eddy viscosity and cross diffusion at one point (Menter 2003). */
    PointState
    point_state(const double          k_raw,
                const double          omega_raw,
                const Tensor<1, dim> &grad_k,
                const Tensor<1, dim> &grad_omega,
                const double          y,
                const double          S2,
                const double          nu) const
    {
      PointState s;
      s.k               = std::max(k_raw, 0.);
      s.omega           = std::max(omega_raw, omega_floor);
      s.y               = std::max(y, 1e-15);
      s.S2              = S2;
      const double bs   = sst.beta_star;
      const double kw   = grad_k * grad_omega;
      const double CD   = std::max(2 * sst.sigma_omega[1] * kw / s.omega, 1e-10);
      const double y2   = s.y * s.y;
      const double sk   = std::sqrt(s.k);
      const double a    = std::max(sk / (bs * s.omega * s.y), 500 * nu / (y2 * s.omega));
      const double arg1 = std::min(a, 4 * sst.sigma_omega[1] * s.k / (CD * y2));
      s.F1              = std::tanh(std::pow(arg1, 4));
      const double arg2 = std::max(2 * sk / (bs * s.omega * s.y), 500 * nu / (y2 * s.omega));
      const double F2   = std::tanh(arg2 * arg2);
      const double den  = std::max(sst.a1 * s.omega, std::sqrt(S2) * F2);
      s.nu_t            = std::min(sst.a1 * s.k / den, ratio_limit * nu);
      s.cross           = 2 * (1 - s.F1) * sst.sigma_omega[1] * kw / s.omega;
      return s;
    }

    /**
     * One backward-Euler step (in steady cycles: of the local pseudo time step c / omega) of
     * omega (`for_omega`) or k, the other field and the velocity fixed at their latest values.
     */
    void
    solve(const bool for_omega)
    {
      const bool   steady = context.time.steady;
      const double inv_dt = steady || !(context.time.dt > 0) ? 0. : 1. / context.time.dt;
      AffineConstraints<double> constraints;
      make_constraints(for_omega, constraints);

      const DoFHandler<dim, dim>          &fluid_dofs = fluid->get_dof_handler();
      const auto                          &u          = fluid->get_solution();
      const QGauss<dim>                    quadrature(3);
      FEValues<dim>                        values(context.mapping,
                           fe,
                           quadrature,
                           update_values | update_gradients | update_JxW_values);
      FEValues<dim>                        fluid_values(context.mapping,
                                 fluid_dofs.get_fe(),
                                 quadrature,
                                 update_values | update_gradients);
      const FEValuesExtractors::Vector     velocity(0);
      const unsigned int                   n  = fe.n_dofs_per_cell();
      const unsigned int                   nq = quadrature.size();
      FullMatrix<double>                   local(n, n);
      dealii::Vector<double>               local_rhs(n);
      std::vector<types::global_dof_index> indices(n);
      std::vector<double>                  kq(nq), wq(nq), yq(nq);
      std::vector<Tensor<1, dim>>          gkq(nq), gwq(nq), uq(nq);
      std::vector<Tensor<2, dim>>          guq(nq);
      dealii::Vector<double>               old_local(n);
      const Vector                        &field = for_omega ? omega : k;
      // the grains' fluid fraction alpha_f (volume-averaged k and omega equations)
      std::unique_ptr<FEValues<dim>> grain_values;
      std::vector<double>            afq(nq, 1.);
      if (grains != nullptr)
        grain_values = std::make_unique<FEValues<dim>>(context.mapping,
                                                       grains->fluid_fraction_dofs().get_fe(),
                                                       quadrature,
                                                       update_values);

      matrix = 0;
      rhs    = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            values.reinit(cell);
            const typename DoFHandler<dim, dim>::active_cell_iterator
              fluid_cell(&context.triangulation, cell->level(), cell->index(), &fluid_dofs);
            fluid_values.reinit(fluid_cell);
            values.get_function_values(k, kq);
            values.get_function_values(omega, wq);
            values.get_function_values(distance, yq);
            values.get_function_gradients(k, gkq);
            values.get_function_gradients(omega, gwq);
            fluid_values[velocity].get_function_values(u, uq);
            fluid_values[velocity].get_function_gradients(u, guq);
            cell->get_dof_values(field, old_local);
            if (grain_values)
              {
                const typename DoFHandler<dim, dim>::active_cell_iterator grain_cell(
                  &context.triangulation,
                  cell->level(),
                  cell->index(),
                  &grains->fluid_fraction_dofs());
                grain_values->reinit(grain_cell);
                grain_values->get_function_values(grains->fluid_fraction(), afq);
                const double minimum = grains->minimum_fluid_fraction();
                for (auto &a : afq)
                  a = std::clamp(a, minimum, 1.);
              }
            const double nu        = nu_cell[cell->active_cell_index()];
            const double interface = for_omega ? interface_source[cell->active_cell_index()] : 0.;
            local                  = 0;
            local_rhs              = 0;
            for (unsigned int q = 0; q < nq; ++q)
              {
                const Tensor<2, dim> S  = 0.5 * (guq[q] + transpose(guq[q]));
                const double         S2 = 2 * scalar_product(S, S);
                const PointState     s  = point_state(kq[q], wq[q], gkq[q], gwq[q], yq[q], S2, nu);
                const double         F1 = s.F1;
                const auto           blend = [F1](const double(&c)[2]) {
                  return F1 * c[0] + (1 - F1) * c[1];
                };
                double diffusivity, destruction, source;
                if (for_omega)
                  {
                    diffusivity = nu + blend(sst.sigma_omega) * s.nu_t;
                    // beta omega^2 -> beta omega^n omega^{n+1}; gamma S^2 explicit; the cross
                    // diffusion explicit where it produces, implicit where it destroys.
                    destruction = blend(sst.beta) * s.omega;
                    source      = blend(sst.gamma) * S2 + interface;
                    if (s.cross >= 0)
                      source += s.cross;
                    else
                      destruction += -s.cross / s.omega;
                  }
                else
                  {
                    diffusivity = nu + blend(sst.sigma_k) * s.nu_t;
                    destruction = sst.beta_star * s.omega;
                    source      = std::min(s.nu_t * S2, 10 * sst.beta_star * s.k * s.omega);
                  }
                // the mass of the step: 1/dt, or in steady cycles 1/dtau = omega / c
                const double mass = steady ? s.omega / pseudo_factor : inv_dt;
                // the volume-averaged form: every term weighted by alpha_f (the convective
                // form of d(alpha_f phi)/dt + div(alpha_f u phi) with the fluid's continuity),
                // which keeps the M-matrix for any alpha_f > 0
                const double JxW = afq[q] * values.JxW(q);
                for (unsigned int i = 0; i < n; ++i)
                  {
                    const double phi_i = values.shape_value(i, q);
                    // lumped: the mass and the reaction on the diagonal
                    local(i, i) += (mass + destruction) * phi_i * JxW;
                    local_rhs(i) += (mass * old_local(i) + source) * phi_i * JxW;
                    for (unsigned int j = 0; j < n; ++j)
                      local(i, j) +=
                        (phi_i * (uq[q] * values.shape_grad(j, q)) +
                         diffusivity * (values.shape_grad(i, q) * values.shape_grad(j, q))) *
                        JxW;
                  }
              }
            // Discrete upwinding of the element's operator: d_ij = max(0, K_ij, K_ji) taken
            // off the pair's off-diagonal entries and put on their diagonals (row sums
            // unchanged, every off-diagonal entry <= 0).
            for (unsigned int i = 0; i < n; ++i)
              for (unsigned int j = i + 1; j < n; ++j)
                {
                  const double d = std::max({0., local(i, j), local(j, i)});
                  local(i, j) -= d;
                  local(j, i) -= d;
                  local(i, i) += d;
                  local(j, j) += d;
                }
            cell->get_dof_indices(indices);
            constraints.distribute_local_to_global(local, local_rhs, indices, matrix, rhs);
          }
      matrix.compress(VectorOperation::add);
      rhs.compress(VectorOperation::add);

      Vector                           &x = for_omega ? omega_owned : k_owned;
      TrilinosWrappers::PreconditionILU ilu;
      ilu.initialize(matrix);
      const double           norm = rhs.l2_norm();
      SolverControl          control(1000, std::max(tolerance * norm, 1e-300), false, false);
      SolverBicgstab<Vector> solver(control);
      if (norm > 0)
        {
          try
            {
              solver.solve(matrix, x, rhs, ilu);
            }
          catch (const SolverControl::NoConvergence &e)
            {
              AssertThrow(false,
                          ExcMessage(
                            std::string("k-omega SST: the ") + (for_omega ? "omega" : "k") +
                            " solve did not converge at step " + std::to_string(context.time.step) +
                            " (t = " + std::to_string(context.time.time) + " s): residual " +
                            std::to_string(e.last_residual) + " after " +
                            std::to_string(e.last_step) + " iterations."));
            }
          iterations += control.last_step();
        }
      else
        x = 0;
      constraints.distribute(x);
      const double floor = for_omega ? omega_floor : 0.;
      for (const auto i : owned)
        if (!(x[i] >= floor))
          {
            AssertThrow(std::isfinite(x[i]),
                        ExcMessage(std::string("k-omega SST: ") + (for_omega ? "omega" : "k") +
                                   " is not finite at step " + std::to_string(context.time.step)));
            x[i] = floor;
            ++clipped;
          }
      x.compress(VectorOperation::insert);
      (for_omega ? omega : k) = x;
    }

    /** Hanging nodes, periodicity, and the walls' and inlets' values of k or omega. */
    void
    make_constraints(const bool for_omega, AffineConstraints<double> &c) const
    {
      c.clear();
      c.reinit(relevant);
      DoFTools::make_hanging_node_constraints(dof_handler, c);
      add_periodicity_constraints(dof_handler, context.boundaries, c);
      // walls: k = 0, omega = 60 nu / (beta1 y1^2) with y1 the wall cell's height (Menter
      // 1994: ten times the value that omega takes at y1 in the viscous sublayer)
      for (const auto &[dof, value] : wall_omega)
        if (!c.is_constrained(dof))
          {
            c.add_line(dof);
            c.set_inhomogeneity(dof, for_omega ? value : 0.);
          }
      if (!inflows.empty())
        {
          const DoFHandler<dim, dim> &fluid_dofs = fluid->get_dof_handler();
          const Quadrature<dim>       nodes(fe.get_unit_support_points());
          FEValues<dim> fluid_values(context.mapping, fluid_dofs.get_fe(), nodes, update_values);
          const FEValuesExtractors::Vector     velocity(0);
          std::vector<Tensor<1, dim>>          un(nodes.size());
          std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
          const double                         bs4 = std::pow(sst.beta_star, 0.25);
          for (const auto &cell : dof_handler.active_cell_iterators())
            if ((cell->is_locally_owned() || cell->is_ghost()) && cell->at_boundary())
              for (const auto f : cell->face_indices())
                if (internal::on_boundary(cell, f, inflows))
                  {
                    const typename DoFHandler<dim, dim>::active_cell_iterator
                      fluid_cell(&context.triangulation, cell->level(), cell->index(), &fluid_dofs);
                    fluid_values.reinit(fluid_cell);
                    fluid_values[velocity].get_function_values(fluid->get_solution(), un);
                    cell->get_dof_indices(indices);
                    for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
                      // where the fluid enters (|u| > 0: not the still air above the
                      // water of an inlet, where k and omega are left free)
                      if (fe.has_support_on_face(i, f) && !c.is_constrained(indices[i]) &&
                          un[i].norm() > 0)
                        {
                          const double kin = 1.5 * std::pow(intensity * un[i].norm(), 2);
                          const double win =
                            std::max(std::sqrt(kin) / (bs4 * length_scale), omega_floor);
                          c.add_line(indices[i]);
                          c.set_inhomogeneity(indices[i], for_omega ? win : kin);
                        }
                  }
        }
      c.close();
    }

    /** omega at the wall dofs from the height of the wall cells (the smallest next to a dof). */
    void
    compute_wall_omega()
    {
      wall_omega.clear();
      std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
      const double                         beta1 = sst.beta[0];
      for (const auto &cell : dof_handler.active_cell_iterators())
        if ((cell->is_locally_owned() || cell->is_ghost()) && cell->at_boundary())
          for (const auto f : cell->face_indices())
            if (internal::on_boundary(cell, f, walls))
              {
                const double y1    = cell->measure() / cell->face(f)->measure();
                const double value = 60 * nu / (beta1 * y1 * y1);
                cell->get_dof_indices(indices);
                for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
                  if (fe.has_support_on_face(i, f))
                    {
                      auto [it, fresh] = wall_omega.emplace(indices[i], value);
                      if (!fresh)
                        it->second = std::max(it->second, value);
                    }
              }
    }

    /** The distance of every dof to the nearest wall face (of every rank). */
    void
    compute_wall_distance()
    {
      const unsigned int            nv = GeometryInfo<dim>::vertices_per_face;
      const std::vector<Point<dim>> vertices =
        internal::gather_wall_faces(context.triangulation, walls, context.mpi_communicator);
      const unsigned int                            n_faces = vertices.size() / nv;
      std::map<types::global_dof_index, Point<dim>> points;
      DoFTools::map_dofs_to_support_points(context.mapping, dof_handler, points);
      Vector owned_distance(owned, context.mpi_communicator);
      for (const auto &[dof, p] : points)
        if (owned.is_element(dof))
          {
            double best = n_faces == 0 ? 1e30 : std::numeric_limits<double>::max();
            for (unsigned int face = 0; face < n_faces; ++face)
              best = std::min(best, internal::face_distance(p, &vertices[face * nv]));
            owned_distance[dof] = best;
          }
      owned_distance.compress(VectorOperation::insert);
      distance = owned_distance;
    }

    /** After an interpolation onto a new mesh: continuity, the floor, the ghosts, nu_t. */
    void
    after_transfer()
    {
      base_constraints.distribute(k_owned);
      base_constraints.distribute(omega_owned);
      for (const auto i : owned)
        {
          k_owned[i]     = std::max(static_cast<double>(k_owned[i]), 0.);
          omega_owned[i] = std::max(static_cast<double>(omega_owned[i]), omega_floor);
        }
      k_owned.compress(VectorOperation::insert);
      omega_owned.compress(VectorOperation::insert);
      k     = k_owned;
      omega = omega_owned;
      update_eddy_viscosity();
    }

    /**
     * The molecular nu of each owned cell (the mixture mu / rho of the cell's alpha_1 with
     * the VOF, else the fluid's constant) and the interface damping's omega source (Egorov
     * 2004): da beta1 omega_i^2 with omega_i = 6 B nu / (beta1 dn^2), da the largest jump
     * of alpha_1 to a face neighbour (1 across a sharp surface), dn = |K|^(1/dim).
     */
    void
    update_cell_properties()
    {
      const unsigned int n_cells = context.triangulation.n_active_cells();
      nu_cell.assign(n_cells, nu);
      interface_source.assign(n_cells, 0.);
      interface_jump.assign(n_cells, 0.);
      if (mixture == nullptr)
        return;
      const std::vector<double> &alpha = mixture->cell_phase_fraction();
      const double               beta1 = sst.beta[0];
      for (const auto &cell : context.triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            const unsigned int c   = cell->active_cell_index();
            const double       a   = std::clamp(alpha[c], 0., 1.);
            const double       rho = a * phases.rho_water + (1 - a) * phases.rho_air;
            const double       mu  = a * phases.mu_water + (1 - a) * phases.mu_air;
            nu_cell[c]             = mu / rho;
            double jump            = 0;
            for (const auto f : cell->face_indices())
              {
                if (cell->at_boundary(f))
                  continue;
                const auto neighbor = cell->neighbor(f);
                if (neighbor->has_children())
                  for (unsigned int sf = 0; sf < cell->face(f)->n_children(); ++sf)
                    jump = std::max(
                      jump,
                      std::abs(alpha[cell->neighbor_child_on_subface(f, sf)->active_cell_index()] -
                               alpha[c]));
                else
                  jump = std::max(jump, std::abs(alpha[neighbor->active_cell_index()] - alpha[c]));
              }
            jump                 = std::min(jump, 1.);
            interface_jump[c]    = jump;
            const double dn      = std::pow(cell->measure(), 1. / dim);
            const double omega_i = 6 * damping_factor * nu_cell[c] / (beta1 * dn * dn);
            interface_source[c]  = jump * beta1 * omega_i * omega_i;
          }
    }

    /** nu_t per cell for the fluid: the mean of a1 k / max(a1 omega, S F2) over the cell. */
    void
    update_eddy_viscosity()
    {
      const DoFHandler<dim, dim>      &fluid_dofs = fluid->get_dof_handler();
      const auto                      &u          = fluid->get_solution();
      const QGauss<dim>                quadrature(3);
      FEValues<dim>                    values(context.mapping,
                           fe,
                           quadrature,
                           update_values | update_gradients | update_JxW_values);
      FEValues<dim>                    fluid_values(context.mapping,
                                 fluid_dofs.get_fe(),
                                 quadrature,
                                 update_gradients);
      const FEValuesExtractors::Vector velocity(0);
      const unsigned int               nq = quadrature.size();
      std::vector<double>              kq(nq), wq(nq), yq(nq);
      std::vector<Tensor<1, dim>>      gkq(nq), gwq(nq);
      std::vector<Tensor<2, dim>>      guq(nq);
      const bool                       relax = context.time.steady && relax_from_last;
      nu_t_cell.resize(context.triangulation.n_active_cells(), 0.);
      update_cell_properties();
      limited = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            values.reinit(cell);
            const typename DoFHandler<dim, dim>::active_cell_iterator
              fluid_cell(&context.triangulation, cell->level(), cell->index(), &fluid_dofs);
            fluid_values.reinit(fluid_cell);
            values.get_function_values(k, kq);
            values.get_function_values(omega, wq);
            values.get_function_values(distance, yq);
            values.get_function_gradients(k, gkq);
            values.get_function_gradients(omega, gwq);
            fluid_values[velocity].get_function_gradients(u, guq);
            double       sum = 0, volume = 0;
            bool         hit = false;
            const double nu  = nu_cell[cell->active_cell_index()];
            for (unsigned int q = 0; q < nq; ++q)
              {
                const Tensor<2, dim> S = 0.5 * (guq[q] + transpose(guq[q]));
                const PointState     s =
                  point_state(kq[q], wq[q], gkq[q], gwq[q], yq[q], 2 * scalar_product(S, S), nu);
                hit = hit || s.nu_t >= ratio_limit * nu;
                sum += s.nu_t * values.JxW(q);
                volume += values.JxW(q);
              }
            limited += hit;
            double &value = nu_t_cell[cell->active_cell_index()];
            value         = relax ? 0.5 * (value + sum / volume) : sum / volume;
          }
      relax_from_last = true;
    }

    SimulationContext<dim>         context;
    FluidSolver<dim>              *fluid = nullptr;
    FE_Q<dim>                      fe;
    DoFHandler<dim>                dof_handler;
    IndexSet                       owned, relevant;
    AffineConstraints<double>      base_constraints;
    TrilinosWrappers::SparseMatrix matrix;
    /** k, omega and the wall distance y with ghosts; their owned copies; the rhs. */
    Vector                                    k, omega, distance;
    Vector                                    k_owned, omega_owned, rhs, lumped_mass;
    std::unique_ptr<Transfer>                 transfer;
    std::map<types::global_dof_index, double> wall_omega;
    std::vector<unsigned int>                 walls, inflows;
    SSTConstants                              sst;
    /** The water's nu with the VOF (the walls' omega), else the fluid's. */
    double                    nu      = 0;
    const MixtureSource<dim> *mixture = nullptr;
    /** The coupling's alpha_f (nullptr without grains). */
    const FluidFractionSource<dim>     *grains = nullptr;
    typename MixtureSource<dim>::Phases phases;
    double                              damping_factor = 10;
    /** nu of each owned active cell and the interface damping's source of omega (1/s^2). */
    std::vector<double> nu_cell, interface_source;
    /** The largest jump of alpha_1 from each owned cell to a face neighbour (0 without VOF). */
    std::vector<double> interface_jump;
    double              intensity         = 0.05;
    double              length_scale      = 0.01;
    double              ratio_limit       = 1e5;
    unsigned int        steady_iterations = 4;
    double              pseudo_factor     = 10;
    double              tolerance         = 1e-10;
    /** The smallest omega (1/s): a guard of the divisions, never reached by the scheme. */
    static constexpr double              omega_floor = 1e-12;
    std::unique_ptr<FunctionParser<dim>> initial_k, initial_omega;
    /** nu_t (m^2/s) per active cell (owned cells; 0 elsewhere). */
    std::vector<double>           nu_t_cell;
    mutable dealii::Vector<float> output;
    bool                          relax_from_last = false;
    double                        clipped         = 0;
    unsigned int                  limited         = 0;
    double                        iterations      = 0;
  };
} // namespace vofdem

VOFDEM_REGISTER_PHYSICS(vofdem::KOmegaSST, "k-omega SST", 46)
