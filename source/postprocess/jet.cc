// The `jet` postprocessor: the largest water velocity and its height on vertical lines (the
// wall jet behind a weir, seed Figs. 2-3).
#include <deal.II/base/quadrature.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>

#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>

#include <deal.II/lac/trilinos_vector.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/point_values.h>
#include <vofdem/core/statistics.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/fluid/phase_fields.h>
#include <vofdem/postprocess/postprocessor.h>

#include <limits>
#include <memory>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    const std::string where = "subsection Postprocess / subsection Jet";
  }

  /**
   * On each vertical line x = `Stations` (through the middle y = 0 of a 3D slice), at
   * `Points per station` points from `Bottom` to `Top` along the vertical (the last
   * coordinate): the largest |u| among the points in the water (alpha_1 > 1/2 in the
   * point's cell; every point without the VOF) and the height of that point. Columns
   * jet_velocity_max_i (m/s) and jet_height_i (m), i = 1, 2, ... in the order of `Stations`;
   * 0 and 0 for a line with no water. A point is evaluated by the rank owning its cell.
   */
  template <int dim>
  class Jet : public Postprocessor<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Jet");
      prm.declare_entry("Stations",
                        "",
                        Patterns::Anything(),
                        "x (m) of the vertical lines, separated by `,` (e.g. distances from the "
                        "weir).");
      prm.declare_entry("Bottom", "0", Patterns::Double(), "Lowest point of the lines (m).");
      prm.declare_entry("Top", "0.342", Patterns::Double(), "Highest point of the lines (m).");
      prm.declare_entry("Points per station",
                        "200",
                        Patterns::Integer(2),
                        "Points on each line, the two ends included.");
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      prm.enter_subsection("Jet");
      stations.clear();
      for (const auto &item : split_and_trim(prm.get("Stations"), ','))
        {
          double x = 0;
          check_input(parse_number(item, x),
                      "`Stations` in `" + where + "`: '" + item + "' is not a number.");
          stations.push_back(x);
        }
      bottom = prm.get_double("Bottom");
      top    = prm.get_double("Top");
      n      = prm.get_integer("Points per station");
      prm.leave_subsection();
      check_input(!stations.empty(),
                  "`Stations` in `" + where + "` is empty: give the x of at least one line.");
      check_input(top > bottom, "`Top` in `" + where + "` must exceed `Bottom`.");
      speed.assign(stations.size(), 0.);
      height.assign(stations.size(), 0.);
    }

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<FluidSolver<dim>>() != nullptr,
                  "The `jet` postprocessor in `List` of `subsection Postprocess` needs the "
                  "fluid: set `Enabled = true` in `subsection Fluid`, or remove `jet` from "
                  "`List`.");
    }

    void
    connect(const SimulationContext<dim> &context) override
    {
      fluid   = context.template find<FluidSolver<dim>>();
      mixture = context.template find<MixtureSource<dim>>();
    }

    void
    execute(const SimulationContext<dim> &context) override
    {
      const MPI_Comm             comm = context.mpi_communicator;
      const std::vector<double> *alpha =
        mixture != nullptr ? &mixture->cell_phase_fraction() : nullptr;
      std::vector<Point<dim>> points;
      for (unsigned int s = 0; s < stations.size(); ++s)
        for (unsigned int i = 0; i < n; ++i)
          {
            Point<dim> p;
            p[0]       = stations[s];
            p[dim - 1] = bottom + (top - bottom) * static_cast<double>(i) / (n - 1);
            points.push_back(p);
          }
      std::vector<unsigned int> cells;
      std::vector<double>       values;
      owned_point_values(context.mapping,
                         fluid->get_dof_handler(),
                         fluid->get_solution(),
                         points,
                         cells,
                         values);
      const unsigned int nc = values.size() / points.size();
      // per line: the largest |u| of this rank's points and its height; -1 where none
      std::vector<double> best(stations.size(), -1.), at(stations.size(), 0.);
      unsigned int        found_points = 0;
      for (unsigned int k = 0; k < points.size(); ++k)
        {
          if (cells[k] == numbers::invalid_unsigned_int)
            continue;
          ++found_points;
          if (alpha != nullptr && (*alpha)[cells[k]] <= 0.5)
            continue;
          Tensor<1, dim> v;
          for (unsigned int d = 0; d < dim; ++d)
            v[d] = values[k * nc + d];
          const unsigned int s = k / n;
          if (v.norm() > best[s])
            {
              best[s] = v.norm();
              at[s]   = points[k][dim - 1];
            }
        }
      check_input(Utilities::MPI::sum(found_points, comm) > 0,
                  "No point of the lines of `Stations` in `" + where +
                    "` lies in the mesh; give lines inside the domain.");
      for (unsigned int s = 0; s < stations.size(); ++s)
        {
          // the largest over the ranks, and the height from the rank that has it
          const double largest = Utilities::MPI::max(best[s], comm);
          const double mine    = best[s] == largest && largest >= 0 ? at[s] : -1e300;
          speed[s]             = std::max(largest, 0.);
          height[s]            = largest >= 0 ? Utilities::MPI::max(mine, comm) : 0.;
        }
    }

    void
    add_statistics(Statistics &statistics) const override
    {
      for (unsigned int s = 0; s < stations.size(); ++s)
        {
          statistics.add("jet_velocity_max_" + std::to_string(s + 1), speed[s]);
          statistics.add("jet_height_" + std::to_string(s + 1), height[s]);
        }
    }

  private:
    std::vector<double>       stations;
    double                    bottom = 0, top = 0.342;
    unsigned int              n       = 200;
    FluidSolver<dim>         *fluid   = nullptr;
    const MixtureSource<dim> *mixture = nullptr;
    std::vector<double>       speed, height;
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::Postprocessor,
                      vofdem::Jet,
                      "jet",
                      "The largest water velocity on vertical lines and its height, columns "
                      "jet_velocity_max_i and jet_height_i (see `subsection Jet`).")
