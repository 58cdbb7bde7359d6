// Helpers shared by the dem_solver*.cc files of source/dem/ (a private header): the
// conversions to and from Vector3, the contact histories by grain ids, the time-step check.
#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/types.h>

#include <vofdem/core/input_error.h>
#include <vofdem/dem/contact_laws.h>
#include <vofdem/dem/dem_solver.h>
#include <vofdem/particles/grain_geometry.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <unordered_map>

namespace vofdem
{
  namespace DEM
  {
    namespace internal
    {
      const std::string where = "subsection DEM";

      template <int dim>
      DEM::Vector3
      to3(const dealii::Point<dim> &p)
      {
        DEM::Vector3 v;
        for (unsigned int d = 0; d < dim; ++d)
          v[d] = p[d];
        return v;
      }

      template <int dim>
      dealii::Point<dim>
      from3(const DEM::Vector3 &v)
      {
        dealii::Point<dim> p;
        for (unsigned int d = 0; d < dim; ++d)
          p[d] = v[d];
        return p;
      }

      inline DEM::Vector3
      slot(const double *props, const unsigned int first)
      {
        return DEM::Vector3({props[first], props[first + 1], props[first + 2]});
      }


      /** Key of a pair of grain ids, the smaller first. */
      inline std::uint64_t
      pair_key(const dealii::types::particle_index a, const dealii::types::particle_index b)
      {
        const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
        return (hi << 32) | lo;
      }

      struct Histories
      {
        // oriented from the smaller id to the larger one
        std::unordered_map<std::uint64_t, std::array<double, 3>> grains;
        // grain id * 64 + wall index
        std::unordered_map<std::uint64_t, std::array<double, 3>> walls;

        template <class Archive>
        void
        serialize(Archive &ar, const unsigned int)
        {
          ar &grains &walls;
        }
      };

      inline std::array<double, 3>
      as_array(const DEM::Vector3 &v)
      {
        return {{v[0], v[1], v[2]}};
      }

      inline DEM::Vector3
      as_vector(const std::array<double, 3> &a)
      {
        return DEM::Vector3({a[0], a[1], a[2]});
      }

      /** Add the non-zero histories of the current lists to `h`, keyed by grain ids. */
      template <typename PairList, typename WallList>
      void
      collect_histories(const PairList &pairs, const WallList &wall_contacts, Histories &h)
      {
        // (most listed pairs touch in a packed bed: no rehashing while they are added)
        h.grains.reserve(h.grains.size() + pairs.size() / 2);
        for (const auto &p : pairs)
          if (p.history.norm_square() > 0)
            h.grains[pair_key(p.id_i, p.id_j)] = as_array(p.id_i < p.id_j ? p.history : -p.history);
        for (const auto &w : wall_contacts)
          if (w.history.norm_square() > 0)
            h.walls[std::uint64_t(w.id) * 64 + w.wall] = as_array(w.history);
      }

      /** InputError unless dt <= fraction x the contact time of two grains of diameter d. */
      inline void
      check_time_step(const std::string       &law,
                      const DEM::MaterialPair &pair,
                      const double             density,
                      const double             d,
                      const double             dt,
                      const double             fraction,
                      const std::string       &which)
      {
        const double m = grain::sphere_mass(density, d);
        const double tc =
          law == "hertz" ? DEM::HertzMindlin::contact_time(pair, d / 4, m / 2, pair.char_velocity) :
                           DEM::LinearSpringDashpot::contact_time(pair, d / 4, m / 2, 0.);
        std::ostringstream message;
        message << "`Time step` in `" << where << "` is above the limit " << fraction * tc
                << " s (`Contact time fraction` times the contact time " << tc << " s of two "
                << which << ", d = " << d << " m): reduce it.";
        check_input(dt <= fraction * tc, message.str());
      }

    } // namespace internal
  }   // namespace DEM
} // namespace vofdem
