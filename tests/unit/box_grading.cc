// Graded box meshes (`Grading`, `Grade towards`): the coarse cell sizes along each axis, their
// ratios and sum, the boundary ids, and periodic pairs along and across a graded axis.
#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <vofdem/core/mesh.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <vector>

using namespace dealii;
using Towards = vofdem::MeshParameters::GradeTowards;

namespace
{
  const char *
  name(const Towards t)
  {
    return t == Towards::min ? "min" : t == Towards::max ? "max" : "both";
  }

  void
  print_sizes(const std::vector<double> &h)
  {
    double sum = 0;
    for (const double x : h)
      sum += x;
    std::cout << "  sizes";
    for (const double x : h)
      std::cout << ' ' << x;
    std::cout << "\n  ratios";
    for (unsigned int i = 1; i < h.size(); ++i)
      std::cout << ' ' << h[i] / h[i - 1];
    std::cout << "\n  sum " << sum << '\n';
  }

  /** The coarse cell sizes of the mesh along `axis`, from its vertices (min side first). */
  template <int dim>
  std::vector<double>
  mesh_sizes(const Triangulation<dim> &tria, const unsigned int axis)
  {
    std::vector<double> x;
    for (const auto &v : tria.get_vertices())
      x.push_back(v[axis]);
    std::sort(x.begin(), x.end());
    x.erase(std::unique(x.begin(),
                        x.end(),
                        [](double a, double b) {
                          return b - a < 1e-12;
                        }),
            x.end());
    std::vector<double> h;
    for (unsigned int i = 1; i < x.size(); ++i)
      h.push_back(x[i] - x[i - 1]);
    return h;
  }

  template <int dim>
  void
  test_mesh(const std::vector<double>  &grading,
            const std::vector<Towards> &towards,
            const std::string          &periodic)
  {
    vofdem::MeshParameters p;
    p.lower                                        = {0, -1, 2};
    p.upper                                        = {2, 1, 3};
    p.subdivisions                                 = {3, 5, 4};
    p.grading                                      = grading;
    p.grade_towards                                = towards;
    p.periodic_boundaries                          = periodic;
    vofdem::BoundaryInfo                      info = p.boundary_info(dim);
    parallel::distributed::Triangulation<dim> tria(MPI_COMM_WORLD);
    vofdem::create_coarse_mesh(tria, p, info);

    std::cout << dim << "D box, Grading";
    for (unsigned int d = 0; d < dim; ++d)
      std::cout << ' ' << grading[d];
    std::cout << ", Grade towards";
    for (unsigned int d = 0; d < dim; ++d)
      std::cout << ' ' << name(towards[d]);
    std::cout << ", periodic '" << periodic << "': " << tria.n_global_active_cells() << " cells\n";
    for (unsigned int d = 0; d < dim; ++d)
      {
        std::cout << " axis " << d << '\n';
        print_sizes(mesh_sizes(tria, d));
      }
    // The boundary ids of the uniform box: 2d on the lower side of axis d, 2d + 1 on the upper.
    std::map<types::boundary_id, unsigned int> faces;
    bool                                       ids_right = true;
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          {
            const auto id = cell->face(f)->boundary_id();
            ++faces[id];
            const unsigned int d    = id / 2;
            const double       side = id % 2 == 0 ? p.lower[d] : p.upper[d];
            ids_right = ids_right && std::abs(cell->face(f)->center()[d] - side) < 1e-12;
          }
    std::cout << " boundary faces";
    for (const auto &[id, n] : faces)
      std::cout << ' ' << info.names.at(id) << '=' << n;
    std::cout << (ids_right ? ", each on its side" : ", ids WRONG") << '\n';
    for (const auto &pair : info.periodic)
      std::cout << " periodic " << info.names.at(pair.first) << ':' << info.names.at(pair.second)
                << " along axis " << pair.direction << ", from " << pair.lower << " to "
                << pair.upper << '\n';
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::cout << std::setprecision(12);

  // The sequences: r = 2 over 5 and 4 cells towards each side; r = 1 is uniform.
  for (const unsigned int n : {5u, 4u})
    for (const Towards t : {Towards::min, Towards::max, Towards::both})
      {
        std::cout << "n = " << n << ", r = 2, towards " << name(t) << '\n';
        print_sizes(vofdem::graded_cell_sizes(3., n, 2., t));
      }
  std::cout << "n = 4, r = 1\n";
  print_sizes(vofdem::graded_cell_sizes(3., 4, 1., Towards::both));
  std::cout << "n = 1, r = 1.5\n";
  print_sizes(vofdem::graded_cell_sizes(3., 1, 1.5, Towards::min));

  // Ratio 1 everywhere: the uniform box. A graded y with a periodic x (the channel), and a
  // periodic pair along a graded axis (both sides have the same faces).
  test_mesh<2>({1, 1, 1}, {Towards::both, Towards::both, Towards::both}, "");
  test_mesh<2>({1, 1.1, 1}, {Towards::both, Towards::min, Towards::both}, "xmin:xmax");
  test_mesh<2>({1.2, 1.3, 1}, {Towards::both, Towards::max, Towards::both}, "xmin:xmax, ymin:ymax");
  test_mesh<3>({1, 1.1, 1.5}, {Towards::min, Towards::both, Towards::max}, "xmin:xmax, zmin:zmax");
  return 0;
}
