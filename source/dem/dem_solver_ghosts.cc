// DEMSolver<dim>: the ghost exchange, the positions and velocities of the grains of the
// neighbouring ranks (set up at each rebuild, sent early, received before the forces).

#include <deal.II/base/mpi.h>

#include <vofdem/particles/particle_system.h>

#include "dem_solver_inline.h"
#include "dem_solver_tools.h"
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

namespace vofdem
{
  using namespace dealii;
  using namespace DEM::internal;
  using DEM::Vector3;

  template <int dim>
  void
  DEMSolver<dim>::pack_ghost_values(const unsigned int k, double *out) const
  {
    const double *props = properties_of[k];
    const Vector3 x     = to3<dim>(*location_of[k]);
    for (unsigned int c = 0; c < 3; ++c)
      {
        out[c]     = x[c];
        out[3 + c] = props[velocity + c];
        out[6 + c] = props[omega + c];
      }
    out[9] = props[quiet];
  }



  template <int dim>
  void
  DEMSolver<dim>::setup_ghost_exchange()
  {
    // The ghosts as the ParticleHandler just sent them, and who owns each. Of the
    // ghosts (every grain in the ghost cells, a layer one fluid cell thick) only
    // those in a pair of the new list can touch a grain of this rank before the next
    // rebuild: only they are asked for in each step.
    const unsigned int n_ghosts = grains.size() - n_local;
    ghost_state.resize(ghost_values * n_ghosts);
    std::vector<char> in_a_pair(n_ghosts, 0);
    for (const auto &p : pairs)
      if (!p.j_local)
        in_a_pair[p.j - n_local] = 1;
    std::map<unsigned int, std::vector<types::particle_index>> wanted;
    std::map<unsigned int, std::vector<unsigned int>>          slots;
    for (unsigned int k = n_local; k < grains.size(); ++k)
      {
        pack_ghost_values(k, &ghost_state[ghost_values * (k - n_local)]);
        if (!in_a_pair[k - n_local])
          continue;
        const unsigned int owner = grains[k]->get_surrounding_cell()->subdomain_id();
        wanted[owner].push_back(grains[k]->get_id());
        slots[owner].push_back(k);
      }
    if (Utilities::MPI::n_mpi_processes(context.mpi_communicator) == 1)
      {
        AssertDimension(n_ghosts, 0);
        return;
      }
    if (ghost_communicator == MPI_COMM_NULL)
      ghost_communicator = Utilities::MPI::duplicate_communicator(context.mpi_communicator);
    receive_peers.clear();
    receive_slots.clear();
    for (auto &[rank, k] : slots)
      {
        receive_peers.push_back(rank);
        receive_slots.push_back(std::move(k));
      }
    // Each owner learns which of its grains each peer holds, in the peer's order.
    const auto asked = Utilities::MPI::some_to_some(context.mpi_communicator, wanted);
    std::unordered_map<types::particle_index, unsigned int> local_of;
    local_of.reserve(n_local);
    for (unsigned int k = 0; k < n_local; ++k)
      local_of[grains[k]->get_id()] = k;
    send_peers.clear();
    send_grains.clear();
    for (const auto &[rank, ids] : asked)
      {
        std::vector<unsigned int> which(ids.size());
        for (unsigned int j = 0; j < ids.size(); ++j)
          {
            const auto found = local_of.find(ids[j]);
            AssertThrow(found != local_of.end(),
                        ExcMessage("DEM ghost exchange: rank " + std::to_string(rank) +
                                   " holds grain " + std::to_string(ids[j]) +
                                   " as a ghost of this rank, which does not own it."));
            which[j] = found->second;
          }
        send_peers.push_back(rank);
        send_grains.push_back(std::move(which));
      }
    send_buffers.resize(send_peers.size());
    receive_buffers.resize(receive_peers.size());
    for (unsigned int p = 0; p < send_peers.size(); ++p)
      send_buffers[p].resize(ghost_values * send_grains[p].size());
    for (unsigned int p = 0; p < receive_peers.size(); ++p)
      receive_buffers[p].resize(ghost_values * receive_slots[p].size());
  }



  template <int dim>
  void
  DEMSolver<dim>::pack_next_ghost_values(const unsigned int k, double *out) const
  {
    // The state step() will give grain k at the start of the next step of length
    // dt_step: the same operations, so the same bits.
    const double *props = properties_of[k];
    if (sleeping && props[quiet] >= sleep_time)
      {
        pack_ghost_values(k, out);
        return;
      }
    const double h_rot = half_spin_kick(k, dt_step);
    Vector3      v;
    const auto   x = to3<dim>(from3<dim>(next_location(k, props, v)));
    for (unsigned int c = 0; c < 3; ++c)
      {
        out[c]     = x[c];
        out[3 + c] = v[c];
        out[6 + c] = props[omega + c] + h_rot * props[torque + c];
      }
    out[9] = props[quiet];
  }



  template <int dim>
  void
  DEMSolver<dim>::check_early_ghost_state() const
  {
    // What was sent at the end of the last step must be what this step's drift gave
    // (the send buffers may be read while the sends are in flight).
    double now[ghost_values];
    for (unsigned int p = 0; p < send_peers.size(); ++p)
      for (unsigned int j = 0; j < send_grains[p].size(); ++j)
        {
          pack_ghost_values(send_grains[p][j], now);
          if (!std::equal(now, now + ghost_values, &send_buffers[p][ghost_values * j]))
            throw RunError("DEM (a bug): the ghost state sent at the end of step " +
                           std::to_string(context.time.step - 1) + " differs from the state step " +
                           std::to_string(context.time.step) + " gave grain " +
                           std::to_string(grains[send_grains[p][j]]->get_id()) + ".");
        }
  }



  template <int dim>
  void
  DEMSolver<dim>::cancel_ghost_exchange()
  {
    if (!ghost_exchange_pending)
      return;
    const int ierr = MPI_Waitall(ghost_requests.size(), ghost_requests.data(), MPI_STATUSES_IGNORE);
    AssertThrowMPI(ierr);
    ghost_exchange_pending = false;
  }



  template <int dim>
  void
  DEMSolver<dim>::begin_ghost_exchange(const bool next_step)
  {
    if (ghost_communicator == MPI_COMM_NULL)
      return; // one rank: no ghosts
    const int tag = 1;
    ghost_requests.resize(send_peers.size() + receive_peers.size());
    for (unsigned int p = 0; p < receive_peers.size(); ++p)
      {
        const int ierr = MPI_Irecv(receive_buffers[p].data(),
                                   receive_buffers[p].size(),
                                   MPI_DOUBLE,
                                   receive_peers[p],
                                   tag,
                                   ghost_communicator,
                                   &ghost_requests[p]);
        AssertThrowMPI(ierr);
      }
    for (unsigned int p = 0; p < send_peers.size(); ++p)
      {
        double *b = send_buffers[p].data();
        for (const unsigned int k : send_grains[p])
          {
            if (next_step)
              pack_next_ghost_values(k, b);
            else
              pack_ghost_values(k, b);
            b += ghost_values;
          }
        const int ierr = MPI_Isend(send_buffers[p].data(),
                                   send_buffers[p].size(),
                                   MPI_DOUBLE,
                                   send_peers[p],
                                   tag,
                                   ghost_communicator,
                                   &ghost_requests[receive_peers.size() + p]);
        AssertThrowMPI(ierr);
      }
    ghost_exchange_pending = true;
    early_ghost_dt         = next_step ? dt_step : -1;
  }



  template <int dim>
  void
  DEMSolver<dim>::end_ghost_exchange()
  {
    if (!ghost_exchange_pending)
      return; // none in flight (one rank, or the lists were just rebuilt)
    const int ierr = MPI_Waitall(ghost_requests.size(), ghost_requests.data(), MPI_STATUSES_IGNORE);
    AssertThrowMPI(ierr);
    ghost_exchange_pending = false;
    for (unsigned int p = 0; p < receive_peers.size(); ++p)
      {
        const double *b = receive_buffers[p].data();
        for (const unsigned int k : receive_slots[p])
          {
            std::copy(b, b + ghost_values, &ghost_state[ghost_values * (k - n_local)]);
            b += ghost_values;
          }
      }
  }



  template void
  DEMSolver<2>::pack_ghost_values(const unsigned int, double *) const;
  template void
  DEMSolver<3>::pack_ghost_values(const unsigned int, double *) const;
  template void
  DEMSolver<2>::setup_ghost_exchange();
  template void
  DEMSolver<3>::setup_ghost_exchange();
  template void
  DEMSolver<2>::pack_next_ghost_values(const unsigned int, double *) const;
  template void
  DEMSolver<3>::pack_next_ghost_values(const unsigned int, double *) const;
  template void
  DEMSolver<2>::check_early_ghost_state() const;
  template void
  DEMSolver<3>::check_early_ghost_state() const;
  template void
  DEMSolver<2>::cancel_ghost_exchange();
  template void
  DEMSolver<3>::cancel_ghost_exchange();
  template void
  DEMSolver<2>::begin_ghost_exchange(const bool);
  template void
  DEMSolver<3>::begin_ghost_exchange(const bool);
  template void
  DEMSolver<2>::end_ghost_exchange();
  template void
  DEMSolver<3>::end_ghost_exchange();
} // namespace vofdem
