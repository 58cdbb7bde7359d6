// The water phase fraction (seed eq. 3): face fluxes made discretely conservative, upwind
// plus Zalesak-limited central and compression fluxes, mixture properties for the fluid.
#include <deal.II/base/bounding_box.h>
#include <deal.II/base/function_parser.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_dgq.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/fe_values_extractors.h>
#include <deal.II/fe/mapping.h>

#include <deal.II/grid/grid_tools.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <deal.II/numerics/data_out.h>

#include <vofdem/adaptivity/refinement_indicator.h>
#include <vofdem/core/exact_sum.h>
#include <vofdem/core/function.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/core/statistics.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/vof/phase_fraction.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <sstream>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    const std::string where = "subsection VOF";

    /** How the phase-fraction fluxes treat a boundary, from its `Fluid` condition. */
    enum class FaceKind : unsigned char
    {
      interior,
      wall,  // no-slip, weak no-slip, slip: no flux
      fixed, // velocity: the flux of the velocity as it is
      open   // outflow, pressure: the flux may be corrected for continuity
    };

    constexpr unsigned int none = numbers::invalid_unsigned_int;

    /** Is the parsed expression a plain number? Then it is returned in `value`. */
    bool
    constant_expression(const std::string &expression, double &value)
    {
      const std::string text = trim(expression);
      char             *end  = nullptr;
      value                  = std::strtod(text.c_str(), &end);
      return !text.empty() && end != nullptr && *end == '\0';
    }
  } // namespace

  template <int dim>
  struct PhaseFraction<dim>::Data
  {
    Data(const SimulationContext<dim> &context)
        : fe(0)
        , dof_handler(context.triangulation)
        , mapping(&context.mapping)
        , fe_smooth(1)
        , smooth_dofs(context.triangulation)
    {}

    FE_DGQ<dim>     fe;
    DoFHandler<dim> dof_handler;
    IndexSet        owned, relevant;
    using Vector = LinearAlgebra::distributed::Vector<double>;
    /** alpha_1 and the cell's fluid volume W (m^dim), the scheme's state (for checkpoints). */
    Vector alpha_vector, volume_vector, scratch;

    // parameters
    bool   use_fluid = true;
    double rho_water = 1000, rho_air = 1, mu_water = 1e-3, mu_air = 1.8e-5;
    double compression = 1, max_courant = 0.5, tolerance = 1e-12;
    std::unique_ptr<FunctionParser<dim>>   velocity, void_fraction, initial, exact;
    bool                                   constant_void_fraction = true;
    double                                 void_fraction_value    = 1;
    std::map<types::boundary_id, FaceKind> boundary_kind;
    std::map<types::boundary_id, std::unique_ptr<FunctionParser<dim>>> boundary_alpha;
    types::boundary_id front_boundary = numbers::invalid_boundary_id;
    double             front_origin   = 0;
    // `Surface elevation points`: the horizontal coordinates of each vertical probe line,
    // and per mesh the owned cells whose bounding box it crosses
    std::vector<std::array<double, 2>>     elevation_points;
    std::vector<std::vector<unsigned int>> elevation_cells;
    FluidSolver<dim>                      *fluid = nullptr;

    // per active cell (owned and ghost; artificial cells unused)
    std::vector<unsigned int> owned_cells, ghost_cells;
    std::vector<unsigned int> local_index; // into the distributed vectors
    std::vector<typename DoFHandler<dim>::active_cell_iterator> cells;
    std::vector<types::global_dof_index>                        dof;
    std::vector<double>                                         cell_volume; // |K|
    std::vector<Point<dim>>                                     centroid;
    std::vector<char>   on_front;            // has a face on the front boundary
    std::vector<double> alpha, fluid_volume; // alpha_1, W
    bool                exact_steady = false;
    std::vector<double> exact_mean;
    std::vector<double> new_volume, low, alpha_max, alpha_min, p_plus, p_minus, r_plus, r_minus,
      water, phi;
    std::vector<Tensor<1, dim>> gradient;

    // per face (each face touching a locally owned cell once, oriented from K to L; K is
    // the finer side, or the smaller CellId on one level)
    struct Face
    {
      unsigned int       K = none, L = none; // active cell indices; L = none on the boundary
      unsigned char      face_no = 0;        // of K
      FaceKind           kind    = FaceKind::interior;
      bool               K_owned = false, L_owned = false;
      double             area = 0, coefficient = 0; // |S|, |S| / distance (correction)
      Tensor<1, dim>     normal;                    // mean unit normal, K to L
      types::boundary_id boundary       = numbers::invalid_boundary_id;
      const FunctionParser<dim> *inflow = nullptr; // `Phase fraction` of the boundary
    };
    std::vector<Face>   faces;
    std::vector<double> flux, corrected, alpha_in, antidiffusive;

    // continuity correction: graph Laplacian of the cells
    TrilinosWrappers::SparseMatrix    laplacian;
    TrilinosWrappers::PreconditionAMG amg;
    bool                              singular = false, matrix_ready = false;
    TrilinosWrappers::MPI::Vector     rhs, solution;
    unsigned int                      correction_iterations = 0;
    double                            continuity_error      = 0; // max |W - int alpha_f| / |K|
    unsigned int                      subcycles             = 0;
    double                            initial_water = -1, boundary_outflow = 0;

    // surface tension (CSF): a continuous Q1 copy of alpha_1 (lumped L2 projection of the
    // cell values, `Curvature smoothing` times), its unit normal projected the same way,
    // and per cell the force sigma kappa grad(alpha~) at the centre
    double                      sigma     = 0;
    unsigned int                smoothing = 1;
    bool                        bubble    = false;
    const Mapping<dim>         *mapping   = nullptr;
    FE_Q<dim>                   fe_smooth;
    DoFHandler<dim>             smooth_dofs;
    AffineConstraints<double>   smooth_constraints;
    IndexSet                    smooth_owned, smooth_relevant;
    Vector                      lumped_mass, smooth, work;
    std::vector<Vector>         normal;
    std::vector<Tensor<1, dim>> capillary_force; // per active cell
    std::vector<double>         curvature;       // per active cell
    double                      h_min = 0;
    /** For the fluid's quadrature points: grad alpha~ there (QGauss(m), m^dim points). */
    mutable std::unique_ptr<FEValues<dim>> force_values;
    mutable std::vector<Tensor<1, dim>>    force_gradient;

    // mesh changes and checkpoints
    std::unique_ptr<parallel::distributed::SolutionTransfer<dim, Vector>> transfer;
    Vector                                                                transfer_q, transfer_w;

    /** Owned values of `values` (stride `stride`, component `c`) to the ghost cells. */
    void
    exchange(double *values, const unsigned int stride, const unsigned int c)
    {
      for (const unsigned int k : owned_cells)
        scratch.local_element(local_index[k]) = values[stride * k + c];
      scratch.update_ghost_values();
      for (const unsigned int k : ghost_cells)
        values[stride * k + c] = scratch.local_element(local_index[k]);
    }

    void
    exchange(std::vector<double> &values)
    {
      exchange(values.data(), 1, 0);
    }

    void
    exchange(std::vector<Tensor<1, dim>> &values)
    {
      for (unsigned int c = 0; c < dim; ++c)
        exchange(reinterpret_cast<double *>(values.data()), dim, c);
    }

    double
    density(const double a) const
    {
      return a * rho_water + (1 - a) * rho_air;
    }

    double
    viscosity(const double a) const
    {
      return a * mu_water + (1 - a) * mu_air;
    }
  };

  static_assert(sizeof(Tensor<1, 3>) == 3 * sizeof(double), "Tensor layout");



  namespace
  {
    /** The fluid's coefficients from alpha_1: mixture density and viscosity (cell values). */
    template <int dim, typename Data>
    class MixtureCoefficients : public CoefficientSource<dim>
    {
    public:
      MixtureCoefficients(const Data &data)
          : data(data)
      {}

      void
      fill(const unsigned int             active_cell_index,
           const std::vector<Point<dim>> &points,
           FluidCoefficients<dim>        &coefficients) const override
      {
        const double a   = std::clamp(data.alpha[active_cell_index], 0., 1.);
        const double rho = data.density(a), mu = data.viscosity(a);
        for (unsigned int q = 0; q < coefficients.density.size(); ++q)
          {
            coefficients.density[q]            = rho;
            coefficients.viscosity[q]          = mu;
            coefficients.viscosity_gradient[q] = Tensor<1, dim>();
          }
        if (data.sigma > 0)
          add_capillary_force(active_cell_index, points, coefficients);
      }

    private:
      /**
       * sigma kappa_K grad(alpha~)(x_q): with grad alpha~ of the continuous alpha~ at the
       * points (the fluid's Gauss points, recognised by their number and position), the
       * force is a gradient of a field in the pressure space where kappa is uniform, so
       * the pressure can balance it (balanced force). At other points: the centre value.
       */
      void
      add_capillary_force(const unsigned int             k,
                          const std::vector<Point<dim>> &points,
                          FluidCoefficients<dim>        &coefficients) const
      {
        const unsigned int n = points.size();
        const unsigned int m = std::lround(std::pow(double(n), 1. / dim));
        if (!data.force_values || data.force_values->n_quadrature_points != n)
          {
            data.force_values.reset();
            if (Utilities::fixed_power<dim>(m) == n)
              data.force_values =
                std::make_unique<FEValues<dim>>(*data.mapping,
                                                data.fe_smooth,
                                                QGauss<dim>(m),
                                                update_gradients | update_quadrature_points);
            data.force_gradient.resize(n);
          }
        bool at_gauss_points = false;
        if (data.force_values)
          {
            const auto                                          &c = data.cells[k];
            const typename DoFHandler<dim>::active_cell_iterator cell(
              &data.smooth_dofs.get_triangulation(),
              c->level(),
              c->index(),
              &data.smooth_dofs);
            data.force_values->reinit(cell);
            at_gauss_points =
              (data.force_values->quadrature_point(0) - points[0]).norm() <= 1e-10 * data.h_min;
            if (at_gauss_points)
              data.force_values->get_function_gradients(data.smooth, data.force_gradient);
          }
        for (unsigned int q = 0; q < n; ++q)
          coefficients.force[q] += at_gauss_points ?
                                     data.sigma * data.curvature[k] * data.force_gradient[q] :
                                     data.capillary_force[k];
      }

    private:
      const Data &data;
    };
  } // namespace



  template <int dim>
  PhaseFraction<dim>::PhaseFraction(const SimulationContext<dim> &context)
      : context(context)
      , data(std::make_unique<Data>(context))
  {}



  template <int dim>
  PhaseFraction<dim>::~PhaseFraction() = default;



  template <int dim>
  void
  PhaseFraction<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("VOF");
    prm.declare_entry("Enabled",
                      "false",
                      Patterns::Bool(),
                      "Transport the water phase fraction alpha_1 (seed eq. 3) and give the "
                      "fluid the mixture density and viscosity (doc/models.md).");
    prm.declare_entry("Velocity",
                      "fluid",
                      Patterns::Selection("fluid|function"),
                      "`fluid`: transport with the velocity of `subsection Fluid`; "
                      "`function`: with `subsection Velocity` (tests of the transport alone).");
    prm.declare_entry("Water density", "1000", Patterns::Double(), "rho_w (kg/m^3), > 0.");
    prm.declare_entry("Air density", "1", Patterns::Double(), "rho_a (kg/m^3), > 0.");
    prm.declare_entry("Water viscosity", "1e-3", Patterns::Double(), "mu_w (Pa s), > 0.");
    prm.declare_entry("Air viscosity", "1.8e-5", Patterns::Double(), "mu_a (Pa s), > 0.");
    prm.declare_entry("Compression coefficient",
                      "1",
                      Patterns::Double(),
                      "c_alpha >= 0 of the compression velocity u_c = c_alpha |u| n (seed "
                      "eq. 3); 0 switches the sharpening off.");
    prm.declare_entry("Maximum Courant number",
                      "0.5",
                      Patterns::Double(),
                      "Courant number dt sum(outflux) / fluid volume of a cell, in (0, 1): "
                      "a fluid step above it is split into equal VOF sub-steps.");
    prm.declare_entry("Surface tension coefficient",
                      "0",
                      Patterns::Double(),
                      "sigma (N/m) >= 0 of the continuum surface force sigma kappa grad(alpha) "
                      "(Brackbill et al. 1992); 0: none. Adds the capillary time-step limit "
                      "dt <= sqrt((rho_w + rho_a) h^3 / (4 pi sigma)).");
    prm.declare_entry("Curvature smoothing",
                      "1",
                      Patterns::Integer(1, 10),
                      "Passes of cell average -> lumped Q1 projection that smooth alpha_1 "
                      "before its normal and curvature are taken.");
    prm.declare_entry("Bubble statistics",
                      "false",
                      Patterns::Bool(),
                      "Columns of the air region (alpha_1 < 1): bubble_area, its centre "
                      "bubble_center_y (the last coordinate), rise_velocity (the mean of u "
                      "there), circularity (perimeter of the circle of equal area over the "
                      "perimeter: in 2D the length of the 0.5 contour of the Q1 projection "
                      "alpha~, in 3D int |grad alpha~|).");
    prm.declare_entry("Continuity tolerance",
                      "1e-12",
                      Patterns::Double(),
                      "Relative tolerance of the CG solve that makes the face fluxes satisfy "
                      "continuity cell by cell (the water volume is conserved to about it).");
    prm.declare_entry("Front boundary",
                      "",
                      Patterns::Anything(),
                      "Boundary along which `front_position` is measured (the alpha_1 = 0.5 "
                      "crossing farthest in +x, interpolated between cell centres); empty: "
                      "no front.");
    prm.declare_entry("Front origin",
                      "0",
                      Patterns::Double(),
                      "x of the wall the front is measured from (m).");
    prm.declare_entry("Surface elevation points",
                      "",
                      Patterns::Anything(),
                      "Vertical lines along which the free-surface elevation is written "
                      "(columns surface_elevation_1, _2, ...: the highest alpha_1 = 0.5 "
                      "crossing, water below, interpolated between the centres of the cells "
                      "the line passes): x in 2D, `x, y` in 3D, separated by `;`; empty: "
                      "none.");
    prm.enter_subsection("Initial phase fraction");
    declare_function(prm, "0", "alpha_1 at t = 0, in [0, 1] (1 water, 0 air).");
    prm.leave_subsection();
    prm.declare_entry("Compare with exact",
                      "false",
                      Patterns::Bool(),
                      "Report `phase_fraction_error_l1`, the L1 distance int |alpha_1 - "
                      "alpha_exact| of the cell averages to `subsection Exact phase fraction`.");
    prm.enter_subsection("Exact phase fraction");
    declare_function(prm, "0", "alpha_1(x, t) exact, for `Compare with exact`.");
    prm.leave_subsection();
    prm.enter_subsection("Velocity");
    declare_function(prm, dim == 2 ? "0; 0" : "0; 0; 0", "u(x, t) of `Velocity = function`.");
    prm.leave_subsection();
    prm.enter_subsection("Void fraction");
    declare_function(prm,
                     "1",
                     "alpha_f(x, t) of `Velocity = function` (the pair must satisfy "
                     "d alpha_f/dt + div(alpha_f u) = 0 for alpha_1 to stay in [0, 1]).");
    prm.leave_subsection();
    prm.leave_subsection();
  }



  template <int dim>
  void
  PhaseFraction<dim>::declare_boundary_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Phase fraction");
    declare_function(prm,
                     "0",
                     "alpha_1 of what flows in through this boundary (1 water, 0 air; e.g. "
                     "`if(y < 0.157, 1, 0)` for an inlet water level).");
    prm.leave_subsection();
  }



  template <int dim>
  bool
  PhaseFraction<dim>::enabled(ParameterHandler &prm)
  {
    return subsection_enabled(prm, "VOF");
  }



  template <int dim>
  void
  PhaseFraction<dim>::parse_parameters(ParameterHandler &prm)
  {
    auto &d = *data;
    prm.enter_subsection("VOF");
    d.use_fluid         = prm.get("Velocity") == "fluid";
    const auto positive = [&](const std::string &entry) {
      return get_positive(prm, entry, where);
    };
    d.rho_water   = positive("Water density");
    d.rho_air     = positive("Air density");
    d.mu_water    = positive("Water viscosity");
    d.mu_air      = positive("Air viscosity");
    d.compression = prm.get_double("Compression coefficient");
    check_input(d.compression >= 0,
                "`Compression coefficient` in `" + where + "` is " +
                  prm.get("Compression coefficient") +
                  ": it must be >= 0 (0 switches the interface compression off; 1 is usual).");
    d.max_courant = prm.get_double("Maximum Courant number");
    check_input(d.max_courant > 0 && d.max_courant < 1,
                "`Maximum Courant number` in `" + where +
                  "` must lie in (0, 1) for the "
                  "phase fraction to stay bounded; 0.5 is usual.");
    d.tolerance = positive("Continuity tolerance");
    d.sigma     = prm.get_double("Surface tension coefficient");
    check_input(d.sigma >= 0,
                "`Surface tension coefficient` in `" + where + "` is " +
                  prm.get("Surface tension coefficient") + ": it must be >= 0 (N/m).");
    d.smoothing             = prm.get_integer("Curvature smoothing");
    d.bubble                = prm.get_bool("Bubble statistics");
    const std::string front = trim(prm.get("Front boundary"));
    if (!front.empty())
      d.front_boundary = context.boundaries.id(front, "Front boundary` in `" + where);
    d.front_origin = prm.get_double("Front origin");
    d.elevation_points.clear();
    for (const auto &item : split_and_trim(prm.get("Surface elevation points"), ';'))
      {
        const auto            numbers = split_and_trim(item, ',');
        std::array<double, 2> point{{0., 0.}};
        bool                  good = numbers.size() == dim - 1;
        for (unsigned int c = 0; good && c < dim - 1; ++c)
          {
            char *end = nullptr;
            point[c]  = std::strtod(numbers[c].c_str(), &end);
            good      = end != numbers[c].c_str() && *end == '\0' && std::isfinite(point[c]);
          }
        check_input(good,
                    "`Surface elevation points` in `" + where + "`: '" + item + "' is not " +
                      (dim == 2 ? "an x coordinate" : "a pair `x, y`") +
                      " (the lines are vertical; separate them with `;`).");
        d.elevation_points.push_back(point);
      }
    prm.enter_subsection("Initial phase fraction");
    d.initial = parse_function<dim>(prm, 1, where + " / subsection Initial phase fraction");
    prm.leave_subsection();
    if (prm.get_bool("Compare with exact"))
      {
        prm.enter_subsection("Exact phase fraction");
        d.exact = parse_function<dim>(prm, 1, where + " / subsection Exact phase fraction");
        const std::string expression = " " + prm.get("Function expression") + " ";
        d.exact_steady               = true;
        for (std::size_t i = 1; i + 1 < expression.size(); ++i)
          if (expression[i] == 't' && !std::isalnum(expression[i - 1]) &&
              expression[i - 1] != '_' && !std::isalnum(expression[i + 1]) &&
              expression[i + 1] != '_')
            d.exact_steady = false;
        prm.leave_subsection();
      }
    prm.enter_subsection("Velocity");
    d.velocity = parse_function<dim>(prm, dim, where + " / subsection Velocity");
    prm.leave_subsection();
    prm.enter_subsection("Void fraction");
    d.void_fraction = parse_function<dim>(prm, 1, where + " / subsection Void fraction");
    d.constant_void_fraction =
      constant_expression(prm.get("Function expression"), d.void_fraction_value);
    check_input(!d.use_fluid || (d.constant_void_fraction && d.void_fraction_value == 1),
                "`subsection Void fraction` in `" + where +
                  "` is for `Velocity = "
                  "function`; with the fluid's velocity alpha_f comes from the fluid.");
    check_input(!d.constant_void_fraction || d.void_fraction_value > 0,
                "`subsection Void fraction` in `" + where + "` must be > 0.");
    prm.leave_subsection();
    prm.leave_subsection();

    // Boundaries: the kind of flux from the `Fluid` condition, the inflow phase fraction.
    prm.enter_subsection("Boundary conditions");
    for (const auto &[id, boundary_name] : context.boundaries.names)
      {
        const std::string here = "subsection Boundary conditions / subsection " + boundary_name;
        prm.enter_subsection(boundary_name);
        const std::string type = prm.get("Fluid");
        check_input(type != "unset",
                    "Boundary '" + boundary_name +
                      "' has no fluid condition, which the phase fraction needs to know "
                      "whether water can cross it: set `Fluid = no-slip|weak no-slip|velocity|"
                      "slip|outflow|pressure` in `" +
                      here + "`.");
        d.boundary_kind[id] = (type == "no-slip" || type == "weak no-slip" || type == "slip") ?
                                FaceKind::wall :
                              type == "velocity" ? FaceKind::fixed :
                                                   FaceKind::open;
        prm.enter_subsection("Phase fraction");
        d.boundary_alpha[id] = parse_function<dim>(prm, 1, here + " / subsection Phase fraction");
        prm.leave_subsection();
        prm.leave_subsection();
      }
    prm.leave_subsection();
  }



  template <int dim>
  void
  PhaseFraction<dim>::attach_fluid(FluidSolver<dim> &fluid)
  {
    data->fluid = &fluid;
    fluid.add_coefficient_source(std::make_shared<MixtureCoefficients<dim, Data>>(*data));
  }



  template <int dim>
  dealii::types::global_dof_index
  PhaseFraction<dim>::n_dofs() const
  {
    return data->dof_handler.n_dofs();
  }



  template <int dim>
  void
  PhaseFraction<dim>::setup_dofs()
  {
    auto &d    = *data;
    auto &tria = context.triangulation;
    d.dof_handler.distribute_dofs(d.fe);
    d.owned = d.dof_handler.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(d.dof_handler, d.relevant);
    d.alpha_vector.reinit(d.owned, d.relevant, context.mpi_communicator);
    d.volume_vector.reinit(d.owned, d.relevant, context.mpi_communicator);
    d.scratch.reinit(d.owned, d.relevant, context.mpi_communicator);

    const unsigned int n = tria.n_active_cells();
    d.owned_cells.clear();
    d.ghost_cells.clear();
    d.local_index.assign(n, none);
    d.dof.assign(n, numbers::invalid_dof_index);
    d.cells.assign(n, typename DoFHandler<dim>::active_cell_iterator());
    d.cell_volume.assign(n, 0.);
    d.centroid.assign(n, Point<dim>());
    d.on_front.assign(n, 0);
    for (auto *v : {&d.alpha,
                    &d.fluid_volume,
                    &d.new_volume,
                    &d.low,
                    &d.alpha_max,
                    &d.alpha_min,
                    &d.p_plus,
                    &d.p_minus,
                    &d.r_plus,
                    &d.r_minus,
                    &d.water,
                    &d.phi})
      v->assign(n, 0.);
    d.gradient.assign(n, Tensor<1, dim>());
    d.exact_mean.clear(); // the cache of the exact solution belongs to the old mesh

    // Cells: volumes and centroids with the scene's mapping.
    const QGauss<dim>                    quadrature(3);
    FEValues<dim>                        fe_values(context.mapping,
                            d.fe,
                            quadrature,
                            update_JxW_values | update_quadrature_points);
    std::vector<types::global_dof_index> index(1);
    for (const auto &cell : d.dof_handler.active_cell_iterators())
      {
        if (cell->is_artificial())
          continue;
        const unsigned int k = cell->active_cell_index();
        cell->get_dof_indices(index);
        d.cells[k]       = cell;
        d.dof[k]         = index[0];
        d.local_index[k] = d.scratch.get_partitioner()->global_to_local(index[0]);
        (cell->is_locally_owned() ? d.owned_cells : d.ghost_cells).push_back(k);
        fe_values.reinit(cell);
        double     volume = 0;
        Point<dim> moment;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            volume += fe_values.JxW(q);
            moment += fe_values.JxW(q) * fe_values.quadrature_point(q);
          }
        d.cell_volume[k] = volume;
        d.centroid[k]    = moment / volume;
        for (const unsigned int f : cell->face_indices())
          if (cell->at_boundary(f) && cell->face(f)->boundary_id() == d.front_boundary)
            d.on_front[k] = 1;
      }

    // The owned cells each elevation line passes (by bounding box, half-open in the
    // horizontal directions so that a line on a face counts one column of cells).
    d.elevation_cells.assign(d.elevation_points.size(), {});
    for (const unsigned int k : d.owned_cells)
      {
        const BoundingBox<dim> box = d.cells[k]->bounding_box();
        for (unsigned int e = 0; e < d.elevation_points.size(); ++e)
          {
            bool inside = true;
            for (unsigned int c = 0; c < dim - 1; ++c)
              inside = inside && box.get_boundary_points().first[c] <= d.elevation_points[e][c] &&
                       d.elevation_points[e][c] < box.get_boundary_points().second[c];
            if (inside)
              d.elevation_cells[e].push_back(k);
          }
      }
    for (unsigned int e = 0; e < d.elevation_points.size(); ++e)
      {
        const unsigned int found =
          Utilities::MPI::sum(static_cast<unsigned int>(d.elevation_cells[e].size()),
                              context.mpi_communicator);
        std::ostringstream where;
        where << d.elevation_points[e][0];
        if (dim == 3)
          where << ", " << d.elevation_points[e][1];
        check_input(found > 0,
                    "`Surface elevation points` in `subsection VOF`: the line at " + where.str() +
                      " passes no cell of the mesh; give lines inside the domain.");
      }

    // Faces, each once.
    d.faces.clear();
    const QGauss<dim - 1> face_quadrature(3);
    FEFaceValues<dim>     face_values(context.mapping,
                                  d.fe,
                                  face_quadrature,
                                  update_JxW_values | update_normal_vectors |
                                    update_quadrature_points);
    unsigned int          n_open = 0;
    for (const auto &cell : d.dof_handler.active_cell_iterators())
      {
        if (cell->is_artificial())
          continue;
        for (const unsigned int f : cell->face_indices())
          {
            typename Data::Face face;
            face.K       = cell->active_cell_index();
            face.face_no = f;
            face.K_owned = cell->is_locally_owned();
            if (cell->at_boundary(f))
              {
                if (!face.K_owned)
                  continue;
                face.boundary = cell->face(f)->boundary_id();
                face.kind     = d.boundary_kind.at(face.boundary);
                face.inflow   = d.boundary_alpha.at(face.boundary).get();
                if (face.kind == FaceKind::open)
                  ++n_open;
              }
            else
              {
                const auto neighbor = cell->neighbor(f);
                if (neighbor->has_children() || neighbor->is_artificial())
                  continue;
                const bool canonical =
                  cell->neighbor_is_coarser(f) ||
                  (neighbor->level() == cell->level() && cell->id() < neighbor->id());
                if (!canonical)
                  continue;
                face.L       = neighbor->active_cell_index();
                face.L_owned = neighbor->is_locally_owned();
                if (!face.K_owned && !face.L_owned)
                  continue;
              }
            face_values.reinit(cell, f);
            Point<dim> center;
            for (unsigned int q = 0; q < face_quadrature.size(); ++q)
              {
                face.area += face_values.JxW(q);
                face.normal += face_values.JxW(q) * face_values.normal_vector(q);
                center += face_values.JxW(q) * face_values.quadrature_point(q);
              }
            face.normal /= face.normal.norm();
            center /= face.area;
            const double distance = face.L == none ?
                                      std::abs((center - d.centroid[face.K]) * face.normal) :
                                      (d.centroid[face.L] - d.centroid[face.K]).norm();
            face.coefficient      = face.area / distance;
            d.faces.push_back(face);
          }
      }
    const unsigned int n_faces = d.faces.size();
    for (auto *v : {&d.flux, &d.corrected, &d.alpha_in, &d.antidiffusive})
      v->assign(n_faces, 0.);
    d.singular     = Utilities::MPI::sum(n_open, context.mpi_communicator) == 0;
    d.matrix_ready = false;

    double h = std::numeric_limits<double>::max();
    for (const unsigned int k : d.owned_cells)
      h = std::min(h, std::pow(d.cell_volume[k], 1. / dim));
    d.h_min = Utilities::MPI::min(h, context.mpi_communicator);
    d.capillary_force.assign(n, Tensor<1, dim>());
    d.curvature.assign(n, 0.);
    if (d.sigma > 0 || d.bubble)
      {
        d.smooth_dofs.distribute_dofs(d.fe_smooth);
        d.smooth_owned = d.smooth_dofs.locally_owned_dofs();
        DoFTools::extract_locally_relevant_dofs(d.smooth_dofs, d.smooth_relevant);
        d.smooth_constraints.clear();
        d.smooth_constraints.reinit(d.smooth_relevant);
        DoFTools::make_hanging_node_constraints(d.smooth_dofs, d.smooth_constraints);
        d.smooth_constraints.close();
        for (auto *v : {&d.lumped_mass, &d.smooth, &d.work})
          v->reinit(d.smooth_owned, d.smooth_relevant, context.mpi_communicator);
        d.normal.resize(dim);
        for (auto &v : d.normal)
          v.reinit(d.smooth_owned, d.smooth_relevant, context.mpi_communicator);
        // the lumped mass: int phi_i
        const QGauss<dim>                    quadrature(2);
        FEValues<dim>                        values(context.mapping,
                             d.fe_smooth,
                             quadrature,
                             update_values | update_JxW_values);
        std::vector<types::global_dof_index> indices(d.fe_smooth.n_dofs_per_cell());
        dealii::Vector<double>               local(d.fe_smooth.n_dofs_per_cell());
        for (const auto &cell : d.smooth_dofs.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              values.reinit(cell);
              local = 0;
              for (unsigned int q = 0; q < quadrature.size(); ++q)
                for (unsigned int i = 0; i < local.size(); ++i)
                  local[i] += values.shape_value(i, q) * values.JxW(q);
              cell->get_dof_indices(indices);
              d.smooth_constraints.distribute_local_to_global(local, indices, d.lumped_mass);
            }
        d.lumped_mass.compress(VectorOperation::add);
      }
  }



  namespace
  {
    /** Fill the graph Laplacian of the continuity correction and its AMG preconditioner. */
    template <typename Data>
    void
    build_correction(Data &d, const MPI_Comm comm)
    {
      TrilinosWrappers::SparsityPattern pattern(d.owned, d.owned, d.relevant, comm);
      const types::global_dof_index     pinned = 0;
      const bool pin = d.singular && d.owned.n_elements() > 0 && d.owned.is_element(pinned);
      const auto add = [&](const types::global_dof_index i, const types::global_dof_index j) {
        if (d.owned.is_element(i))
          pattern.add(i, j);
      };
      for (const auto &face : d.faces)
        {
          const auto i = d.dof[face.K];
          add(i, i);
          if (face.L != none)
            {
              const auto j = d.dof[face.L];
              add(i, j);
              add(j, i);
              add(j, j);
            }
        }
      if (pin)
        pattern.add(pinned, pinned);
      pattern.compress();
      d.laplacian.reinit(pattern);
      const auto skip = [&](const types::global_dof_index i, const types::global_dof_index j) {
        return d.singular && (i == pinned || j == pinned);
      };
      const auto enter =
        [&](const types::global_dof_index i, const types::global_dof_index j, const double v) {
          if (d.owned.is_element(i) && !skip(i, j))
            d.laplacian.add(i, j, v);
        };
      for (const auto &face : d.faces)
        {
          const double c = face.coefficient;
          const auto   i = d.dof[face.K];
          if (face.L == none)
            {
              if (face.kind == FaceKind::open)
                enter(i, i, c);
            }
          else
            {
              const auto j = d.dof[face.L];
              enter(i, i, c);
              enter(i, j, -c);
              enter(j, j, c);
              enter(j, i, -c);
            }
        }
      if (pin)
        d.laplacian.add(pinned, pinned, 1.);
      d.laplacian.compress(VectorOperation::add);
      TrilinosWrappers::PreconditionAMG::AdditionalData amg;
      amg.elliptic              = true;
      amg.higher_order_elements = false;
      amg.smoother_sweeps       = 2;
      d.amg.initialize(d.laplacian, amg);
      d.rhs.reinit(d.owned, comm);
      d.solution.reinit(d.owned, comm);
      d.matrix_ready = true;
    }
  } // namespace



  namespace
  {
    /**
     * Lumped L2 projection onto Q1 of a field that `fill(cell, fe_values, values)` gives at
     * the quadrature points of each owned cell; hanging nodes constrained; with ghosts.
     */
    template <int dim, typename Data, typename Fill>
    void
    project_lumped(Data                  &d,
                   const Mapping<dim>    &mapping,
                   const Fill            &fill,
                   typename Data::Vector &result,
                   const UpdateFlags      flags)
    {
      const QGauss<dim>                    quadrature(2);
      FEValues<dim>                        fe_values(mapping,
                              d.fe_smooth,
                              quadrature,
                              flags | update_values | update_JxW_values);
      std::vector<types::global_dof_index> indices(d.fe_smooth.n_dofs_per_cell());
      dealii::Vector<double>               local(d.fe_smooth.n_dofs_per_cell());
      std::vector<double>                  at_q(quadrature.size());
      result.zero_out_ghost_values();
      result = 0;
      for (const auto &cell : d.smooth_dofs.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            fill(cell, fe_values, at_q);
            local = 0;
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              for (unsigned int i = 0; i < local.size(); ++i)
                local[i] += at_q[q] * fe_values.shape_value(i, q) * fe_values.JxW(q);
            cell->get_dof_indices(indices);
            d.smooth_constraints.distribute_local_to_global(local, indices, result);
          }
      result.compress(VectorOperation::add);
      for (unsigned int i = 0; i < result.locally_owned_size(); ++i)
        if (d.lumped_mass.local_element(i) > 0)
          result.local_element(i) /= d.lumped_mass.local_element(i);
      d.smooth_constraints.distribute(result);
      result.update_ghost_values();
    }

    /**
     * The continuum surface force sigma kappa grad(alpha~) of each owned cell at its
     * centre: alpha~ the lumped Q1 projection of the cell values (repeated `Curvature
     * smoothing` times through cell averages), n = grad alpha~ / |grad alpha~| projected
     * the same way per component, kappa = -div n.
     */
    template <int dim, typename Data>
    void
    compute_capillary_force(Data &d, const Mapping<dim> &mapping)
    {
      if (d.sigma <= 0)
        return;
      using Cell                     = typename DoFHandler<dim>::active_cell_iterator;
      std::vector<double> cell_value = d.alpha;
      for (unsigned int pass = 0; pass < d.smoothing; ++pass)
        {
          if (pass > 0)
            {
              // cell averages of the previous alpha~ (owned cells; ghosts exchanged)
              const QGauss<dim>   quadrature(2);
              FEValues<dim>       fe_values(mapping,
                                      d.fe_smooth,
                                      quadrature,
                                      update_values | update_JxW_values);
              std::vector<double> at_q(quadrature.size());
              for (const unsigned int k : d.owned_cells)
                {
                  const Cell cell(&d.smooth_dofs.get_triangulation(),
                                  d.cells[k]->level(),
                                  d.cells[k]->index(),
                                  &d.smooth_dofs);
                  fe_values.reinit(cell);
                  fe_values.get_function_values(d.smooth, at_q);
                  double sum = 0;
                  for (unsigned int q = 0; q < quadrature.size(); ++q)
                    sum += at_q[q] * fe_values.JxW(q);
                  cell_value[k] = sum / d.cell_volume[k];
                }
            }
          project_lumped<dim>(
            d,
            mapping,
            [&](const Cell &cell, const FEValues<dim> &, std::vector<double> &at_q) {
              std::fill(at_q.begin(), at_q.end(), cell_value[cell->active_cell_index()]);
            },
            d.smooth,
            update_default);
        }
      const double                eps = 1e-8 / d.h_min;
      std::vector<Tensor<1, dim>> gradient(QGauss<dim>(2).size());
      for (unsigned int c = 0; c < dim; ++c)
        project_lumped<dim>(
          d,
          mapping,
          [&](const Cell &, const FEValues<dim> &fe_values, std::vector<double> &at_q) {
            fe_values.get_function_gradients(d.smooth, gradient);
            for (unsigned int q = 0; q < at_q.size(); ++q)
              {
                const double norm = gradient[q].norm();
                at_q[q]           = norm > eps ? gradient[q][c] / norm : 0.;
              }
          },
          d.normal[c],
          update_gradients);
      const QMidpoint<dim>        centre;
      FEValues<dim>               fe_values(mapping, d.fe_smooth, centre, update_gradients);
      std::vector<Tensor<1, dim>> at_centre(1);
      for (const auto &cell : d.smooth_dofs.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            double divergence = 0;
            for (unsigned int c = 0; c < dim; ++c)
              {
                fe_values.get_function_gradients(d.normal[c], at_centre);
                divergence += at_centre[0][c];
              }
            fe_values.get_function_gradients(d.smooth, at_centre);
            const unsigned int k = cell->active_cell_index();
            d.curvature[k]       = -divergence;
            d.capillary_force[k] = d.sigma * d.curvature[k] * at_centre[0];
          }
    }
  } // namespace



  template <int dim>
  void
  PhaseFraction<dim>::set_initial_conditions()
  {
    auto &d = *data;
    check_input(!d.use_fluid || d.fluid != nullptr,
                "`Velocity = fluid` in `" + where +
                  "` transports the phase fraction with the fluid's velocity, but the scene "
                  "has no fluid: set `Enabled = true` in `subsection Fluid`, or `Velocity = "
                  "function`.");
    // Cell averages of the initial function on a 5 x 5 (x 5) Gauss 2-point subdivision, so
    // that a sharp initial shape is resolved inside a cell; every value must be in [0, 1].
    const QIterated<dim> quadrature(QGauss<1>(2), 5);
    FEValues<dim>        fe_values(context.mapping,
                            d.fe,
                            quadrature,
                            update_JxW_values | update_quadrature_points);
    d.initial->set_time(0);
    d.void_fraction->set_time(0);
    double     worst = 0;
    Point<dim> worst_point;
    for (const auto &cell : d.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          double water = 0, fluid = 0;
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const Point<dim> &p = fe_values.quadrature_point(q);
              const double      a = d.initial->value(p);
              if (!(a >= -1e-12 && a <= 1 + 1e-12) && std::abs(a - 0.5) >= worst)
                {
                  worst       = std::isfinite(a) ? std::abs(a - 0.5) : 1e300;
                  worst_point = p;
                }
              const double af =
                d.constant_void_fraction ? d.void_fraction_value : d.void_fraction->value(p);
              water += std::clamp(a, 0., 1.) * af * fe_values.JxW(q);
              fluid += af * fe_values.JxW(q);
            }
          const unsigned int k = cell->active_cell_index();
          d.alpha[k]           = std::clamp(water / fluid, 0., 1.);
          d.fluid_volume[k]    = fluid;
        }
    const double global_worst = Utilities::MPI::max(worst, context.mpi_communicator);
    if (global_worst > 0)
      {
        std::ostringstream point;
        if (worst == global_worst)
          point << " (e.g. " << d.initial->value(worst_point) << " at " << worst_point << ")";
        throw InputError("`subsection Initial phase fraction` in `" + where +
                         "` gives values outside [0, 1]" + point.str() +
                         ": alpha_1 is a volume fraction; clip the expression, e.g. "
                         "`min(1, max(0, ...))`.");
      }
    d.exchange(d.alpha);
    compute_capillary_force<dim>(d, context.mapping);
    d.initial_water    = -1;
    d.boundary_outflow = 0;
    d.subcycles        = 0;
  }



  namespace
  {
    /**
     * Raw face fluxes F = int alpha_f u.n (K to L) of the fluid velocity (or the
     * function at time t), and for boundary faces the phase fraction of the inflow.
     */
    template <int dim, typename Data>
    void
    compute_fluxes(Data &d, const SimulationContext<dim> &context, const double t)
    {
      const auto &tria = context.triangulation;
      for (auto &[id, f] : d.boundary_alpha)
        f->set_time(t);
      d.velocity->set_time(t);
      d.void_fraction->set_time(t);
      std::unique_ptr<FEFaceValues<dim>> fluid_values;
      const FEValuesExtractors::Vector   velocities(0);
      const DoFHandler<dim>             *fluid_dofs = nullptr;
      unsigned int                       n_q        = 3;
      if (d.use_fluid)
        {
          fluid_dofs = &d.fluid->get_dof_handler();
          n_q        = fluid_dofs->get_fe().degree + 1;
        }
      const QGauss<dim - 1> quadrature(n_q);
      if (d.use_fluid)
        fluid_values =
          std::make_unique<FEFaceValues<dim>>(context.mapping,
                                              fluid_dofs->get_fe(),
                                              quadrature,
                                              update_values | update_JxW_values |
                                                update_normal_vectors | update_quadrature_points);
      FEFaceValues<dim>           geometry(context.mapping,
                                 d.fe,
                                 quadrature,
                                 update_JxW_values | update_normal_vectors |
                                   update_quadrature_points);
      std::vector<Tensor<1, dim>> u(quadrature.size());
      Vector<double>              value(dim);
      for (unsigned int r = 0; r < d.faces.size(); ++r)
        {
          const auto &face = d.faces[r];
          d.alpha_in[r]    = 0;
          if (face.kind == FaceKind::wall)
            {
              d.flux[r] = 0;
              continue;
            }
          FEFaceValuesBase<dim> *values   = nullptr;
          const auto            &dof_cell = d.cells[face.K];
          if (d.use_fluid)
            {
              const typename DoFHandler<dim>::active_cell_iterator fluid_cell(&tria,
                                                                              dof_cell->level(),
                                                                              dof_cell->index(),
                                                                              fluid_dofs);
              fluid_values->reinit(fluid_cell, face.face_no);
              (*fluid_values)[velocities].get_function_values(d.fluid->get_solution(), u);
              values = fluid_values.get();
            }
          else
            {
              geometry.reinit(dof_cell, face.face_no);
              for (unsigned int q = 0; q < quadrature.size(); ++q)
                {
                  d.velocity->vector_value(geometry.quadrature_point(q), value);
                  for (unsigned int c = 0; c < dim; ++c)
                    u[q][c] = value[c];
                }
              values = &geometry;
            }
          double flux = 0, water = 0;
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const Point<dim> &p = values->quadrature_point(q);
              const double      af =
                d.constant_void_fraction ? d.void_fraction_value : d.void_fraction->value(p);
              const double dF = af * (u[q] * values->normal_vector(q)) * values->JxW(q);
              flux += dF;
              if (face.L == none)
                water += std::clamp(face.inflow->value(p), 0., 1.) * dF;
            }
          d.flux[r] = flux;
          if (face.L == none)
            d.alpha_in[r] = std::abs(flux) > 0 ?
                              std::clamp(water / flux, 0., 1.) :
                              std::clamp(face.inflow->value(values->quadrature_point(0)), 0., 1.);
        }
    }
  } // namespace



  namespace
  {
    /** int_K f for every locally owned cell K, by `quadrature` with the scene's mapping. */
    template <int dim, typename Data>
    void
    cell_integrals(const Data            &d,
                   const Mapping<dim>    &mapping,
                   const Function<dim>   &f,
                   const Quadrature<dim> &quadrature,
                   std::vector<double>   &integral)
    {
      FEValues<dim> fe_values(mapping,
                              d.fe,
                              quadrature,
                              update_JxW_values | update_quadrature_points);
      integral.assign(d.cell_volume.size(), 0.);
      for (const unsigned int k : d.owned_cells)
        {
          fe_values.reinit(d.cells[k]);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            integral[k] += f.value(fe_values.quadrature_point(q)) * fe_values.JxW(q);
        }
    }
  } // namespace



  template <int dim>
  double
  PhaseFraction<dim>::maximum_time_step() const
  {
    // The transport sub-cycles to its own Courant limit; surface tension limits the step
    // to the capillary wave time of the smallest cell (Brackbill, Kothe & Zemach 1992).
    const auto &d = *data;
    if (d.sigma <= 0)
      return std::numeric_limits<double>::max();
    return std::sqrt((d.rho_water + d.rho_air) * std::pow(d.h_min, 3) / (4 * M_PI * d.sigma));
  }



  namespace
  {
    /** One explicit sub-step of length dt with the corrected fluxes held fixed. */
    template <int dim, typename Data>
    double
    substep(Data &d, const double dt)
    {
      const unsigned int n_faces = d.faces.size();
      const double       c_alpha = d.compression;
      auto              &a       = d.alpha;

      // Interface normals: Gauss-Green gradients of the cell values.
      if (c_alpha > 0)
        {
          for (const unsigned int k : d.owned_cells)
            d.gradient[k] = Tensor<1, dim>();
          for (const auto &face : d.faces)
            {
              const double         af = face.L == none ? a[face.K] : 0.5 * (a[face.K] + a[face.L]);
              const Tensor<1, dim> v  = (af * face.area) * face.normal;
              if (face.K_owned)
                d.gradient[face.K] += v;
              if (face.L_owned)
                d.gradient[face.L] -= v;
            }
          for (const unsigned int k : d.owned_cells)
            d.gradient[k] /= d.cell_volume[k];
          d.exchange(d.gradient);
        }

      // Low-order (upwind) and antidiffusive (central + compression - upwind) fluxes.
      double outflow = 0;
      for (const unsigned int k : d.owned_cells)
        {
          d.water[k]      = a[k] * d.fluid_volume[k];
          d.new_volume[k] = d.fluid_volume[k];
        }
      for (unsigned int r = 0; r < n_faces; ++r)
        {
          const auto  &face = d.faces[r];
          const double F    = d.corrected[r];
          const double aK   = a[face.K];
          double       lo;
          if (face.L == none)
            {
              lo                 = F * (F >= 0 ? aK : d.alpha_in[r]);
              d.antidiffusive[r] = 0;
              outflow += dt * lo;
            }
          else
            {
              const double aL = a[face.L];
              lo              = F * (F >= 0 ? aK : aL);
              double hi       = 0.5 * F * (aK + aL);
              if (c_alpha > 0)
                {
                  const Tensor<1, dim> g    = 0.5 * (d.gradient[face.K] + d.gradient[face.L]);
                  const double         norm = g.norm();
                  if (norm > 1e-12 * std::sqrt(face.coefficient / face.area))
                    {
                      const double C = c_alpha * std::abs(F) * (g * face.normal) / norm;
                      hi += C > 0 ? C * aK * (1 - aL) : C * aL * (1 - aK);
                    }
                }
              d.antidiffusive[r] = hi - lo;
            }
          if (face.K_owned)
            {
              d.water[face.K] -= dt * lo;
              d.new_volume[face.K] -= dt * F;
            }
          if (face.L_owned)
            {
              d.water[face.L] += dt * lo;
              d.new_volume[face.L] += dt * F;
            }
        }
      for (const unsigned int k : d.owned_cells)
        d.low[k] = d.water[k] / d.new_volume[k];
      d.exchange(d.low);

      // Zalesak's limiter: the antidiffusive fluxes may not take a cell beyond the
      // extrema of itself and its face neighbours, old and low-order values.
      for (const unsigned int k : d.owned_cells)
        {
          d.alpha_max[k] = std::max(a[k], d.low[k]);
          d.alpha_min[k] = std::min(a[k], d.low[k]);
          d.p_plus[k]    = 0;
          d.p_minus[k]   = 0;
        }
      for (unsigned int r = 0; r < n_faces; ++r)
        {
          const auto &face = d.faces[r];
          if (face.L == none)
            continue;
          const double A = dt * d.antidiffusive[r]; // out of K
          if (face.K_owned)
            {
              d.alpha_max[face.K] = std::max({d.alpha_max[face.K], a[face.L], d.low[face.L]});
              d.alpha_min[face.K] = std::min({d.alpha_min[face.K], a[face.L], d.low[face.L]});
              (A > 0 ? d.p_minus[face.K] : d.p_plus[face.K]) += std::abs(A);
            }
          if (face.L_owned)
            {
              d.alpha_max[face.L] = std::max({d.alpha_max[face.L], a[face.K], d.low[face.K]});
              d.alpha_min[face.L] = std::min({d.alpha_min[face.L], a[face.K], d.low[face.K]});
              (A > 0 ? d.p_plus[face.L] : d.p_minus[face.L]) += std::abs(A);
            }
        }
      for (const unsigned int k : d.owned_cells)
        {
          const double top    = std::min(d.alpha_max[k], 1.);
          const double bottom = std::max(d.alpha_min[k], 0.);
          const double W      = d.new_volume[k];
          d.r_plus[k] =
            d.p_plus[k] > 0 ? std::clamp(W * (top - d.low[k]) / d.p_plus[k], 0., 1.) : 1.;
          d.r_minus[k] =
            d.p_minus[k] > 0 ? std::clamp(W * (d.low[k] - bottom) / d.p_minus[k], 0., 1.) : 1.;
          d.water[k] = d.low[k] * W;
        }
      d.exchange(d.r_plus);
      d.exchange(d.r_minus);
      for (unsigned int r = 0; r < n_faces; ++r)
        {
          const auto &face = d.faces[r];
          if (face.L == none)
            continue;
          const double A      = d.antidiffusive[r];
          const double lambda = A >= 0 ? std::min(d.r_minus[face.K], d.r_plus[face.L]) :
                                         std::min(d.r_plus[face.K], d.r_minus[face.L]);
          if (face.K_owned)
            d.water[face.K] -= dt * lambda * A;
          if (face.L_owned)
            d.water[face.L] += dt * lambda * A;
        }
      for (const unsigned int k : d.owned_cells)
        {
          d.fluid_volume[k] = d.new_volume[k];
          a[k]              = d.water[k] / d.new_volume[k];
        }
      d.exchange(a);
      return outflow;
    }
  } // namespace



  template <int dim>
  void
  PhaseFraction<dim>::advance(const Stage)
  {
    auto               &d = *data;
    SectionTimer::Scope scope(context.timer, "vof");
    const MPI_Comm      comm  = context.mpi_communicator;
    const double        dt    = context.time.dt;
    const double        t_new = context.time.time;
    if (!d.matrix_ready)
      build_correction(d, comm);

    // Fluxes at the start of the step (the fluid's u^n) or at mid-step (a function).
    compute_fluxes<dim>(d, context, d.use_fluid ? t_new - dt : t_new - 0.5 * dt);

    // The fluid volume each cell must hold at t_new: int_K alpha_f(t_new).
    std::vector<double> target(d.cell_volume.size(), 0.);
    if (d.constant_void_fraction)
      for (const unsigned int k : d.owned_cells)
        target[k] = d.void_fraction_value * d.cell_volume[k];
    else
      {
        d.void_fraction->set_time(t_new);
        cell_integrals<dim>(d, context.mapping, *d.void_fraction, QGauss<dim>(4), target);
      }

    // Continuity correction: F~ = F + c (phi_K - phi_L) with sum_faces F~ = -(target - W)/dt.
    {
      SectionTimer::Scope inner(context.timer, "vof: continuity correction");
      std::vector<double> residual(d.cell_volume.size(), 0.);
      for (const unsigned int k : d.owned_cells)
        residual[k] = (target[k] - d.fluid_volume[k]) / dt;
      for (unsigned int r = 0; r < d.faces.size(); ++r)
        {
          const auto &face = d.faces[r];
          if (face.K_owned)
            residual[face.K] += d.flux[r];
          if (face.L_owned)
            residual[face.L] -= d.flux[r];
        }
      for (const unsigned int k : d.owned_cells)
        d.rhs[d.dof[k]] = -residual[k];
      if (d.singular && d.owned.is_element(0))
        d.rhs[0] = 0;
      d.rhs.compress(VectorOperation::insert);
      const double norm       = d.rhs.l2_norm();
      d.solution              = 0;
      d.correction_iterations = 0;
      if (norm > 0)
        {
          SolverControl                           control(2000, d.tolerance * norm);
          SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
          cg.solve(d.laplacian, d.solution, d.rhs, d.amg);
          d.correction_iterations = control.last_step();
        }
      for (const unsigned int k : d.owned_cells)
        d.phi[k] = d.solution[d.dof[k]];
      d.exchange(d.phi);
      for (unsigned int r = 0; r < d.faces.size(); ++r)
        {
          const auto &face = d.faces[r];
          if (face.L != none)
            d.corrected[r] = d.flux[r] + face.coefficient * (d.phi[face.K] - d.phi[face.L]);
          else
            d.corrected[r] =
              d.flux[r] + (face.kind == FaceKind::open ? face.coefficient * d.phi[face.K] : 0.);
        }
    }

    // Sub-steps: the largest Courant number dt sum(outflux) / W over the step.
    std::vector<double> out(d.cell_volume.size(), 0.), net(d.cell_volume.size(), 0.);
    for (unsigned int r = 0; r < d.faces.size(); ++r)
      {
        const auto  &face = d.faces[r];
        const double F    = d.corrected[r];
        if (face.K_owned)
          {
            out[face.K] += std::max(F, 0.);
            net[face.K] += F;
          }
        if (face.L_owned)
          {
            out[face.L] += std::max(-F, 0.);
            net[face.L] -= F;
          }
      }
    double courant = 0, continuity = 0;
    for (const unsigned int k : d.owned_cells)
      {
        const double W_new = d.fluid_volume[k] - dt * net[k];
        courant            = std::max(courant, dt * out[k] / std::min(d.fluid_volume[k], W_new));
        continuity         = std::max(continuity, std::abs(W_new - target[k]) / d.cell_volume[k]);
      }
    courant            = Utilities::MPI::max(courant, comm);
    d.continuity_error = Utilities::MPI::max(continuity, comm);
    if (!(std::isfinite(courant) && courant / d.max_courant < 1e5))
      throw RunError("The phase fraction's Courant number is " + std::to_string(courant) +
                     " at step " + std::to_string(context.time.step) +
                     " (t = " + std::to_string(t_new) +
                     " s): the velocity is not finite or a cell empties its fluid volume. "
                     "Reduce `Time step` in `subsection Simulation control`; the last good "
                     "checkpoint is kept.");
    const unsigned int n_sub =
      std::max(1u, static_cast<unsigned int>(std::ceil(courant / d.max_courant - 1e-12)));
    d.subcycles = n_sub;
    std::vector<ExactSum> outflow(1);
    for (unsigned int s = 0; s < n_sub; ++s)
      outflow[0] += substep<dim>(d, dt / n_sub);
    ExactSum::reduce(outflow, comm);
    d.boundary_outflow += outflow[0].value();
    compute_capillary_force<dim>(d, context.mapping);
  }



  template <int dim>
  void
  PhaseFraction<dim>::add_statistics(Statistics &statistics)
  {
    auto                 &d = *data;
    std::vector<ExactSum> sums(1);
    double                a_min = 1, a_max = 0;
    for (const unsigned int k : d.owned_cells)
      {
        sums[0] += d.alpha[k] * d.fluid_volume[k];
        a_min = std::min(a_min, d.alpha[k]);
        a_max = std::max(a_max, d.alpha[k]);
      }
    ExactSum::reduce(sums, context.mpi_communicator);
    const double water = sums[0].value();
    if (d.initial_water < 0)
      d.initial_water = water;
    statistics.add("water_volume", water);
    statistics.add("water_volume_error",
                   (water + d.boundary_outflow - d.initial_water) /
                     std::max(d.initial_water, std::numeric_limits<double>::min()));
    statistics.add("alpha_min", Utilities::MPI::min(a_min, context.mpi_communicator));
    statistics.add("alpha_max", Utilities::MPI::max(a_max, context.mpi_communicator));
    statistics.add("vof_continuity_error", d.continuity_error);
    statistics.add_integer("vof_subcycles", d.subcycles);
    statistics.add_integer("vof_correction_iterations", d.correction_iterations);

    if (d.exact)
      {
        // Cell averages of the exact phase fraction (kept per mesh if it does not depend on t).
        if (!d.exact_steady || d.exact_mean.empty())
          {
            d.exact->set_time(context.time.time);
            cell_integrals<dim>(d,
                                context.mapping,
                                *d.exact,
                                QIterated<dim>(QGauss<1>(2), 5),
                                d.exact_mean);
          }
        std::vector<ExactSum> error(1);
        for (const unsigned int k : d.owned_cells)
          error[0] += std::abs(d.alpha[k] * d.cell_volume[k] - d.exact_mean[k]);
        ExactSum::reduce(error, context.mpi_communicator);
        statistics.add("phase_fraction_error_l1", error[0].value());
      }
    if (d.bubble)
      add_bubble_statistics(statistics);
    if (d.front_boundary != numbers::invalid_boundary_id)
      {
        // The farthest alpha_1 = 0.5 crossing in +x between cells along the boundary.
        double front = -std::numeric_limits<double>::max();
        for (const unsigned int k : d.owned_cells)
          if (d.on_front[k] && d.alpha[k] >= 0.5)
            front = std::max(front, d.centroid[k][0]);
        for (const auto &face : d.faces)
          if (face.L != none && face.K_owned && d.on_front[face.K] && d.on_front[face.L] &&
              std::abs(face.normal[0]) > 0.7)
            {
              unsigned int left = face.K, right = face.L;
              if (d.centroid[left][0] > d.centroid[right][0])
                std::swap(left, right);
              const double a0 = d.alpha[left], a1 = d.alpha[right];
              if (a0 >= 0.5 && a1 < 0.5)
                front =
                  std::max(front,
                           d.centroid[left][0] +
                             (a0 - 0.5) / (a0 - a1) * (d.centroid[right][0] - d.centroid[left][0]));
            }
        front = Utilities::MPI::max(front, context.mpi_communicator);
        statistics.add("front_position",
                       front == -std::numeric_limits<double>::max() ? 0. : front - d.front_origin);
      }
    for (unsigned int e = 0; e < d.elevation_points.size(); ++e)
      {
        // The column of cells on the line, from all ranks, by height of the centres.
        std::vector<std::pair<double, double>> mine;
        for (const unsigned int k : d.elevation_cells[e])
          mine.emplace_back(d.centroid[k][dim - 1], d.alpha[k]);
        std::vector<std::pair<double, double>> column;
        for (const auto &part : Utilities::MPI::all_gather(context.mpi_communicator, mine))
          column.insert(column.end(), part.begin(), part.end());
        std::sort(column.begin(), column.end());
        // The highest crossing from water (>= 0.5) below to air above; a column all of
        // water gives its highest centre, one without water its lowest.
        double elevation = column.empty() ? 0. : column.front().first;
        if (!column.empty() && column.back().second >= 0.5)
          elevation = column.back().first;
        else
          for (std::size_t i = column.size(); i-- > 1;)
            {
              const auto &[y0, a0] = column[i - 1];
              const auto &[y1, a1] = column[i];
              if (a0 >= 0.5 && a1 < 0.5)
                {
                  elevation = y0 + (a0 - 0.5) / (a0 - a1) * (y1 - y0);
                  break;
                }
            }
        statistics.add("surface_elevation_" + std::to_string(e + 1), elevation);
      }
  }



  namespace
  {
    /**
     * 2D: the length of the alpha~ = 0.5 contour in a cell, by marching squares on the
     * vertex values of the Q1 field (straight edges, linear interpolation on each edge; a
     * saddle pairs the crossings in the order around the cell). 3D: 0 (not used).
     */
    template <int dim, typename VectorType>
    double
    contour_length(const typename DoFHandler<dim>::active_cell_iterator &cell,
                   const VectorType                                     &field)
    {
      if constexpr (dim != 2)
        return 0;
      else
        {
          dealii::Vector<double> a(4);
          cell->get_dof_values(field, a);
          // vertices 0 1 3 2 go around the cell
          constexpr unsigned int around[5] = {0, 1, 3, 2, 0};
          Point<dim>             crossing[4];
          unsigned int           n = 0;
          for (unsigned int e = 0; e < 4; ++e)
            {
              const unsigned int i = around[e], j = around[e + 1];
              if ((a[i] - 0.5) * (a[j] - 0.5) < 0)
                crossing[n++] = cell->vertex(i) +
                                (0.5 - a[i]) / (a[j] - a[i]) * (cell->vertex(j) - cell->vertex(i));
            }
          if (n == 2)
            return crossing[0].distance(crossing[1]);
          if (n == 4)
            return crossing[0].distance(crossing[1]) + crossing[2].distance(crossing[3]);
          return 0;
        }
    }
  } // namespace



  template <int dim>
  void
  PhaseFraction<dim>::add_bubble_statistics(Statistics &statistics)
  {
    auto &d    = *data;
    using Cell = typename DoFHandler<dim>::active_cell_iterator;
    // alpha~: one lumped projection of the cell values (not the smoothed field of the
    // surface tension, whose 0.5 contour the smoothing moves)
    project_lumped<dim>(
      d,
      context.mapping,
      [&](const Cell &cell, const FEValues<dim> &, std::vector<double> &at_q) {
        std::fill(at_q.begin(), at_q.end(), d.alpha[cell->active_cell_index()]);
      },
      d.work,
      update_default);
    const QGauss<dim>              quadrature(2);
    FEValues<dim>                  fe_values(context.mapping,
                            d.fe_smooth,
                            quadrature,
                            update_gradients | update_JxW_values | update_quadrature_points);
    std::unique_ptr<FEValues<dim>> fluid_values;
    if (d.fluid)
      fluid_values = std::make_unique<FEValues<dim>>(context.mapping,
                                                     d.fluid->get_dof_handler().get_fe(),
                                                     quadrature,
                                                     update_values);
    std::vector<Tensor<1, dim>>      gradient(quadrature.size()), u(quadrature.size());
    std::vector<ExactSum>            sums(4); // area, int y, int u_y, perimeter
    const FEValuesExtractors::Vector velocities(0);
    for (const unsigned int k : d.owned_cells)
      {
        const auto &c = d.cells[k];
        const Cell  cell(&context.triangulation, c->level(), c->index(), &d.smooth_dofs);
        fe_values.reinit(cell);
        fe_values.get_function_gradients(d.work, gradient);
        const double air = 1 - d.alpha[k];
        if (fluid_values)
          {
            const Cell fluid_cell(&context.triangulation,
                                  c->level(),
                                  c->index(),
                                  &d.fluid->get_dof_handler());
            fluid_values->reinit(fluid_cell);
            (*fluid_values)[velocities].get_function_values(d.fluid->get_solution(), u);
          }
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            const double JxW = fe_values.JxW(q);
            sums[0] += air * JxW;
            sums[1] += air * fe_values.quadrature_point(q)[dim - 1] * JxW;
            sums[2] += air * u[q][dim - 1] * JxW;
            if (dim == 3)
              sums[3] += gradient[q].norm() * JxW;
          }
        if (dim == 2)
          sums[3] += contour_length<dim>(cell, d.work);
      }
    ExactSum::reduce(sums, context.mpi_communicator);
    const double area = sums[0].value(), perimeter = sums[3].value();
    const double equal =
      dim == 2 ? 2 * std::sqrt(M_PI * area) : std::pow(M_PI, 1. / 3) * std::pow(6 * area, 2. / 3);
    statistics.add("bubble_area", area);
    statistics.add("bubble_center_y", area > 0 ? sums[1].value() / area : 0.);
    statistics.add("rise_velocity", area > 0 ? sums[2].value() / area : 0.);
    statistics.add("circularity", perimeter > 0 ? equal / perimeter : 0.);
  }



  template <int dim>
  void
  PhaseFraction<dim>::prepare_for_mesh_change()
  {
    auto &d = *data;
    // Transfer the cell averages of alpha_f alpha_1 and of alpha_f: copied on refinement,
    // averaged on coarsening (the L2 projection of FE_DGQ(0)), so the water and fluid
    // volumes of a family are kept on cells of equal volume and alpha_1 = q/w stays in [0, 1].
    d.transfer_q.reinit(d.owned, d.relevant, context.mpi_communicator);
    d.transfer_w.reinit(d.owned, d.relevant, context.mpi_communicator);
    for (const unsigned int k : d.owned_cells)
      {
        d.transfer_q.local_element(d.local_index[k]) =
          d.alpha[k] * d.fluid_volume[k] / d.cell_volume[k];
        d.transfer_w.local_element(d.local_index[k]) = d.fluid_volume[k] / d.cell_volume[k];
      }
    d.transfer_q.update_ghost_values();
    d.transfer_w.update_ghost_values();
    d.transfer =
      std::make_unique<parallel::distributed::SolutionTransfer<dim, typename Data::Vector>>(
        d.dof_handler);
    d.transfer->prepare_for_coarsening_and_refinement(
      std::vector<const typename Data::Vector *>{&d.transfer_q, &d.transfer_w});
  }



  template <int dim>
  void
  PhaseFraction<dim>::finish_mesh_change()
  {
    auto &d = *data;
    setup_dofs();
    typename Data::Vector                q(d.owned, d.relevant, context.mpi_communicator);
    typename Data::Vector                w(d.owned, d.relevant, context.mpi_communicator);
    std::vector<typename Data::Vector *> targets{&q, &w};
    d.transfer->interpolate(targets);
    d.transfer.reset();
    d.transfer_q.reinit(0);
    d.transfer_w.reinit(0);
    for (const unsigned int k : d.owned_cells)
      {
        const double qk   = q.local_element(d.local_index[k]);
        const double wk   = w.local_element(d.local_index[k]);
        d.fluid_volume[k] = wk * d.cell_volume[k];
        d.alpha[k]        = wk > 0 ? std::clamp(qk / wk, 0., 1.) : 0.;
      }
    d.exchange(d.alpha);
    compute_capillary_force<dim>(d, context.mapping);
  }



  template <int dim>
  void
  PhaseFraction<dim>::prepare_for_serialization()
  {
    auto &d = *data;
    for (const unsigned int k : d.owned_cells)
      {
        d.alpha_vector.local_element(d.local_index[k])  = d.alpha[k];
        d.volume_vector.local_element(d.local_index[k]) = d.fluid_volume[k];
      }
    d.alpha_vector.update_ghost_values();
    d.volume_vector.update_ghost_values();
    d.transfer =
      std::make_unique<parallel::distributed::SolutionTransfer<dim, typename Data::Vector>>(
        d.dof_handler);
    d.transfer->prepare_for_serialization(
      std::vector<const typename Data::Vector *>{&d.alpha_vector, &d.volume_vector});
  }



  template <int dim>
  void
  PhaseFraction<dim>::deserialize()
  {
    auto &d = *data;
    setup_dofs();
    d.transfer =
      std::make_unique<parallel::distributed::SolutionTransfer<dim, typename Data::Vector>>(
        d.dof_handler);
    std::vector<typename Data::Vector *> targets{&d.alpha_vector, &d.volume_vector};
    d.transfer->deserialize(targets);
    d.transfer.reset();
    for (const unsigned int k : d.owned_cells)
      {
        d.alpha[k]        = d.alpha_vector.local_element(d.local_index[k]);
        d.fluid_volume[k] = d.volume_vector.local_element(d.local_index[k]);
      }
    d.exchange(d.alpha);
    compute_capillary_force<dim>(d, context.mapping);
  }



  template <int dim>
  std::string
  PhaseFraction<dim>::save_state() const
  {
    std::ostringstream out;
    out.precision(17);
    out << data->initial_water << ' ' << data->boundary_outflow << ' ' << data->subcycles << ' '
        << data->correction_iterations << ' ' << data->continuity_error;
    return out.str();
  }



  template <int dim>
  void
  PhaseFraction<dim>::load_state(const std::string &state)
  {
    std::istringstream in(state);
    in >> data->initial_water >> data->boundary_outflow >> data->subcycles >>
      data->correction_iterations >> data->continuity_error;
  }



  template <int dim>
  void
  PhaseFraction<dim>::add_data_vectors(DataOut<dim, dim> &data_out) const
  {
    auto &d = *data;
    for (const unsigned int k : d.owned_cells)
      d.alpha_vector.local_element(d.local_index[k]) = d.alpha[k];
    d.alpha_vector.update_ghost_values();
    data_out.add_data_vector(d.dof_handler, d.alpha_vector, "phase_fraction");
  }



  template <int dim>
  void
  PhaseFraction<dim>::interface_band(const unsigned int     band,
                                     dealii::Vector<float> &indicator) const
  {
    auto               &d = *data;
    std::vector<double> mark(d.cell_volume.size(), 0.), grown;
    for (const unsigned int k : d.owned_cells)
      mark[k] = d.alpha[k] > 1e-3 && d.alpha[k] < 1 - 1e-3;
    for (const auto &face : d.faces)
      if (face.L != none && std::abs(d.alpha[face.K] - d.alpha[face.L]) > 0.5)
        {
          if (face.K_owned)
            mark[face.K] = 1;
          if (face.L_owned)
            mark[face.L] = 1;
        }
    d.exchange(mark);
    for (unsigned int layer = 0; layer < band; ++layer)
      {
        grown = mark;
        for (const auto &face : d.faces)
          if (face.L != none)
            {
              if (face.K_owned && mark[face.L] > 0)
                grown[face.K] = 1;
              if (face.L_owned && mark[face.K] > 0)
                grown[face.L] = 1;
            }
        mark.swap(grown);
        d.exchange(mark);
      }
    for (const unsigned int k : d.owned_cells)
      indicator[k] = mark[k];
  }



  /** The `interface` refinement indicator: a band of cells around the free surface. */
  template <int dim>
  class InterfaceIndicator : public RefinementIndicator<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Interface indicator");
      prm.declare_entry("Band",
                        "2",
                        Patterns::Integer(0, 50),
                        "Cells (face neighbours, repeated) on each side of the cells holding "
                        "the interface that are refined with them.");
      prm.leave_subsection();
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      prm.enter_subsection("Interface indicator");
      band = prm.get_integer("Band");
      prm.leave_subsection();
      max_level = prm.get_integer("Maximum level");
    }

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<PhaseFraction<dim>>() != nullptr,
                  "`Indicators = interface` in `subsection Adaptivity` refines around the "
                  "free surface, but the scene has no phase fraction: set `Enabled = true` "
                  "in `subsection VOF`, or choose another indicator.");
      // The band, 2 Band + 1 cells of the finest level, must be narrower than the domain.
      double coarse = std::numeric_limits<double>::max();
      for (const auto &cell : context.triangulation.cell_iterators_on_level(0))
        coarse =
          std::min(coarse, cell->minimum_vertex_distance()); // the coarse mesh is on every rank
      const auto box   = GridTools::compute_bounding_box(context.triangulation);
      double     width = std::numeric_limits<double>::max();
      for (unsigned int d = 0; d < dim; ++d)
        width = std::min(width, box.side_length(d));
      const double finest = coarse / std::pow(2., max_level);
      check_input((2 * band + 1) * finest < width,
                  "`Band` in `subsection Adaptivity / subsection Interface indicator` is " +
                    std::to_string(band) + " cells on each side: at `Maximum level` " +
                    std::to_string(max_level) + " (cells of " + std::to_string(finest) +
                    " m) the band is wider than the domain (" + std::to_string(width) +
                    " m), so every cell would be refined. Reduce `Band` or raise `Maximum "
                    "level`.");
    }

    void
    compute(const SimulationContext<dim> &context, dealii::Vector<float> &indicator) const override
    {
      context.template find<PhaseFraction<dim>>()->interface_band(band, indicator);
    }

  private:
    unsigned int band      = 2;
    unsigned int max_level = 10;
  };

  template class PhaseFraction<2>;
  template class PhaseFraction<3>;
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::RefinementIndicator,
                      vofdem::InterfaceIndicator,
                      "interface",
                      "1 in a band of `Band` cells around the free surface (alpha_1 between "
                      "0 and 1, or a jump across a face), 0 elsewhere: with `Strategy = "
                      "threshold` the band is refined to `Maximum level` and the rest coarsened; "
                      "needs `subsection VOF`.")
