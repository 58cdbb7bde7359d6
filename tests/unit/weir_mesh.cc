// The weir channel mesh (seed Tables 2-3): boundary ids, and area/volume and weir
// surface converging to the exact values under refinement with a Q2 mapping; with a pit in
// the floor (0.4 m long, 30 mm deep), also the bottom's area (floor, pit walls and floor),
// exact at every level.
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/fe/fe_nothing.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>

#include <vofdem/core/mesh.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>

using namespace dealii;

template <int dim>
void
test(const unsigned int n_levels, const double pit_depth = 0)
{
  const MPI_Comm         comm = MPI_COMM_WORLD;
  vofdem::MeshParameters p;
  p.type                    = "weir";
  p.pit_depth               = pit_depth;
  vofdem::BoundaryInfo info = p.boundary_info(dim);

  parallel::distributed::Triangulation<dim> tria(comm);
  vofdem::create_coarse_mesh(tria, p, info);

  const double R = p.weir_height, L = p.inlet_length + 2 * R + p.outlet_length,
               H = p.channel_height, W = dim == 3 ? p.width : 1.;
  const double exact_volume = W * (L * H - M_PI * R * R / 2 + p.pit_length * pit_depth);
  const double exact_weir   = W * M_PI * R;
  const double exact_bottom = W * (L - 2 * R + 2 * pit_depth);

  std::cout << dim << "D weir channel" << (pit_depth > 0 ? " with a pit" : "") << ", boundaries:";
  for (const auto &[id, name] : info.names)
    std::cout << ' ' << id << '=' << name;
  std::cout << '\n';

  const MappingQ<dim>   mapping(2);
  const QGauss<dim>     quadrature(3);
  const QGauss<dim - 1> face_quadrature(3);
  const FE_Q<dim>       fe(1);
  for (unsigned int level = 0; level < n_levels; ++level)
    {
      if (level > 0)
        tria.refine_global(1);
      FEValues<dim>     fe_values(mapping, fe, quadrature, update_JxW_values);
      FEFaceValues<dim> face_values(mapping, fe, face_quadrature, update_JxW_values);
      double            volume = 0;
      std::map<types::boundary_id, double> area;
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              volume += fe_values.JxW(q);
            for (const unsigned int f : cell->face_indices())
              if (cell->face(f)->at_boundary())
                {
                  face_values.reinit(cell, f);
                  for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                    area[cell->face(f)->boundary_id()] += face_values.JxW(q);
                }
          }
      volume             = Utilities::MPI::sum(volume, comm);
      const double weir  = Utilities::MPI::sum(area[3], comm);
      const double inlet = Utilities::MPI::sum(area[0], comm);
      std::cout << std::scientific << std::setprecision(3) << "  level " << level << ": "
                << tria.n_global_active_cells() << " cells, volume error "
                << std::abs(volume - exact_volume) / exact_volume << ", weir surface error "
                << std::abs(weir - exact_weir) / exact_weir << ", inlet area error "
                << std::abs(inlet - W * H) / (W * H);
      if (pit_depth > 0)
        std::cout << ", bottom area error "
                  << std::abs(Utilities::MPI::sum(area[2], comm) - exact_bottom) / exact_bottom;
      std::cout << '\n';
    }
}

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  test<2>(4);
  test<3>(3);
  test<2>(3, 0.03);
  test<3>(2, 0.03);
  return 0;
}
