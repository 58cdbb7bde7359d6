// Meshes: box, the seed's weir channel, gmsh files; boundary ids with names from the prm.
#pragma once

#include <deal.II/base/types.h>

#include <vofdem/core/parameters.h>

#include <array>
#include <map>
#include <string>
#include <vector>

namespace dealii
{
  template <int dim, int spacedim>
  class DoFHandler;
  template <typename number>
  class AffineConstraints;
  namespace parallel
  {
    namespace distributed
    {
      template <int dim, int spacedim>
      class Triangulation;
    }
  } // namespace parallel
} // namespace dealii

namespace vofdem
{
  /** A circular cylinder (3D) or circle (2D): the exact shape of a curved boundary. */
  struct BoundaryCylinder
  {
    std::array<double, 3> point_on_axis{{0, 0, 0}};
    std::array<double, 3> axis{{0, 0, 1}}; // unit; the out-of-plane axis in 2D
    double                radius = 0;
  };

  /** Two boundaries that are one by translation along an axis (`Periodic boundaries`). */
  struct PeriodicPair
  {
    dealii::types::boundary_id first = 0, second = 0;
    /** The axis of the translation from `first` to `second` (found from the mesh). */
    unsigned int direction = 0;
    /** The coordinates along `direction` of the two sides, lower first (from the mesh):
        a point past `upper` is at x - (upper - lower), one before `lower` at x + it. */
    double lower = 0, upper = 0;
  };

  /** The names of the boundary ids of the scene's mesh. */
  struct BoundaryInfo
  {
    std::map<dealii::types::boundary_id, std::string> names;
    /**
     * The exact shape of the curved boundaries the generator makes (the weir's
     * half cylinder, the DFG cylinder), for the DEM's wall contacts.
     */
    std::map<dealii::types::boundary_id, BoundaryCylinder> cylinders;
    /** The periodic pairs of `Periodic boundaries` in `subsection Mesh`. */
    std::vector<PeriodicPair> periodic;

    /** Is the boundary one side of a periodic pair? */
    bool
    is_periodic(const dealii::types::boundary_id id) const;

    /** The id of a boundary by its name; InputError naming `parameter` if unknown. */
    dealii::types::boundary_id
    id(const std::string &name, const std::string &parameter) const;

    std::vector<std::string>
    all_names() const;
  };

  /** `subsection Mesh`. */
  struct MeshParameters
  {
    std::string  type               = "box";
    unsigned int initial_refinement = 0;
    std::string  boundary_names;
    std::string  periodic_boundaries;

    // box
    std::vector<double>       lower{0, 0, 0};
    std::vector<double>       upper{1, 1, 1};
    std::vector<unsigned int> subdivisions{1, 1, 1};
    /** The side of a graded axis where its smallest coarse cell is (`Grade towards`). */
    enum class GradeTowards
    {
      min,
      max,
      both
    };
    /** The ratio of the sizes of successive coarse cells along each axis (`Grading`, >= 1;
        1: uniform) and the side(s) of the smallest. */
    std::vector<double>       grading{1, 1, 1};
    std::vector<GradeTowards> grade_towards{GradeTowards::both,
                                            GradeTowards::both,
                                            GradeTowards::both};

    // weir (seed Tables 2 and 3)
    double inlet_length     = 0.5;
    double outlet_length    = 1.0;
    double weir_height      = 0.095;
    double channel_height   = 0.342;
    double width            = 0.04;
    double coarse_cell_size = 0.095;
    /** A recess in the floor behind the weir: depth (0: none), distance of its upstream
        wall from the weir's downstream foot, length (m). */
    double pit_depth  = 0;
    double pit_start  = 0.1;
    double pit_length = 0.4;

    // gmsh
    std::string file_name;

    /** Declarations with the defaults of a `dim`-dimensional scene. */
    static void
    declare_parameters(dealii::ParameterHandler &prm, const unsigned int dim);

    /** Parse and check everything that can be checked before the mesh exists. */
    void
    parse_parameters(dealii::ParameterHandler &prm, const unsigned int dim);

    /** Default names of the generator, then the overrides of `Boundary names`. */
    BoundaryInfo
    boundary_info(const unsigned int dim) const;
  };

  /**
   * The sizes of the `n` coarse cells of a box along an axis of length `length`, from its
   * min side: a geometric sequence of ratio `ratio` (>= 1) whose smallest cell is at the min
   * side, at the max side, or at both (symmetric: the largest in the middle, one largest
   * cell for an odd `n`, two for an even one). They add up to `length`.
   */
  std::vector<double>
  graded_cell_sizes(const double                       length,
                    const unsigned int                 n,
                    const double                       ratio,
                    const MeshParameters::GradeTowards towards);

  /**
   * Create the coarse mesh (no global refinement yet) with boundary ids and
   * manifolds. Every boundary id of the mesh must have a name in `info` and
   * every named id must be in the mesh, else InputError. The periodic pairs
   * of `info` are matched face by face (InputError if they do not match), their
   * directions set, and made periodic in the triangulation.
   */
  template <int dim>
  void
  create_coarse_mesh(dealii::parallel::distributed::Triangulation<dim, dim> &tria,
                     const MeshParameters                                   &parameters,
                     BoundaryInfo                                           &info);

  /**
   * Add the constraints of the periodic pairs of `info` (every component) to
   * `constraints`: after the hanging-node constraints, before the boundary values
   * (a dof of both keeps its periodic constraint).
   */
  template <int dim>
  void
  add_periodicity_constraints(const dealii::DoFHandler<dim, dim> &dof_handler,
                              const BoundaryInfo                 &info,
                              dealii::AffineConstraints<double>  &constraints);
} // namespace vofdem
