# vofdem: a deal.II VOF-DEM solver for sediment erosion in free-surface flow.
cmake_minimum_required(VERSION 3.18)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type: Release (default) or Debug" FORCE)
endif()

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})

# The solver needs a parallel deal.II: refuse early, with the package that provides it.
foreach(_feature MPI P4EST TRILINOS HDF5)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR
      "vofdem needs deal.II configured with ${_feature} (DEAL_II_WITH_${_feature} is OFF in "
      "${deal.II_DIR}). On Debian 12 install libdeal.ii-dev, which has all of MPI, p4est, "
      "Trilinos and HDF5 (scripts/install-dependencies.sh does it).")
  endif()
endforeach()

deal_ii_initialize_cached_variables()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

project(vofdem CXX)

file(GLOB_RECURSE VOFDEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/source/*.cc)
list(REMOVE_ITEM VOFDEM_SOURCES ${CMAKE_SOURCE_DIR}/source/main.cc)

# A shared library so that the registration objects of every model are always linked in.
add_library(vofdem_lib SHARED ${VOFDEM_SOURCES})
set_target_properties(vofdem_lib PROPERTIES OUTPUT_NAME vofdem)
target_include_directories(vofdem_lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
deal_ii_setup_target(vofdem_lib)
# The DEM's files are compiled as one translation unit (CMake's unity build of one group):
# the per-grain loops of step(), the contacts, the ghost exchange and the move prediction
# inline one another as they did when they were one file (the split cost 10-17 % of the
# DEM's run time as separate units; doc/benchmarks.md). The files stay one responsibility
# each; the dem_solver*.cc must not define file-local names that clash.
file(GLOB VOFDEM_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/source/dem/dem_solver*.cc)
set_source_files_properties(${VOFDEM_DEM_SOURCES} PROPERTIES UNITY_GROUP dem)
set_target_properties(vofdem_lib PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)

add_executable(vofdem ${CMAKE_SOURCE_DIR}/source/main.cc)
target_link_libraries(vofdem vofdem_lib)
deal_ii_setup_target(vofdem)

enable_testing()
add_subdirectory(tests)
