// ParticleSystem<dim>, the grains of `subsection Particles`: construction, the handler and
// its bounding boxes, prescribed motion, the work per cell, mesh changes, checkpoints, output.

#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/fe/mapping.h>

#include <deal.II/grid/filtered_iterator.h>
#include <deal.II/grid/grid_tools.h>

#include <deal.II/particles/data_out.h>

#include <vofdem/core/parameters.h>
#include <vofdem/core/physics_registry.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/core/statistics.h>
#include <vofdem/particles/particle_system.h>

#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>

#include <sstream>

namespace vofdem
{
  using namespace dealii;

  template <int dim>
  bool
  ParticleSystem<dim>::enabled(ParameterHandler &prm)
  {
    return subsection_enabled(prm, "Particles");
  }



  template <int dim>
  ParticleSystem<dim>::ParticleSystem(const SimulationContext<dim> &context)
      : context(context)
      , cache(context.triangulation, context.mapping)
  {
    velocity_index = property_layout.add(slots::velocity, dim, true);
    diameter_index = property_layout.add(slots::diameter, 1, false);
  }



  template <int dim>
  void
  ParticleSystem<dim>::initialize()
  {
    property_layout.freeze();
    if (property_layout.has(slots::material))
      material_index = property_layout.index(slots::material);
    particle_handler.initialize(context.triangulation, context.mapping, property_layout.size());
    particle_handler.signals.particle_lost.connect(
      [this](const typename Particles::ParticleIterator<dim>         &particle,
             const typename Triangulation<dim>::active_cell_iterator &cell) {
        on_particle_lost(particle, cell);
      });
    update_bounding_boxes();
  }



  template <int dim>
  void
  ParticleSystem<dim>::update_bounding_boxes()
  {
    const auto local =
      GridTools::compute_mesh_predicate_bounding_box(context.triangulation,
                                                     IteratorFilters::LocallyOwnedCell());
    global_bounding_boxes = Utilities::MPI::all_gather(context.mpi_communicator, local);

    double h = std::numeric_limits<double>::max();
    for (const auto &cell : context.triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        h = std::min(h, cell->minimum_vertex_distance());
    minimum_cell_size = Utilities::MPI::min(h, context.mpi_communicator);
  }



  template <int dim>
  double
  ParticleSystem<dim>::maximum_time_step() const
  {
    if (motion != "prescribed velocity")
      return std::numeric_limits<double>::max();
    double v_max = 0;
    for (const auto &particle : particle_handler)
      {
        const auto props = particle.get_properties();
        double     v2    = 0;
        for (unsigned int d = 0; d < dim; ++d)
          v2 += props[velocity_index + d] * props[velocity_index + d];
        v_max = std::max(v_max, std::sqrt(v2));
      }
    v_max = Utilities::MPI::max(v_max, context.mpi_communicator);
    return v_max > 0 ? cfl * minimum_cell_size / v_max : std::numeric_limits<double>::max();
  }



  template <int dim>
  std::vector<Stage>
  ParticleSystem<dim>::stages() const
  {
    if (has_prescribed_motion())
      return {Stage::grain_motion};
    return {};
  }



  template <int dim>
  void
  ParticleSystem<dim>::connect()
  {
    initialize();
  }



  template <int dim>
  void
  ParticleSystem<dim>::start_new_run()
  {
    insert_initial_particles();
  }



  template <int dim>
  unsigned int
  ParticleSystem<dim>::partition_work(
    const dealii::TriaIterator<dealii::CellAccessor<dim, dim>> &cell,
    const unsigned int                                          status) const
  {
    const auto cell_status = static_cast<typename Triangulation<dim>::CellStatus>(status);
    return context.partition_weights.particle * n_particles_in_cell_or_children(cell, cell_status) +
           context.partition_weights.contact * cell_work_in_cell_or_children(cell, cell_status);
  }



  template <int dim>
  void
  ParticleSystem<dim>::update_partition_work()
  {
    update_cell_work();
  }



  template <int dim>
  std::vector<std::string>
  ParticleSystem<dim>::output_files() const
  {
    if (context.write_particles)
      return {"particles.pvd"};
    return {};
  }



  template <int dim>
  void
  ParticleSystem<dim>::advance(const Stage)
  {
    if (motion != "prescribed velocity")
      return;
    SectionTimer::Scope scope(context.timer, "particles: motion");
    const double        dt    = context.time.dt;
    const double        t_old = context.time.time - dt;
    Vector<double>      v(dim);
    for (auto &particle : particle_handler)
      {
        const Point<dim> x = particle.get_location();
        velocity_function->set_time(t_old);
        velocity_function->vector_value(x, v);
        Point<dim> midpoint = x;
        for (unsigned int d = 0; d < dim; ++d)
          midpoint[d] += 0.5 * dt * v[d];
        velocity_function->set_time(t_old + 0.5 * dt);
        velocity_function->vector_value(midpoint, v);
        Point<dim> x_new = x;
        auto       props = particle.get_properties();
        for (unsigned int d = 0; d < dim; ++d)
          {
            x_new[d] += dt * v[d];
            props[velocity_index + d] = v[d];
          }
        particle.set_location(x_new);
      }
    sort_and_account("motion");
  }



  template <int dim>
  void
  ParticleSystem<dim>::prepare_for_mesh_change()
  {
    particle_handler.prepare_for_coarsening_and_refinement();
  }



  template <int dim>
  void
  ParticleSystem<dim>::finish_mesh_change()
  {
    particle_handler.unpack_after_coarsening_and_refinement();
    cell_work.clear(); // indexed by the cells of the old mesh
    update_bounding_boxes();
    check_count("mesh adaptation or repartition", expected_count);
  }



  template <int dim>
  void
  ParticleSystem<dim>::prepare_for_serialization()
  {
    particle_handler.prepare_for_serialization();
  }



  template <int dim>
  void
  ParticleSystem<dim>::deserialize()
  {
    particle_handler.deserialize();
    update_bounding_boxes();
    check_count("restart from a checkpoint", expected_count);
  }



  template <int dim>
  std::string
  ParticleSystem<dim>::save_state() const
  {
    std::ostringstream            out;
    boost::archive::text_oarchive archive(out);
    std::ostringstream            random_state;
    random_state << rng;
    const std::string random = random_state.str();
    archive << n_removed_total << n_reinserted << expected_count << pvd << particle_handler
            << n_poured << next_pour << region_count << random;
    return out.str();
  }



  template <int dim>
  void
  ParticleSystem<dim>::load_state(const std::string &state)
  {
    std::istringstream            in(state);
    boost::archive::text_iarchive archive(in);
    std::string                   random;
    archive >> n_removed_total >> n_reinserted >> expected_count >> pvd >> particle_handler >>
      n_poured >> next_pour >> region_count >> random;
    std::istringstream random_state(random);
    random_state >> rng;
  }



  template <int dim>
  void
  ParticleSystem<dim>::set_statistics_provider(
    const unsigned int                                  n_sets,
    std::function<void(GridSums &)>                     fill,
    std::function<void(Statistics &, const GridSums &)> report)
  {
    statistic_sums.resize(1 + dim + n_sets);
    statistics_fill   = std::move(fill);
    statistics_report = std::move(report);
  }



  template <int dim>
  void
  ParticleSystem<dim>::write_output(const unsigned int index)
  {
    if (!context.write_particles)
      return;
    Particles::DataOut<dim> data_out;
    data_out.build_patches(particle_handler,
                           property_layout.component_names(),
                           property_layout.component_interpretations());
    const std::string file = data_out.write_vtu_with_pvtu_record(context.output_directory + "/",
                                                                 "particles",
                                                                 index,
                                                                 context.mpi_communicator,
                                                                 5);
    pvd.add(context.output_directory,
            "particles",
            context.time.time,
            file,
            context.mpi_communicator);
  }



  template <int dim>
  unsigned int
  ParticleSystem<dim>::n_particles_in_cell_or_children(
    const typename Triangulation<dim>::cell_iterator &cell,
    const typename Triangulation<dim>::CellStatus     status) const
  {
    switch (status)
      {
        case Triangulation<dim>::CELL_PERSIST:
        case Triangulation<dim>::CELL_REFINE:
          return particle_handler.n_particles_in_cell(cell);
        case Triangulation<dim>::CELL_COARSEN:
          {
            unsigned int n = 0;
            for (const auto &child : cell->child_iterators())
              n += particle_handler.n_particles_in_cell(child);
            return n;
          }
        default:
          return 0;
      }
  }



  template <int dim>
  void
  ParticleSystem<dim>::set_cell_work_function(std::function<void(std::vector<unsigned int> &)> f)
  {
    cell_work_function = std::move(f);
  }



  template <int dim>
  void
  ParticleSystem<dim>::update_cell_work()
  {
    cell_work.clear();
    if (cell_work_function)
      cell_work_function(cell_work);
  }



  template <int dim>
  unsigned int
  ParticleSystem<dim>::cell_work_in_cell_or_children(
    const typename Triangulation<dim>::cell_iterator &cell,
    const typename Triangulation<dim>::CellStatus     status) const
  {
    const auto of = [this](const typename Triangulation<dim>::cell_iterator &c) -> unsigned int {
      return c->is_active() && c->active_cell_index() < cell_work.size() ?
               cell_work[c->active_cell_index()] :
               0;
    };
    switch (status)
      {
        case Triangulation<dim>::CELL_PERSIST:
        case Triangulation<dim>::CELL_REFINE:
          return of(cell);
        case Triangulation<dim>::CELL_COARSEN:
          {
            unsigned int w = 0;
            for (const auto &child : cell->child_iterators())
              w += of(child);
            return w;
          }
        default:
          return 0;
      }
  }

  template class ParticleSystem<2>;
  template class ParticleSystem<3>;
} // namespace vofdem

VOFDEM_REGISTER_PHYSICS(vofdem::ParticleSystem, "particles", 0)
