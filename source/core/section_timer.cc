#include <deal.II/base/mpi.h>

#include <vofdem/core/section_timer.h>

#include <algorithm>
#include <iomanip>
#include <set>
#include <sstream>

namespace vofdem
{
  SectionTimer::SectionTimer()
      : created(std::chrono::steady_clock::now())
  {}



  SectionTimer::Scope::Scope(SectionTimer &timer, const char *name)
      : timer(timer)
      , index(timer.find(name))
      , start(std::chrono::steady_clock::now())
  {}



  SectionTimer::Scope::~Scope()
  {
    timer.add(index, std::chrono::steady_clock::now() - start);
  }



  unsigned int
  SectionTimer::add_key(const char *name)
  {
    // A new call site; its name may be one already known from another site.
    const auto   it    = std::find(names.begin(), names.end(), name);
    unsigned int index = it - names.begin();
    if (it == names.end())
      {
        names.emplace_back(name);
        time.emplace_back(std::chrono::steady_clock::duration::zero());
        calls.push_back(0);
      }
    keys.push_back(name);
    index_of_key.push_back(index);
    return index;
  }



  void
  SectionTimer::print_wall_time_statistics(const MPI_Comm comm, std::ostream &out) const
  {
    using namespace dealii;
    // The sections of every rank, in alphabetical order.
    std::set<std::string> all;
    for (const auto &part : Utilities::MPI::all_gather(comm, names))
      all.insert(part.begin(), part.end());

    std::vector<double> seconds_here(1 + all.size(), 0.);
    std::vector<double> calls_here(all.size(), 0.); // (exact below 2^53)
    seconds_here[0] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - created).count();
    unsigned int n = 0;
    for (const auto &name : all)
      {
        const auto it = std::find(names.begin(), names.end(), name);
        if (it != names.end())
          {
            seconds_here[1 + n] = std::chrono::duration<double>(time[it - names.begin()]).count();
            calls_here[n]       = static_cast<double>(calls[it - names.begin()]);
          }
        ++n;
      }
    const auto stats   = Utilities::MPI::min_max_avg(seconds_here, comm);
    const auto n_calls = Utilities::MPI::min_max_avg(calls_here, comm);
    if (Utilities::MPI::this_mpi_process(comm) != 0)
      return;

    std::size_t width = 27;
    for (const auto &name : all)
      width = std::max(width, name.size());
    const std::string rule = "+" + std::string(width + 14, '-') + "+" + std::string(18, '-') + "+" +
                             std::string(12, '-') + "+" + std::string(18, '-') + "+";
    const auto seconds_text = [](const double s) {
      std::ostringstream t;
      t << std::setprecision(4) << s << 's';
      return t.str();
    };
    const auto min_max_avg = [&](const Utilities::MPI::MinMaxAvg &m) {
      std::ostringstream t;
      t << "| " << std::setw(10) << seconds_text(m.min) << std::setw(6) << m.min_index << " | "
        << std::setw(10) << seconds_text(m.avg) << " | " << std::setw(10) << seconds_text(m.max)
        << std::setw(6) << m.max_index << " |";
      return t.str();
    };

    std::ostringstream table;
    table << '\n'
          << rule << '\n'
          << "| " << std::left << std::setw(width + 13) << "Total wallclock time elapsed"
          << std::right << min_max_avg(stats[0]) << '\n'
          << "|" << std::string(width + 14, ' ') << "|" << std::string(18, ' ') << "|"
          << std::string(31, ' ') << "|\n"
          << "| " << std::left << std::setw(width + 1) << "Section" << std::right
          << "| no. calls |   min time  rank |   avg time |   max time  rank |\n"
          << rule << '\n';
    n = 0;
    for (const auto &name : all)
      {
        table << "| " << std::left << std::setw(width + 1) << name << std::right << "| "
              << std::setw(9) << static_cast<unsigned long long>(n_calls[n].max) << " "
              << min_max_avg(stats[1 + n]) << '\n';
        ++n;
      }
    table << rule << '\n';
    out << table.str() << std::flush;
  }
} // namespace vofdem
