# The list of tests. Quick ones run in CI; see tests/CMakeLists.txt for the helpers.

# --- unit tests ----------------------------------------------------------------------
vofdem_unit_test(statistics)
vofdem_unit_test(exact_sum)
vofdem_unit_test(exact_sum RANKS 2)
vofdem_unit_test(grid_sum)
vofdem_unit_test(grid_sum RANKS 2)
vofdem_unit_test(weir_mesh TOLERANCES "-r 1e-6 -a 1e-12")
vofdem_unit_test(dem_contact TOLERANCES "-r 1e-3 -a 1e-6")
vofdem_unit_test(drag_laws TOLERANCES "-r 1e-6 -a 1e-12")

# --- scenes --------------------------------------------------------------------------
# The default scene (prm/default.prm) as shipped, and on 2 ranks. Its mesh coarsens
# behind the particles; deal.II 9.4.1 can not coarsen a family split by a partition
# boundary, so `cells` and `dofs` may differ by a few between 1 and 2 ranks and are
# left out of that comparison (no_coarsening_np1_np2 compares every column).
vofdem_scene_test(scenes/default PRM scenes/default.prm OUTPUT scenes/default.output)
vofdem_compare_test(scenes/default_np1_np2 PRM scenes/default.prm RANKS_A 1 RANKS_B 2
  IGNORE "wall_time,cells,dofs" TOLERANCES "-r 1e-8 -a 1e-12")
vofdem_compare_test(scenes/no_coarsening_np1_np2 PRM scenes/no_coarsening.prm RANKS_A 1 RANKS_B 2
  TOLERANCES "-r 1e-8 -a 1e-12")
vofdem_restart_test(scenes/restart_np1 PRM scenes/default.prm RANKS 1 SPLIT_STEP 37)
vofdem_restart_test(scenes/restart_np2 PRM scenes/default.prm RANKS 2 SPLIT_STEP 23)
vofdem_scene_test(scenes/outflow PRM scenes/outflow.prm OUTPUT scenes/outflow.output)
vofdem_scene_test(scenes/particles_on_vertices PRM scenes/particles_on_vertices.prm RANKS 2
  OUTPUT scenes/particles_on_vertices.output IGNORE "wall_time,cells,dofs")
vofdem_scene_test(scenes/particles_amr_3d PRM scenes/particles_amr_3d.prm RANKS 2
  OUTPUT scenes/particles_amr_3d.output IGNORE "wall_time,cells,dofs")
vofdem_scene_test(scenes/hdf5 PRM scenes/hdf5.prm RANKS 2 OUTPUT scenes/hdf5.output
  IGNORE "wall_time,cells,dofs")
vofdem_scene_test(scenes/weir_2d PRM scenes/weir_2d.prm OUTPUT scenes/weir_2d.output)
vofdem_scene_test(scenes/weir_3d PRM scenes/weir_3d.prm RANKS 2 OUTPUT scenes/weir_3d.output)
vofdem_scene_test(scenes/gmsh PRM scenes/gmsh.prm OUTPUT scenes/gmsh.output)

# --- postprocessors ------------------------------------------------------------------
include(${CMAKE_CURRENT_SOURCE_DIR}/postprocess.cmake)

# --- bad input ----------------------------------------------------------------------
include(${CMAKE_CURRENT_SOURCE_DIR}/bad_input.cmake)
add_test(NAME bad_input/missing_scene_file
  COMMAND sh -c "! $<TARGET_FILE:vofdem> no-such-scene.prm 2> err.txt && grep -q \"Cannot open the scene file 'no-such-scene.prm'\" err.txt")
set_tests_properties(bad_input/missing_scene_file PROPERTIES LABELS quick)

# --- parameters and documentation ----------------------------------------------------
# doc/parameters.prm must be what `vofdem --print-parameters` prints
# (scripts/update-parameter-doc.sh rewrites it).
add_test(NAME doc/parameters_up_to_date
  COMMAND sh -c "$<TARGET_FILE:vofdem> --print-parameters | diff -u ${CMAKE_SOURCE_DIR}/doc/parameters.prm -")
set_tests_properties(doc/parameters_up_to_date PROPERTIES LABELS quick)
add_test(NAME doc/print_parameters_of_scene
  COMMAND sh -c "$<TARGET_FILE:vofdem> --print-parameters ${CMAKE_SOURCE_DIR}/prm/default.prm | grep -q 'set Directory *= output/default'")
set_tests_properties(doc/print_parameters_of_scene PROPERTIES LABELS quick)

# --- formatting ----------------------------------------------------------------------
find_program(CLANG_FORMAT_EXECUTABLE clang-format-14)
if(CLANG_FORMAT_EXECUTABLE)
  add_test(NAME format/clang_format
    COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-format.sh ${CLANG_FORMAT_EXECUTABLE}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(format/clang_format PROPERTIES LABELS quick)
endif()

# --- DEM -----------------------------------------------------------------------------
vofdem_scene_test(scenes/dem_bounce PRM scenes/dem_bounce.prm OUTPUT scenes/dem_bounce.output
  EVERY 200)
vofdem_scene_test(scenes/dem_settle PRM scenes/dem_settle.prm RANKS 2 OUTPUT scenes/dem_settle.output
  IGNORE "wall_time,cells,dofs" EVERY 250)
vofdem_restart_test(scenes/dem_restart_np1 PRM scenes/dem_restart.prm RANKS 1 SPLIT_STEP 2000)
vofdem_restart_test(scenes/dem_restart_np2 PRM scenes/dem_restart.prm RANKS 2 SPLIT_STEP 2000)
# The shipped 5 000-grain scene on 2 ranks, split between two load-balancing checks (step
# 100 repartitions by `Maximum imbalance`): the resumed run must keep the partition's state
# (its `partition_imbalance` column and the threshold of the next check) bit for bit.
vofdem_restart_test(scenes/dem_settle_5k_restart_np2 PRM scenes/dem-settle-5k-restart.prm RANKS 2
  SPLIT_STEP 150)
vofdem_scene_test(scenes/dem_settle_5k_shipped PRM scenes/dem-settle-5k.prm RANKS 2
  OUTPUT scenes/dem-settle-5k.output IGNORE "wall_time,cells,dofs" EVERY 20)
vofdem_scene_test(scenes/dem_settle_shipped PRM scenes/dem-settle.prm
  OUTPUT scenes/dem-settle.output IGNORE "wall_time,cells,dofs" EVERY 50)
vofdem_reference_test(dem/weir_rebound PRM scenes/dem_weir_rebound.prm
  CHECKS "mean_particle_velocity_x=0.8660254:3e-3,mean_particle_velocity_z=0.5:5e-3,particle_kinetic_energy=5.235987756e-06:2e-3")
vofdem_reference_test(dem/weir_rebound_np2 PRM scenes/dem_weir_rebound.prm RANKS 2
  CHECKS "mean_particle_velocity_x=0.8660254:3e-3,mean_particle_velocity_z=0.5:5e-3,particle_kinetic_energy=5.235987756e-06:2e-3")
vofdem_scene_test(dem/bed_settle PRM scenes/dem_bed_settle.prm OUTPUT scenes/dem_bed_settle.output
  IGNORE "wall_time" EVERY 2000)
set_tests_properties(dem/bed_settle PROPERTIES FIXTURES_SETUP dem_bed)
vofdem_reference_test(dem/bed_reuse_np2 PRM scenes/dem_bed_reuse.prm RANKS 2
  CHECKS "particles=355:0,particle_centroid_z=0.0035364580167277:1e-3")
set_tests_properties(dem/bed_reuse_np2 PROPERTIES FIXTURES_REQUIRED dem_bed)
vofdem_scene_test(dem/pour_np2 PRM scenes/dem_pour.prm RANKS 2 OUTPUT scenes/dem_pour.output
  IGNORE "wall_time" EVERY 400)
vofdem_scene_test(scenes/dem_rolling PRM scenes/dem_rolling.prm OUTPUT scenes/dem_rolling.output
  EVERY 2000)

# --- fluid ---------------------------------------------------------------------------
# Manufactured solutions (tests/scripts/mms_forcing.py): observed orders of the two finest
# levels. 2D has variable alpha_f, mu and an exchange term. Stabilised Q1/Q1: pressure 3/2
# in theory (observed 1.65). 3D Q2/Q1 pressure superconverges on these uniform meshes
# (observed 2.9 at 8^3 cells), so it is checked as "at least 2".
vofdem_convergence_test(fluid/mms_2d_taylor_hood PRM scenes/mms_2d.prm LEVELS "2 3 4 5"
  ORDERS "velocity_error_l2=3,velocity_error_h1=2,pressure_error_l2=2")
vofdem_convergence_test(fluid/mms_2d_q1q1 PRM scenes/mms_2d_q1q1.prm LEVELS "3 4 5 6"
  ORDERS "velocity_error_l2=2,velocity_error_h1=1,pressure_error_l2=1.5")
vofdem_convergence_test(fluid/mms_2d_q2q2 PRM scenes/mms_2d_q2q2.prm LEVELS "3 4 5"
  ORDERS "velocity_error_l2=3,velocity_error_h1=2,pressure_error_l2=2")
vofdem_convergence_test(fluid/mms_3d_taylor_hood PRM scenes/mms_3d.prm LEVELS "1 2 3"
  ORDERS "velocity_error_l2=3,velocity_error_h1=2,pressure_error_l2>=2")
# Poiseuille flow, velocity- and pressure-driven: exact in the Q2 space (errors ~1e-16;
# velocity_error_h1 ~1e-8 is the finite-difference gradient of the parsed exact solution).
vofdem_scene_test(fluid/poiseuille PRM scenes/poiseuille.prm OUTPUT scenes/poiseuille.output
  TOLERANCES "-r 1e-9 -a 1e-7")
vofdem_scene_test(fluid/poiseuille_pressure PRM scenes/poiseuille_pressure.prm
  OUTPUT scenes/poiseuille_pressure.output TOLERANCES "-r 1e-9 -a 1e-7")
# Two still layers (density ratio 833) with the interface on cell faces stay at rest:
# every max_velocity in the expected file is < 1e-10 and the absolute tolerance is 1e-8.
vofdem_scene_test(fluid/two_layers PRM scenes/two_layers.prm OUTPUT scenes/two_layers.output
  TOLERANCES "-r 1e30 -a 1e-8" IGNORE "wall_time,fluid_residual")
# A smooth stratification: spurious currents vanish at least at the pressure order (2);
# observed 2.8 (the L2-type velocity error gains an order over the pressure error).
vofdem_convergence_test(fluid/stratification PRM scenes/stratification.prm LEVELS "0 1 2 3"
  ORDERS "max_velocity>=2")
# A short transient (Re = 100 start-up, CFL-adaptive BDF2, Kelly refinement) on 1 and 2
# ranks. Direct solver: the runs agree to round-off; checked at 1e-10 (10 x the Newton
# tolerance). Q1/Q1 with GMRES-ILU (relative tolerance 1e-10): checked at 1e-8.
vofdem_compare_test(fluid/transient_np1_np2 PRM scenes/fluid_transient.prm RANKS_A 1 RANKS_B 2
  IGNORE "wall_time,fluid_residual" TOLERANCES "-r 1e-10 -a 1e-10")
vofdem_compare_test(fluid/transient_q1_gmres_np1_np2 PRM scenes/fluid_transient_q1.prm
  RANKS_A 1 RANKS_B 2 IGNORE "wall_time,fluid_residual,linear_iterations"
  TOLERANCES "-r 1e-8 -a 1e-8")
# Restart = unbroken run, bit for bit (wall time aside), at a checkpoint step.
vofdem_restart_test(fluid/restart_np1 PRM scenes/fluid_transient.prm RANKS 1 SPLIT_STEP 10)
vofdem_restart_test(fluid/restart_np2 PRM scenes/fluid_transient.prm RANKS 2 SPLIT_STEP 15)
# Temporal orders with variable dt (CFL-controlled, every dt halves with the CFL number).
vofdem_convergence_test(fluid/bdf2_order PRM scenes/bdf_order.prm VARY "Fluid/Maximum CFL"
  VALUES "0.2 0.1 0.05 0.025" ORDERS "velocity_error_l2=2")
vofdem_convergence_test(fluid/bdf1_order PRM scenes/bdf1_order.prm VARY "Fluid/Maximum CFL"
  VALUES "0.2 0.1 0.05 0.025" ORDERS "velocity_error_l2=1")
# DFG 2D-1 against Schaefer & Turek's reference values: the shipped scene (level 3, ~5 s:
# c_D 9e-7, c_L 1.6e-4, dp 2.1e-3) and one level coarser (c_D 1.2e-5, c_L 1.4e-3), each
# checked at about twice its measured error.
vofdem_reference_test(fluid/dfg_2d_1 PRM ../prm/dfg-2d-1.prm
  CHECKS "drag_coefficient=5.57953523384:2e-6,lift_coefficient=0.010618948146:4e-4,pressure_difference=0.11752016697:5e-3")
vofdem_reference_test(fluid/dfg_2d_1_level2 PRM scenes/dfg_2d_1_level2.prm
  CHECKS "drag_coefficient=5.57953523384:3e-5,lift_coefficient=0.010618948146:3e-3,pressure_difference=0.11752016697:2e-2")
# The short transient as a regression (cells, dofs, iterations, forces, CFL): fails if the
# Kelly indicator, the CFL step control or the solution transfer change.
vofdem_scene_test(fluid/transient PRM scenes/fluid_transient.prm OUTPUT scenes/fluid_transient.output
  IGNORE "wall_time,fluid_residual" TOLERANCES "-r 1e-7 -a 1e-9")
# Slip walls (plug flow exact, KLU), Picard, grad-div, steady cycles with Kelly refinement.
vofdem_scene_test(fluid/slip_channel PRM scenes/slip_channel.prm OUTPUT scenes/slip_channel.output
  TOLERANCES "-r 1e-9 -a 1e-7")
vofdem_reference_test(fluid/dfg_2d_1_picard PRM scenes/dfg_2d_1_picard.prm
  CHECKS "drag_coefficient=5.57953523384:3e-5,lift_coefficient=0.010618948146:3e-3")
vofdem_reference_test(fluid/dfg_2d_1_adaptive PRM scenes/dfg_2d_1_adaptive.prm
  CHECKS "drag_coefficient=5.57953523384:3e-4")
vofdem_convergence_test(fluid/mms_2d_graddiv PRM scenes/mms_2d_graddiv.prm LEVELS "3 4 5"
  ORDERS "velocity_error_l2=3,velocity_error_h1=2,pressure_error_l2=2")

# Sleeping: a resting bed with sleeping grains matches the bed without (within 1 % of d, none lost)
add_test(NAME dem/sleeping_matches_awake_np2
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/compare_beds.py
    --vofdem $<TARGET_FILE:vofdem> --workdir ${CMAKE_CURRENT_BINARY_DIR}/work/dem/sleeping_matches_awake
    --ranks 2 --prm-a ${CMAKE_CURRENT_BINARY_DIR}/scenes/dem_rest_sleeping.prm
    --prm-b ${CMAKE_CURRENT_BINARY_DIR}/scenes/dem_rest_awake.prm --diameter 2e-3 --tolerance 0.01)
set_tests_properties(dem/sleeping_matches_awake_np2 PROPERTIES FIXTURES_REQUIRED dem_bed
  LABELS quick PROCESSORS 2)

# Sleeping, waking: one grain dropped onto the sleeping bed of dem/bed_settle (see the scene)
add_test(NAME dem/wake_setup
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/add_grain.py
    ${CMAKE_CURRENT_BINARY_DIR}/work/dem/bed_settle/output/bed.data
    ${CMAKE_CURRENT_BINARY_DIR}/work/dem/wake_setup/bed-and-grain.data
    --position 0.01,0.01,0.03 --diameter 2e-3)
set_tests_properties(dem/wake_setup PROPERTIES FIXTURES_REQUIRED dem_bed
  FIXTURES_SETUP dem_wake LABELS quick)
vofdem_reference_test(dem/wake_np2 PRM scenes/dem_wake.prm RANKS 2
  CHECKS "sleeping@0.056:0.064>=320,min(sleeping)@0.066:0.12<=50,max_overlap<=1e-4,particles=356:0")
set_tests_properties(dem/wake_np2 PROPERTIES FIXTURES_REQUIRED "dem_bed;dem_wake")

# --- coupling ----------------------------------------------------------------------------
vofdem_reference_test(coupling/void_fraction PRM scenes/coupling_void_fraction.prm
  CHECKS "void_fraction_conservation_error<=1e-12,particles=355:0")
vofdem_reference_test(coupling/void_fraction_amr_np2 PRM scenes/coupling_void_fraction_amr.prm RANKS 2
  CHECKS "void_fraction_conservation_error<=1e-12,particles=500:0")
vofdem_reference_test(coupling/settling_sphere PRM scenes/coupling_settling.prm
  CHECKS "mean_particle_velocity_z=-0.18492:0.03,particles=1:0,momentum_balance_error<=1e-12")
vofdem_reference_test(coupling/settling_sphere_np2 PRM scenes/coupling_settling.prm RANKS 2
  CHECKS "mean_particle_velocity_z=-0.18492:0.03,particles=1:0,momentum_balance_error<=1e-12")
vofdem_reference_test(coupling/settling_sphere_updated PRM scenes/coupling_settling_updated.prm
  CHECKS "mean_particle_velocity_z=-0.18492:0.03,particles=1:0,momentum_balance_error<=1e-12")
vofdem_restart_test(coupling/settling_restart_np1 PRM scenes/coupling_settling_restart.prm RANKS 1 SPLIT_STEP 30)
# On 2 ranks the parallel direct solve of the fluid is not reproducible to the last bit (as
# for vof/dam_break): the restarted run must agree to 1e-7 relative (measured: 2.6e-8 at most,
# in quantities of 1e-17).
vofdem_restart_test(coupling/settling_restart_np2 PRM scenes/coupling_settling_restart.prm RANKS 2 SPLIT_STEP 30
  TOLERANCES "-a 1e-12 -r 1e-7")
# The coupled step in order: a grain at rest feels, in the DEM sub-steps of the first step,
# the pressure gradient and the drag of the fluid that this step solved (analytic values
# within 2e-3; the grain's velocity also to 1e-9 of the value measured when written). The
# order of session 13 (forces before the fluid) gives 0 here.
vofdem_reference_test(coupling/first_step PRM scenes/coupling_first_step.prm
  CHECKS "mean_particle_velocity_x=0.00474221:2e-3,total_drag_force=9.71542e-6:2e-3,total_pressure_force=5.23599e-5:2e-3,mean_particle_velocity_x=0.00474409778610354:1e-9")
vofdem_reference_test(coupling/first_step_np2 PRM scenes/coupling_first_step.prm RANKS 2
  CHECKS "mean_particle_velocity_x=0.00474221:2e-3,total_drag_force=9.71542e-6:2e-3,total_pressure_force=5.23599e-5:2e-3,mean_particle_velocity_x=0.00474409778610354:1e-9")
vofdem_reference_test(coupling/virtual_mass PRM scenes/coupling_virtual_mass.prm
  CHECKS "mean_particle_velocity_z=-0.00491235872154980:1e-6")
# Pressure-gradient and viscous forces on fixed grains in Poiseuille flow (last row: each within
# 1 % of 4 V_p 2 mu U / h^2; their sum, the stress force, below 6e-9 N = 1.4 % of either, which
# fails if either has the wrong sign).
vofdem_reference_test(coupling/poiseuille_forces PRM scenes/coupling_poiseuille_forces.prm
  CHECKS "total_pressure_force=4.18879e-7:0.01,total_viscous_force=4.18879e-7:0.01,total_stress_force=5.5e-10:10")
# Packed bed: bed generation (fixture), then the fixed bed with upward flow on 1 and 2 ranks.
vofdem_reference_test(coupling/bed_column PRM scenes/coupling_bed_column.prm
  CHECKS "particles=4800:0,particle_centroid_z=0.0416188471954555:1e-4")
set_tests_properties(coupling/bed_column PROPERTIES FIXTURES_SETUP coupling_bed)
# A reference test on the bed of coupling/bed_column, as NAME on 1 rank and NAME_np2 on 2.
function(_bed_test_1_2 NAME PRM CHECKS)
  foreach(_ranks 1 2)
    set(_name ${NAME})
    if(_ranks EQUAL 2)
      set(_name ${NAME}_np2)
    endif()
    vofdem_reference_test(${_name} PRM ${PRM} RANKS ${_ranks} CHECKS "${CHECKS}")
    set_tests_properties(${_name} PROPERTIES FIXTURES_REQUIRED coupling_bed)
  endforeach()
endfunction()
_bed_test_1_2(coupling/packed_bed scenes/coupling_packed_bed.prm
  "slab_pressure_gradient=2000.93:0.03,slab_pressure_gradient=2015.15809379457:1e-6,slab_void_fraction=0.442602713997321:1e-9,momentum_balance_error<=1e-12,void_fraction_conservation_error<=1e-12,particles=4800:0,pressure_drop=97.5021101313797:1e-6,bed_height=0.058237694390911:1e-9,bed_void_fraction=0.447610192861959:1e-9")
# The same bed on the bottom boundary with a superficial-velocity inlet, 1 and 2 ranks.
_bed_test_1_2(coupling/packed_bed_superficial scenes/coupling_packed_bed_superficial.prm
  "flow_rate_zmin=-6.25e-6:1e-9,flow_rate_zmax=6.25e-6:1e-9,slab_pressure_gradient=2000.93:0.03,slab_pressure_gradient=2013.24570497126:1e-6,pressure_drop=104.192953309408:1e-6,momentum_balance_error<=1e-12,void_fraction_conservation_error<=1e-12,particles=4800:0")
# The fluidised bed, short: the plateau of its first 0.3 s on 2 ranks. The shipped prm
# includes prm/packed-bed.prm relative to the project root; the test runs elsewhere, so it
# reads a copy whose include has the absolute path (made here, from the shipped file).
file(READ ${VOFDEM_SOURCE_DIR}/prm/fluidized-bed.prm _fluidized_bed)
string(REPLACE "include prm/" "include ${VOFDEM_SOURCE_DIR}/prm/" _fluidized_bed "${_fluidized_bed}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/scenes/fluidized-bed-shipped.prm "${_fluidized_bed}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${VOFDEM_SOURCE_DIR}/prm/fluidized-bed.prm)
vofdem_reference_test(coupling/fluidized_bed_np2 PRM scenes/coupling_fluidized_bed.prm RANKS 2
  CHECKS "pressure_drop@0.24:0.3>=459.73,pressure_drop@0.24:0.3<=488.17,flow_rate_zmin=-3.125e-5:1e-9,momentum_balance_error<=1e-12,void_fraction_conservation_error<=1e-12,particles=4800:0")
set_tests_properties(coupling/fluidized_bed_np2 PROPERTIES FIXTURES_REQUIRED coupling_bed)
vofdem_reference_test(coupling/packed_bed_adaptive PRM scenes/coupling_packed_bed_adaptive.prm
  CHECKS "cells=132:0,slab_pressure_gradient=1988.39:0.03,slab_void_fraction=0.443192495658155:1e-9,momentum_balance_error<=1e-12,void_fraction_conservation_error<=1e-12,particles=4800:0")
set_tests_properties(coupling/packed_bed_adaptive PROPERTIES FIXTURES_REQUIRED coupling_bed)

# DEM materials: per-pair restitution with the walls and between grains
vofdem_reference_test(dem/two_materials_wall PRM scenes/dem_two_materials_wall.prm
  CHECKS "mean_particle_velocity_z=0.6:1e-3")
vofdem_reference_test(dem/two_materials_pair PRM scenes/dem_two_materials_pair.prm
  CHECKS "particle_kinetic_energy=3.7699e-06:2e-3")
vofdem_reference_test(dem/region_random PRM scenes/dem_region_random.prm
  CHECKS "particles=300:0,max_overlap<=0,contacts<=0")

# --- free surface (VOF) ------------------------------------------------------------------
# Transport alone in the single vortex: water volume to 1e-10, bounds to 1e-12, fluxes
# in discrete continuity (relative cell residual of the CG correction), the shape error at T
# (0.0108639 measured; regression at 2 %). The same on 2 ranks, and on an adaptive mesh.
vofdem_reference_test(vof/vortex PRM scenes/vof_vortex.prm
  CHECKS "|water_volume_error|<=1e-10,alpha_min>=-1e-12,alpha_max<=1.000000000001,vof_continuity_error<=1e-10,phase_fraction_error_l1=0.0108639:0.02")
vofdem_reference_test(vof/vortex_np2 PRM scenes/vof_vortex.prm RANKS 2
  CHECKS "|water_volume_error|<=1e-10,alpha_min>=-1e-12,alpha_max<=1.000000000001,phase_fraction_error_l1=0.0108639:0.02")
vofdem_reference_test(vof/vortex_amr_np2 PRM scenes/vof_vortex_amr.prm RANKS 2
  CHECKS "|water_volume_error|<=1e-10,alpha_min>=-1e-12,alpha_max<=1.000000000001,phase_fraction_error_l1=0.0062:0.25")
# A prescribed (alpha_f, u) pair in continuity, through an inflow and an outflow.
vofdem_reference_test(vof/moving_void_fraction PRM scenes/vof_moving_void_fraction.prm
  CHECKS "|water_volume_error|<=1e-10,alpha_min>=-1e-12,alpha_max<=1.000000000001")
vofdem_reference_test(vof/moving_void_fraction_full PRM scenes/vof_moving_void_fraction_full.prm
  CHECKS "alpha_min>=0.999999999999,alpha_max<=1.000000000001")
# The dam break, short (tau = 1.1), with the fluid: volume, bounds, front; 1 and 2 ranks;
# restart = unbroken run on 1 rank (the phase fraction and its fluid volumes are checkpointed
# exactly). On 2 ranks two unbroken runs of this Q1/Q1 scene already differ at 1e-9 in
# fluid_residual from step 1 (the parallel direct solve), so no bit-identical 2-rank restart here.
vofdem_reference_test(vof/dam_break PRM scenes/vof_dam_break.prm
  CHECKS "|water_volume_error|<=1e-10,water_volume=0.006532245:1e-10,alpha_min>=-1e-12,alpha_max<=1.000000000001,front_position=0.0871662:0.01")
vofdem_compare_test(vof/dam_break_np1_np2 PRM scenes/vof_dam_break.prm RANKS_A 1 RANKS_B 2
  IGNORE "wall_time,fluid_residual,vof_correction_iterations,vof_continuity_error" TOLERANCES "-r 1e-6 -a 1e-9")
vofdem_restart_test(vof/dam_break_restart_np1 PRM scenes/vof_dam_break_restart.prm RANKS 1 SPLIT_STEP 17)
vofdem_reference_test(vof/two_layers PRM scenes/vof_two_layers.prm
  CHECKS "max_velocity<=1e-8,|water_volume_error|<=1e-12,alpha_min>=-1e-12,alpha_max<=1.000000000001")
vofdem_restart_test(vof/vortex_amr_restart_np2 PRM scenes/vof_vortex_amr.prm RANKS 2 SPLIT_STEP 53)
# Free-surface elevation along vertical lines (`Surface elevation points`), 2 ranks: a
# surface stepping by one cell, on cell faces (the exact values to the motion of one step).
vofdem_reference_test(vof/surface_elevation_np2 PRM scenes/vof_surface_elevation.prm RANKS 2
  CHECKS "surface_elevation_1=0.5:1e-4,surface_elevation_2=0.5:1e-4,surface_elevation_3=0.5625:1e-4")
# Surface tension: a static drop (CSF, balanced at the fluid's Gauss points).
vofdem_reference_test(vof/static_drop PRM scenes/vof_static_drop.prm
  CHECKS "max_velocity<=0.025,pressure_difference=4:0.07,dt<=0.0022039")
# The rising bubble (Hysing 1), short and coarse: air volume kept, bubble statistics as a
# regression at 2 % (measured at t = 0.6: y_c 0.568503, rise velocity 0.201282, circularity
# 1.01697 -- above 1 at 16 x 32 cells: the 0.5 contour of the projected field is short by
# about 1.5 % at this resolution, 1.0156 for the initial circle).
vofdem_reference_test(vof/rising_bubble PRM scenes/vof_rising_bubble.prm
  CHECKS "|water_volume_error|<=1e-10,bubble_center_y=0.568503:0.02,rise_velocity=0.201282:0.02,circularity=1.01697:0.02")
# Weakly imposed no-slip (Nitsche): consistent, so Q2 Poiseuille stays exact (errors at
# solver tolerance, as fluid/poiseuille); with Q1/Q1 the errors converge at the orders of
# strong no-slip.
vofdem_scene_test(fluid/poiseuille_weak PRM scenes/poiseuille_weak.prm
  OUTPUT scenes/poiseuille_weak.output TOLERANCES "-r 1e-9 -a 1e-7")
vofdem_convergence_test(fluid/poiseuille_weak_q1 PRM scenes/poiseuille_weak_q1.prm
  LEVELS "2 3 4 5" ORDERS "velocity_error_l2=2,velocity_error_h1=1")
