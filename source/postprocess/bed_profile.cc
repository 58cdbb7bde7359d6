// The `bed profile` postprocessor: the height of the grain bed's surface along x (and y).
#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <vofdem/core/grid_sum.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/statistics.h>
#include <vofdem/particles/particle_system.h>
#include <vofdem/postprocess/csv_file.h>
#include <vofdem/postprocess/postprocessor.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    /**
     * The part of a grain of radius r between the heights a and b above its centre
     * (-r <= a <= b <= r): the slab of a sphere in 3D, of a disc (per unit depth) in 2D,
     * the grain shapes of the void fraction. The antiderivative of the cross-section
     * pi (r^2 - s^2) in 3D, 2 sqrt(r^2 - s^2) in 2D.
     */
    template <int dim>
    double
    slab_of_grain(const double r, const double a, const double b)
    {
      const auto primitive = [r](const double s) {
        if constexpr (dim == 3)
          return M_PI * (r * r * s - s * s * s / 3);
        else
          {
            const double c = std::max(-1., std::min(1., s / r));
            return s * std::sqrt(std::max(0., r * r - s * s)) + r * r * std::asin(c);
          }
      };
      return primitive(b) - primitive(a);
    }
  } // namespace



  /**
   * h_b on columns of the domain (doc/models.md, "Bed profile"): the grains' solid fraction
   * in a window of `Window height` moved along each column in steps of a thin bin; the
   * bed surface is the highest height where it crosses `Solid fraction threshold`. The grain
   * volumes in each bin are sums on a grid that does not depend on the order of the grains
   * (GridSums), so the profile is the same bit for bit on any number of ranks and after a restart.
   */
  template <int dim>
  class BedProfile : public Postprocessor<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Bed profile");
      prm.declare_entry("Column width",
                        "0",
                        Patterns::Double(0.),
                        "Width of the columns along x (and y in 3D) on which h_b is computed "
                        "(m): the domain's extent along each axis is divided into the largest "
                        "number of equal columns not narrower than this. 0: twice the largest "
                        "diameter of `subsection Particles`.");
      prm.declare_entry("Window height",
                        "0",
                        Patterns::Double(0.),
                        "Height of the window in which the solid fraction is measured (m); "
                        "one period of a layered bed makes the fraction inside the bed steady. "
                        "0: the largest diameter of `subsection Particles`.");
      prm.declare_entry("Bins per window",
                        "8",
                        Patterns::Integer(1, 1000),
                        "The window moves up in steps of `Window height` / this; the height "
                        "is interpolated linearly between two steps.");
      prm.declare_entry("Solid fraction threshold",
                        "0.3",
                        Patterns::Double(0., 1.),
                        "The bed surface is the highest height where the solid fraction in "
                        "the window crosses this. Half the fraction inside the bed puts it at "
                        "the top of the top layer's grains: about 0.3 for a random bed of "
                        "spheres (3D), 0.4 of discs (2D).");
      prm.declare_entry("Scour metrics",
                        "false",
                        Patterns::Bool(),
                        "Also the scour and deposition relative to the profile of `Scour "
                        "reference time`, in statistics.csv: scour_depth_max (m: the largest "
                        "h_b,ref - h_b over the columns), scour_x_max (its column's centre x), "
                        "deposition_height_max and deposition_x_max (the largest h_b - "
                        "h_b,ref), eroded_volume and deposited_volume (m^3 of grains: the sums "
                        "over the columns of the grain volume each lost, or gained, since the "
                        "reference; a grain belongs to the column of its centre).");
      prm.declare_entry("Scour reference time",
                        "0",
                        Patterns::Double(0.),
                        "With `Scour metrics`: the first profile computed at or after this "
                        "time (s) is the reference (the initial bed at 0); the metrics are 0 "
                        "before it.");
      prm.declare_entry("Average over y",
                        "false",
                        Patterns::Bool(),
                        "3D: one column across the whole width in y at each x, so that "
                        "bed_profile.csv holds h_b(x) of the solid fraction averaged over y "
                        "(for thin slices such as the 3D weir). Ignored in 2D.");
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      prm.enter_subsection("Bed profile");
      column_width   = prm.get_double("Column width");
      window_height  = prm.get_double("Window height");
      bins_in_window = prm.get_integer("Bins per window");
      threshold      = prm.get_double("Solid fraction threshold");
      average_over_y = dim == 3 && prm.get_bool("Average over y");
      scour_metrics  = prm.get_bool("Scour metrics");
      reference_time = prm.get_double("Scour reference time");
      prm.leave_subsection();
      check_input(threshold > 0 && threshold < 1,
                  "`Solid fraction threshold` in `subsection Postprocess / subsection Bed "
                  "profile` must lie strictly between 0 and 1.");
    }

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<ParticleSystem<dim>>() != nullptr,
                  "The `bed profile` postprocessor in `List` of `subsection Postprocess` "
                  "needs grains: set `Enabled = true` in `subsection Particles`, or remove "
                  "`bed profile` from `List`.");
    }

    void
    open_files(const SimulationContext<dim> &context, const double keep_until_time) override
    {
      file.open(context.mpi_communicator,
                context.output_directory + "/bed_profile.csv",
                per_xy() ? "time,x,y,height" : "time,x,height",
                keep_until_time);
    }

    void
    execute(const SimulationContext<dim> &context) override;

    void
    add_statistics(Statistics &statistics) const override
    {
      statistics.add("bed_profile_mean", mean);
      statistics.add("bed_profile_min", minimum);
      statistics.add("bed_profile_max", maximum);
      if (scour_metrics)
        {
          statistics.add("scour_depth_max", scour[0]);
          statistics.add("scour_x_max", scour[1]);
          statistics.add("deposition_height_max", scour[2]);
          statistics.add("deposition_x_max", scour[3]);
          statistics.add("eroded_volume", scour[4]);
          statistics.add("deposited_volume", scour[5]);
        }
    }

    std::string
    save_state() const override
    {
      std::ostringstream out;
      out << std::hexfloat << mean << ' ' << minimum << ' ' << maximum;
      if (scour_metrics)
        {
          // the metrics, then the reference (its columns' heights and grain volumes)
          std::vector<double> state(scour.begin(), scour.end());
          state.push_back(have_reference ? reference_height.size() : -1.);
          state.insert(state.end(), reference_height.begin(), reference_height.end());
          state.insert(state.end(), reference_volume.begin(), reference_volume.end());
          out << ' ' << save_numbers(state);
        }
      return out.str();
    }

    void
    load_state(const std::string &state) override
    {
      std::istringstream in(state);
      std::string        a, b, c;
      in >> a >> b >> c;
      mean    = std::strtod(a.c_str(), nullptr); // (hexfloat)
      minimum = std::strtod(b.c_str(), nullptr);
      maximum = std::strtod(c.c_str(), nullptr);
      if (!scour_metrics)
        return;
      std::string rest;
      std::getline(in, rest);
      const std::vector<double> v = load_numbers(rest);
      AssertThrow(v.size() >= scour.size() + 1,
                  ExcMessage("The checkpoint's bed profile has no scour reference: it was "
                             "written without `Scour metrics`; restart with it off, or "
                             "start the run again."));
      std::copy(v.begin(), v.begin() + scour.size(), scour.begin());
      const double n = v[scour.size()];
      have_reference = n >= 0;
      if (have_reference)
        {
          const auto first = v.begin() + scour.size() + 1;
          const auto size  = static_cast<std::size_t>(n);
          AssertThrow(v.size() == scour.size() + 1 + 2 * size,
                      ExcMessage("The checkpoint's scour reference is damaged."));
          reference_height.assign(first, first + size);
          reference_volume.assign(first + size, first + 2 * size);
        }
    }

    std::vector<std::string>
    output_files() const override
    {
      return {"bed_profile.csv"};
    }

  private:
    /** Columns along x and y (3D without `Average over y`)? */
    bool
    per_xy() const
    {
      return dim == 3 && !average_over_y;
    }

    /** The box of the domain's vertices, over all ranks (the mesh does not move). */
    void
    find_domain(const SimulationContext<dim> &context);

    double       column_width   = 0;
    double       window_height  = 0;
    unsigned int bins_in_window = 8;
    double       threshold      = 0.3;
    bool         average_over_y = false;
    bool         scour_metrics  = false;
    double       reference_time = 0;

    CsvFile file;

    bool                  have_domain = false;
    std::array<double, 3> lower{}, upper{};
    std::vector<double>   heights;
    std::vector<double>   bin_volume;
    GridSums              sums{0};
    double                mean = 0, minimum = 0, maximum = 0;

    /** The reference profile of the scour metrics: each column's height and grain volume. */
    bool                have_reference = false;
    std::vector<double> reference_height, reference_volume;
    /** scour_depth_max, scour_x_max, deposition_height_max, deposition_x_max,
        eroded_volume, deposited_volume */
    std::array<double, 6> scour{};
  };



  template <int dim>
  void
  BedProfile<dim>::find_domain(const SimulationContext<dim> &context)
  {
    std::array<double, 2 * dim> extremes;
    std::fill(extremes.begin(), extremes.end(), std::numeric_limits<double>::max());
    for (const auto &cell : context.triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int v : cell->vertex_indices())
          for (unsigned int d = 0; d < dim; ++d)
            {
              extremes[d]       = std::min(extremes[d], cell->vertex(v)[d]);
              extremes[dim + d] = std::min(extremes[dim + d], -cell->vertex(v)[d]);
            }
    Utilities::MPI::min(ArrayView<const double>(extremes.data(), extremes.size()),
                        context.mpi_communicator,
                        ArrayView<double>(extremes.data(), extremes.size()));
    for (unsigned int d = 0; d < dim; ++d)
      {
        lower[d] = extremes[d];
        upper[d] = -extremes[dim + d];
      }
    have_domain = true;
  }



  template <int dim>
  void
  BedProfile<dim>::execute(const SimulationContext<dim> &context)
  {
    if (!have_domain)
      find_domain(context);
    const auto            &particles = *context.template find<ParticleSystem<dim>>();
    const auto            &handler   = particles.handler();
    const double           d_max     = particles.largest_diameter();
    const double           width     = column_width > 0 ? column_width : 2 * d_max;
    const double           window    = window_height > 0 ? window_height : d_max;
    const double           bin       = window / bins_in_window;
    constexpr unsigned int up        = dim - 1;

    // Columns: the largest number of equal columns not narrower than `width`.
    std::array<unsigned int, 2> n_columns{{1, 1}};
    std::array<double, 2>       column_size{{0, 1}};
    for (unsigned int d = 0; d < (per_xy() ? 2u : 1u); ++d)
      n_columns[d] = std::max(1u,
                              static_cast<unsigned int>(
                                std::floor((upper[d] - lower[d]) / width * (1 + 1e-12))));
    for (unsigned int d = 0; d < dim - 1; ++d)
      column_size[d] = (upper[d] - lower[d]) / n_columns[d];
    const unsigned int n_total = n_columns[0] * n_columns[1];
    // the column's horizontal area (its width in 2D: the grains are discs per unit depth)
    const double area = dim == 3 ? column_size[0] * column_size[1] : column_size[0];

    // The bins that grains reach, over all ranks: outside them the fraction is 0.
    const double z0      = lower[up];
    double       reach[] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    const unsigned int diameter = particles.diameter_slot();
    for (const auto &p : handler)
      {
        const double z = p.get_location()[up], r = 0.5 * p.get_properties()[diameter];
        reach[0] = std::min(reach[0], z - r);
        reach[1] = std::min(reach[1], -(z + r));
      }
    Utilities::MPI::min(ArrayView<const double>(reach, 2),
                        context.mpi_communicator,
                        ArrayView<double>(reach, 2));
    const bool any_grain = reach[0] <= -reach[1];
    long long  first_bin = 0, n_bins = 0;
    if (any_grain)
      {
        first_bin = std::max(0LL, static_cast<long long>(std::floor((reach[0] - z0) / bin)));
        n_bins    = static_cast<long long>(std::floor((-reach[1] - z0) / bin)) - first_bin + 1;
      }

    // Each grain's volume in each bin of its column (the column of its centre).
    sums.resize(n_total * n_bins);
    for (unsigned int s = 0; s < sums.size(); ++s)
      sums.terms(s).clear();
    for (const auto &p : handler)
      {
        const Point<dim> x = p.get_location();
        const double     r = 0.5 * p.get_properties()[diameter];
        // (a grain on the domain's last face belongs to the last column)
        std::array<unsigned int, 2> i{{0, 0}};
        for (unsigned int d = 0; d < (per_xy() ? 2u : 1u); ++d)
          i[d] = static_cast<unsigned int>(
            std::clamp(std::floor((x[d] - lower[d]) / column_size[d]), 0., n_columns[d] - 1.));
        const unsigned int c = i[0] + n_columns[0] * i[1];
        const double       z = x[up];
        const long long    j0 =
          std::max(first_bin, static_cast<long long>(std::floor((z - r - z0) / bin)));
        const long long j1 =
          std::min(first_bin + n_bins - 1, static_cast<long long>(std::floor((z + r - z0) / bin)));
        for (long long j = j0; j <= j1; ++j)
          {
            const double a = std::max(z0 + j * bin - z, -r);
            const double b = std::min(z0 + (j + 1) * bin - z, r);
            if (b > a)
              sums.terms(c * n_bins + (j - first_bin)).push_back(slab_of_grain<dim>(r, a, b));
          }
      }
    sums.reduce(context.mpi_communicator);

    // Each column: the windows k (bins k ... k + n - 1, centre z0 + k bin + window / 2)
    // inside the domain.
    const long long n = bins_in_window;
    const long long last_start =
      std::max(0LL,
               static_cast<long long>(std::floor((upper[up] - z0 - window) / bin * (1 + 1e-12))));
    heights.assign(n_total, z0);
    for (unsigned int c = 0; c < n_total && any_grain; ++c)
      {
        const auto fraction = [&](const long long k) {
          double v = 0;
          for (long long j = std::max(k, first_bin); j < std::min(k + n, first_bin + n_bins); ++j)
            v += sums.value(c * n_bins + (j - first_bin));
          return v / (area * window);
        };
        // From the top down: the highest window that reaches the threshold, and the one
        // above it (windows above every grain hold nothing).
        const long long lowest = std::max(0LL, first_bin - n + 1);
        double          above  = 0;
        for (long long k = std::min(last_start, first_bin + n_bins); k >= lowest; --k)
          {
            const double phi = fraction(k);
            if (phi >= threshold)
              {
                heights[c] =
                  k == last_start ? // the bed fills the column to the top
                    upper[up] :
                    z0 + k * bin + 0.5 * window + bin * (phi - threshold) / (phi - above);
                break;
              }
            above = phi;
          }
      }

    double total = 0;
    minimum      = std::numeric_limits<double>::max();
    maximum      = -std::numeric_limits<double>::max();
    for (const double h : heights)
      {
        total += h;
        minimum = std::min(minimum, h);
        maximum = std::max(maximum, h);
      }
    mean = total / n_total;

    if (scour_metrics)
      {
        // each column's grain volume (the sums are the same on every rank after reduce)
        std::vector<double> volume(n_total, 0.);
        for (unsigned int c = 0; c < n_total; ++c)
          for (long long j = 0; j < n_bins; ++j)
            volume[c] += sums.value(c * n_bins + j);
        if (!have_reference && context.time.time >= reference_time * (1 - 1e-12))
          {
            reference_height = heights;
            reference_volume = volume;
            have_reference   = true;
          }
        scour.fill(0.);
        if (have_reference)
          {
            AssertThrow(reference_height.size() == n_total,
                        ExcMessage("The bed profile's columns changed since the scour reference."));
            const auto x_of = [&](const unsigned int c) {
              return lower[0] + (c % n_columns[0] + 0.5) * column_size[0];
            };
            scour[1] = scour[3] = x_of(0);
            for (unsigned int c = 0; c < n_total; ++c)
              {
                const double change = heights[c] - reference_height[c];
                if (-change > scour[0])
                  {
                    scour[0] = -change;
                    scour[1] = x_of(c);
                  }
                if (change > scour[2])
                  {
                    scour[2] = change;
                    scour[3] = x_of(c);
                  }
                const double gained = volume[c] - reference_volume[c];
                (gained < 0 ? scour[4] : scour[5]) += std::abs(gained);
              }
          }
      }

    if (Utilities::MPI::this_mpi_process(context.mpi_communicator) == 0)
      {
        for (unsigned int iy = 0; iy < n_columns[1]; ++iy)
          for (unsigned int ix = 0; ix < n_columns[0]; ++ix)
            {
              std::string row = "," + csv_number(lower[0] + (ix + 0.5) * column_size[0]);
              if (per_xy())
                row += "," + csv_number(lower[1] + (iy + 0.5) * column_size[1]);
              row += "," + csv_number(heights[ix + n_columns[0] * iy]);
              file.add_row(context.time.time, row);
            }
        file.flush();
      }
  }
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::Postprocessor,
                      vofdem::BedProfile,
                      "bed profile",
                      "The bed surface height h_b(x) (2D; 3D with `Average over y`) or h_b(x, y) "
                      "(3D) from the grains' solid fraction, in bed_profile.csv, and its mean, "
                      "minimum and maximum over the columns as statistics (see "
                      "`subsection Bed profile`).")
