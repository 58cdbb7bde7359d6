// statistics.csv: header and rows, resume truncation, and the checks on columns.
#include <deal.II/base/mpi.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/statistics.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>

using vofdem::Statistics;

void
write_rows(Statistics &s, const int first, const int last, const double scale)
{
  for (int step = first; step <= last; ++step)
    {
      s.add_integer("step", step);
      s.add("time", 0.1 * step);
      s.add("value", scale * step / 3.);
      s.end_row();
    }
}

void
print_file(const std::string &name)
{
  std::ifstream in(name);
  std::string   line;
  while (std::getline(in, line))
    std::cout << "  " << line << '\n';
}

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                           comm = MPI_COMM_WORLD;

  {
    Statistics s(comm);
    s.open("stats.csv");
    write_rows(s, 0, 3, 1.);
  }
  std::cout << "four rows, 15 significant digits:\n";
  print_file("stats.csv");

  {
    // Resume after step 1: rows 2 and 3 of the earlier run are dropped.
    Statistics s(comm);
    s.open("stats.csv", 1);
    write_rows(s, 2, 4, 10.);
  }
  std::cout << "resumed after step 1 with other values from step 2:\n";
  print_file("stats.csv");

  try
    {
      Statistics s(comm);
      s.open("stats.csv", 4);
      s.add_integer("step", 5);
      s.add("other", 1.);
      s.end_row();
      std::cout << "no error for changed columns (wrong)\n";
    }
  catch (const vofdem::InputError &e)
    {
      std::cout << "changed columns on resume: " << e.what() << '\n';
    }

  try
    {
      Statistics s(comm);
      s.open("twice.csv");
      s.add("a", 1.);
      s.add("a", 2.);
      std::cout << "no error for a column added twice (wrong)\n";
    }
  catch (const vofdem::RunError &e)
    {
      std::cout << "column twice: " << e.what() << '\n';
    }

  {
    Statistics s(comm);
    s.open("nan.csv");
    s.add("finite", 1.);
    s.add("bad", std::numeric_limits<double>::quiet_NaN());
    std::cout << "first non-finite column: " << s.first_non_finite() << '\n';
  }
  return 0;
}
