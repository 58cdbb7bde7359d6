// PhaseFraction<dim>::Data, the state of the phase fraction, and the functions on it that
// the phase_fraction*.cc files of source/vof/ share (a private header).
#pragma once

#include <deal.II/base/function_parser.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/point.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/tensor.h>

#include <deal.II/distributed/solution_transfer.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_dgq.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/vof/phase_fraction.h>

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace vofdem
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

  constexpr unsigned int none = dealii::numbers::invalid_unsigned_int;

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

    dealii::FE_DGQ<dim>     fe;
    dealii::DoFHandler<dim> dof_handler;
    dealii::IndexSet        owned, relevant;
    using Vector = dealii::LinearAlgebra::distributed::Vector<double>;
    /** alpha_1 and the cell's fluid volume W (m^dim), the scheme's state (for checkpoints). */
    Vector alpha_vector, volume_vector, scratch;

    // parameters
    bool   use_fluid = true;
    double rho_water = 1000, rho_air = 1, mu_water = 1e-3, mu_air = 1.8e-5;
    double compression = 1, max_courant = 0.5, tolerance = 1e-12;
    std::unique_ptr<dealii::FunctionParser<dim>>   velocity, void_fraction, initial, exact;
    bool                                           constant_void_fraction = true;
    double                                         void_fraction_value    = 1;
    std::map<dealii::types::boundary_id, FaceKind> boundary_kind;
    std::map<dealii::types::boundary_id, std::unique_ptr<dealii::FunctionParser<dim>>>
      boundary_alpha;
    // What the postprocessors measure: the boundary of the front; the horizontal
    // coordinates of each vertical line of the surface elevation (and the entry that names
    // them), and per mesh the owned cells whose bounding box it crosses
    dealii::types::boundary_id             front_boundary = dealii::numbers::invalid_boundary_id;
    std::vector<std::array<double, 2>>     elevation_points;
    std::string                            elevation_entry;
    std::vector<std::vector<unsigned int>> elevation_cells;
    FluidSolver<dim>                      *fluid = nullptr;
    /** The coupling's alpha_f, if the scene has grains coupled to the fluid (else the
        `Void fraction` function). */
    const FluidFractionSource<dim> *coupled = nullptr;

    // per active cell (owned and ghost; artificial cells unused)
    std::vector<unsigned int> owned_cells, ghost_cells;
    std::vector<unsigned int> local_index; // into the distributed vectors
    std::vector<typename dealii::DoFHandler<dim>::active_cell_iterator> cells;
    std::vector<dealii::types::global_dof_index>                        dof;
    std::vector<double>                                                 cell_volume; // |K|
    std::vector<dealii::Point<dim>>                                     centroid;
    std::vector<char>   on_front;            // has a face on the front boundary
    std::vector<double> alpha, fluid_volume; // alpha_1, W
    bool                exact_steady = false;
    std::vector<double> exact_mean;
    std::vector<double> new_volume, low, alpha_max, alpha_min, p_plus, p_minus, r_plus, r_minus,
      water, phi;
    std::vector<dealii::Tensor<1, dim>> gradient;

    // per face (each face touching a locally owned cell once, oriented from K to L; K is
    // the finer side, or the smaller CellId on one level)
    struct Face
    {
      unsigned int           K = none, L = none; // active cell indices; L = none on the boundary
      unsigned char          face_no = 0;        // of K
      FaceKind               kind    = FaceKind::interior;
      bool                   K_owned = false, L_owned = false;
      double                 area = 0, coefficient = 0; // |S|, |S| / distance (correction)
      dealii::Tensor<1, dim> normal;                    // mean unit normal, K to L
      dealii::types::boundary_id         boundary = dealii::numbers::invalid_boundary_id;
      const dealii::FunctionParser<dim> *inflow   = nullptr; // `Phase fraction` of the boundary
    };
    std::vector<Face>   faces;
    std::vector<double> flux, corrected, alpha_in, antidiffusive;

    // continuity correction: graph Laplacian of the cells
    dealii::TrilinosWrappers::SparseMatrix    laplacian;
    dealii::TrilinosWrappers::PreconditionAMG amg;
    bool                                      singular = false, matrix_ready = false;
    dealii::TrilinosWrappers::MPI::Vector     rhs, solution;
    unsigned int                              correction_iterations = 0;
    double                                    continuity_error = 0; // max |W - int alpha_f| / |K|
    unsigned int                              subcycles        = 0;
    double                                    initial_water = -1, boundary_outflow = 0;

    // surface tension (CSF): a continuous Q1 copy of alpha_1 (lumped L2 projection of the
    // cell values, `Curvature smoothing` times), its unit normal projected the same way,
    // and per cell the force sigma kappa grad(alpha~) at the centre
    double                              sigma     = 0;
    unsigned int                        smoothing = 1;
    bool                                bubble    = false;
    const dealii::Mapping<dim>         *mapping   = nullptr;
    dealii::FE_Q<dim>                   fe_smooth;
    dealii::DoFHandler<dim>             smooth_dofs;
    dealii::AffineConstraints<double>   smooth_constraints;
    dealii::IndexSet                    smooth_owned, smooth_relevant;
    Vector                              lumped_mass, smooth, work;
    std::vector<Vector>                 normal;
    std::vector<dealii::Tensor<1, dim>> capillary_force; // per active cell
    std::vector<double>                 curvature;       // per active cell
    double                              h_min = 0;
    /** For the fluid's quadrature points: grad alpha~ there (QGauss(m), m^dim points). */
    mutable std::unique_ptr<dealii::FEValues<dim>> force_values;
    mutable std::vector<dealii::Tensor<1, dim>>    force_gradient;

    // mesh changes and checkpoints
    std::unique_ptr<dealii::parallel::distributed::SolutionTransfer<dim, Vector>> transfer;
    Vector transfer_q, transfer_w;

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
    exchange(std::vector<dealii::Tensor<1, dim>> &values)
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

  static_assert(sizeof(dealii::Tensor<1, 3>) == 3 * sizeof(double), "Tensor layout");



  /** Fill the graph Laplacian of the continuity correction and its AMG preconditioner. */
  template <typename Data>
  void
  build_correction(Data &d, const MPI_Comm comm);

  /**
   * The continuum surface force sigma kappa grad(alpha~) of each owned cell at its
   * centre: alpha~ the lumped Q1 projection of the cell values (repeated `Curvature
   * smoothing` times through cell averages), n = grad alpha~ / |grad alpha~| projected
   * the same way per component, kappa = -div n.
   */
  template <int dim, typename Data>
  void
  compute_capillary_force(Data &d, const dealii::Mapping<dim> &mapping);

  /**
   * Raw face fluxes F = int alpha_f u.n (K to L) of the fluid velocity (or the
   * function at time t), and for boundary faces the phase fraction of the inflow.
   */
  template <int dim, typename Data>
  void
  compute_fluxes(Data &d, const SimulationContext<dim> &context, const double t);

  /** int_K max(alpha_f, alpha_min) of the coupling's field for every locally owned cell K. */
  template <int dim, typename Data>
  void
  coupled_cell_integrals(const Data                    &d,
                         const dealii::Mapping<dim>    &mapping,
                         const dealii::Quadrature<dim> &quadrature,
                         std::vector<double>           &integral);

  /** int_K f for every locally owned cell K, by `quadrature` with the scene's mapping. */
  template <int dim, typename Data>
  void
  cell_integrals(const Data                    &d,
                 const dealii::Mapping<dim>    &mapping,
                 const dealii::Function<dim>   &f,
                 const dealii::Quadrature<dim> &quadrature,
                 std::vector<double>           &integral);

  /** One explicit sub-step of length dt with the corrected fluxes held fixed. */
  template <int dim, typename Data>
  double
  substep(Data &d, const double dt);
} // namespace vofdem
