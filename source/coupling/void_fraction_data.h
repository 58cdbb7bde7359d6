// VoidFraction<dim>::Data, the state of the coupling shared by the void_fraction*.cc files
// of source/coupling/ (a private header): the Q1 field, the grains' kernels, the exchange.
#pragma once

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <deal.II/distributed/solution_transfer.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_q.h>

#include <deal.II/grid/grid_tools_cache.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/vector.h>

#include <vofdem/core/lumped_projection.h>
#include <vofdem/coupling/grain_force.h>
#include <vofdem/coupling/void_fraction.h>
#include <vofdem/coupling/zanke_turbulence.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace vofdem
{
  namespace Coupling
  {
    namespace internal
    {
      const std::string where = "subsection Coupling";
    }
  } // namespace Coupling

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
      dealii::Vector<double>                       local(n_dofs);
      std::vector<dealii::types::global_dof_index> cell_dofs(n_dofs);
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
      if (reaction)
        {
          for (unsigned int m = 0; m < dim; ++m)
            exchange_force[m] = 0;
          for (const unsigned int c : touched)
            {
              std::copy(dofs.begin() + c * n_dofs,
                        dofs.begin() + (c + 1) * n_dofs,
                        cell_dofs.begin());
              for (unsigned int m = 0; m < dim; ++m)
                {
                  for (unsigned int j = 0; j < n_dofs; ++j)
                    {
                      local[j] = accumulated_force[(c * dim + m) * n_dofs + j];
                      accumulated_force[(c * dim + m) * n_dofs + j] = 0;
                    }
                  constraints.distribute_local_to_global(local, cell_dofs, exchange_force[m]);
                }
            }
          for (unsigned int m = 0; m < dim; ++m)
            finish_projection(exchange_force[m]);
        }
    }

    /** Add the force F of a grain on the fluid's exchange (the reaction -F of the lift
        models, spread with the weights of its volume), if `reaction`. */
    void
    accumulate_reaction(const unsigned int g, const dealii::Tensor<1, dim> &f)
    {
      const unsigned int n_dofs = fe.n_dofs_per_cell();
      if (accumulated_force.size() != accumulated.size() / (dim + 1) * dim)
        accumulated_force.assign(accumulated.size() / (dim + 1) * dim, 0.);
      for (unsigned int e = grain_offset[g]; e < grain_offset[g + 1]; ++e)
        {
          const double *b   = &grain_weight[e * n_dofs];
          double       *acc = &accumulated_force[grain_cell[e] * dim * n_dofs];
          for (unsigned int m = 0; m < dim; ++m)
            for (unsigned int j = 0; j < n_dofs; ++j)
              acc[m * n_dofs + j] += f[m] * b[j];
        }
    }

    /** Add a grain's gamma and gamma u_p to `accumulated` with the weights that spread its
        volume (grain g of compute()). */
    void
    accumulate_exchange(const unsigned int g, const double gamma, const dealii::Tensor<1, dim> &up)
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

    /** The end of a lumped projection onto the Q1 field (lumped_projection.h). */
    void
    finish_projection(dealii::LinearAlgebra::distributed::Vector<double> &v) const
    {
      finish_lumped_projection(v, lumped_mass, constraints);
    }

    dealii::FE_Q<dim>                                  fe;
    dealii::DoFHandler<dim>                            dof_handler;
    dealii::GridTools::Cache<dim>                      cache;
    dealii::AffineConstraints<double>                  constraints;
    dealii::LinearAlgebra::distributed::Vector<double> lumped_mass, solid, fluid_fraction;

    double filter_length = 0, alpha_min = 0.35, cell_factor = 3;
    /** Cell size factor times the largest grain: no grain may be in a narrower cell. */
    double smallest_cell = 0;
    double d_max         = 0;
    /** The finest level adaptivity may reach (for the unresolved check), or -1 without it. */
    int finest_level = -1;

    // forces and exchange
    FluidSolver<dim> *fluid = nullptr;
    /** The VOF's alpha_1 and phases, if the scene has a free surface (three phases). */
    const MixtureSource<dim>           *mixture = nullptr;
    typename MixtureSource<dim>::Phases phases;
    /** The force models, in the order their forces are summed: the drag, the lift (if
        any), then those of `Forces` in the registry's order. */
    std::vector<std::unique_ptr<GrainForce<dim>>> forces;
    /** Their sums over this rank's grains in the last force computation. */
    std::vector<dealii::Tensor<1, dim>> force_sums;
    /** Per model: 1 if the fluid feels minus its force (GrainForce::reacts_on_fluid()). */
    std::vector<char> reacts;
    /** Any model reacts and `Two-way`: the fluid gets the explicit exchange force. */
    bool reaction = false;
    /** The slot of the reacting forces' sum on a grain of its last force computation
        (spread again where the grain is at the next fluid step), if `reaction`. */
    unsigned int reaction_slot = 0;
    /** Zanke's bed turbulence (seed eqs. 8-10) and whether the forces need it. */
    ZankeTurbulence<dim> turbulence;
    /** The slot of the bed-surface flag (1: the grain feels the bed's turbulence and lift),
        if a model uses the bed. */
    unsigned int bed_surface_slot = dealii::numbers::invalid_unsigned_int;
    /** `Bed surface grains = void fraction band`: the surface is where alpha_f at the grain
        lies in bed_alpha_range; else every grain. `Drag void fraction` (0: off). */
    bool                  bed_band        = false;
    std::array<double, 2> bed_alpha_range = {{0, 1}};
    double                bed_drag_alpha  = 0;
    GrainForceNeeds       needs;
    FluidAtGrains<dim>    fluid_constants;
    /** The arrays of one cell's grains (scratch, kept to avoid allocations). */
    struct Batch
    {
      std::vector<double> diameter, volume, void_fraction, drag_coefficient, random_normal,
        rms_ratio, intensity, bed_surface, density, viscosity;
      /** Fill density and viscosity (the VOF's mixture at the grains)? */
      bool                                mixture = false;
      std::vector<dealii::Tensor<1, dim>> velocity, fluid_velocity, pressure_gradient,
        stress_divergence, fluid_fraction_gradient, force, total, reaction;
      std::vector<dealii::Tensor<2, dim>> velocity_gradient;
      std::vector<double *>               properties;
      std::vector<std::uint64_t>          id;

      void
      resize(const unsigned int n)
      {
        for (auto *v : {&diameter,
                        &volume,
                        &void_fraction,
                        &drag_coefficient,
                        &random_normal,
                        &rms_ratio,
                        &intensity,
                        &bed_surface})
          v->resize(n);
        if (mixture)
          {
            density.resize(n);
            viscosity.resize(n);
          }
        for (auto *v : {&velocity,
                        &fluid_velocity,
                        &pressure_gradient,
                        &stress_divergence,
                        &fluid_fraction_gradient,
                        &force,
                        &total,
                        &reaction})
          v->resize(n);
        velocity_gradient.resize(n);
        properties.resize(n);
        id.resize(n);
      }

      GrainBatch<dim>
      view()
      {
        GrainBatch<dim> b;
        b.n                       = diameter.size();
        b.diameter                = diameter.data();
        b.volume                  = volume.data();
        b.void_fraction           = void_fraction.data();
        b.density                 = mixture ? density.data() : nullptr;
        b.viscosity               = mixture ? viscosity.data() : nullptr;
        b.velocity                = velocity.data();
        b.fluid_velocity          = fluid_velocity.data();
        b.pressure_gradient       = pressure_gradient.data();
        b.stress_divergence       = stress_divergence.data();
        b.fluid_fraction_gradient = fluid_fraction_gradient.data();
        b.velocity_gradient       = velocity_gradient.data();
        b.random_normal           = random_normal.data();
        b.rms_ratio               = rms_ratio.data();
        b.bed_surface             = bed_surface.data();
        b.properties              = properties.data();
        b.drag_coefficient        = drag_coefficient.data();
        b.force                   = force.data();
        return b;
      }
    } batch;
    bool   two_way    = true;
    bool   filtered   = true;
    double bed_bottom = 0, cross_section = 0; // VoidFraction::bed_column()
    /** `Coupling interval`: DEM steps per fluid step. */
    unsigned int coupling_interval = 1;
    /** d_max and the filter length of the run's start, from a checkpoint (-1: none). */
    double restored_d_max = -1, restored_filter_length = -1;
    /** Unit vector against gravity (the DEM's), for the bed statistics. */
    dealii::Tensor<1, dim>                             up;
    double                                             rho = 1000, mu = 1e-3, rho_ref = 0;
    dealii::Tensor<1, dim>                             gravity;
    unsigned int                                       fluid_force = 0;
    dealii::LinearAlgebra::distributed::Vector<double> fluid_fraction_old;
    /** The times of the grains that gave fluid_fraction_old and fluid_fraction (-1: none). */
    double time_of_old = -1, time_of_new = -1;
    /** alpha_f across a mesh change or a checkpoint: the rate of the next fluid step needs
        the alpha_f of the grains before. */
    std::unique_ptr<dealii::parallel::distributed::
                      SolutionTransfer<dim, dealii::LinearAlgebra::distributed::Vector<double>>>
      transfer;
    /** Q1 fields on the void fraction's dofs: K_pf (kg/m^3/s) and K_pf <u_p> (one vector per
        component), spread with the grains' kernels, and the fluid velocity projected onto Q1
        (lumped), which the kernels average for the `filtered` velocity at a grain. */
    dealii::LinearAlgebra::distributed::Vector<double>                  exchange;
    std::array<dealii::LinearAlgebra::distributed::Vector<double>, dim> exchange_velocity,
      projected;
    /** Q1 fields, by component, of the explicit exchange (N/m^3): the reacting forces on the
        grains (the lift models) spread with the grains' kernels; the fluid feels minus it. */
    std::array<dealii::LinearAlgebra::distributed::Vector<double>, dim> exchange_force;
    std::vector<double> accumulated_force; // per cell, component and dof, before assembly
    /** div tau of the fluid, reconstructed on the Q1 field (weak form, lumped mass), by
        component, for the viscous force V_p div tau on the grains. */
    std::array<dealii::LinearAlgebra::distributed::Vector<double>, dim> stress_divergence;
    bool                                                                updated = false;
    /** The DEM's total force slot, if it has one. */
    unsigned int dem_force       = dealii::numbers::invalid_unsigned_int;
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
    std::vector<double>                                                in_front;
    std::vector<std::pair<dealii::Point<dim>, dealii::Tensor<1, dim>>> planes;
    /** Sums of the last force computation (this rank): the drag on the grains, and the
        exchange the fluid feels at the same fluid solution, int K (u_f - <u_p>) dV. */
    dealii::Tensor<1, dim> exchange_sum;
    /** Level and index of each active cell, by active cell index. */
    std::vector<std::pair<int, int>> cell_of_active;

    // Per mesh, for every locally owned or ghost cell (by active cell index):
    // quadrature points, weights, shape values and dofs, and a bounding box;
    // for every locally owned cell the cells sharing a vertex with it.
    static constexpr unsigned int                n_q = dim == 3 ? 64 : 16; // QGauss(4)
    std::vector<dealii::Point<dim>>              points;
    std::vector<double>                          JxW, shape;
    std::vector<dealii::types::global_dof_index> dofs;
    std::vector<dealii::BoundingBox<dim>>        boxes;
    /** Per cell: its smallest vertex distance (the unresolved check of compute()). */
    std::vector<double>                    cell_size;
    std::vector<std::vector<unsigned int>> around;
    /** Per cell: 1 if it is an axis-aligned box in front of every plane whose quadrature
        points, weights and shape values are the tensor products of QGauss<1>(4) and of the
        1D linear functions (checked), so that compute() can sum-factorise; its lower
        corner and edge lengths. The 1D points and weights on [0, 1]. */
    std::vector<char>                   tensor_cell;
    std::vector<dealii::Point<dim>>     corner;
    std::vector<dealii::Tensor<1, dim>> edge;
    std::array<double, 4>               xi{}, omega{};
    /** factor[i][a] = omega_a phi_i(xi_a), phi_0 = 1 - xi, phi_1 = xi. */
    std::array<std::array<double, 4>, 2> factor{};
    std::vector<double>                  kernel;      // scratch
    std::vector<double>                  accumulated; // per cell and dof, before assembly
    std::vector<unsigned int>            touched;
    std::vector<char>                    touched_flag;
  };
} // namespace vofdem
