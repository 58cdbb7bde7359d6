// The .pvd index of a series of parallel VTU outputs, kept across restarts.
#pragma once

#include <mpi.h>

#include <string>
#include <utility>
#include <vector>

namespace vofdem
{
  class PvdRecord
  {
  public:
    /** Add (time, file) and rewrite `directory/name.pvd` on rank 0. */
    void
    add(const std::string &directory,
        const std::string &name,
        const double       time,
        const std::string &file,
        const MPI_Comm     comm);

    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &entries;
    }

  private:
    std::vector<std::pair<double, std::string>> entries;
  };
} // namespace vofdem
