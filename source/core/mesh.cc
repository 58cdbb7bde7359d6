// Mesh generators: box, weir channel (seed Tables 2-3), gmsh input.
#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>

#include <deal.II/lac/affine_constraints.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    constexpr types::manifold_id weir_manifold_id = 1;
    constexpr types::manifold_id tfi_manifold_id  = 2;

    enum WeirBoundary : types::boundary_id
    {
      inlet      = 0,
      outlet     = 1,
      bottom     = 2,
      weir       = 3,
      atmosphere = 4,
      sides      = 5
    };

    /** Vertices and cells of one structured block, mapped from [0,1]^2. */
    template <typename PointFunction>
    void
    add_block(const unsigned int        n_s,
              const unsigned int        n_r,
              const PointFunction      &point,
              std::vector<Point<2>>    &vertices,
              std::vector<CellData<2>> &cells)
    {
      const unsigned int first = vertices.size();
      for (unsigned int j = 0; j <= n_r; ++j)
        for (unsigned int i = 0; i <= n_s; ++i)
          vertices.push_back(point(double(i) / n_s, double(j) / n_r));
      for (unsigned int j = 0; j < n_r; ++j)
        for (unsigned int i = 0; i < n_s; ++i)
          {
            CellData<2> cell;
            cell.vertices[0] = first + j * (n_s + 1) + i;
            cell.vertices[1] = cell.vertices[0] + 1;
            cell.vertices[2] = cell.vertices[0] + n_s + 1;
            cell.vertices[3] = cell.vertices[2] + 1;
            cells.push_back(cell);
          }
    }

    unsigned int
    cells_for(const double length, const double h)
    {
      return std::max(1u, static_cast<unsigned int>(std::ceil(length / h - 1e-9)));
    }

    /**
     * The 2D weir channel: the flow runs in +x, gravity in -y. The half
     * cylinder of radius R stands on the bottom, surrounded by a ring block
     * out to a square of half-width 2R; straight blocks fill the rest.
     */
    void
    weir_coarse_mesh_2d(const MeshParameters &p, Triangulation<2> &tria)
    {
      const double R  = p.weir_height;
      const double b  = 2 * R;
      const double xc = p.inlet_length + R;
      const double xa = xc - b, xb = xc + b;
      const double L = p.inlet_length + 2 * R + p.outlet_length;
      const double H = p.channel_height;
      const double h = p.coarse_cell_size;

      const unsigned int k   = cells_for(b, h);
      const unsigned int m   = cells_for(H - b, h);
      const unsigned int n_r = cells_for(0.5 * (b - R + std::sqrt(2.) * b - R), h);
      const unsigned int n_u = cells_for(xa, h);
      const unsigned int n_d = cells_for(L - xb, h);

      std::vector<Point<2>>    vertices;
      std::vector<CellData<2>> cells;
      const auto               rectangle =
        [](const double x0, const double x1, const double y0, const double y1) {
          return [=](const double s, const double r) {
            return Point<2>(x0 + s * (x1 - x0), y0 + r * (y1 - y0));
          };
        };
      add_block(n_u, k, rectangle(0, xa, 0, b), vertices, cells);
      add_block(n_u, m, rectangle(0, xa, b, H), vertices, cells);
      add_block(2 * k, m, rectangle(xa, xb, b, H), vertices, cells);
      // Behind the weir: with a pit, three column blocks (before, over and after it) so
      // that its walls lie on column seams, and the pit's own block beneath the middle one.
      if (p.pit_depth > 0)
        {
          const double x0 = p.inlet_length + 2 * R + p.pit_start, x1 = x0 + p.pit_length;
          const double xs[] = {xb, x0, x1, L};
          for (unsigned int i = 0; i < 3; ++i)
            {
              if (xs[i + 1] - xs[i] < 1e-9 * L) // the pit starts at the block around the weir
                continue;
              const unsigned int n = cells_for(xs[i + 1] - xs[i], h);
              add_block(n, k, rectangle(xs[i], xs[i + 1], 0, b), vertices, cells);
              add_block(n, m, rectangle(xs[i], xs[i + 1], b, H), vertices, cells);
              if (i == 1)
                add_block(n,
                          cells_for(p.pit_depth, h),
                          rectangle(x0, x1, -p.pit_depth, 0),
                          vertices,
                          cells);
            }
        }
      else
        {
          add_block(n_d, k, rectangle(xb, L, 0, b), vertices, cells);
          add_block(n_d, m, rectangle(xb, L, b, H), vertices, cells);
        }

      // Ring: s runs from the left bottom corner up, over the top and down the
      // right side of the square; the inner point moves on the circle so that
      // the square's corners meet the 135 and 45 degree points.
      const auto ring = [=](const double s, const double r) {
        double   angle;
        Point<2> outer;
        if (s <= 0.25)
          {
            angle = M_PI - (s / 0.25) * (M_PI / 4);
            outer = Point<2>(xa, (s / 0.25) * b);
          }
        else if (s <= 0.75)
          {
            angle = 0.75 * M_PI - ((s - 0.25) / 0.5) * (M_PI / 2);
            outer = Point<2>(xa + ((s - 0.25) / 0.5) * 2 * b, b);
          }
        else
          {
            angle = 0.25 * M_PI - ((s - 0.75) / 0.25) * (M_PI / 4);
            outer = Point<2>(xb, b - ((s - 0.75) / 0.25) * b);
          }
        const Point<2> inner(xc + R * std::cos(angle), R * std::sin(angle));
        return Point<2>((1 - r) * inner[0] + r * outer[0], (1 - r) * inner[1] + r * outer[1]);
      };
      add_block(4 * k, n_r, ring, vertices, cells);

      SubCellData               subcell_data;
      std::vector<unsigned int> considered;
      GridTools::delete_duplicated_vertices(vertices, cells, subcell_data, considered, 1e-9 * L);
      // The blocks are assembled independently: orient the cells consistently
      // (deal.II needs it for neighbour relations across block seams).
      GridTools::invert_all_negative_measure_cells(vertices, cells);
      GridTools::consistently_order_cells(cells);
      tria.create_triangulation(vertices, cells, subcell_data);
    }

    /** Boundary and manifold ids of the weir channel, from face and cell centres. */
    template <int dim>
    void
    set_weir_ids(Triangulation<dim> &tria, const MeshParameters &p)
    {
      const unsigned int up  = dim - 1; // the vertical axis
      const double       R   = p.weir_height;
      const double       xc  = p.inlet_length + R;
      const double       L   = p.inlet_length + 2 * R + p.outlet_length;
      const double       H   = p.channel_height;
      const double       tol = 1e-9 * L;
      for (const auto &cell : tria.active_cell_iterators())
        {
          const Point<dim> c = cell->center();
          if (c[up] < 2 * R && std::abs(c[0] - xc) < 2 * R)
            cell->set_all_manifold_ids(tfi_manifold_id);
        }
      for (const auto &cell : tria.active_cell_iterators())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            {
              const Point<dim>   f = face->center();
              types::boundary_id id;
              if (std::abs(f[0]) < tol)
                id = inlet;
              else if (std::abs(f[0] - L) < tol)
                id = outlet;
              else if (std::abs(f[up] - H) < tol)
                id = atmosphere;
              else if (dim == 3 && std::abs(std::abs(f[1]) - 0.5 * p.width) < tol)
                id = sides;
              else if (f[up] < tol) // the floor, and the pit's floor and walls
                id = bottom;
              else
                {
                  id = weir;
                  face->set_all_manifold_ids(weir_manifold_id);
                }
              face->set_boundary_id(id);
            }
    }

    void
    weir_mesh(const MeshParameters &p, parallel::distributed::Triangulation<2, 2> &tria)
    {
      weir_coarse_mesh_2d(p, tria);
      set_weir_ids(tria, p);
      tria.set_manifold(weir_manifold_id,
                        PolarManifold<2>(Point<2>(p.inlet_length + p.weir_height, 0)));
      TransfiniteInterpolationManifold<2> tfi;
      tfi.initialize(tria);
      tria.set_manifold(tfi_manifold_id, tfi);
    }

    void
    weir_mesh(const MeshParameters &p, parallel::distributed::Triangulation<3, 3> &tria)
    {
      Triangulation<2> plane;
      weir_coarse_mesh_2d(p, plane);
      Triangulation<3>   extruded;
      const unsigned int layers = cells_for(p.width, p.coarse_cell_size);
      GridGenerator::extrude_triangulation(plane, layers + 1, p.width, extruded);
      // (x, y, z) -> (x, w/2 - z, y): a proper rotation, so that z is vertical
      // and the slice is centred on y = 0.
      const double w = p.width;
      GridTools::transform(
        [w](const Point<3> &q) {
          return Point<3>(q[0], 0.5 * w - q[2], q[1]);
        },
        extruded);
      tria.copy_triangulation(extruded);
      set_weir_ids(tria, p);
      tria.set_manifold(weir_manifold_id,
                        CylindricalManifold<3>(Tensor<1, 3>({0., 1., 0.}),
                                               Point<3>(p.inlet_length + p.weir_height, 0, 0)));
      TransfiniteInterpolationManifold<3> tfi;
      tfi.initialize(tria);
      tria.set_manifold(tfi_manifold_id, tfi);
    }

    std::map<types::boundary_id, std::string>
    default_names(const std::string &type, const unsigned int dim)
    {
      std::map<types::boundary_id, std::string> names;
      if (type == "box")
        {
          const char *axis = "xyz";
          for (unsigned int d = 0; d < dim; ++d)
            {
              names[2 * d]     = std::string(1, axis[d]) + "min";
              names[2 * d + 1] = std::string(1, axis[d]) + "max";
            }
        }
      else if (type == "weir")
        {
          names = {{inlet, "inlet"},
                   {outlet, "outlet"},
                   {bottom, "bottom"},
                   {weir, "weir"},
                   {atmosphere, "atmosphere"}};
          if (dim == 3)
            names[sides] = "sides";
        }
      else if (type == "channel with cylinder")
        names = {{0, "inflow"}, {1, "outflow"}, {2, "cylinder"}, {3, "walls"}};
      return names;
    }
  } // namespace



  types::boundary_id
  BoundaryInfo::id(const std::string &name, const std::string &parameter) const
  {
    for (const auto &[id, n] : names)
      if (n == name)
        return id;
    std::string allowed;
    for (const auto &n : all_names())
      allowed += (allowed.empty() ? "" : ", ") + n;
    throw InputError("`" + parameter + "` names boundary '" + name +
                     "', which the mesh does not have; its boundaries are: " + allowed +
                     " (see `Boundary names` in `subsection Mesh`).");
  }



  bool
  BoundaryInfo::is_periodic(const types::boundary_id id) const
  {
    for (const auto &p : periodic)
      if (p.first == id || p.second == id)
        return true;
    return false;
  }



  std::vector<std::string>
  BoundaryInfo::all_names() const
  {
    std::vector<std::string> result;
    for (const auto &entry : names)
      result.push_back(entry.second);
    return result;
  }



  void
  MeshParameters::declare_parameters(ParameterHandler &prm, const unsigned int dim)
  {
    const std::string zeros = dim == 2 ? "0, 0" : "0, 0, 0";
    const std::string ones  = dim == 2 ? "1, 1" : "1, 1, 1";
    prm.enter_subsection("Mesh");
    prm.declare_entry("Type",
                      "box",
                      Patterns::Selection("box|weir|channel with cylinder|gmsh"),
                      "`box`: a rectangle/brick (subsection Box), boundaries "
                      "xmin, xmax, ymin, ymax(, zmin, zmax). `weir`: the seed's "
                      "channel with a half-cylinder weir (subsection Weir); flow "
                      "in +x, vertical axis y in 2D and z in 3D; boundaries inlet, "
                      "outlet, bottom, weir, atmosphere(, sides). `channel with "
                      "cylinder`: the DFG benchmark channel [0, 2.2] x [0, 0.41] (x [0, 0.41]) "
                      "around a cylinder of radius 0.05 at (0.2, 0.2); boundaries "
                      "inflow, outflow, cylinder, walls. `gmsh`: a .msh "
                      "file (subsection Gmsh); name its physical ids in `Boundary "
                      "names`.");
    prm.declare_entry("Initial global refinement",
                      "0",
                      Patterns::Integer(0, 20),
                      "Global refinements of the coarse mesh before the run.");
    prm.declare_entry("Periodic boundaries",
                      "",
                      Patterns::Anything(),
                      "Comma-separated pairs `a:b` of boundary names that are one boundary "
                      "by translation along an axis (e.g. `xmin:xmax, ymin:ymax` of a box): "
                      "the fluid flows out of one and into the other. Grains do not cross "
                      "them yet (give them `Particles = wall` or `symmetry`); the phase "
                      "fraction and the scalar field do not take them yet.");
    prm.declare_entry("Boundary names",
                      "",
                      Patterns::Anything(),
                      "Comma-separated `key: name` pairs that (re)name boundaries; "
                      "the key is a boundary id or a generator's default name, e.g. "
                      "`xmin: inlet, 1: outlet`. Each name gets a subsection in "
                      "`subsection Boundary conditions`.");
    prm.enter_subsection("Box");
    prm.declare_entry("Lower corner",
                      zeros,
                      Patterns::Anything(),
                      "Lowest corner (m), dim comma-separated coordinates.");
    prm.declare_entry("Upper corner",
                      ones,
                      Patterns::Anything(),
                      "Highest corner (m), dim comma-separated coordinates.");
    prm.declare_entry("Subdivisions",
                      ones,
                      Patterns::Anything(),
                      "Coarse cells per direction, dim comma-separated integers.");
    prm.declare_entry(
      "Grading",
      ones,
      Patterns::Anything(),
      "The ratio r of the sizes of successive coarse cells along each axis, dim "
      "comma-separated numbers >= 1. 1: the `Subdivisions` cells of the axis are all alike "
      "(the uniform box). r > 1: they form a geometric sequence h, r h, r^2 h, ... whose "
      "smallest cell h is at the side(s) of `Grade towards`; with n cells the largest is "
      "r^(n-1) h (`min`, `max`) or r^(ceil(n/2)-1) h (`both`). E.g. a wall-resolved channel "
      "between ymin and ymax: `Grading = 1, 1.1` and `Grade towards = both, both`. "
      "`Initial global refinement` halves every coarse cell, so the size changes by r "
      "between coarse cells only. A graded axis may carry a pair of `Periodic boundaries` "
      "(its two sides keep the same faces), and so may the axes across it.");
    prm.declare_entry("Grade towards",
                      dim == 2 ? "both, both" : "both, both, both",
                      Patterns::Anything(),
                      "Where the smallest coarse cell of each graded axis is (see `Grading`), "
                      "dim comma-separated words: `min` (at the axis' min side, the cells "
                      "grow towards max), `max` (the reverse), or `both` (symmetric: the "
                      "smallest at both sides, the largest in the middle, one largest cell "
                      "for an odd number of cells, two for an even one). An axis of `Grading` "
                      "1 is uniform whatever its word.");
    prm.leave_subsection();
    prm.enter_subsection("Weir");
    prm.declare_entry("Inlet length",
                      "0.5",
                      Patterns::Double(0.),
                      "Distance from the inlet to the foot of the weir (m) [seed Table 2].");
    prm.declare_entry("Outlet length",
                      "1.0",
                      Patterns::Double(0.),
                      "Distance from the downstream foot of the weir to the outlet (m).");
    prm.declare_entry("Weir height",
                      "0.095",
                      Patterns::Double(0.),
                      "Radius = height of the half-cylinder weir (m).");
    prm.declare_entry("Channel height", "0.342", Patterns::Double(0.), "Height of the domain (m).");
    prm.declare_entry("Width",
                      "0.04",
                      Patterns::Double(0.),
                      "Width of the 3D slice (m), centred on y = 0; unused in 2D.");
    prm.declare_entry("Coarse cell size",
                      "0.095",
                      Patterns::Double(0.),
                      "Target size of the coarse cells (m); refinement halves it.");
    prm.declare_entry("Pit depth",
                      "0",
                      Patterns::Double(0.),
                      "Depth of a recess in the floor behind the weir (m), for a bed of grains "
                      "whose surface lies level with the floor (the bottom boundary: its "
                      "floor and walls); 0: no pit, the floor is flat.");
    prm.declare_entry("Pit start",
                      "0.1",
                      Patterns::Double(0.),
                      "Distance from the downstream foot of the weir to the pit's upstream "
                      "wall (m); at least `Weir height` (the block around the weir).");
    prm.declare_entry("Pit length", "0.4", Patterns::Double(0.), "Length of the pit in x (m).");
    prm.leave_subsection();
    prm.enter_subsection("Gmsh");
    prm.declare_entry("File name",
                      "",
                      Patterns::Anything(),
                      "The .msh file, relative to the working directory.");
    prm.leave_subsection();
    prm.leave_subsection();
  }



  void
  MeshParameters::parse_parameters(ParameterHandler &prm, const unsigned int dim)
  {
    prm.enter_subsection("Mesh");
    type                = prm.get("Type");
    initial_refinement  = prm.get_integer("Initial global refinement");
    boundary_names      = prm.get("Boundary names");
    periodic_boundaries = prm.get("Periodic boundaries");
    prm.enter_subsection("Box");
    lower                                  = get_double_list(prm, "Lower corner");
    upper                                  = get_double_list(prm, "Upper corner");
    std::vector<double>            n       = get_double_list(prm, "Subdivisions");
    const std::vector<std::string> towards = split_and_trim(prm.get("Grade towards"), ',');
    grading =
      parse_double_list(prm.get("Grading"), "Grading` in `subsection Mesh / subsection Box");
    prm.leave_subsection();
    prm.enter_subsection("Weir");
    inlet_length     = get_positive(prm, "Inlet length", "subsection Mesh / subsection Weir");
    outlet_length    = get_positive(prm, "Outlet length", "subsection Mesh / subsection Weir");
    weir_height      = get_positive(prm, "Weir height", "subsection Mesh / subsection Weir");
    channel_height   = get_positive(prm, "Channel height", "subsection Mesh / subsection Weir");
    width            = get_positive(prm, "Width", "subsection Mesh / subsection Weir");
    coarse_cell_size = get_positive(prm, "Coarse cell size", "subsection Mesh / subsection Weir");
    pit_depth        = prm.get_double("Pit depth");
    pit_start        = prm.get_double("Pit start");
    pit_length       = prm.get_double("Pit length");
    prm.leave_subsection();
    prm.enter_subsection("Gmsh");
    file_name = prm.get("File name");
    prm.leave_subsection();
    prm.leave_subsection();

    if (type == "box")
      {
        const std::string where = "subsection Mesh / subsection Box";
        for (const auto &[name, list] :
             {std::pair<std::string, std::size_t>{"Lower corner", lower.size()},
              {"Upper corner", upper.size()},
              {"Subdivisions", n.size()}})
          check_input(list == dim,
                      "`" + name + "` in `" + where + "` needs " + std::to_string(dim) +
                        " comma-separated values for a " + std::to_string(dim) +
                        "D scene (it has " + std::to_string(list) + ").");
        lower.resize(dim);
        upper.resize(dim);
        subdivisions.resize(dim);
        for (unsigned int d = 0; d < dim; ++d)
          {
            check_input(upper[d] > lower[d],
                        "`Upper corner` must exceed `Lower corner` in every coordinate (`" + where +
                          "`); coordinate " + std::to_string(d) + " does not.");
            check_input(n[d] >= 1 && n[d] == std::floor(n[d]),
                        "`Subdivisions` in `" + where + "` must be whole numbers >= 1.");
            subdivisions[d] = static_cast<unsigned int>(n[d]);
          }

        const std::string axes = dim == 2 ? "x, y" : "x, y, z";
        check_input(grading.size() == dim,
                    "`Grading` in `" + where + "` needs " + std::to_string(dim) +
                      " comma-separated ratios >= 1 (one per axis " + axes +
                      "; 1: uniform) for a " + std::to_string(dim) + "D scene (it has " +
                      std::to_string(grading.size()) + ").");
        check_input(towards.size() == dim,
                    "`Grade towards` in `" + where + "` needs " + std::to_string(dim) +
                      " comma-separated words among min, max, both (one per axis " + axes +
                      ") for a " + std::to_string(dim) + "D scene (it has " +
                      std::to_string(towards.size()) + ").");
        grade_towards.resize(dim);
        for (unsigned int d = 0; d < dim; ++d)
          {
            const std::string  axis(1, "xyz"[d]);
            std::ostringstream ratio;
            ratio << grading[d];
            check_input(grading[d] >= 1,
                        "`Grading` in `" + where + "`: the ratio of axis " + axis + " is " +
                          ratio.str() +
                          "; give a ratio >= 1 (1: uniform) and put the smallest cell on "
                          "the side you want with `Grade towards` (min, max or both), not "
                          "with a ratio below 1.");
            if (towards[d] == "min")
              grade_towards[d] = GradeTowards::min;
            else if (towards[d] == "max")
              grade_towards[d] = GradeTowards::max;
            else if (towards[d] == "both")
              grade_towards[d] = GradeTowards::both;
            else
              throw InputError("`Grade towards` in `" + where + "`: '" + towards[d] + "' (axis " +
                               axis + ") is not one of min, max, both.");
            // (a ratio so large that the smallest cell vanishes next to the largest)
            const auto sizes =
              graded_cell_sizes(upper[d] - lower[d], subdivisions[d], grading[d], grade_towards[d]);
            const double h_min = *std::min_element(sizes.begin(), sizes.end());
            check_input(std::isfinite(h_min) && h_min > 1e-10 * (upper[d] - lower[d]),
                        "`Grading` in `" + where + "`: the ratio " + ratio.str() + " of axis " +
                          axis + " over " + std::to_string(subdivisions[d]) +
                          " cells makes its smallest cell vanish next to its largest; lower "
                          "the ratio or the `Subdivisions`.");
          }
      }
    else if (type == "weir")
      {
        const std::string where = "subsection Mesh / subsection Weir";
        check_input(inlet_length > weir_height && outlet_length > weir_height,
                    "`Inlet length` and `Outlet length` in `" + where +
                      "` must exceed `Weir height` (the block around the weir is 2R wide).");
        check_input(channel_height > 2 * weir_height,
                    "`Channel height` in `" + where + "` must exceed twice `Weir height`.");
        if (pit_depth > 0)
          {
            check_input(pit_start >= weir_height - 1e-12,
                        "`Pit start` = " + std::to_string(pit_start) + " in `" + where +
                          "` must be at least `Weir height` (" + std::to_string(weir_height) +
                          "): the pit lies behind the block around the weir.");
            check_input(pit_length > 0 && pit_start + pit_length < outlet_length - 1e-12,
                        "The pit (`Pit start` + `Pit length` = " +
                          std::to_string(pit_start + pit_length) + " in `" + where +
                          "`) must end before the outlet (`Outlet length` = " +
                          std::to_string(outlet_length) + ") and be longer than 0.");
          }
      }
    else if (type == "gmsh")
      {
        check_input(!file_name.empty(),
                    "`Type = gmsh` in `subsection Mesh` needs `File name` in `subsection Gmsh`.");
        std::ifstream f(file_name);
        check_input(static_cast<bool>(f),
                    "Mesh file '" + file_name +
                      "' (`File name` in `subsection Mesh / subsection "
                      "Gmsh`) cannot be opened; the path is relative to the working directory.");
      }
  }



  BoundaryInfo
  MeshParameters::boundary_info(const unsigned int dim) const
  {
    BoundaryInfo info;
    info.names = default_names(type, dim);
    if (type == "weir")
      // The half cylinder stands on the bottom at x = inlet + R; its axis is z
      // in 2D (the plane's normal) and y (across the slice) in 3D.
      info.cylinders[weir] = BoundaryCylinder{{{inlet_length + weir_height, 0, 0}},
                                              dim == 2 ? std::array<double, 3>{{0, 0, 1}} :
                                                         std::array<double, 3>{{0, 1, 0}},
                                              weir_height};
    else if (type == "channel with cylinder")
      info.cylinders[2] = BoundaryCylinder{{{0.2, 0.2, 0}}, {{0, 0, 1}}, 0.05};
    const auto defaults = info.names;
    for (const auto &pair : split_and_trim(boundary_names, ','))
      {
        const auto colon = pair.find(':');
        check_input(colon != std::string::npos,
                    "`Boundary names` in `subsection Mesh`: '" + pair +
                      "' is not of the form `key: name` (key = id or default name).");
        const std::string key  = trim(pair.substr(0, colon));
        const std::string name = trim(pair.substr(colon + 1));
        check_input(!name.empty() && name.find_first_of(" \t/") == std::string::npos,
                    "`Boundary names` in `subsection Mesh`: the name for '" + key +
                      "' must be one word without '/'.");
        bool found = false;
        for (const auto &[id, default_name] : defaults)
          if (default_name == key)
            {
              info.names[id] = name;
              found          = true;
            }
        if (!found)
          {
            check_input(key.find_first_not_of("0123456789") == std::string::npos,
                        "`Boundary names` in `subsection Mesh`: '" + key +
                          "' is neither a boundary id nor a default name of the `" + type +
                          "` mesh.");
            info.names[static_cast<types::boundary_id>(std::stoul(key))] = name;
          }
      }
    std::set<std::string> unique;
    for (const auto &entry : info.names)
      check_input(unique.insert(entry.second).second,
                  "`Boundary names` in `subsection Mesh` gives the name '" + entry.second +
                    "' to two boundaries; names must be unique.");

    const std::string where = "`Periodic boundaries` in `subsection Mesh`";
    for (const auto &pair : split_and_trim(periodic_boundaries, ','))
      {
        const auto colon = pair.find(':');
        check_input(colon != std::string::npos,
                    where + ": '" + pair + "' is not of the form `a:b` (two boundary names).");
        PeriodicPair p;
        p.first  = info.id(trim(pair.substr(0, colon)), "Periodic boundaries");
        p.second = info.id(trim(pair.substr(colon + 1)), "Periodic boundaries");
        check_input(p.first != p.second && !info.is_periodic(p.first) &&
                      !info.is_periodic(p.second),
                    where +
                      ": each boundary may be in one pair only, paired with another "
                      "boundary ('" +
                      pair + "').");
        info.periodic.push_back(p);
      }
    return info;
  }



  std::vector<double>
  graded_cell_sizes(const double                       length,
                    const unsigned int                 n,
                    const double                       ratio,
                    const MeshParameters::GradeTowards towards)
  {
    // The weights r^k, k the cell's distance (in cells) from the nearest side that has the
    // smallest cell, scaled to the length.
    std::vector<double> sizes(n);
    double              sum = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        const unsigned int k =
          towards == MeshParameters::GradeTowards::min ? i :
          towards == MeshParameters::GradeTowards::max ? n - 1 - i :
                                                         std::min(i, n - 1 - i);
        sizes[i] = std::pow(ratio, static_cast<double>(k));
        sum += sizes[i];
      }
    for (auto &h : sizes)
      h *= length / sum;
    return sizes;
  }



  template <int dim>
  void
  create_coarse_mesh(parallel::distributed::Triangulation<dim, dim> &tria,
                     const MeshParameters                           &p,
                     BoundaryInfo                                   &info)
  {
    if (p.type == "box")
      {
        Point<dim> lower, upper;
        for (unsigned int d = 0; d < dim; ++d)
          {
            lower[d] = p.lower[d];
            upper[d] = p.upper[d];
          }
        bool graded = false;
        for (unsigned int d = 0; d < dim; ++d)
          graded = graded || (p.grading[d] != 1 && p.subdivisions[d] > 1);
        if (!graded)
          GridGenerator::subdivided_hyper_rectangle(tria, p.subdivisions, lower, upper, true);
        else
          {
            std::vector<std::vector<double>> steps(dim);
            for (unsigned int d = 0; d < dim; ++d)
              steps[d] = graded_cell_sizes(upper[d] - lower[d],
                                           p.subdivisions[d],
                                           p.grading[d],
                                           p.grade_towards[d]);
            GridGenerator::subdivided_hyper_rectangle(tria, steps, lower, upper, true);
          }
      }
    else if (p.type == "weir")
      weir_mesh(p, tria);
    else if (p.type == "channel with cylinder")
      {
        // The DFG benchmark geometry (Schaefer & Turek 1996): [0, 2.2] x [0, 0.41]
        // (x [0, 0.41] in 3D) minus a cylinder of radius 0.05 at (0.2, 0.2), with a
        // polar/cylindrical manifold on the cylinder and transfinite cells around it.
        GridGenerator::channel_with_cylinder(tria, 0.03, 2, 2.0, true);
      }
    else
      {
        GridIn<dim> grid_in;
        grid_in.attach_triangulation(tria);
        std::ifstream file(p.file_name);
        try
          {
            grid_in.read_msh(file);
          }
        catch (const std::exception &e)
          {
            throw InputError("Mesh file '" + p.file_name +
                             "' could not be read as a gmsh .msh file of dimension " +
                             std::to_string(dim) + ".");
          }
      }

    std::set<types::boundary_id> present;
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary())
          present.insert(face->boundary_id());
    for (const auto id : present)
      check_input(info.names.count(id) == 1,
                  "The mesh has boundary id " + std::to_string(id) + " without a name: add `" +
                    std::to_string(id) + ": <name>` to `Boundary names` in `subsection Mesh`.");
    for (const auto &[id, name] : info.names)
      check_input(present.count(id) == 1,
                  "`Boundary names` in `subsection Mesh` names boundary id " + std::to_string(id) +
                    " ('" + name + "'), which the mesh does not have.");

    // The periodic pairs: the axis from a face of the first boundary to the centre of its
    // cell, then the faces matched by translation along it (every rank holds the whole
    // coarse mesh, so each finds the same).
    std::vector<GridTools::PeriodicFacePair<typename Triangulation<dim>::cell_iterator>> faces;
    for (auto &pair : info.periodic)
      {
        const std::string names = "'" + info.names.at(pair.first) + ":" +
                                  info.names.at(pair.second) + "' of `Periodic boundaries` " +
                                  "in `subsection Mesh`";
        unsigned int   n_first = 0, n_second = 0;
        Tensor<1, dim> offset;
        Point<dim>     first_face, second_face;
        for (const auto &cell : tria.cell_iterators_on_level(0))
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                const auto id = cell->face(f)->boundary_id();
                if (id == pair.first && n_first++ == 0)
                  {
                    offset     = cell->face(f)->center() - cell->center();
                    first_face = cell->face(f)->center();
                  }
                if (id == pair.second && n_second++ == 0)
                  second_face = cell->face(f)->center();
              }
        unsigned int axis = 0;
        for (unsigned int d = 1; d < dim; ++d)
          if (std::abs(offset[d]) > std::abs(offset[axis]))
            axis = d;
        pair.direction     = axis;
        pair.lower         = std::min(first_face[axis], second_face[axis]);
        pair.upper         = std::max(first_face[axis], second_face[axis]);
        const auto before  = faces.size();
        bool       matched = n_first > 0 && n_first == n_second;
        if (matched)
          try
            {
              GridTools::collect_periodic_faces(tria, pair.first, pair.second, axis, faces);
            }
          catch (const std::exception &)
            {
              matched = false; // (deal.II found faces without a partner)
            }
        check_input(matched && faces.size() - before == n_first,
                    "The boundaries " + names +
                      " do not match face by face by a translation "
                      "along axis " +
                      std::to_string(axis) +
                      ": they must have the same faces, "
                      "shifted.");
      }
    if (!faces.empty())
      tria.add_periodicity(faces);
  }



  template <int dim>
  void
  add_periodicity_constraints(const DoFHandler<dim, dim> &dof_handler,
                              const BoundaryInfo         &info,
                              AffineConstraints<double>  &constraints)
  {
    for (const auto &pair : info.periodic)
      DoFTools::make_periodicity_constraints(dof_handler,
                                             pair.first,
                                             pair.second,
                                             pair.direction,
                                             constraints);
  }

  template void
  add_periodicity_constraints<2>(const DoFHandler<2, 2> &,
                                 const BoundaryInfo &,
                                 AffineConstraints<double> &);
  template void
  add_periodicity_constraints<3>(const DoFHandler<3, 3> &,
                                 const BoundaryInfo &,
                                 AffineConstraints<double> &);

  template void
  create_coarse_mesh<2>(parallel::distributed::Triangulation<2, 2> &,
                        const MeshParameters &,
                        BoundaryInfo &);
  template void
  create_coarse_mesh<3>(parallel::distributed::Triangulation<3, 3> &,
                        const MeshParameters &,
                        BoundaryInfo &);
} // namespace vofdem
