// .pvd index files.
#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>

#include <vofdem/core/pvd_record.h>

#include <fstream>

namespace vofdem
{
  void
  PvdRecord::add(const std::string &directory,
                 const std::string &name,
                 const double       time,
                 const std::string &file,
                 const MPI_Comm     comm)
  {
    entries.emplace_back(time, file);
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      {
        std::ofstream out(directory + "/" + name + ".pvd");
        dealii::DataOutBase::write_pvd_record(out, entries);
      }
  }
} // namespace vofdem
