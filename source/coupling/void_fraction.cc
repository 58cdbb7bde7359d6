// The void fraction from the grains: kernel spreading, lumped-mass projection, statistics.
#include <deal.II/base/bounding_box.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/fe_values_extractors.h>
#include <deal.II/fe/mapping.h>

#include <deal.II/grid/grid_tools_cache.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/trilinos_vector.h>

#include <deal.II/numerics/data_out.h>

#include <vofdem/adaptivity/refinement_indicator.h>
#include <vofdem/core/exact_sum.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/physics_registry.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/core/statistics.h>
#include <vofdem/coupling/grain_force.h>
#include <vofdem/coupling/void_fraction.h>
#include <vofdem/dem/dem_solver.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/particles/particle_system.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    const std::string where = "subsection Coupling";
  }

  template <int dim>
  struct VoidFraction<dim>::Data
  {
    Data(const SimulationContext<dim> &context)
        : fe(1)
        , dof_handler(context.triangulation)
        , cache(context.triangulation, context.mapping)
    {}

    /** K_pf and K_pf u_p from the per-cell sums in `accumulated` (which it zeroes) on the
        cells the kernels reached, projected onto the Q1 field (lumped). */
    void
    assemble_exchange()
    {
      const unsigned int n_dofs = fe.n_dofs_per_cell();
      const unsigned int stride = (dim + 1) * n_dofs; // K, then K u_p by component
      exchange                  = 0;
      for (unsigned int m = 0; m < dim; ++m)
        exchange_velocity[m] = 0;
      Vector<double>                       local(n_dofs);
      std::vector<types::global_dof_index> cell_dofs(n_dofs);
      for (const unsigned int c : touched)
        {
          std::copy(dofs.begin() + c * n_dofs, dofs.begin() + (c + 1) * n_dofs, cell_dofs.begin());
          for (unsigned int m = 0; m <= dim; ++m)
            {
              for (unsigned int j = 0; j < n_dofs; ++j)
                {
                  local[j] = accumulated[c * stride + m * n_dofs + j];
                  accumulated[c * stride + m * n_dofs + j] = 0;
                }
              constraints.distribute_local_to_global(local,
                                                     cell_dofs,
                                                     m == 0 ? exchange : exchange_velocity[m - 1]);
            }
        }
      finish_projection(exchange);
      for (unsigned int m = 0; m < dim; ++m)
        finish_projection(exchange_velocity[m]);
    }

    /** Add a grain's gamma and gamma u_p to `accumulated` with the weights that spread its
        volume (grain g of compute()). */
    void
    accumulate_exchange(const unsigned int g, const double gamma, const Tensor<1, dim> &up)
    {
      const unsigned int n_dofs = fe.n_dofs_per_cell();
      const unsigned int stride = (dim + 1) * n_dofs;
      for (unsigned int e = grain_offset[g]; e < grain_offset[g + 1]; ++e)
        {
          const double *b   = &grain_weight[e * n_dofs];
          double       *acc = &accumulated[grain_cell[e] * stride];
          for (unsigned int j = 0; j < n_dofs; ++j)
            {
              acc[j] += gamma * b[j];
              for (unsigned int m = 0; m < dim; ++m)
                acc[(m + 1) * n_dofs + j] += gamma * up[m] * b[j];
            }
        }
    }

    /** The end of a lumped projection onto the Q1 field: sum the assembled integrals over
        the ranks, divide by the lumped mass, fill the hanging nodes and the ghosts. */
    void
    finish_projection(LinearAlgebra::distributed::Vector<double> &v) const
    {
      v.compress(VectorOperation::add);
      for (const auto i : v.locally_owned_elements())
        if (!constraints.is_constrained(i))
          v[i] /= lumped_mass[i];
      v.update_ghost_values();
      constraints.distribute(v);
      v.update_ghost_values();
    }

    FE_Q<dim>                                  fe;
    DoFHandler<dim>                            dof_handler;
    GridTools::Cache<dim>                      cache;
    AffineConstraints<double>                  constraints;
    LinearAlgebra::distributed::Vector<double> lumped_mass, solid, fluid_fraction;

    double filter_length = 0, alpha_min = 0.35, cell_factor = 3;
    double d_max = 0;
    /** The finest level adaptivity may reach (for the unresolved check), or -1 without it. */
    int finest_level = -1;

    // forces and exchange
    FluidSolver<dim> *fluid = nullptr;
    /** The force models, in the order their forces are summed: the drag, the lift (if
        any), then those of `Forces` in the registry's order. */
    std::vector<std::unique_ptr<GrainForce<dim>>> forces;
    /** Their sums over this rank's grains in the last force computation. */
    std::vector<Tensor<1, dim>> force_sums;
    GrainForceNeeds             needs;
    FluidAtGrains<dim>          fluid_constants;
    /** The arrays of one cell's grains (scratch, kept to avoid allocations). */
    struct Batch
    {
      std::vector<double>         diameter, volume, void_fraction, drag_coefficient;
      std::vector<Tensor<1, dim>> velocity, fluid_velocity, pressure_gradient, stress_divergence,
        force, total;
      std::vector<double *> properties;

      void
      resize(const unsigned int n)
      {
        for (auto *v : {&diameter, &volume, &void_fraction, &drag_coefficient})
          v->resize(n);
        for (auto *v :
             {&velocity, &fluid_velocity, &pressure_gradient, &stress_divergence, &force, &total})
          v->resize(n);
        properties.resize(n);
      }

      GrainBatch<dim>
      view()
      {
        GrainBatch<dim> b;
        b.n                 = diameter.size();
        b.diameter          = diameter.data();
        b.volume            = volume.data();
        b.void_fraction     = void_fraction.data();
        b.velocity          = velocity.data();
        b.fluid_velocity    = fluid_velocity.data();
        b.pressure_gradient = pressure_gradient.data();
        b.stress_divergence = stress_divergence.data();
        b.properties        = properties.data();
        b.drag_coefficient  = drag_coefficient.data();
        b.force             = force.data();
        return b;
      }
    } batch;
    bool                two_way   = true;
    bool                filtered  = true;
    double              bed_floor = 0, cross_section = 0;
    bool                bed_floor_given = false;
    std::vector<double> slab; // `Measurement slab`: z1, z2 or empty
    /** `Coupling interval`: DEM steps per fluid step. */
    unsigned int coupling_interval = 1;
    /** d_max and the filter length of the run's start, from a checkpoint (-1: none). */
    double restored_d_max = -1, restored_filter_length = -1;
    /** Unit vector against gravity (the DEM's), for the bed statistics. */
    Tensor<1, dim>                             up;
    double                                     rho = 1000, mu = 1e-3, rho_ref = 0;
    Tensor<1, dim>                             gravity;
    unsigned int                               fluid_force = 0;
    LinearAlgebra::distributed::Vector<double> fluid_fraction_old;
    /** The times of the grains that gave fluid_fraction_old and fluid_fraction (-1: none). */
    double time_of_old = -1, time_of_new = -1;
    /** alpha_f across a mesh change or a checkpoint: the rate of the next fluid step needs
        the alpha_f of the grains before. */
    std::unique_ptr<
      parallel::distributed::SolutionTransfer<dim, LinearAlgebra::distributed::Vector<double>>>
      transfer;
    /** Q1 fields on the void fraction's dofs: K_pf (kg/m^3/s) and K_pf <u_p> (one vector per
        component), spread with the grains' kernels, and the fluid velocity projected onto Q1
        (lumped), which the kernels average for the `filtered` velocity at a grain. */
    LinearAlgebra::distributed::Vector<double>                  exchange;
    std::array<LinearAlgebra::distributed::Vector<double>, dim> exchange_velocity, projected;
    /** div tau of the fluid, reconstructed on the Q1 field (weak form, lumped mass), by
        component, for the viscous force V_p div tau on the grains. */
    std::array<LinearAlgebra::distributed::Vector<double>, dim> stress_divergence;
    bool                                                        updated = false;
    /** The DEM's total force slot, if it has one. */
    unsigned int dem_force       = numbers::invalid_unsigned_int;
    unsigned int added_mass_slot = 0, previous_velocity_slot = 0;
    unsigned int drag_coefficient_slot = 0, drag_velocity_slot = 0;
    /** The drag coefficient gamma of the grain's last force computation, from which the
        exchange of the next fluid step is spread where the grain is then. */
    unsigned int exchange_coefficient_slot = 0;
    /** Per locally owned grain (in the order of the cells and of particles_in_cell): its
        entries [offset[g], offset[g + 1]), each a cell reached by its kernel and the weights
        b_i = sum_q w(x_q) phi_i(x_q) JxW_q / W_p of that cell's dofs (sum of all b_i: 1). */
    std::vector<unsigned int> grain_offset, grain_cell;
    std::vector<double>       grain_weight;
    /** Per (cell, quadrature point): 1 if in front of every DEM plane of `Planes`, else 0. */
    std::vector<double>                                in_front;
    std::vector<std::pair<Point<dim>, Tensor<1, dim>>> planes;
    /** Sums of the last force computation (this rank): the drag on the grains, and the
        exchange the fluid feels at the same fluid solution, int K (u_f - <u_p>) dV. */
    Tensor<1, dim> exchange_sum;
    /** Level and index of each active cell, by active cell index. */
    std::vector<std::pair<int, int>> cell_of_active;

    // Per mesh, for every locally owned or ghost cell (by active cell index):
    // quadrature points, weights, shape values and dofs, and a bounding box;
    // for every locally owned cell the cells sharing a vertex with it.
    static constexpr unsigned int          n_q = dim == 3 ? 64 : 16; // QGauss(4)
    std::vector<Point<dim>>                points;
    std::vector<double>                    JxW, shape;
    std::vector<types::global_dof_index>   dofs;
    std::vector<BoundingBox<dim>>          boxes;
    std::vector<std::vector<unsigned int>> around;
    /** Per cell: 1 if it is an axis-aligned box in front of every plane whose quadrature
        points, weights and shape values are the tensor products of QGauss<1>(4) and of the
        1D linear functions (checked), so that compute() can sum-factorise; its lower
        corner and edge lengths. The 1D points and weights on [0, 1]. */
    std::vector<char>           tensor_cell;
    std::vector<Point<dim>>     corner;
    std::vector<Tensor<1, dim>> edge;
    std::array<double, 4>       xi{}, omega{};
    /** factor[i][a] = omega_a phi_i(xi_a), phi_0 = 1 - xi, phi_1 = xi. */
    std::array<std::array<double, 4>, 2> factor{};
    std::vector<double>                  kernel;      // scratch
    std::vector<double>                  accumulated; // per cell and dof, before assembly
    std::vector<unsigned int>            touched;
    std::vector<char>                    touched_flag;
  };



  template <int dim>
  void
  VoidFraction<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Coupling");
    prm.declare_entry("Enabled",
                      "false",
                      Patterns::Bool(),
                      "Couple the grains to the fluid mesh (needs `subsection DEM`): the void "
                      "fraction alpha_f from the grains (doc/models.md).");
    prm.declare_entry("Filter length",
                      "0",
                      Patterns::Double(0.),
                      "Radius L of the kernel that spreads a grain's volume (m); 0: 2.5 times "
                      "the largest grain diameter. At most the smallest cell.");
    prm.declare_entry("Minimum void fraction",
                      "0.35",
                      Patterns::Double(0., 1.),
                      "alpha_min in (0, 1): the fluid and the forces see max(alpha_f, alpha_min).");
    prm.declare_entry("Drag model",
                      "koch-hill",
                      Patterns::Selection(DragModelRegistry<dim>::instance().pattern()),
                      "Drag on each grain (doc/models.md): " +
                        DragModelRegistry<dim>::instance().documentation());
    const std::string lift = LiftModelRegistry<dim>::instance().pattern();
    prm.declare_entry("Lift model",
                      "none",
                      Patterns::Selection(lift.empty() ? "none" : "none|" + lift),
                      "Lift on each grain (doc/models.md): `none`, or " +
                        LiftModelRegistry<dim>::instance().documentation());
    prm.declare_entry("Forces",
                      "pressure gradient, viscous",
                      Patterns::MultipleSelection(GrainForceRegistry<dim>::instance().pattern()),
                      "The fluid's forces on each grain besides drag and lift, summed in a "
                      "fixed order whatever the order of the list (doc/models.md): " +
                        GrainForceRegistry<dim>::instance().documentation());
    // each model's own subsection
    DragModelRegistry<dim>::instance().declare_all_parameters(prm);
    LiftModelRegistry<dim>::instance().declare_all_parameters(prm);
    GrainForceRegistry<dim>::instance().declare_all_parameters(prm);
    prm.declare_entry("Two-way",
                      "true",
                      Patterns::Bool(),
                      "Put the drag's reaction into the fluid (implicit K_pf (u_f - <u_p>)).");
    prm.declare_entry("Coupling interval",
                      "1",
                      Patterns::Integer(1),
                      "DEM sub-steps per fluid step: the simulation's step is at most `Time "
                      "step` of `subsection DEM` times this; the fluid force on the grains is "
                      "held over the sub-steps.");
    prm.declare_entry("Fluid velocity at grains",
                      "filtered",
                      Patterns::Selection("filtered|interpolated"),
                      "The fluid velocity u_f in a grain's drag: `filtered` the FE velocity "
                      "projected onto the void fraction's Q1 field and averaged with the "
                      "grain's kernel (the same weights that spread its volume and its "
                      "exchange, so the exchange the fluid feels is exactly minus the drag); "
                      "`interpolated` its value at the grain's centre.");
    prm.declare_entry("Fluid forces in sub-steps",
                      "held",
                      Patterns::Selection("held|updated"),
                      "`held`: the fluid force of the last coupling update acts unchanged in "
                      "every DEM sub-step; `updated`: the drag is recomputed in every "
                      "sub-step from the grain's velocity then, gamma (u_f - u_p(t)), with "
                      "gamma and u_f of the last update (stable for longer `Coupling "
                      "interval`s).");
    prm.declare_entry("Bed bottom",
                      "auto",
                      Patterns::Anything(),
                      "Height (along -g, m) of the bottom of the bed for `bed_height` and "
                      "`bed_void_fraction`; `auto`: the lowest point of the mesh.");
    prm.declare_entry("Measurement slab",
                      "",
                      Patterns::Anything(),
                      "Two heights 'z1, z2' (along -g, m) of a slab inside a bed, like the "
                      "pressure taps of an experiment: slab_void_fraction = 1 - (volume of "
                      "the grains whose centres lie in it) / (slab volume), and, with the "
                      "fluid, slab_pressure_gradient = the mean of -dp*/dz over it (Pa/m). "
                      "Empty for none.");
    prm.declare_entry("Cell size factor",
                      "3",
                      Patterns::Double(0.),
                      "The unresolved assumption: every cell must be at least this many "
                      "largest grain diameters wide.");
    prm.leave_subsection();
  }



  template <int dim>
  bool
  VoidFraction<dim>::enabled(ParameterHandler &prm)
  {
    return subsection_enabled(prm, "Coupling");
  }



  template <int dim>
  VoidFraction<dim>::VoidFraction(const SimulationContext<dim> &context)
      : context(context)
      , particles(context.template find<ParticleSystem<dim>>())
      , data(std::make_unique<Data>(context))
  {
    check_input(particles != nullptr,
                "`subsection Coupling` is enabled, but the scene has no grains: enable "
                "`subsection Particles` and `subsection DEM`.");
    data->fluid_force = particles->layout().add(slots::fluid_force, dim, true);
    // For `Fluid forces in sub-steps = updated`: the drag's gamma and u_f of the last update.
    data->drag_coefficient_slot = particles->layout().add(slots::drag_coefficient, 1, false);
    data->drag_velocity_slot    = particles->layout().add(slots::drag_fluid_velocity, dim, false);
    data->exchange_coefficient_slot =
      particles->layout().add(slots::exchange_coefficient, 1, false);
    // The virtual mass C rho V_p, and u_f and the time of the last update (for du_f/dt).
    data->added_mass_slot = particles->layout().add(slots::added_mass, 1, false);
    data->previous_velocity_slot =
      particles->layout().add(slots::previous_fluid_velocity, dim + 1, false);
    // What the DEM integrates between two updates.
    FluidForceSlots fluid_slots;
    fluid_slots.force            = data->fluid_force;
    fluid_slots.drag_coefficient = data->drag_coefficient_slot;
    fluid_slots.drag_velocity    = data->drag_velocity_slot;
    fluid_slots.added_mass       = data->added_mass_slot;
    particles->set_fluid_force_slots(fluid_slots);
  }



  template <int dim>
  VoidFraction<dim>::~VoidFraction() = default;



  template <int dim>
  void
  VoidFraction<dim>::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Coupling");
    data->filter_length = prm.get_double("Filter length");
    data->alpha_min     = prm.get_double("Minimum void fraction");
    data->cell_factor   = prm.get_double("Cell size factor");
    data->two_way       = prm.get_bool("Two-way");
    data->filtered      = prm.get("Fluid velocity at grains") == "filtered";
    {
      // The force models, each parsing its own subsection (inside this one).
      auto &forces = data->forces;
      forces.clear();
      forces.push_back(
        DragModelRegistry<dim>::instance().create(prm.get("Drag model"), "Drag model"));
      if (prm.get("Lift model") != "none")
        forces.push_back(
          LiftModelRegistry<dim>::instance().create(prm.get("Lift model"), "Lift model"));
      const auto chosen = Utilities::split_string_list(prm.get("Forces"));
      for (const auto &name : GrainForceRegistry<dim>::instance().names())
        if (std::find(chosen.begin(), chosen.end(), name) != chosen.end())
          forces.push_back(GrainForceRegistry<dim>::instance().create(name, "Forces"));
      data->needs = GrainForceNeeds();
      for (auto &f : forces)
        {
          f->parse_parameters(prm);
          f->set_slots(data->added_mass_slot, data->previous_velocity_slot);
          data->needs.pressure_gradient |= f->needs().pressure_gradient;
          data->needs.stress_divergence |= f->needs().stress_divergence;
        }
    }
    data->updated           = prm.get("Fluid forces in sub-steps") == "updated";
    data->coupling_interval = prm.get_integer("Coupling interval");
    data->slab              = get_double_list(prm, "Measurement slab");
    check_input(data->slab.empty() || (data->slab.size() == 2 && data->slab[0] < data->slab[1]),
                "`Measurement slab` in `" + where +
                  "` needs two heights 'z1, z2' with z1 < z2 (it is '" +
                  prm.get("Measurement slab") + "').");
    {
      const std::string bottom = prm.get("Bed bottom");
      if (bottom != "auto")
        {
          char *end       = nullptr;
          data->bed_floor = std::strtod(bottom.c_str(), &end);
          check_input(!bottom.empty() && *end == '\0',
                      "`Bed bottom` in `" + where + "` must be `auto` or a height in m (it is '" +
                        bottom + "').");
          data->bed_floor_given = true;
        }
    }
    prm.leave_subsection();
    check_input(data->alpha_min > 0 && data->alpha_min < 1,
                "`Minimum void fraction` in `" + where + "` must lie in (0, 1).");
  }



  namespace
  {
    /**
     * Whether cell c (its points, weights and shape values already stored) is the box
     * [v0, v1] with Q1 shape functions in lexicographic order and QGauss(4) points with x
     * running fastest, all in front of the planes: then compute() may evaluate the kernel
     * and the weights b_i by sum factorisation. Stores its corner and edge lengths.
     */
    template <int dim, typename DataType>
    bool
    is_tensor_cell(DataType &d, const unsigned int c, const Point<dim> &v0, const Point<dim> &v1)
    {
      const unsigned int   n_q = DataType::n_q, n_dofs = 1 << dim;
      const Tensor<1, dim> h      = v1 - v0;
      double               volume = 1;
      for (unsigned int e = 0; e < dim; ++e)
        {
          if (!(h[e] > 0))
            return false;
          volume *= h[e];
        }
      const double tol = 1e-12;
      for (unsigned int q = 0; q < n_q; ++q)
        {
          const unsigned int a[3]   = {q % 4, (q / 4) % 4, q / 16};
          double             weight = volume;
          for (unsigned int e = 0; e < dim; ++e)
            {
              if (std::abs(v0[e] + h[e] * d.xi[a[e]] - d.points[c * n_q + q][e]) > tol * h[e])
                return false;
              weight *= d.omega[a[e]];
            }
          if (std::abs(weight - d.JxW[c * n_q + q]) > tol * weight || d.in_front[c * n_q + q] != 1.)
            return false;
          for (unsigned int i = 0; i < n_dofs; ++i)
            {
              double phi = 1;
              for (unsigned int e = 0; e < dim; ++e)
                phi *= (i >> e) & 1 ? d.xi[a[e]] : 1 - d.xi[a[e]];
              if (std::abs(phi - d.shape[(c * n_q + q) * n_dofs + i]) > tol)
                return false;
            }
        }
      d.corner[c] = v0;
      d.edge[c]   = h;
      return true;
    }
    /**
     * b_i = sum_q w_q JxW_q phi_i(x_q) / total on a tensor cell (see is_tensor_cell()), by
     * sum factorisation: JxW_q phi_i(x_q) = |cell| prod_e omega_{a_e} phi_{i_e}(xi_{a_e}), so
     * the 64 x 8 products of the direct sum become 128 + 64 + 32 (3D).
     */
    template <int dim>
    void
    tensor_weights(const double                               *w,
                   const std::array<std::array<double, 4>, 2> &P,
                   const Tensor<1, dim>                       &edge,
                   const double                                total,
                   double                                     *b)
    {
      double volume = 1;
      for (unsigned int e = 0; e < dim; ++e)
        volume *= edge[e];
      const double scale = volume / total;
      if constexpr (dim == 3)
        {
          double T[4][4][2], S[4][2][2];
          for (unsigned int bb = 0; bb < 4; ++bb)
            for (unsigned int a = 0; a < 4; ++a)
              {
                double t0 = 0, t1 = 0;
                for (unsigned int cc = 0; cc < 4; ++cc)
                  {
                    const double v = w[a + 4 * bb + 16 * cc];
                    t0 += v * P[0][cc];
                    t1 += v * P[1][cc];
                  }
                T[a][bb][0] = t0;
                T[a][bb][1] = t1;
              }
          for (unsigned int a = 0; a < 4; ++a)
            for (unsigned int j = 0; j < 2; ++j)
              for (unsigned int k = 0; k < 2; ++k)
                {
                  double sum = 0;
                  for (unsigned int bb = 0; bb < 4; ++bb)
                    sum += T[a][bb][k] * P[j][bb];
                  S[a][j][k] = sum;
                }
          for (unsigned int k = 0; k < 2; ++k)
            for (unsigned int j = 0; j < 2; ++j)
              for (unsigned int i = 0; i < 2; ++i)
                {
                  double sum = 0;
                  for (unsigned int a = 0; a < 4; ++a)
                    sum += S[a][j][k] * P[i][a];
                  b[i + 2 * j + 4 * k] = scale * sum;
                }
        }
      else
        {
          double T[4][2];
          for (unsigned int a = 0; a < 4; ++a)
            for (unsigned int j = 0; j < 2; ++j)
              {
                double sum = 0;
                for (unsigned int bb = 0; bb < 4; ++bb)
                  sum += w[a + 4 * bb] * P[j][bb];
                T[a][j] = sum;
              }
          for (unsigned int j = 0; j < 2; ++j)
            for (unsigned int i = 0; i < 2; ++i)
              {
                double sum = 0;
                for (unsigned int a = 0; a < 4; ++a)
                  sum += T[a][j] * P[i][a];
                b[i + 2 * j] = scale * sum;
              }
        }
    }
  } // namespace



  template <int dim>
  void
  VoidFraction<dim>::setup_dofs()
  {
    auto &d = *data;
    d.dof_handler.distribute_dofs(d.fe);
    IndexSet relevant;
    DoFTools::extract_locally_relevant_dofs(d.dof_handler, relevant);
    d.constraints.clear();
    d.constraints.reinit(relevant);
    DoFTools::make_hanging_node_constraints(d.dof_handler, d.constraints);
    d.constraints.close();
    d.lumped_mass.reinit(d.dof_handler.locally_owned_dofs(), relevant, context.mpi_communicator);
    d.solid.reinit(d.lumped_mass);
    d.fluid_fraction.reinit(d.lumped_mass);
    d.fluid_fraction_old.reinit(d.lumped_mass);
    d.exchange.reinit(d.lumped_mass);
    for (unsigned int c = 0; c < dim; ++c)
      {
        d.exchange_velocity[c].reinit(d.lumped_mass);
        d.projected[c].reinit(d.lumped_mass);
        d.stress_divergence[c].reinit(d.lumped_mass);
      }
    d.cell_of_active.assign(context.triangulation.n_active_cells(), {0, 0});
    for (const auto &cell : context.triangulation.active_cell_iterators())
      d.cell_of_active[cell->active_cell_index()] = {cell->level(), cell->index()};

    // The lumped mass: the integral of each (constrained) shape function.
    const QGauss<dim> quadrature(2);
    FEValues<dim>  fe_values(context.mapping, d.fe, quadrature, update_values | update_JxW_values);
    Vector<double> local(d.fe.n_dofs_per_cell());
    std::vector<types::global_dof_index> dofs(d.fe.n_dofs_per_cell());
    for (const auto &cell : d.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          local = 0;
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            for (unsigned int i = 0; i < local.size(); ++i)
              local[i] += fe_values.shape_value(i, q) * fe_values.JxW(q);
          cell->get_dof_indices(dofs);
          d.constraints.distribute_local_to_global(local, dofs, d.lumped_mass);
        }
    d.lumped_mass.compress(VectorOperation::add);
    d.cache.mark_for_update();

    const QGauss<dim>  q4(4);
    FEValues<dim>      fv(context.mapping,
                     d.fe,
                     q4,
                     update_values | update_JxW_values | update_quadrature_points);
    const unsigned int n_cells = context.triangulation.n_active_cells(),
                       n_dofs  = d.fe.n_dofs_per_cell();
    AssertDimension(q4.size(), Data::n_q);
    d.points.assign(n_cells * Data::n_q, Point<dim>());
    d.JxW.assign(n_cells * Data::n_q, 0.);
    d.shape.assign(n_cells * Data::n_q * n_dofs, 0.);
    d.dofs.assign(n_cells * n_dofs, 0);
    d.boxes.assign(n_cells, BoundingBox<dim>());
    d.around.assign(n_cells, {});
    d.accumulated.assign(n_cells * n_dofs * (dim + 1), 0.);
    d.in_front.assign(n_cells * Data::n_q, 1.);
    d.touched_flag.assign(n_cells, 0);
    d.tensor_cell.assign(n_cells, 0);
    d.corner.assign(n_cells, Point<dim>());
    d.edge.assign(n_cells, Tensor<1, dim>());
    const QGauss<1> q1(4);
    for (unsigned int a = 0; a < 4; ++a)
      {
        d.xi[a]        = q1.point(a)[0];
        d.omega[a]     = q1.weight(a);
        d.factor[0][a] = d.omega[a] * (1 - d.xi[a]);
        d.factor[1][a] = d.omega[a] * d.xi[a];
      }
    for (const auto &cell : d.dof_handler.active_cell_iterators())
      if (!cell->is_artificial())
        {
          const unsigned int c = cell->active_cell_index();
          fv.reinit(cell);
          std::vector<types::global_dof_index> cell_dofs(n_dofs);
          cell->get_dof_indices(cell_dofs);
          std::copy(cell_dofs.begin(), cell_dofs.end(), d.dofs.begin() + c * n_dofs);
          for (unsigned int q = 0; q < Data::n_q; ++q)
            {
              d.points[c * Data::n_q + q] = fv.quadrature_point(q);
              for (const auto &[x0, n] : d.planes)
                if ((fv.quadrature_point(q) - x0) * n < 0)
                  d.in_front[c * Data::n_q + q] = 0;
              d.JxW[c * Data::n_q + q] = fv.JxW(q);
              for (unsigned int i = 0; i < n_dofs; ++i)
                d.shape[(c * Data::n_q + q) * n_dofs + i] = fv.shape_value(i, q);
            }
          d.boxes[c] =
            BoundingBox<dim>(std::vector<Point<dim>>(d.points.begin() + c * Data::n_q,
                                                     d.points.begin() + (c + 1) * Data::n_q));
          d.tensor_cell[c] = is_tensor_cell(d, c, cell->vertex(0), cell->vertex((1 << dim) - 1));
        }
    const auto &vertex_to_cells = d.cache.get_vertex_to_cell_map();
    for (const auto &cell : context.triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          std::set<unsigned int> near{cell->active_cell_index()};
          for (const unsigned int v : cell->vertex_indices())
            for (const auto &c : vertex_to_cells[cell->vertex_index(v)])
              if (!c->is_artificial())
                near.insert(c->active_cell_index());
          d.around[cell->active_cell_index()].assign(near.begin(), near.end());
        }
  }



  template <int dim>
  void
  VoidFraction<dim>::set_initial_conditions()
  {
    prepare();
    compute(context.time.time);
    compute_forces();
  }



  template <int dim>
  void
  VoidFraction<dim>::prepare()
  {
    auto &d = *data;
    if (particles->layout().has(slots::force))
      d.dem_force = particles->layout().index(slots::force);
    // The unresolved assumption and the kernel's reach, before any work.
    d.d_max = 0;
    for (const auto &particle : particles->handler())
      d.d_max = std::max(d.d_max, particle.get_properties()[particles->diameter_slot()]);
    d.d_max = std::max(Utilities::MPI::max(d.d_max, context.mpi_communicator),
                       particles->pouring() ? particles->largest_diameter() : 0.);
    if (d.restored_d_max >= 0)
      {
        // On resume: those of the run's start (grains may have left since).
        d.d_max         = d.restored_d_max;
        d.filter_length = d.restored_filter_length;
      }
    if (d.filter_length == 0)
      d.filter_length = 2.5 * d.d_max;
    // The smallest cell now, and the smallest that adaptivity may make.
    double h = std::numeric_limits<double>::max(), h_finest = h;
    for (const auto &cell : context.triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          h                     = std::min(h, cell->minimum_vertex_distance());
          const int levels_left = std::max(0, d.finest_level - cell->level());
          h_finest =
            std::min(h_finest, cell->minimum_vertex_distance() / std::pow(2., levels_left));
        }
    h        = Utilities::MPI::min(h, context.mpi_communicator);
    h_finest = Utilities::MPI::min(h_finest, context.mpi_communicator);
    std::ostringstream limit;
    limit << "`Maximum level` " << d.finest_level << " of `subsection Adaptivity` lets cells "
          << "shrink to " << h_finest << " m, narrower than `Cell size factor` (" << d.cell_factor
          << ") times the largest grain (" << d.d_max << " m) in `" << where
          << "`: the unresolved coupling needs cells several grains wide. Lower `Maximum level`.";
    check_input(h < d.cell_factor * d.d_max || h_finest >= d.cell_factor * d.d_max, limit.str());
    std::ostringstream message;
    message << "The smallest fluid cell (" << h << " m) is narrower than `Cell size factor` ("
            << d.cell_factor << ") times the largest grain (" << d.d_max << " m) in `" << where
            << "`: the unresolved coupling needs cells several grains wide. Coarsen the mesh or "
            << "raise `Minimum level` / lower `Maximum level` in `subsection Adaptivity`.";
    check_input(h >= d.cell_factor * d.d_max, message.str());
    std::ostringstream filter;
    filter << "`Filter length` in `" << where << "` (" << d.filter_length
           << " m) exceeds the smallest cell (" << h_finest
           << " m): the kernel must stay within the cells around a grain's cell. Lower it.";
    check_input(d.filter_length <= h_finest, filter.str());
    // The bed statistics: the lowest and highest point of the mesh along -g, and the
    // cross-section of the column (its volume over its height: a prismatic column).
    {
      double lo = std::numeric_limits<double>::max(), hi = -lo, volume = 0;
      for (const auto &cell : context.triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            volume += cell->measure();
            for (const unsigned int v : cell->vertex_indices())
              {
                const double z = d.up * cell->vertex(v);
                lo             = std::min(lo, z);
                hi             = std::max(hi, z);
              }
          }
      lo     = Utilities::MPI::min(lo, context.mpi_communicator);
      hi     = Utilities::MPI::max(hi, context.mpi_communicator);
      volume = Utilities::MPI::sum(volume, context.mpi_communicator);
      if (!d.bed_floor_given)
        d.bed_floor = lo;
      d.cross_section = volume / (hi - lo);
    }
  }



  template <int dim>
  std::unique_ptr<VoidFraction<dim>>
  VoidFraction<dim>::create(const SimulationContext<dim> &context, ParameterHandler &prm)
  {
    check_input(context.template find<DEMSolver<dim>>() != nullptr,
                "`subsection Coupling` is enabled, but `subsection DEM` is not: the "
                "coupling needs the grains of the DEM.");
    auto coupling = std::make_unique<VoidFraction<dim>>(context);
    coupling->parse_parameters(prm);
    return coupling;
  }



  template <int dim>
  void
  VoidFraction<dim>::connect()
  {
    auto &d        = *data;
    d.finest_level = context.finest_level;

    // The DEM sub-cycles in the fluid's step; its gravity points down into the bed and its
    // `Planes` bound the kernels too.
    auto *dem = context.template find<DEMSolver<dim>>();
    dem->set_steps_per_fluid_step(d.coupling_interval);
    const Tensor<1, 3> up = dem->up();
    for (unsigned int c = 0; c < dim; ++c)
      d.up[c] = up[c];
    d.planes.clear();
    for (const auto &[x, n] : dem->planes())
      {
        Point<dim>     point;
        Tensor<1, dim> normal;
        for (unsigned int c = 0; c < dim; ++c)
          {
            point[c]  = x[c];
            normal[c] = n[c];
          }
        d.planes.emplace_back(point, normal);
      }

    auto *fluid = context.template find<FluidSolver<dim>>();
    if (fluid == nullptr)
      return;
    // The forces read the fluid's constants (a constant density and viscosity).
    const auto constants = fluid->constants();
    check_input(constants.has_constant_density,
                "`subsection Coupling` needs a constant `Density` in `subsection Fluid` (a "
                "number in its `Function expression`).");
    check_input(constants.has_constant_viscosity,
                "`subsection Coupling` needs a constant `Viscosity` in `subsection Fluid` (a "
                "number in its `Function expression`).");
    d.rho                               = constants.density;
    d.mu                                = constants.viscosity;
    d.rho_ref                           = constants.reference_density;
    d.gravity                           = constants.gravity;
    d.fluid_constants.density           = d.rho;
    d.fluid_constants.viscosity         = d.mu;
    d.fluid_constants.reference_density = d.rho_ref;
    d.fluid_constants.gravity           = d.gravity;
    check_input(constants.stress_form,
                "`subsection Coupling` makes the void fraction vary: set `Viscous term = "
                "stress` in `subsection Fluid` (the `laplacian` form needs a constant one).");
    // The grains and the fluid must feel the same gravity (buoyancy comes from the
    // fluid's pressure).
    const Tensor<1, 3> &g_dem = dem->gravity_vector();
    bool                same  = true;
    for (unsigned int c = 0; c < dim; ++c)
      same = same && std::abs(g_dem[c] - d.gravity[c]) <= 1e-12 * (1 + std::abs(g_dem[c]));
    check_input(same,
                "`Gravity` differs between `subsection DEM` and `subsection Fluid`: with "
                "`subsection Coupling` both must be the same vector (the buoyancy of the "
                "grains comes from the fluid's pressure).");
    attach_fluid(*fluid);
  }



  template <int dim>
  void
  VoidFraction<dim>::advance(const Stage stage)
  {
    if (stage == Stage::void_fraction)
      {
        // the grains are those of the start of the step
        compute(context.time.time - context.time.dt);
        spread_exchange();
      }
    else if (stage == Stage::grain_forces)
      compute_forces();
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
            ++g;
          }
      }
    AssertDimension(g + 1, d.grain_offset.size());
    d.assemble_exchange();
  }



  template <int dim>
  void
  VoidFraction<dim>::prepare_for_mesh_change()
  {
    auto &d    = *data;
    d.transfer = std::make_unique<
      parallel::distributed::SolutionTransfer<dim, LinearAlgebra::distributed::Vector<double>>>(
      d.dof_handler);
    d.fluid_fraction.update_ghost_values();
    d.transfer->prepare_for_coarsening_and_refinement(d.fluid_fraction);
  }



  template <int dim>
  void
  VoidFraction<dim>::finish_mesh_change()
  {
    // alpha_f of the grains before, on the new mesh, becomes the old one when compute()
    // gives that of the grains now. The forces and the exchange wait for the next step
    // (the fluid's solution is transferred after this physics); the grains keep their
    // fluid force until then.
    auto &d = *data;
    setup_dofs();
    d.fluid_fraction.zero_out_ghost_values();
    d.transfer->interpolate(d.fluid_fraction);
    d.transfer.reset();
    d.constraints.distribute(d.fluid_fraction);
    d.fluid_fraction.update_ghost_values();
    compute(context.time.time);
  }



  template <int dim>
  void
  VoidFraction<dim>::prepare_for_serialization()
  {
    auto &d    = *data;
    d.transfer = std::make_unique<
      parallel::distributed::SolutionTransfer<dim, LinearAlgebra::distributed::Vector<double>>>(
      d.dof_handler);
    d.fluid_fraction.update_ghost_values();
    d.transfer->prepare_for_serialization(d.fluid_fraction);
  }



  template <int dim>
  std::string
  VoidFraction<dim>::save_state() const
  {
    std::ostringstream out;
    out << std::setprecision(17) << data->d_max << ' ' << data->filter_length << ' '
        << data->time_of_new;
    return out.str();
  }



  template <int dim>
  void
  VoidFraction<dim>::load_state(const std::string &state)
  {
    std::istringstream in(state);
    in >> data->restored_d_max >> data->restored_filter_length >> data->time_of_new;
    AssertThrow(!in.fail(),
                ExcMessage("The checkpoint has no state of `subsection Coupling` (it was written "
                           "by an older vofdem): start the run again."));
  }



  template <int dim>
  void
  VoidFraction<dim>::deserialize()
  {
    // alpha_f of the grains before the checkpoint's step (the rate of the next fluid step
    // needs it); the grains' fluid forces come with their checkpointed properties, the
    // exchange is spread again in the next step before the fluid solves.
    auto &d = *data;
    setup_dofs();
    d.transfer = std::make_unique<
      parallel::distributed::SolutionTransfer<dim, LinearAlgebra::distributed::Vector<double>>>(
      d.dof_handler);
    d.fluid_fraction.zero_out_ghost_values();
    d.transfer->deserialize(d.fluid_fraction);
    d.transfer.reset();
    d.constraints.distribute(d.fluid_fraction);
    d.fluid_fraction.update_ghost_values();
    prepare();
    compute(context.time.time);
  }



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
        std::vector<Point<dim>> unit(points.size());
        for (unsigned int q = 0; q < points.size(); ++q)
          unit[q] = context.mapping.transform_real_to_unit_cell(cell, points[q]);
        const Quadrature<dim> quadrature(unit);
        FEValues<dim>         fe_values(context.mapping,
                                d.fe,
                                quadrature,
                                update_values | update_gradients);
        fe_values.reinit(cell);
        std::vector<double>         alpha(points.size()), alpha_old(points.size());
        std::vector<Tensor<1, dim>> grad(points.size());
        fe_values.get_function_values(d.fluid_fraction, alpha);
        fe_values.get_function_gradients(d.fluid_fraction, grad);
        const bool rate = d.time_of_old >= 0 && d.time_of_new > d.time_of_old;
        if (rate)
          fe_values.get_function_values(d.fluid_fraction_old, alpha_old);
        std::vector<double>                  k(points.size());
        std::array<std::vector<double>, dim> ku;
        if (d.two_way)
          {
            fe_values.get_function_values(d.exchange, k);
            for (unsigned int c = 0; c < dim; ++c)
              {
                ku[c].resize(points.size());
                fe_values.get_function_values(d.exchange_velocity[c], ku[c]);
              }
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
          }
      }

    private:
      const SimulationContext<dim> context;
      const DataType              &data;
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
  VoidFraction<dim>::compute_forces()
  {
    auto &d = *data;
    if (d.fluid == nullptr)
      return;
    SectionTimer::Scope              scope(context.timer, "coupling: forces");
    const auto                      &fluid_dofs = d.fluid->get_dof_handler();
    const auto                      &solution   = d.fluid->get_solution();
    const auto                      &fe         = fluid_dofs.get_fe();
    const FEValuesExtractors::Vector velocities(0);
    const FEValuesExtractors::Scalar pressure(dim);
    auto                            &handler  = particles->handler();
    const unsigned int               diameter = particles->diameter_slot();
    const unsigned int               velocity = particles->velocity_slot();
    const unsigned int               n_dofs   = d.fe.n_dofs_per_cell();
    const QGauss<dim>                cell_quadrature(fe.degree + 1);

    // The fluid velocity projected onto the Q1 field with the lumped mass,
    // u~_i = int phi_i u / m_i, and div tau in the weak form, -int tau . grad phi_i
    // + int_boundary phi_i tau n, over m_i.
    FEValues<dim> fc(context.mapping,
                     fe,
                     cell_quadrature,
                     update_values | update_gradients | update_JxW_values |
                       update_quadrature_points);
    FEValues<dim> fq(context.mapping, d.fe, cell_quadrature, update_values | update_gradients);
    std::vector<Tensor<1, dim>>          u_cell(cell_quadrature.size());
    std::vector<Tensor<2, dim>>          grad_u(cell_quadrature.size());
    const QGauss<dim - 1>                face_quadrature(fe.degree + 1);
    std::vector<Tensor<2, dim>>          grad_u_face(face_quadrature.size());
    FEFaceValues<dim>                    ff(context.mapping,
                         fe,
                         face_quadrature,
                         update_gradients | update_normal_vectors | update_JxW_values);
    FEFaceValues<dim>                    ffq(context.mapping, d.fe, face_quadrature, update_values);
    std::vector<types::global_dof_index> cell_dofs(n_dofs);
    if (d.filtered || d.needs.stress_divergence)
      {
        std::array<Vector<double>, dim> local, local_tau;
        for (unsigned int c = 0; c < dim; ++c)
          {
            local[c].reinit(n_dofs);
            local_tau[c].reinit(n_dofs);
            d.projected[c]         = 0;
            d.stress_divergence[c] = 0;
          }
        for (const auto &cell : fluid_dofs.active_cell_iterators())
          {
            if (!cell->is_locally_owned())
              continue;
            const typename DoFHandler<dim>::active_cell_iterator vf_cell(&context.triangulation,
                                                                         cell->level(),
                                                                         cell->index(),
                                                                         &d.dof_handler);
            fc.reinit(cell);
            fq.reinit(vf_cell);
            fc[velocities].get_function_values(solution, u_cell);
            fc[velocities].get_function_gradients(solution, grad_u);
            for (unsigned int c = 0; c < dim; ++c)
              local[c] = local_tau[c] = 0;
            // u~: int phi_i u; div tau: -int tau . grad phi_i (+ the boundary traction below)
            for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
              {
                const Tensor<2, dim> tau = d.mu * (grad_u[q] + transpose(grad_u[q]));
                for (unsigned int i = 0; i < n_dofs; ++i)
                  {
                    const double         phi = fq.shape_value(i, q) * fc.JxW(q);
                    const Tensor<1, dim> tg  = tau * fq.shape_grad(i, q) * fc.JxW(q);
                    for (unsigned int c = 0; c < dim; ++c)
                      {
                        local[c][i] += phi * u_cell[q][c];
                        local_tau[c][i] -= tg[c];
                      }
                  }
              }
            if (d.needs.stress_divergence && cell->at_boundary())
              for (const auto f : cell->face_indices())
                if (cell->face(f)->at_boundary())
                  {
                    ff.reinit(cell, f);
                    ffq.reinit(vf_cell, f);
                    ff[velocities].get_function_gradients(solution, grad_u_face);
                    for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                      {
                        const Tensor<1, dim> traction =
                          d.mu * (grad_u_face[q] + transpose(grad_u_face[q])) *
                          ff.normal_vector(q) * ff.JxW(q);
                        for (unsigned int i = 0; i < n_dofs; ++i)
                          for (unsigned int c = 0; c < dim; ++c)
                            local_tau[c][i] += ffq.shape_value(i, q) * traction[c];
                      }
                  }
            vf_cell->get_dof_indices(cell_dofs);
            for (unsigned int c = 0; c < dim; ++c)
              {
                d.constraints.distribute_local_to_global(local[c], cell_dofs, d.projected[c]);
                d.constraints.distribute_local_to_global(local_tau[c],
                                                         cell_dofs,
                                                         d.stress_divergence[c]);
              }
          }
        for (unsigned int c = 0; c < dim; ++c)
          {
            d.finish_projection(d.projected[c]);
            d.finish_projection(d.stress_divergence[c]);
          }
      }

    // Drag, -V_p grad p and the kernel-spread exchange K_pf, K_pf u_p.
    std::vector<Point<dim>>     unit;
    std::vector<Tensor<1, dim>> u, grad_p;
    std::vector<double>         alpha;
    d.exchange_sum = Tensor<1, dim>();
    d.force_sums.assign(d.forces.size(), Tensor<1, dim>());
    d.fluid_constants.time = context.time.time;
    unsigned int g         = 0; // grain, in the order of compute()
    for (const auto &cell : fluid_dofs.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        const auto n = handler.n_particles_in_cell(cell);
        if (n == 0)
          continue; // no coupling work where there are no grains
        const auto grains = handler.particles_in_cell(cell);
        unit.clear();
        for (const auto &particle : grains)
          unit.push_back(particle.get_reference_location());
        const Quadrature<dim> at_grains(unit);
        FEValues<dim>         fv(context.mapping, fe, at_grains, update_values | update_gradients);
        fv.reinit(cell);
        u.resize(n);
        grad_p.resize(n);
        alpha.resize(n);
        if (!d.filtered)
          fv[velocities].get_function_values(solution, u);
        fv[pressure].get_function_gradients(solution, grad_p);
        const typename DoFHandler<dim>::active_cell_iterator vf_cell(&context.triangulation,
                                                                     cell->level(),
                                                                     cell->index(),
                                                                     &d.dof_handler);
        FEValues<dim> fa(context.mapping, d.fe, at_grains, update_values);
        fa.reinit(vf_cell);
        fa.get_function_values(d.fluid_fraction, alpha);
        // The fluid at the cell's grains, as arrays for the force models.
        auto &b = d.batch;
        b.resize(n);
        unsigned int k = 0;
        for (auto &particle : grains)
          {
            AssertIndexRange(g + k + 1, d.grain_offset.size());
            auto         props = particle.get_properties();
            const double dp    = props[diameter];
            b.diameter[k]      = dp;
            b.volume[k]        = dim == 3 ? M_PI * dp * dp * dp / 6 : M_PI * dp * dp / 4;
            for (unsigned int c = 0; c < dim; ++c)
              b.velocity[k][c] = props[velocity + c];
            b.properties[k] = props.data();
            // u_f = sum over the kernel's cells and dofs of b_i u~_i, and div tau likewise
            Tensor<1, dim> uf, div_tau;
            if (d.filtered || d.needs.stress_divergence)
              for (unsigned int e = d.grain_offset[g + k]; e < d.grain_offset[g + k + 1]; ++e)
                {
                  const unsigned int             c = d.grain_cell[e];
                  const double                  *w = &d.grain_weight[e * n_dofs];
                  const types::global_dof_index *i = &d.dofs[c * n_dofs];
                  for (unsigned int j = 0; j < n_dofs; ++j)
                    for (unsigned int m = 0; m < dim; ++m)
                      {
                        uf[m] += w[j] * d.projected[m](i[j]);
                        div_tau[m] += w[j] * d.stress_divergence[m](i[j]);
                      }
                }
            b.fluid_velocity[k]    = d.filtered ? uf : u[k];
            b.stress_divergence[k] = div_tau;
            b.pressure_gradient[k] = grad_p[k];
            b.void_fraction[k]     = std::max(alpha[k], d.alpha_min);
            b.total[k]             = Tensor<1, dim>();
            ++k;
          }

        // Each model's force, summed in the models' fixed order: the drag first (its gamma
        // is known to the others), then `Lift model`, then the list `Forces`.
        const GrainBatch<dim> batch = b.view();
        for (unsigned int m = 0; m < d.forces.size(); ++m)
          {
            d.forces[m]->compute(d.fluid_constants, batch);
            for (unsigned int j = 0; j < n; ++j)
              {
                b.total[j] += b.force[j];
                d.force_sums[m] += b.force[j];
              }
          }

        for (unsigned int j = 0; j < n; ++j, ++g)
          {
            double *const         props = b.properties[j];
            const Tensor<1, dim> &up    = b.velocity[j];
            const Tensor<1, dim> &f     = b.total[j];
            const double          gamma = b.drag_coefficient[j];
            const Tensor<1, dim>  slip  = b.fluid_velocity[j] - up;
            // `updated`: the DEM adds gamma (u_f - u_p) itself in every sub-step. The DEM's
            // total force, with which its next sub-step starts (the first half kick of
            // velocity Verlet), takes the new fluid force in place of the old one.
            for (unsigned int c = 0; c < dim; ++c)
              {
                const double old_total =
                  props[d.fluid_force + c] +
                  props[d.drag_coefficient_slot] * (props[d.drag_velocity_slot + c] - up[c]);
                props[d.fluid_force + c]        = d.updated ? f[c] - gamma * slip[c] : f[c];
                props[d.drag_velocity_slot + c] = b.fluid_velocity[j][c];
                if (d.dem_force != numbers::invalid_unsigned_int)
                  props[d.dem_force + c] += f[c] - old_total;
              }
            props[d.drag_coefficient_slot]     = d.updated ? gamma : 0.;
            props[d.exchange_coefficient_slot] = gamma;
            // The exchange at this solution, for the momentum balance.
            d.accumulate_exchange(g, gamma, up);
          }
      }
    AssertDimension(g + 1, d.grain_offset.size());

    d.assemble_exchange();

    // What the fluid feels at the same solution, int K (u_f - <u_p>) dV, from the Q1 fields
    // K and K u_p that CouplingCoefficients::fill() hands to the fluid's assembly, here at
    // the same quadrature points (without fill()'s point inversion: this runs every step).
    if (d.two_way)
      {
        std::vector<double>                  k_dofs(n_dofs), k_q(cell_quadrature.size());
        std::array<std::vector<double>, dim> ku_q;
        for (auto &v : ku_q)
          v.resize(cell_quadrature.size());
        for (const auto &cell : fluid_dofs.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              const typename DoFHandler<dim>::active_cell_iterator vf_cell(&context.triangulation,
                                                                           cell->level(),
                                                                           cell->index(),
                                                                           &d.dof_handler);
              vf_cell->get_dof_values(d.exchange, k_dofs.begin(), k_dofs.end());
              if (*std::max_element(k_dofs.begin(), k_dofs.end()) <= 0)
                continue;
              fc.reinit(cell);
              fq.reinit(vf_cell);
              fc[velocities].get_function_values(solution, u_cell);
              fq.get_function_values(d.exchange, k_q);
              for (unsigned int m = 0; m < dim; ++m)
                fq.get_function_values(d.exchange_velocity[m], ku_q[m]);
              for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
                for (unsigned int m = 0; m < dim; ++m)
                  d.exchange_sum[m] += (k_q[q] * u_cell[q][m] - ku_q[m][q]) * fc.JxW(q);
            }
      }
  }



  template <int dim>
  void
  VoidFraction<dim>::compute(const double grain_time)
  {
    SectionTimer::Scope scope(context.timer, "coupling: void fraction");
    auto               &d        = *data;
    const auto         &handler  = particles->handler();
    const unsigned int  diameter = particles->diameter_slot();
    const double        L2       = d.filter_length * d.filter_length;
    const unsigned int  n_q = Data::n_q, n_dofs = d.fe.n_dofs_per_cell();
    const unsigned int  stride = (dim + 1) * n_dofs;
    const double        L      = d.filter_length;
    d.solid                    = 0;
    Vector<double>                       local(n_dofs);
    std::vector<types::global_dof_index> cell_dofs(n_dofs);
    d.accumulated.resize(context.triangulation.n_active_cells() * stride, 0.);
    auto &is_touched = d.touched_flag;
    is_touched.assign(context.triangulation.n_active_cells(), 0);
    d.touched.clear();
    d.grain_offset.assign(1, 0);
    d.grain_cell.clear();
    d.grain_weight.clear();
    for (const auto &tria_cell : context.triangulation.active_cell_iterators())
      {
        if (!tria_cell->is_locally_owned() || handler.n_particles_in_cell(tria_cell) == 0)
          continue;
        const auto &near = d.around[tria_cell->active_cell_index()];
        d.kernel.resize(near.size() * n_q);
        for (const auto &particle : handler.particles_in_cell(tria_cell))
          {
            const Point<dim> x  = particle.get_location();
            const double     dp = particle.get_properties()[diameter];
            const double     volume =
              dim == 3 ? M_PI * dp * dp * dp / 6 : M_PI * dp * dp / 4; // per unit depth in 2D
            // The kernel at the points of the cells it reaches (inside the domain and in
            // front of the DEM's planes), and its integral.
            double total = 0;
            for (unsigned int k = 0; k < near.size(); ++k)
              {
                const unsigned int c    = near[k];
                double            *w    = &d.kernel[k * n_q];
                const auto        &box  = d.boxes[c];
                double             gap2 = 0;
                for (unsigned int e = 0; e < dim; ++e)
                  {
                    const double gap =
                      std::max({box.lower_bound(e) - x[e], x[e] - box.upper_bound(e), 0.});
                    gap2 += gap * gap;
                  }
                const bool far = gap2 >= L2;
                if (!far && d.tensor_cell[c])
                  {
                    // r^2 from the 1D offsets of the tensor-product points
                    double dx2[dim][4];
                    for (unsigned int e = 0; e < dim; ++e)
                      for (unsigned int a = 0; a < 4; ++a)
                        {
                          const double dx = d.corner[c][e] + d.edge[c][e] * d.xi[a] - x[e];
                          dx2[e][a]       = dx * dx;
                        }
                    for (unsigned int q = 0; q < n_q; ++q)
                      {
                        double r2 = dx2[0][q % 4] + dx2[1][(q / 4) % 4];
                        if constexpr (dim == 3)
                          r2 += dx2[2][q / 16];
                        const double kq = r2 < L2 ? (1 - r2 / L2) * (1 - r2 / L2) : 0.;
                        w[q]            = kq;
                        total += kq * d.JxW[c * n_q + q];
                      }
                    continue;
                  }
                for (unsigned int q = 0; q < n_q; ++q)
                  {
                    double kq = 0;
                    if (!far)
                      {
                        const double r2 = (d.points[c * n_q + q] - x).norm_square();
                        if (r2 < L2)
                          kq = (1 - r2 / L2) * (1 - r2 / L2) * d.in_front[c * n_q + q];
                      }
                    w[q] = kq;
                    total += kq * d.JxW[c * n_q + q];
                  }
              }
            AssertThrow(total > 0,
                        ExcMessage("`Filter length` (" + std::to_string(L) + " m) of `" + where +
                                   "` is too short for the quadrature of the cells: raise it."));
            // The weights b_i of each cell reached, and the grain's volume V_p b_i.
            for (unsigned int k = 0; k < near.size(); ++k)
              {
                const unsigned int c       = near[k];
                const double      *w       = &d.kernel[k * n_q];
                bool               reached = false;
                for (unsigned int q = 0; q < n_q && !reached; ++q)
                  reached = w[q] > 0;
                if (!reached)
                  continue;
                if (!is_touched[c])
                  {
                    is_touched[c] = 1;
                    d.touched.push_back(c);
                  }
                d.grain_cell.push_back(c);
                d.grain_weight.resize(d.grain_weight.size() + n_dofs, 0.);
                double *b = &d.grain_weight[d.grain_weight.size() - n_dofs];
                if (d.tensor_cell[c])
                  tensor_weights<dim>(w, d.factor, d.edge[c], total, b);
                else
                  for (unsigned int q = 0; q < n_q; ++q)
                    if (w[q] > 0)
                      {
                        const double  fac = w[q] * d.JxW[c * n_q + q] / total;
                        const double *phi = &d.shape[(c * n_q + q) * n_dofs];
                        for (unsigned int i = 0; i < n_dofs; ++i)
                          b[i] += fac * phi[i];
                      }
                double *acc = &d.accumulated[c * stride];
                for (unsigned int i = 0; i < n_dofs; ++i)
                  acc[i] += volume * b[i];
              }
            d.grain_offset.push_back(d.grain_cell.size());
          }
      }
    // Assemble once per cell the grains reached (the list is kept for the exchange).
    for (const unsigned int c : d.touched)
      {
        for (unsigned int i = 0; i < n_dofs; ++i)
          {
            local[i]                      = d.accumulated[c * stride + i];
            d.accumulated[c * stride + i] = 0;
          }
        std::copy(d.dofs.begin() + c * n_dofs,
                  d.dofs.begin() + (c + 1) * n_dofs,
                  cell_dofs.begin());
        d.constraints.distribute_local_to_global(local, cell_dofs, d.solid);
      }
    d.finish_projection(d.solid); // alpha_s at the nodes
    // A new state of the grains: the present alpha_f becomes the old one (the same state
    // computed again, after a mesh change or on resume, replaces it).
    if (grain_time != d.time_of_new)
      {
        d.fluid_fraction_old = d.fluid_fraction;
        d.time_of_old        = d.time_of_new;
        d.time_of_new        = grain_time;
      }
    d.fluid_fraction = 1.;
    d.fluid_fraction -= d.solid;
    d.fluid_fraction.update_ghost_values();
  }



  template <int dim>
  void
  VoidFraction<dim>::add_statistics(Statistics &statistics)
  {
    auto             &d = *data;
    const QGauss<dim> quadrature(2);
    FEValues<dim> fe_values(context.mapping, d.fe, quadrature, update_values | update_JxW_values);
    std::vector<double>   values(quadrature.size());
    std::vector<ExactSum> sums(3); // solid volume, grain volume, volume clipped
    double                minimum = 1;
    for (const auto &cell : d.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_values(d.fluid_fraction, values);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              sums[0] += (1 - values[q]) * fe_values.JxW(q);
              sums[2] += std::max(d.alpha_min - values[q], 0.) * fe_values.JxW(q);
              minimum = std::min(minimum, values[q]);
            }
        }
    sums.resize(4); // and the sums of the grains' heights above the bed bottom and their count
    for (const auto &particle : particles->handler())
      {
        const double dp = particle.get_properties()[particles->diameter_slot()];
        sums[1] += dim == 3 ? M_PI * dp * dp * dp / 6 : M_PI * dp * dp / 4;
        sums[3] += d.up * particle.get_location() - d.bed_floor;
      }
    ExactSum::reduce(sums, context.mpi_communicator);
    const double solid = sums[0].value(), grains = sums[1].value();
    const double n_grains = particles->handler().n_global_particles();
    // A bed of uniform density from the bottom to H has its grain centres at H/2 on average.
    const double height = n_grains > 0 ? 2 * sums[3].value() / n_grains : 0.;
    statistics.add("bed_height", height);
    statistics.add("bed_void_fraction", height > 0 ? 1 - grains / (d.cross_section * height) : 1.);
    if (d.slab.size() == 2)
      {
        // The slab: the grains whose centres lie in it, its volume and, with the fluid,
        // the integral of -dp*/dz (from the quadrature points inside it: exact when z1 and
        // z2 lie on cell faces).
        std::vector<ExactSum> slab(3);
        for (const auto &particle : particles->handler())
          {
            const double z = d.up * particle.get_location();
            if (z >= d.slab[0] && z < d.slab[1])
              {
                const double dp = particle.get_properties()[particles->diameter_slot()];
                slab[0] += dim == 3 ? M_PI * dp * dp * dp / 6 : M_PI * dp * dp / 4;
              }
          }
        if (d.fluid != nullptr)
          {
            const auto                      &fluid_dofs = d.fluid->get_dof_handler();
            const QGauss<dim>                q(fluid_dofs.get_fe().degree + 1);
            FEValues<dim>                    fv(context.mapping,
                             fluid_dofs.get_fe(),
                             q,
                             update_gradients | update_quadrature_points | update_JxW_values);
            std::vector<Tensor<1, dim>>      grad_p(q.size());
            const FEValuesExtractors::Scalar pressure(dim);
            for (const auto &cell : fluid_dofs.active_cell_iterators())
              if (cell->is_locally_owned())
                {
                  fv.reinit(cell);
                  fv[pressure].get_function_gradients(d.fluid->get_solution(), grad_p);
                  for (unsigned int k = 0; k < q.size(); ++k)
                    {
                      const double z = d.up * fv.quadrature_point(k);
                      if (z >= d.slab[0] && z <= d.slab[1])
                        {
                          slab[1] += fv.JxW(k);
                          slab[2] += -(d.up * grad_p[k]) * fv.JxW(k);
                        }
                    }
                }
          }
        ExactSum::reduce(slab, context.mpi_communicator);
        const double volume =
          d.fluid != nullptr ? slab[1].value() : d.cross_section * (d.slab[1] - d.slab[0]);
        statistics.add("slab_void_fraction", 1 - slab[0].value() / volume);
        if (d.fluid != nullptr)
          statistics.add("slab_pressure_gradient", slab[2].value() / volume);
      }
    statistics.add("grain_volume", grains);
    statistics.add("solid_volume", solid);
    statistics.add("void_fraction_conservation_error",
                   grains > 0 ? std::abs(solid - grains) / grains : std::abs(solid));
    statistics.add("void_fraction_min", Utilities::MPI::min(minimum, context.mpi_communicator));
    statistics.add("void_fraction_clipped_volume", sums[2].value());
    if (d.fluid != nullptr)
      {
        // The sums of the models by their columns (drag, exchange, pressure, viscous,
        // lift: the first four always, for scripts; lift with a lift model).
        const auto column_of = [&](const std::string &column) -> int {
          if (column == "total_drag_force")
            return 0;
          if (column == "total_pressure_force")
            return 2;
          if (column == "total_viscous_force")
            return 3;
          if (column == "total_lift_force")
            return 4;
          return -1;
        };
        std::vector<ExactSum> forces(5 * dim);
        bool                  has_lift = false;
        for (unsigned int c = 0; c < dim; ++c)
          forces[dim + c] += d.exchange_sum[c];
        for (unsigned int m = 0; m < d.forces.size(); ++m)
          {
            const int column = column_of(d.forces[m]->statistics_column());
            has_lift         = has_lift || column == 4;
            if (column >= 0)
              for (unsigned int c = 0; c < dim; ++c)
                forces[column * dim + c] += d.force_sums[m][c];
          }
        ExactSum::reduce(forces, context.mpi_communicator);
        Tensor<1, dim> drag, exchange;
        for (unsigned int c = 0; c < dim; ++c)
          {
            drag[c]     = forces[c].value();
            exchange[c] = forces[dim + c].value();
          }
        // Newton's third law: the drag on the grains and the exchange's reaction on the
        // fluid (R_pf = K (<u_p> - u), at the solution the forces used) cancel to round-off
        // with the filtered u_f, up to the difference of the two velocities otherwise.
        statistics.add("total_drag_force", drag.norm());
        Tensor<1, dim> pressure_force, viscous_force;
        for (unsigned int c = 0; c < dim; ++c)
          {
            pressure_force[c] = forces[2 * dim + c].value();
            viscous_force[c]  = forces[3 * dim + c].value();
          }
        statistics.add("total_pressure_force", pressure_force.norm());
        statistics.add("total_viscous_force", viscous_force.norm());
        if (has_lift)
          {
            Tensor<1, dim> lift_force;
            for (unsigned int c = 0; c < dim; ++c)
              lift_force[c] = forces[4 * dim + c].value();
            statistics.add("total_lift_force", lift_force.norm());
          }
        // V_p (-grad p + div tau) summed: the force of the fluid's stress without the drag
        // (zero in steady parallel flow, where the two balance).
        statistics.add("total_stress_force", (pressure_force + viscous_force).norm());
        statistics.add("momentum_balance_error",
                       drag.norm() > 0 ? (drag - exchange).norm() / drag.norm() : 0.);
      }
  }



  template <int dim>
  void
  VoidFraction<dim>::add_data_vectors(DataOut<dim, dim> &data_out) const
  {
    data_out.add_data_vector(data->dof_handler, data->fluid_fraction, "void_fraction");
  }

  template <int dim>
  void
  VoidFraction<dim>::indicator(Vector<float> &values) const
  {
    const auto         &d = *data;
    std::vector<double> alpha(d.fe.n_dofs_per_cell());
    for (const auto &cell : d.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_values(d.fluid_fraction, alpha.begin(), alpha.end());
          values[cell->active_cell_index()] = *std::max_element(alpha.begin(), alpha.end()) -
                                              *std::min_element(alpha.begin(), alpha.end());
        }
  }



  /** `Indicators = void fraction`: refines the bed surface, see VoidFraction::indicator(). */
  template <int dim>
  class VoidFractionIndicator : public RefinementIndicator<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &)
    {}

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<VoidFraction<dim>>() != nullptr,
                  "The `void fraction` indicator in `subsection Adaptivity` needs "
                  "`Enabled = true` in `subsection Coupling`.");
    }

    void
    compute(const SimulationContext<dim> &context, Vector<float> &values) const override
    {
      context.template find<VoidFraction<dim>>()->indicator(values);
    }
  };

  template class VoidFraction<2>;
  template class VoidFraction<3>;
} // namespace vofdem

VOFDEM_REGISTER_PHYSICS(vofdem::VoidFraction, "coupling", 20)

VOFDEM_REGISTER_MODEL(vofdem::RefinementIndicator,
                      vofdem::VoidFractionIndicator,
                      "void fraction",
                      "The range of the coupling's void fraction over the cell: refines the "
                      "surface of a bed and the edge of a fluidised one, coarsens inside a "
                      "packed bed and in clear fluid.")
