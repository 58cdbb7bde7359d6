// PhaseFraction<dim>, the water phase fraction of `subsection VOF` (seed eq. 3): construction,
// the cells and faces of the mesh, initial conditions, mesh changes, restarts, output.

#include <deal.II/base/function_parser.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/grid/grid_tools.h>

#include <deal.II/numerics/data_out.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/lumped_projection.h>
#include <vofdem/core/mesh.h>

#include "phase_fraction_data.h"
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace vofdem
{
  using namespace dealii;

  template <int dim>
  PhaseFraction<dim>::PhaseFraction(const SimulationContext<dim> &context)
      : context(context)
      , data(std::make_unique<Data>(context))
  {}



  template <int dim>
  PhaseFraction<dim>::~PhaseFraction() = default;



  template <int dim>
  dealii::types::global_dof_index
  PhaseFraction<dim>::n_dofs() const
  {
    return data->dof_handler.n_dofs();
  }



  template <int dim>
  void
  PhaseFraction<dim>::setup_dofs()
  {
    auto &d    = *data;
    auto &tria = context.triangulation;
    d.dof_handler.distribute_dofs(d.fe);
    d.owned = d.dof_handler.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(d.dof_handler, d.relevant);
    d.alpha_vector.reinit(d.owned, d.relevant, context.mpi_communicator);
    d.volume_vector.reinit(d.owned, d.relevant, context.mpi_communicator);
    d.scratch.reinit(d.owned, d.relevant, context.mpi_communicator);

    const unsigned int n = tria.n_active_cells();
    d.owned_cells.clear();
    d.ghost_cells.clear();
    d.local_index.assign(n, none);
    d.dof.assign(n, numbers::invalid_dof_index);
    d.cells.assign(n, typename DoFHandler<dim>::active_cell_iterator());
    d.cell_volume.assign(n, 0.);
    d.centroid.assign(n, Point<dim>());
    d.on_front.assign(n, 0);
    for (auto *v : {&d.alpha,
                    &d.fluid_volume,
                    &d.new_volume,
                    &d.low,
                    &d.alpha_max,
                    &d.alpha_min,
                    &d.p_plus,
                    &d.p_minus,
                    &d.r_plus,
                    &d.r_minus,
                    &d.water,
                    &d.phi})
      v->assign(n, 0.);
    d.gradient.assign(n, Tensor<1, dim>());
    d.exact_mean.clear(); // the cache of the exact solution belongs to the old mesh

    // Cells: volumes and centroids with the scene's mapping.
    const QGauss<dim>                    quadrature(3);
    FEValues<dim>                        fe_values(context.mapping,
                            d.fe,
                            quadrature,
                            update_JxW_values | update_quadrature_points);
    std::vector<types::global_dof_index> index(1);
    for (const auto &cell : d.dof_handler.active_cell_iterators())
      {
        if (cell->is_artificial())
          continue;
        const unsigned int k = cell->active_cell_index();
        cell->get_dof_indices(index);
        d.cells[k]       = cell;
        d.dof[k]         = index[0];
        d.local_index[k] = d.scratch.get_partitioner()->global_to_local(index[0]);
        (cell->is_locally_owned() ? d.owned_cells : d.ghost_cells).push_back(k);
        fe_values.reinit(cell);
        double     volume = 0;
        Point<dim> moment;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            volume += fe_values.JxW(q);
            moment += fe_values.JxW(q) * fe_values.quadrature_point(q);
          }
        d.cell_volume[k] = volume;
        d.centroid[k]    = moment / volume;
        for (const unsigned int f : cell->face_indices())
          if (cell->at_boundary(f) && cell->face(f)->boundary_id() == d.front_boundary)
            d.on_front[k] = 1;
      }

    // The owned cells each elevation line passes (by bounding box, half-open in the
    // horizontal directions so that a line on a face counts one column of cells).
    d.elevation_cells.assign(d.elevation_points.size(), {});
    for (const unsigned int k : d.owned_cells)
      {
        const BoundingBox<dim> box = d.cells[k]->bounding_box();
        for (unsigned int e = 0; e < d.elevation_points.size(); ++e)
          {
            bool inside = true;
            for (unsigned int c = 0; c < dim - 1; ++c)
              inside = inside && box.get_boundary_points().first[c] <= d.elevation_points[e][c] &&
                       d.elevation_points[e][c] < box.get_boundary_points().second[c];
            if (inside)
              d.elevation_cells[e].push_back(k);
          }
      }
    for (unsigned int e = 0; e < d.elevation_points.size(); ++e)
      {
        const unsigned int found =
          Utilities::MPI::sum(static_cast<unsigned int>(d.elevation_cells[e].size()),
                              context.mpi_communicator);
        std::ostringstream where;
        where << d.elevation_points[e][0];
        if (dim == 3)
          where << ", " << d.elevation_points[e][1];
        check_input(found > 0,
                    d.elevation_entry + ": the line at " + where.str() +
                      " passes no cell of the mesh; give lines inside the domain.");
      }

    // Faces, each once.
    d.faces.clear();
    const QGauss<dim - 1> face_quadrature(3);
    FEFaceValues<dim>     face_values(context.mapping,
                                  d.fe,
                                  face_quadrature,
                                  update_JxW_values | update_normal_vectors |
                                    update_quadrature_points);
    unsigned int          n_open = 0;
    for (const auto &cell : d.dof_handler.active_cell_iterators())
      {
        if (cell->is_artificial())
          continue;
        for (const unsigned int f : cell->face_indices())
          {
            typename Data::Face face;
            face.K       = cell->active_cell_index();
            face.face_no = f;
            face.K_owned = cell->is_locally_owned();
            if (cell->at_boundary(f))
              {
                if (!face.K_owned)
                  continue;
                face.boundary = cell->face(f)->boundary_id();
                face.kind     = d.boundary_kind.at(face.boundary);
                face.inflow   = d.boundary_alpha.at(face.boundary).get();
                if (face.kind == FaceKind::open)
                  ++n_open;
              }
            else
              {
                const auto neighbor = cell->neighbor(f);
                if (neighbor->has_children() || neighbor->is_artificial())
                  continue;
                const bool canonical =
                  cell->neighbor_is_coarser(f) ||
                  (neighbor->level() == cell->level() && cell->id() < neighbor->id());
                if (!canonical)
                  continue;
                face.L       = neighbor->active_cell_index();
                face.L_owned = neighbor->is_locally_owned();
                if (!face.K_owned && !face.L_owned)
                  continue;
              }
            face_values.reinit(cell, f);
            Point<dim> center;
            for (unsigned int q = 0; q < face_quadrature.size(); ++q)
              {
                face.area += face_values.JxW(q);
                face.normal += face_values.JxW(q) * face_values.normal_vector(q);
                center += face_values.JxW(q) * face_values.quadrature_point(q);
              }
            face.normal /= face.normal.norm();
            center /= face.area;
            const double distance = face.L == none ?
                                      std::abs((center - d.centroid[face.K]) * face.normal) :
                                      (d.centroid[face.L] - d.centroid[face.K]).norm();
            face.coefficient      = face.area / distance;
            d.faces.push_back(face);
          }
      }
    const unsigned int n_faces = d.faces.size();
    for (auto *v : {&d.flux, &d.corrected, &d.alpha_in, &d.antidiffusive})
      v->assign(n_faces, 0.);
    d.singular     = Utilities::MPI::sum(n_open, context.mpi_communicator) == 0;
    d.matrix_ready = false;

    double h = std::numeric_limits<double>::max();
    for (const unsigned int k : d.owned_cells)
      h = std::min(h, std::pow(d.cell_volume[k], 1. / dim));
    d.h_min = Utilities::MPI::min(h, context.mpi_communicator);
    d.capillary_force.assign(n, Tensor<1, dim>());
    d.curvature.assign(n, 0.);
    if (d.sigma > 0 || d.bubble)
      {
        d.smooth_dofs.distribute_dofs(d.fe_smooth);
        d.smooth_owned = d.smooth_dofs.locally_owned_dofs();
        DoFTools::extract_locally_relevant_dofs(d.smooth_dofs, d.smooth_relevant);
        d.smooth_constraints.clear();
        d.smooth_constraints.reinit(d.smooth_relevant);
        DoFTools::make_hanging_node_constraints(d.smooth_dofs, d.smooth_constraints);
        d.smooth_constraints.close();
        for (auto *v : {&d.lumped_mass, &d.smooth, &d.work})
          v->reinit(d.smooth_owned, d.smooth_relevant, context.mpi_communicator);
        d.normal.resize(dim);
        for (auto &v : d.normal)
          v.reinit(d.smooth_owned, d.smooth_relevant, context.mpi_communicator);
        compute_lumped_mass(d.smooth_dofs, context.mapping, d.smooth_constraints, d.lumped_mass);
      }
  }



  template <int dim>
  void
  PhaseFraction<dim>::set_initial_conditions()
  {
    auto &d = *data;
    check_input(!d.use_fluid || d.fluid != nullptr,
                "`Velocity = fluid` in `" + where +
                  "` transports the phase fraction with the fluid's velocity, but the scene "
                  "has no fluid: set `Enabled = true` in `subsection Fluid`, or `Velocity = "
                  "function`.");
    // Cell averages of the initial function on a 5 x 5 (x 5) Gauss 2-point subdivision, so
    // that a sharp initial shape is resolved inside a cell; every value must be in [0, 1].
    const QIterated<dim> quadrature(QGauss<1>(2), 5);
    FEValues<dim>        fe_values(context.mapping,
                            d.fe,
                            quadrature,
                            update_JxW_values | update_quadrature_points);
    d.initial->set_time(0);
    d.void_fraction->set_time(0);
    double     worst = 0;
    Point<dim> worst_point;
    // With the coupling, alpha_f of its field (the grains at the start), clipped as the
    // fluid clips it.
    std::unique_ptr<FEValues<dim>> coupled_values;
    std::vector<double>            coupled_alpha(quadrature.size());
    if (d.coupled != nullptr)
      coupled_values = std::make_unique<FEValues<dim>>(context.mapping,
                                                       d.coupled->fluid_fraction_dofs().get_fe(),
                                                       quadrature,
                                                       update_values);
    for (const auto &cell : d.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          if (coupled_values)
            {
              const typename DoFHandler<dim>::active_cell_iterator coupled_cell(
                &context.triangulation,
                cell->level(),
                cell->index(),
                &d.coupled->fluid_fraction_dofs());
              coupled_values->reinit(coupled_cell);
              coupled_values->get_function_values(d.coupled->fluid_fraction(), coupled_alpha);
            }
          double water = 0, fluid = 0;
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const Point<dim> &p = fe_values.quadrature_point(q);
              const double      a = d.initial->value(p);
              if (!(a >= -1e-12 && a <= 1 + 1e-12) && std::abs(a - 0.5) >= worst)
                {
                  worst       = std::isfinite(a) ? std::abs(a - 0.5) : 1e300;
                  worst_point = p;
                }
              const double af = coupled_values ?
                                  std::max(coupled_alpha[q], d.coupled->minimum_fluid_fraction()) :
                                d.constant_void_fraction ? d.void_fraction_value :
                                                           d.void_fraction->value(p);
              water += std::clamp(a, 0., 1.) * af * fe_values.JxW(q);
              fluid += af * fe_values.JxW(q);
            }
          const unsigned int k = cell->active_cell_index();
          d.alpha[k]           = std::clamp(water / fluid, 0., 1.);
          d.fluid_volume[k]    = fluid;
        }
    const double global_worst = Utilities::MPI::max(worst, context.mpi_communicator);
    if (global_worst > 0)
      {
        std::ostringstream point;
        if (worst == global_worst)
          point << " (e.g. " << d.initial->value(worst_point) << " at " << worst_point << ")";
        throw InputError("`subsection Initial phase fraction` in `" + where +
                         "` gives values outside [0, 1]" + point.str() +
                         ": alpha_1 is a volume fraction; clip the expression, e.g. "
                         "`min(1, max(0, ...))`.");
      }
    d.exchange(d.alpha);
    compute_capillary_force<dim>(d, context.mapping);
    d.initial_water    = -1;
    d.boundary_outflow = 0;
    d.subcycles        = 0;
  }



  template <int dim>
  void
  PhaseFraction<dim>::prepare_for_mesh_change()
  {
    auto &d = *data;
    // Transfer the cell averages of alpha_f alpha_1 and of alpha_f: copied on refinement,
    // averaged on coarsening (the L2 projection of FE_DGQ(0)), so the water and fluid
    // volumes of a family are kept on cells of equal volume and alpha_1 = q/w stays in [0, 1].
    d.transfer_q.reinit(d.owned, d.relevant, context.mpi_communicator);
    d.transfer_w.reinit(d.owned, d.relevant, context.mpi_communicator);
    for (const unsigned int k : d.owned_cells)
      {
        d.transfer_q.local_element(d.local_index[k]) =
          d.alpha[k] * d.fluid_volume[k] / d.cell_volume[k];
        d.transfer_w.local_element(d.local_index[k]) = d.fluid_volume[k] / d.cell_volume[k];
      }
    d.transfer_q.update_ghost_values();
    d.transfer_w.update_ghost_values();
    d.transfer =
      std::make_unique<parallel::distributed::SolutionTransfer<dim, typename Data::Vector>>(
        d.dof_handler);
    d.transfer->prepare_for_coarsening_and_refinement(
      std::vector<const typename Data::Vector *>{&d.transfer_q, &d.transfer_w});
  }



  template <int dim>
  void
  PhaseFraction<dim>::finish_mesh_change()
  {
    auto &d = *data;
    setup_dofs();
    typename Data::Vector                q(d.owned, d.relevant, context.mpi_communicator);
    typename Data::Vector                w(d.owned, d.relevant, context.mpi_communicator);
    std::vector<typename Data::Vector *> targets{&q, &w};
    d.transfer->interpolate(targets);
    d.transfer.reset();
    d.transfer_q.reinit(0);
    d.transfer_w.reinit(0);
    for (const unsigned int k : d.owned_cells)
      {
        const double qk   = q.local_element(d.local_index[k]);
        const double wk   = w.local_element(d.local_index[k]);
        d.fluid_volume[k] = wk * d.cell_volume[k];
        d.alpha[k]        = wk > 0 ? std::clamp(qk / wk, 0., 1.) : 0.;
      }
    d.exchange(d.alpha);
    compute_capillary_force<dim>(d, context.mapping);
  }



  template <int dim>
  void
  PhaseFraction<dim>::prepare_for_serialization()
  {
    auto &d = *data;
    for (const unsigned int k : d.owned_cells)
      {
        d.alpha_vector.local_element(d.local_index[k])  = d.alpha[k];
        d.volume_vector.local_element(d.local_index[k]) = d.fluid_volume[k];
      }
    d.alpha_vector.update_ghost_values();
    d.volume_vector.update_ghost_values();
    d.transfer =
      std::make_unique<parallel::distributed::SolutionTransfer<dim, typename Data::Vector>>(
        d.dof_handler);
    d.transfer->prepare_for_serialization(
      std::vector<const typename Data::Vector *>{&d.alpha_vector, &d.volume_vector});
  }



  template <int dim>
  void
  PhaseFraction<dim>::deserialize()
  {
    auto &d = *data;
    setup_dofs();
    d.transfer =
      std::make_unique<parallel::distributed::SolutionTransfer<dim, typename Data::Vector>>(
        d.dof_handler);
    std::vector<typename Data::Vector *> targets{&d.alpha_vector, &d.volume_vector};
    d.transfer->deserialize(targets);
    d.transfer.reset();
    for (const unsigned int k : d.owned_cells)
      {
        d.alpha[k]        = d.alpha_vector.local_element(d.local_index[k]);
        d.fluid_volume[k] = d.volume_vector.local_element(d.local_index[k]);
      }
    d.exchange(d.alpha);
    compute_capillary_force<dim>(d, context.mapping);
  }



  template <int dim>
  std::string
  PhaseFraction<dim>::save_state() const
  {
    std::ostringstream out;
    out.precision(17);
    out << data->initial_water << ' ' << data->boundary_outflow << ' ' << data->subcycles << ' '
        << data->correction_iterations << ' ' << data->continuity_error;
    return out.str();
  }



  template <int dim>
  void
  PhaseFraction<dim>::load_state(const std::string &state)
  {
    std::istringstream in(state);
    in >> data->initial_water >> data->boundary_outflow >> data->subcycles >>
      data->correction_iterations >> data->continuity_error;
  }



  template <int dim>
  void
  PhaseFraction<dim>::add_data_vectors(DataOut<dim, dim> &data_out) const
  {
    auto &d = *data;
    for (const unsigned int k : d.owned_cells)
      d.alpha_vector.local_element(d.local_index[k]) = d.alpha[k];
    d.alpha_vector.update_ghost_values();
    data_out.add_data_vector(d.dof_handler, d.alpha_vector, "phase_fraction");
  }



  template <int dim>
  void
  PhaseFraction<dim>::interface_band(const unsigned int     band,
                                     dealii::Vector<float> &indicator) const
  {
    auto               &d = *data;
    std::vector<double> mark(d.cell_volume.size(), 0.), grown;
    for (const unsigned int k : d.owned_cells)
      mark[k] = d.alpha[k] > 1e-3 && d.alpha[k] < 1 - 1e-3;
    for (const auto &face : d.faces)
      if (face.L != none && std::abs(d.alpha[face.K] - d.alpha[face.L]) > 0.5)
        {
          if (face.K_owned)
            mark[face.K] = 1;
          if (face.L_owned)
            mark[face.L] = 1;
        }
    d.exchange(mark);
    for (unsigned int layer = 0; layer < band; ++layer)
      {
        grown = mark;
        for (const auto &face : d.faces)
          if (face.L != none)
            {
              if (face.K_owned && mark[face.L] > 0)
                grown[face.K] = 1;
              if (face.L_owned && mark[face.K] > 0)
                grown[face.L] = 1;
            }
        mark.swap(grown);
        d.exchange(mark);
      }
    for (const unsigned int k : d.owned_cells)
      indicator[k] = mark[k];
  }



  template class PhaseFraction<2>;
  template class PhaseFraction<3>;
} // namespace vofdem
