// The `velocity profile` postprocessor: the fluid's velocity along a line, as a CSV file.
#include <deal.II/base/quadrature.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>

#include <deal.II/grid/grid_tools.h>

#include <deal.II/lac/trilinos_vector.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/point_values.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/postprocess/csv_file.h>
#include <vofdem/postprocess/postprocessor.h>

#include <limits>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    const std::string where = "subsection Postprocess / subsection Velocity profile";
  }

  /**
   * u at `Number of points` points evenly spaced from `Start point` to `End point`, each
   * output time, into velocity_profile.csv (time, s = distance from the start, the point,
   * the velocity): the mean profile of a channel, the jet behind a weir. A point is
   * evaluated by the rank owning the cell around it; a point outside the mesh is an input
   * error at the first output.
   */
  template <int dim>
  class VelocityProfile : public Postprocessor<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Velocity profile");
      prm.declare_entry("Start point", "", Patterns::Anything(), "First point of the line (m).");
      prm.declare_entry("End point", "", Patterns::Anything(), "Last point of the line (m).");
      prm.declare_entry("Number of points",
                        "101",
                        Patterns::Integer(2),
                        "Points on the line, the two ends included.");
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      prm.enter_subsection("Velocity profile");
      const Point<dim>   a = point(prm, "Start point");
      const Point<dim>   b = point(prm, "End point");
      const unsigned int n = prm.get_integer("Number of points");
      prm.leave_subsection();
      check_input(a.distance(b) > 0,
                  "`Start point` and `End point` in `" + where + "` must differ.");
      points.clear();
      for (unsigned int i = 0; i < n; ++i)
        points.push_back(a + (static_cast<double>(i) / (n - 1)) * (b - a));
      start = a;
    }

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<FluidSolver<dim>>() != nullptr,
                  "The `velocity profile` postprocessor in `List` of `subsection Postprocess` "
                  "needs the fluid: set `Enabled = true` in `subsection Fluid`, or remove "
                  "`velocity profile` from `List`.");
    }

    void
    connect(const SimulationContext<dim> &context) override
    {
      fluid = context.template find<FluidSolver<dim>>();
    }

    void
    open_files(const SimulationContext<dim> &context, const double keep_until_time) override
    {
      std::string header = "time,s";
      for (unsigned int d = 0; d < dim; ++d)
        header += std::string(",") + axes[d];
      for (unsigned int d = 0; d < dim; ++d)
        header += std::string(",u_") + axes[d];
      file.open(context.mpi_communicator,
                context.output_directory + "/velocity_profile.csv",
                header,
                keep_until_time);
    }

    void
    execute(const SimulationContext<dim> &context) override
    {
      const MPI_Comm            comm = context.mpi_communicator;
      const unsigned int        me   = Utilities::MPI::this_mpi_process(comm);
      std::vector<unsigned int> cells;
      std::vector<double>       field;
      owned_point_values(context.mapping,
                         fluid->get_dof_handler(),
                         fluid->get_solution(),
                         points,
                         cells,
                         field);
      const unsigned int        nc = field.size() / std::max<std::size_t>(points.size(), 1);
      std::vector<double>       values(points.size() * dim, 0.);
      std::vector<unsigned int> owner(points.size(), std::numeric_limits<unsigned int>::max());
      for (unsigned int i = 0; i < points.size(); ++i)
        if (cells[i] != numbers::invalid_unsigned_int)
          {
            for (unsigned int d = 0; d < dim; ++d)
              values[i * dim + d] = field[i * nc + d];
            owner[i] = me;
          }
      // each point from the lowest rank that owns it (a point on a partition boundary)
      MPI_Allreduce(MPI_IN_PLACE, owner.data(), owner.size(), MPI_UNSIGNED, MPI_MIN, comm);
      for (unsigned int i = 0; i < points.size(); ++i)
        {
          check_input(owner[i] != std::numeric_limits<unsigned int>::max(),
                      "A point of the line from `Start point` to `End point` in `" + where +
                        "` lies outside the mesh; give a line inside the domain.");
          if (owner[i] != me)
            for (unsigned int d = 0; d < dim; ++d)
              values[i * dim + d] = 0;
        }
      MPI_Allreduce(MPI_IN_PLACE, values.data(), values.size(), MPI_DOUBLE, MPI_SUM, comm);
      if (me == 0)
        {
          for (unsigned int i = 0; i < points.size(); ++i)
            {
              std::string row = "," + csv_number(start.distance(points[i]));
              for (unsigned int d = 0; d < dim; ++d)
                row += "," + csv_number(points[i][d]);
              for (unsigned int d = 0; d < dim; ++d)
                row += "," + csv_number(values[i * dim + d]);
              file.add_row(context.time.time, row);
            }
          file.flush();
        }
    }

    std::vector<std::string>
    output_files() const override
    {
      return {"velocity_profile.csv"};
    }

  private:
    static constexpr const char *axes[3] = {"x", "y", "z"};

    static Point<dim>
    point(ParameterHandler &prm, const std::string &entry)
    {
      const auto numbers = split_and_trim(prm.get(entry), ',');
      check_input(numbers.size() == dim,
                  "`" + entry + "` in `" + where + "` needs " + std::to_string(dim) +
                    " comma-separated coordinates.");
      Point<dim> p;
      for (unsigned int d = 0; d < dim; ++d)
        check_input(parse_number(numbers[d], p[d]),
                    "`" + entry + "` in `" + where + "`: '" + numbers[d] + "' is not a number.");
      return p;
    }

    std::vector<Point<dim>> points;
    Point<dim>              start;
    FluidSolver<dim>       *fluid = nullptr;
    CsvFile                 file;
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::Postprocessor,
                      vofdem::VelocityProfile,
                      "velocity profile",
                      "The fluid's velocity at points along a line, each output time, into "
                      "velocity_profile.csv (see `subsection Velocity profile`).")
