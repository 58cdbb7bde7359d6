// VoidFraction<dim>: the void fraction alpha_f and the cell-averaged grain velocity <u_p>,
// spread by the grains' kernels and projected (lumped) onto Q1 (the cells, the filter length).

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/lumped_projection.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/dem/dem_solver.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/particles/grain_geometry.h>
#include <vofdem/particles/particle_system.h>

#include "void_fraction_data.h"
#include <cmath>
#include <sstream>

namespace vofdem
{
  using namespace dealii;
  using namespace Coupling::internal;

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
    // (a grain beside a periodic boundary gives its volume to both sides' nodes, which are one)
    add_periodicity_constraints(d.dof_handler, context.boundaries, d.constraints);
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
        d.exchange_force[c].reinit(d.lumped_mass);
      }
    d.cell_of_active.assign(context.triangulation.n_active_cells(), {0, 0});
    for (const auto &cell : context.triangulation.active_cell_iterators())
      d.cell_of_active[cell->active_cell_index()] = {cell->level(), cell->index()};

    compute_lumped_mass(d.dof_handler, context.mapping, d.constraints, d.lumped_mass);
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
    d.cell_size.assign(n_cells, 0.);
    d.around.assign(n_cells, {});
    d.accumulated.assign(n_cells * n_dofs * (dim + 1), 0.);
    d.accumulated_force.assign(d.reaction ? n_cells * n_dofs * dim : 0, 0.);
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
          d.cell_size[c]   = cell->minimum_vertex_distance();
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
    // The smallest cell now, and the smallest that adaptivity may make, where the grains are
    // (all cells while grains are still to be poured, or where there are none yet): a mesh
    // may be finer elsewhere, e.g. at the weir's cylinder upstream of a bed. compute()
    // checks every cell a grain enters later.
    const auto &handler = particles->handler();
    const bool  anywhere =
      particles->pouring() ||
      Utilities::MPI::sum(handler.n_locally_owned_particles(), context.mpi_communicator) == 0;
    double h = std::numeric_limits<double>::max(), h_finest = h;
    for (const auto &cell : context.triangulation.active_cell_iterators())
      if (cell->is_locally_owned() && (anywhere || handler.n_particles_in_cell(cell) > 0))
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
    // (cells of exactly the factor times the grain pass: 1e-9 of round-off in the vertices)
    const double smallest = d.cell_factor * d.d_max * (1 - 1e-9);
    d.smallest_cell       = smallest;
    check_input(h < smallest || h_finest >= smallest, limit.str());
    std::ostringstream message;
    message << "The smallest fluid cell (" << h << " m) is narrower than `Cell size factor` ("
            << d.cell_factor << ") times the largest grain (" << d.d_max << " m) in `" << where
            << "`: the unresolved coupling needs cells several grains wide. Coarsen the mesh or "
            << "raise `Minimum level` / lower `Maximum level` in `subsection Adaptivity`.";
    check_input(h >= smallest, message.str());
    std::ostringstream filter;
    filter << "`Filter length` in `" << where << "` (" << d.filter_length
           << " m) exceeds the smallest cell (" << h_finest
           << " m): the kernel must stay within the cells around a grain's cell. Lower it.";
    check_input(d.filter_length <= h_finest * (1 + 1e-9), filter.str());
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
      lo              = Utilities::MPI::min(lo, context.mpi_communicator);
      hi              = Utilities::MPI::max(hi, context.mpi_communicator);
      volume          = Utilities::MPI::sum(volume, context.mpi_communicator);
      d.bed_bottom    = lo;
      d.cross_section = volume / (hi - lo);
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
        if (d.cell_size[tria_cell->active_cell_index()] < d.smallest_cell)
          {
            std::ostringstream message;
            message << "A grain at ("
                    << handler.particles_in_cell(tria_cell).begin()->get_location()
                    << ") is in a fluid cell of " << d.cell_size[tria_cell->active_cell_index()]
                    << " m at step " << context.time.step << " (t = " << context.time.time
                    << " s), narrower than `Cell size factor` (" << d.cell_factor
                    << ") times the largest grain (" << d.d_max << " m) in `" << where
                    << "`: the unresolved coupling needs cells several grains wide where the "
                    << "grains go. Keep the finest level away from them (`Maximum level`, the "
                    << "regions of the indicators in `subsection Adaptivity`).";
            // (found by this rank alone: main() prints it from here and stops every rank)
            throw LocalInputError(message.str());
          }
        const auto &near = d.around[tria_cell->active_cell_index()];
        d.kernel.resize(near.size() * n_q);
        for (const auto &particle : handler.particles_in_cell(tria_cell))
          {
            const Point<dim> x      = particle.get_location();
            const double     dp     = particle.get_properties()[diameter];
            const double     volume = grain::coupled_volume<dim>(dp);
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
            if (!(total > 0))
              {
                // A kernel shorter than the spacing of the quadrature points of a coarse cell
                // (e.g. the mesh of t = 0, before the initial refinement brings the cells at
                // the bed down to the size `Filter length` was chosen for) reaches none of
                // them: the grain's volume goes uniformly into its own cell.
                const unsigned int own = tria_cell->active_cell_index();
                for (unsigned int k = 0; k < near.size(); ++k)
                  for (unsigned int q = 0; q < n_q; ++q)
                    {
                      d.kernel[k * n_q + q] = near[k] == own ? 1. : 0.;
                      if (near[k] == own)
                        total += d.JxW[own * n_q + q];
                    }
              }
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



  template void
  VoidFraction<2>::setup_dofs();
  template void
  VoidFraction<3>::setup_dofs();
  template void
  VoidFraction<2>::prepare();
  template void
  VoidFraction<3>::prepare();
  template void
  VoidFraction<2>::compute(const double);
  template void
  VoidFraction<3>::compute(const double);
} // namespace vofdem
