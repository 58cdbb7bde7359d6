# The mesh exporter of the OpenFOAM peer (run.py builds it; not part of vofdem's build).
cmake_minimum_required(VERSION 3.13)
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR})
deal_ii_initialize_cached_variables()
project(dfg_export_mesh CXX)
add_executable(export_mesh export_mesh.cc)
deal_ii_setup_target(export_mesh)
