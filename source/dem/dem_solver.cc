// DEMSolver<dim>, the DEM of `subsection DEM`: construction, the initial checks, the
// stage (sub-steps of the fluid's step), mesh changes and checkpoints, the class instances.

#include <deal.II/base/mpi.h>

#include <deal.II/particles/particle_handler.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/physics_registry.h>
#include <vofdem/particles/particle_system.h>

#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>
#include <boost/serialization/unordered_map.hpp>
#include <boost/serialization/vector.hpp>

#include "dem_solver_tools.h"
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace vofdem
{
  using namespace dealii;
  using namespace DEM::internal;
  using DEM::Vector3;

  template <int dim>
  bool
  DEMSolver<dim>::enabled(ParameterHandler &prm)
  {
    return subsection_enabled(prm, "DEM");
  }



  template <int dim>
  DEMSolver<dim>::DEMSolver(const SimulationContext<dim> &context, ParticleSystem<dim> &particles)
      : context(context)
      , particles(particles)
  {
    check_input(dim == 3, "`Enabled = true` in `subsection DEM` needs `Dimension = 3`.");
    velocity      = particles.velocity_slot();
    diameter      = particles.diameter_slot();
    omega         = particles.layout().add(slots::angular_velocity, 3, true);
    force         = particles.layout().add(slots::force, 3, true);
    torque        = particles.layout().add(slots::torque, 3, true);
    quiet         = particles.layout().add(slots::quiet_time, 1, false);
    material_slot = particles.layout().add(slots::material, 1, false);
    particles.set_cell_work_function([this](std::vector<unsigned int> &work) {
      count_contacts_per_cell(work);
    });
    // The grains' statistics row in one reduction (with the particle system's columns).
    particles.set_statistics_provider(
      n_statistic_sets,
      [this](GridSums &sums) {
        fill_statistics(sums);
      },
      [this](Statistics &statistics, const GridSums &sums) {
        report_statistics(statistics, sums);
      });
  }



  template <int dim>
  DEMSolver<dim>::~DEMSolver()
  {
    cancel_ghost_exchange();
    if (ghost_communicator != MPI_COMM_NULL)
      Utilities::MPI::free_communicator(ghost_communicator);
  }



  template <int dim>
  void
  DEMSolver<dim>::set_initial_conditions()
  {
    if (fixed_grains)
      for (auto &particle : particles.handler())
        {
          auto props = particle.get_properties();
          for (unsigned int c = 0; c < 3; ++c)
            props[velocity + c] = props[omega + c] = 0; // a fixed bed is at rest
        }
    // The inserted grains (a file may hold several sizes): the smallest sets
    // the contact time, the largest the reach of the neighbour search.
    double d_min = std::numeric_limits<double>::max(), d_max = 0;
    for (const auto &particle : particles.handler())
      {
        d_min = std::min(d_min, particle.get_properties()[diameter]);
        d_max = std::max(d_max, particle.get_properties()[diameter]);
      }
    d_min = Utilities::MPI::min(d_min, context.mpi_communicator);
    d_max = Utilities::MPI::max(d_max, context.mpi_communicator);
    if (particles.pouring())
      {
        // and the grains still to come
        d_min = std::min(d_min, particles.smallest_diameter());
        d_max = std::max(d_max, particles.largest_diameter());
      }
    smallest_diameter = d_max > 0 ? d_min : 0;
    if (d_max > 0)
      {
        for (const auto &mp : pairs_table)
          check_time_step(law,
                          mp,
                          material.density,
                          d_min,
                          time_step,
                          contact_fraction,
                          "of the smallest inserted grains");

        double h = std::numeric_limits<double>::max();
        for (const auto &cell : context.triangulation.active_cell_iterators())
          if (cell->is_locally_owned())
            h = std::min(h, cell->minimum_vertex_distance());
        h = Utilities::MPI::min(h, context.mpi_communicator);
        std::ostringstream cells;
        cells << "The smallest cell (" << h << " m) is narrower than the largest grain plus the "
              << "`Skin` of `" << where << "` (" << d_max + skin << " m): on several MPI ranks "
              << "the ghost layer of one cell would miss contacts. Use a coarser mesh or a "
              << "smaller `Maximum level`.";
        check_input(Utilities::MPI::n_mpi_processes(context.mpi_communicator) == 1 ||
                      h >= d_max + skin,
                    cells.str());
      }

    {
      double largest = 0;
      for (const auto &particle : particles.handler())
        largest = std::max(largest, particle.get_properties()[material_slot]);
      largest = Utilities::MPI::max(largest, context.mpi_communicator);
      check_input(largest < n_materials,
                  "A grain has material " + std::to_string(static_cast<int>(largest)) +
                    " (a data file's atom type minus 1, or `Material` of `subsection Particles "
                    "/ subsection Insertion`), but `Young's modulus` in `" +
                    where + "` lists " + std::to_string(n_materials) + " material(s).");
    }
    find_coupling_slots();
    needs_rebuild = true;
    rebuild();
    compute_forces();

    // Inserted grains must not overlap (each other or the walls) by more than
    // round-off: an overlap is a spring loaded at the start.
    const double       overlap = Utilities::MPI::max(max_overlap, context.mpi_communicator);
    std::ostringstream message;
    message << "The inserted grains overlap by up to " << overlap << " m, more than 5 % of the "
            << "smallest diameter (each other or a wall; "
            << "`subsection Particles / subsection Insertion`): space them further apart, "
            << "lower `Jitter`, or keep them a radius away from the walls.";
    check_input(overlap <= 0.05 * d_min, message.str());
  }



  template <int dim>
  void
  DEMSolver<dim>::check_overlap(const double overlap) const
  {
    if (overlap_limit <= 0 || smallest_diameter <= 0 ||
        overlap <= overlap_limit * smallest_diameter)
      return;
    // Where: the rank that has the largest overlap finds its contact again (in the positions
    // of the last forces) and describes it; rank 0 prints the first description.
    std::string where;
    if (max_overlap == overlap)
      {
        std::ostringstream out;
        out << std::setprecision(6);
        const auto grain = [&](const unsigned int i) {
          out << " at (" << x_[i][0] << ", " << x_[i][1] << ", " << x_[i][2] << "), velocity "
              << v_[i].norm() << " m/s";
          if (fluid_force != numbers::invalid_unsigned_int && i < n_local) // (not of ghosts)
            out << ", fluid force " << slot(properties_of[i], fluid_force).norm() << " N (weight "
                << m_[i] * gravity.norm() << " N)";
        };
        bool found = false;
        for (const auto &p : pairs)
          if (!found && p.image == 13 && r_[p.i] + r_[p.j] - (x_[p.j] - x_[p.i]).norm() == overlap)
            {
              out << " between grains " << p.id_i << " and " << p.id_j << "; grain " << p.id_i;
              grain(p.i);
              out << "; grain " << p.id_j;
              grain(p.j);
              found = true;
            }
        for (const auto &c : wall_contacts)
          {
            Vector3 n;
            if (!found && r_[c.grain] - walls[c.wall].distance(x_[c.grain], n) == overlap)
              {
                const auto name = context.boundaries.names.find(walls[c.wall].boundary);
                out << " of grain " << c.id << " with the wall of boundary '"
                    << (name != context.boundaries.names.end() ? name->second : "?") << "'";
                grain(c.grain);
                found = true;
              }
          }
        where = found ? out.str() : " (a contact through a periodic boundary)";
      }
    for (const auto &text : Utilities::MPI::all_gather(context.mpi_communicator, where))
      if (!text.empty())
        {
          where = text;
          break;
        }
    std::ostringstream message;
    message << "DEM: two grains, or a grain and a wall, overlap by " << overlap << " m ("
            << 100 * overlap / smallest_diameter << " % of the smallest diameter)" << where
            << ", at step " << context.time.step << " (t = " << context.time.time
            << " s), more than `Overlap limit` (" << 100 * overlap_limit
            << " %) in `subsection DEM`. The grains hit harder than the contacts were set "
               "up for: raise `Characteristic velocity` there to the grains' real impact speed "
               "(the linear law's stiffness and the time-step check come from it), or lower "
               "`Time step` (`Contact time fraction`). The last good checkpoint, if any, is "
               "kept.";
    throw RunError(message.str());
  }



  template <int dim>
  std::unique_ptr<DEMSolver<dim>>
  DEMSolver<dim>::create(const SimulationContext<dim> &context, ParameterHandler &prm)
  {
    auto *particles = context.template find<ParticleSystem<dim>>();
    check_input(particles != nullptr,
                "`subsection DEM` is enabled, but the scene has no particles: set "
                "`Enabled = true` in `subsection Particles`.");
    auto dem = std::make_unique<DEMSolver<dim>>(context, *particles);
    dem->parse_parameters(prm);
    return dem;
  }



  template <int dim>
  void
  DEMSolver<dim>::advance(const Stage)
  {
    if (fixed_grains)
      return; // a fixed bed: nothing moves, nothing to integrate
    // Sub-steps of at most `Time step` within the simulation's step (the fluid's
    // step with `Coupling interval` > 1); the fluid force is held over them.
    const unsigned int n = std::max<unsigned int>(1,
                                                  static_cast<unsigned int>(std::ceil(
                                                    context.time.dt / time_step * (1 - 1e-9))));
    for (unsigned int s = 0; s < n; ++s)
      step(context.time.dt / n);
  }



  template <int dim>
  void
  DEMSolver<dim>::finish_mesh_change()
  {
    // The particle iterators changed: rebuild the lists (histories are kept by
    // id and handed over to whichever rank the grains went to).
    hand_over_to_all = true;
    rebuild();
  }



  template <int dim>
  void
  DEMSolver<dim>::prepare_for_serialization()
  {
    rebuild();
  }



  template <int dim>
  Tensor<1, 3>
  DEMSolver<dim>::up() const
  {
    double norm = 0;
    for (unsigned int c = 0; c < 3; ++c)
      norm += gravity[c] * gravity[c];
    norm = std::sqrt(norm);
    Tensor<1, 3> u;
    for (unsigned int c = 0; c < 3; ++c)
      u[c] = norm > 0 ? -gravity[c] / norm : (c == 2 ? 1. : 0.);
    return u;
  }



  template <int dim>
  std::vector<std::pair<Point<3>, Tensor<1, 3>>>
  DEMSolver<dim>::planes() const
  {
    std::vector<std::pair<Point<3>, Tensor<1, 3>>> result;
    for (const auto &[point, normal] : extra_planes)
      result.emplace_back(Point<3>(point), normal);
    return result;
  }



  template <int dim>
  void
  DEMSolver<dim>::find_coupling_slots()
  {
    // The slots through which the fluid acts on the grains, if a coupling set them: its
    // held force, and the drag's gamma and u_f for `Fluid forces in sub-steps = updated`.
    if (const FluidForceSlots *f = particles.fluid_force_slots())
      {
        fluid_force      = f->force;
        drag_coefficient = f->drag_coefficient;
        drag_velocity    = f->drag_velocity;
        added_mass       = f->added_mass;
      }
  }



  template <int dim>
  void
  DEMSolver<dim>::deserialize()
  {
    find_coupling_slots(); // (set_initial_conditions() does not run on resume)
    // The lists as they were after the checkpoint's own rebuild (which the
    // count already holds).
    pairs.clear();
    wall_contacts.clear();
    grains.clear();
    const auto count = n_rebuilds;
    rebuild();
    n_rebuilds = count;
  }



  template <int dim>
  std::string
  DEMSolver<dim>::save_state() const
  {
    Histories h;
    collect_histories(pairs, wall_contacts, h);
    // Each rank saves its own part; rank 0 writes the metadata, so gather them.
    const auto all = Utilities::MPI::gather(context.mpi_communicator, h, 0);
    Histories  merged;
    for (const auto &part : all)
      {
        merged.grains.insert(part.grains.begin(), part.grains.end());
        merged.walls.insert(part.walls.begin(), part.walls.end());
      }
    std::ostringstream            out;
    boost::archive::text_oarchive archive(out);
    archive << merged << n_rebuilds;
    return out.str();
  }



  template <int dim>
  void
  DEMSolver<dim>::load_state(const std::string &state)
  {
    // Keep the histories until the first rebuild after the particles are back.
    std::istringstream            in(state);
    boost::archive::text_iarchive archive(in);
    Histories                     h;
    archive >> h >> n_rebuilds;
    std::ostringstream            out;
    boost::archive::text_oarchive histories(out);
    histories << h;
    restored_state = out.str();
  }



  template <int dim>
  bool
  DEMSolver<dim>::can_predict_move() const
  {
    // Not with a fluid (its force, drag and added mass are set between the steps), not
    // before the arrays of the grains are rebuilt, nor while grains are poured.
    return fluid_force == numbers::invalid_unsigned_int &&
           added_mass == numbers::invalid_unsigned_int &&
           drag_coefficient == numbers::invalid_unsigned_int && !fixed_grains && !needs_rebuild &&
           !particles.pouring();
  }

  template class DEMSolver<2>;
  template class DEMSolver<3>;
} // namespace vofdem

VOFDEM_REGISTER_PHYSICS(vofdem::DEMSolver, "dem", 10)
