// The `grain motion` postprocessor: which grains of a bed's surface have moved since a
// reference time (the onset of sediment motion).
#include <deal.II/particles/particle_handler.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/statistics.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/particles/particle_system.h>
#include <vofdem/postprocess/csv_file.h>
#include <vofdem/postprocess/postprocessor.h>

#include "bed_level.h"
#include <cmath>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    const std::string where = "subsection Postprocess / subsection Grain motion";
  }

  /**
   * At the first output at or after `Reference time` every grain keeps its position as its
   * reference (a particle property, `reference_position`, so that it follows the grain
   * across ranks and restarts; a grain inserted later takes its reference at the next
   * output). The surface grains are those whose reference centre lay within `Surface
   * layer` diameters below the bed's surface z_b of that time (z_b = z_0 + 2 mean(z - z_0),
   * z_0 = `Bed bottom`, heights along -g) and, with `Region`, inside that box; they stay
   * the surface grains, wherever they go. Columns:
   * surface_grains (their number), moving_fraction (the fraction of them whose centre is
   * more than `Moved distance` diameters from its reference: the onset criterion),
   * surface_displacement (their mean distance from the reference, m).
   */
  template <int dim>
  class GrainMotion : public Postprocessor<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Grain motion");
      prm.declare_entry("Reference time",
                        "0",
                        Patterns::Double(0.),
                        "The grains' positions of the first output at or after this time (s) "
                        "are their references.");
      prm.declare_entry("Moved distance",
                        "1",
                        Patterns::Double(0.),
                        "A surface grain has moved when its centre is more than this many of "
                        "its diameters from its reference (> 0).");
      prm.declare_entry("Surface layer",
                        "1",
                        Patterns::Double(0.),
                        "The surface grains: reference centres within this many mean "
                        "diameters below the bed surface z_b (> 0).");
      declare_bed_bottom(prm);
      prm.declare_entry("Region",
                        "",
                        Patterns::Anything(),
                        "Only grains whose reference centre lies in this box, 'x1, y1(, z1) : "
                        "x2, y2(, z2)' (e.g. away from the walls that hold the bed); empty: "
                        "all.");
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      prm.enter_subsection("Grain motion");
      reference_time                = prm.get_double("Reference time");
      moved                         = prm.get_double("Moved distance");
      layer                         = prm.get_double("Surface layer");
      const std::string region_text = prm.get("Region");
      bottom_given                  = parse_bed_bottom(prm, where, bottom);
      prm.leave_subsection();
      check_input(moved > 0, "`Moved distance` in `" + where + "` must be > 0 (diameters).");
      check_input(layer > 0, "`Surface layer` in `" + where + "` must be > 0 (diameters).");
      const auto corners = split_and_trim(region_text, ':');
      check_input(corners.empty() || corners.size() == 2,
                  "`Region` in `" + where +
                    "` needs two corners 'x1, y1, z1 : x2, y2, z2' (it "
                    "is '" +
                    region_text + "').");
      for (unsigned int c = 0; c < corners.size(); ++c)
        {
          const auto numbers = split_and_trim(corners[c], ',');
          check_input(numbers.size() == dim,
                      "`Region` in `" + where + "`: each corner needs " + std::to_string(dim) +
                        " coordinates (it is '" + region_text + "').");
          for (unsigned int k = 0; k < dim; ++k)
            check_input(parse_number(numbers[k], (c == 0 ? low : high)[k]),
                        "`Region` in `" + where + "`: '" + numbers[k] + "' is not a number.");
        }
      has_region = !corners.empty();
    }

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<ParticleSystem<dim>>() != nullptr,
                  "The `grain motion` postprocessor in `List` of `subsection Postprocess` needs "
                  "grains: enable `subsection Particles`, or remove `grain motion` from `List`.");
    }

    void
    prepare(const SimulationContext<dim> &context) override
    {
      particles = context.template find<ParticleSystem<dim>>();
      if (particles == nullptr)
        return; // (check() says so)
      // x_ref and a flag (1: set), as properties of the grain
      reference = particles->layout().add("reference_position", dim, true);
      has_ref   = particles->layout().add("reference_set", 1, false);
    }

    void
    connect(const SimulationContext<dim> &context) override
    {
      up = upward(context.template find<FluidSolver<dim>>());
    }

    void
    execute(const SimulationContext<dim> &context) override
    {
      if (!bottom_given && !floor_known)
        {
          bottom      = lowest_height(context.triangulation, up, context.mpi_communicator);
          floor_known = true;
        }
      if (context.time.time < reference_time * (1 - 1e-12))
        return;
      // (z_b for the grains that take their reference now)
      const BedLevel     bed  = bed_level(*particles, up, bottom, context.mpi_communicator);
      const unsigned int slot = particles->diameter_slot();
      ExactSum           count, n_moved, distance;
      for (auto &particle : particles->handler())
        {
          auto              props = particle.get_properties();
          const Point<dim> &x     = particle.get_location();
          if (props[has_ref] == 0)
            {
              // The reference, and whether the grain is at the surface then: flag 2, else 1.
              for (unsigned int k = 0; k < dim; ++k)
                props[reference + k] = x[k];
              const bool surface = up * x >= bed.level - layer * bed.mean_diameter && in_region(x);
              props[has_ref]     = surface ? 2 : 1;
            }
          if (props[has_ref] != 2)
            continue;
          Point<dim> x_ref;
          for (unsigned int k = 0; k < dim; ++k)
            x_ref[k] = props[reference + k];
          const double moved_by = x.distance(x_ref);
          count += 1.;
          distance += moved_by;
          if (moved_by > moved * props[slot])
            n_moved += 1.;
        }
      std::vector<ExactSum> sums{count, n_moved, distance};
      ExactSum::reduce(sums, context.mpi_communicator);
      const double n = sums[0].value();
      values         = {n, n > 0 ? sums[1].value() / n : 0., n > 0 ? sums[2].value() / n : 0.};
    }

    void
    add_statistics(Statistics &statistics) const override
    {
      statistics.add_integer("surface_grains", static_cast<long long>(values[0]));
      statistics.add("moving_fraction", values[1]);
      statistics.add("surface_displacement", values[2]);
    }

    std::string
    save_state() const override
    {
      return save_numbers(values);
    }

    void
    load_state(const std::string &state) override
    {
      const std::vector<double> v = load_numbers(state);
      if (v.size() == values.size())
        values = v;
    }

  private:
    bool
    in_region(const Point<dim> &x) const
    {
      if (!has_region)
        return true;
      for (unsigned int k = 0; k < dim; ++k)
        if (x[k] < low[k] || x[k] > high[k])
          return false;
      return true;
    }

    double               reference_time = 0;
    double               moved          = 1;
    double               layer          = 1;
    bool                 bottom_given   = false;
    bool                 floor_known    = false;
    double               bottom         = 0;
    bool                 has_region     = false;
    Point<dim>           low, high;
    Tensor<1, dim>       up;
    ParticleSystem<dim> *particles = nullptr;
    unsigned int         reference = 0, has_ref = 0;
    std::vector<double>  values = std::vector<double>(3, 0.);
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::Postprocessor,
                      vofdem::GrainMotion,
                      "grain motion",
                      "Which grains of a bed's surface moved since `Reference time`: "
                      "surface_grains, moving_fraction (the fraction that moved more than "
                      "`Moved distance` diameters: the onset of motion) and "
                      "surface_displacement (see `subsection Grain motion`).")
