// The active cells of the mesh of prm/dfg-2d-*.prm (deal.II's channel_with_cylinder with
// the arguments of vofdem's `channel with cylinder`) after a number of global
// refinements, as text for run.py: the vertices, each cell's four vertex indices (deal.II
// order) and each boundary edge with its boundary id (0 inflow, 1 outflow, 2 cylinder,
// 3 walls). Refinement puts the new vertices on the cylinder's manifold, so the
// finite-volume mesh's polygon has its corners on the circle.
//
// usage: export_mesh LEVEL FILE
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <cstdlib>
#include <fstream>
#include <iostream>

int
main(int argc, char **argv)
{
  using namespace dealii;
  if (argc != 3)
    {
      std::cerr << "usage: export_mesh LEVEL FILE\n";
      return 1;
    }
  Triangulation<2> tria;
  GridGenerator::channel_with_cylinder(tria, 0.03, 2, 2.0, true);
  tria.refine_global(std::atoi(argv[1]));

  std::ofstream out(argv[2]);
  out.precision(17);
  out << tria.n_vertices() << '\n';
  for (const auto &p : tria.get_vertices())
    out << p[0] << ' ' << p[1] << '\n';
  out << tria.n_active_cells() << '\n';
  unsigned int n_boundary = 0;
  for (const auto &cell : tria.active_cell_iterators())
    {
      for (const auto v : cell->vertex_indices())
        out << cell->vertex_index(v) << (v == 3 ? '\n' : ' ');
      for (const auto f : cell->face_indices())
        n_boundary += cell->face(f)->at_boundary();
    }
  out << n_boundary << '\n';
  for (const auto &cell : tria.active_cell_iterators())
    for (const auto f : cell->face_indices())
      if (cell->face(f)->at_boundary())
        out << cell->face(f)->vertex_index(0) << ' ' << cell->face(f)->vertex_index(1) << ' '
            << static_cast<int>(cell->face(f)->boundary_id()) << '\n';
  std::cout << tria.n_active_cells() << " cells\n";
}
