# The list of tests. Quick ones run in CI; see tests/CMakeLists.txt for the helpers.

# --- unit tests ----------------------------------------------------------------------
# Default strict tolerances (tests/CMakeLists.txt): every printed number within 1e-12
# relative; each unit test repeats its output exactly on one and on two ranks.
vofdem_unit_test(statistics)
vofdem_unit_test(exact_sum)
vofdem_unit_test(exact_sum RANKS 2)
vofdem_unit_test(grid_sum)
vofdem_unit_test(grid_sum RANKS 2)
vofdem_unit_test(weir_mesh)
# Graded boxes (`Grading`, `Grade towards`): the coarse cell sizes, and periodic pairs along
# and across a graded axis.
vofdem_unit_test(box_grading)
vofdem_unit_test(dem_contact)
vofdem_unit_test(drag_laws)
# Zanke (seed eqs. 9-10) against the independent Python evaluation zanke_reference.py (both
# solve eq. 9 to ~1e-15; printed to 13 digits): 1e-11 relative.
vofdem_unit_test(zanke TOLERANCES "-2 -r 1e-11 -a 1e-15")
vofdem_unit_test(zanke_statistics)
vofdem_unit_test(lift_models)

# --- scenes --------------------------------------------------------------------------
# The tracer scene (prm/tracers.prm, the default scene before the weir scour demo) as shipped,
# and on 2 ranks. Its mesh coarsens
# behind the particles; deal.II 9.4.1 can not coarsen a family split by a partition
# boundary, so `cells` and `dofs` may differ by a few between 1 and 2 ranks and are
# left out of that comparison (no_coarsening_np1_np2 compares every column).
vofdem_scene_test(scenes/default PRM scenes/default.prm OUTPUT scenes/default.output)
# 1 and 2 ranks: every column the same to the printed digits but `scalar_field_error`, the
# round-off of the integral of 1 (2.2e-16, measured 7.4e-3 apart: the sums' order differs).
# A run that failed before its first row leaves statistics.csv with its header only: the
# rerun uses the folder (it was refused as "already holds a run") and writes its rows.
vofdem_reference_test(scenes/rerun_after_failed_start PRM bad_input/valid.prm
  CHECKS "step=1:0,time=0.1:1e-14" TOUCH "output/statistics.csv=step,time,dt\\n")
vofdem_compare_test(scenes/default_np1_np2 PRM scenes/default.prm RANKS_A 1 RANKS_B 2
  IGNORE "wall_time,cells,dofs" COLUMN_TOLERANCES "scalar_field_error:-r 0.05")
# Measured: the same text on 1 and 2 ranks (default strict tolerances).
vofdem_compare_test(scenes/no_coarsening_np1_np2 PRM scenes/no_coarsening.prm RANKS_A 1 RANKS_B 2)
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
# Exit code 1 exactly (an input error, source/main.cc): `!` would also accept a crash, an
# abort or a signal that printed the message first.
add_test(NAME bad_input/missing_scene_file
  COMMAND sh -c "$<TARGET_FILE:vofdem> no-such-scene.prm 2> err.txt; status=$?; cat err.txt; \
[ $status -eq 1 ] || { echo \"exit code $status, expected 1\"; exit 1; }; \
grep -q \"Cannot open the scene file 'no-such-scene.prm'\" err.txt")
set_tests_properties(bad_input/missing_scene_file PROPERTIES LABELS quick)

# --- parameters and documentation ----------------------------------------------------
# doc/parameters.prm must be what `vofdem --print-parameters` prints
# (scripts/update-parameter-doc.sh rewrites it).
# No pipelines: without `pipefail` a pipe's status is its last command's, and vofdem's own
# exit status (a crash after printing) would be lost. The output goes to a file first.
add_test(NAME doc/parameters_up_to_date
  COMMAND sh -c "$<TARGET_FILE:vofdem> --print-parameters > printed-parameters.prm && \
diff -u ${CMAKE_SOURCE_DIR}/doc/parameters.prm printed-parameters.prm")
set_tests_properties(doc/parameters_up_to_date PROPERTIES LABELS quick)
add_test(NAME doc/print_parameters_of_scene
  COMMAND sh -c "cd ${CMAKE_SOURCE_DIR} && $<TARGET_FILE:vofdem> --print-parameters prm/default.prm > ${CMAKE_CURRENT_BINARY_DIR}/printed-scene.prm && \
grep -q 'set Directory *= output/default' ${CMAKE_CURRENT_BINARY_DIR}/printed-scene.prm")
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
# `Statistics interval = 20` (a row every 20th step): the same rows as above, on 1 and 2 ranks
# (without a row the DEM reduces its move and starts its ghost exchange itself), and a
# restart split at a step between rows (the resumed run drops the first run's last row, off
# the grid, and goes on with the same rows as the uninterrupted run).
# (scenes/dem-settle-5k-np1.output: the rows of every 20th step of tests/scenes/dem-settle-5k.prm
# run on one rank with a row every step)
vofdem_scene_test(scenes/statistics_interval PRM scenes/dem-settle-5k-interval.prm
  OUTPUT scenes/dem-settle-5k-np1.output IGNORE "wall_time,cells,dofs")
vofdem_scene_test(scenes/statistics_interval_np2 PRM scenes/dem-settle-5k-interval.prm RANKS 2
  OUTPUT scenes/dem-settle-5k.output IGNORE "wall_time,cells,dofs")
vofdem_restart_test(scenes/statistics_interval_restart PRM scenes/dem-settle-5k-interval-restart.prm
  RANKS 1 SPLIT_STEP 150)
# Grains through a periodic boundary (`Particles = periodic`, one rank): a pair colliding
# across it and the same pair colliding inside (half a period along) end with the same
# kinetic energy (e^2 of the pair's, 5e-15 apart) and centroid; a third grain crosses it
# (centroid 16 mm / 3); the restart keeps it bit for bit.
set(_dem_periodic "particles=3:0,particles_reinserted=0:0,particle_kinetic_energy=7.37793950948057e-06:1e-12,particle_centroid_x=0.00533333333333333:1e-12,contacts=0:0,bedload_rate=2.9088820866572157e-05:1e-12")
vofdem_reference_test(dem/periodic PRM scenes/dem_periodic.prm CHECKS "${_dem_periodic}")
vofdem_reference_test(dem/periodic_middle PRM scenes/dem_periodic_middle.prm CHECKS "${_dem_periodic}")
vofdem_restart_test(dem/periodic_restart PRM scenes/dem_periodic_restart.prm RANKS 1 SPLIT_STEP 500)
vofdem_reference_test(dem/weir_rebound PRM scenes/dem_weir_rebound.prm
  CHECKS "mean_particle_velocity_x=0.8660254:3e-3,mean_particle_velocity_z=0.5:5e-3,particle_kinetic_energy=5.235987756e-06:2e-3")
vofdem_reference_test(dem/weir_rebound_np2 PRM scenes/dem_weir_rebound.prm RANKS 2
  CHECKS "mean_particle_velocity_x=0.8660254:3e-3,mean_particle_velocity_z=0.5:5e-3,particle_kinetic_energy=5.235987756e-06:2e-3")
# A pit in the weir channel's floor: the bottom boundary is not convex, so the DEM makes it of
# bounded planes (doc/models.md, DEM walls). The rim reflects a grain about the line from the
# rim to its centre, once: the contact time of one face (dem/pit_floor_rebound's, 7.6e-6 s; an
# edge counted twice: 5.4e-6 s) and the peak overlap of a face hit at v cos 30 (2.4328e-6 m x
# 0.866 = 2.107e-6; measured 2.1054e-6). The rim's rebound leans 0.2 degrees more than the
# ideal reflection (the centre circles the edge during the contact): v = (0.8680, 0.4968)
# measured. An infinite floor plane would give (0, 1). The fill settles into the pit with
# the same grains on 1 and 2 ranks (centroid z = -0.0171 m: below the floor; 49 of 920 grains
# roll along the floor outside it, none is below it). Measured in session 21.
vofdem_reference_test(dem/pit_floor_rebound PRM scenes/dem_pit_floor_rebound.prm
  CHECKS "mean_particle_velocity_x=0:1e-12,mean_particle_velocity_z=1:1e-3,duration(contacts)=7.6e-6:1e-3,max(max_overlap)=2.43275696921227e-06:1e-6")
vofdem_reference_test(dem/pit_rim_rebound PRM scenes/dem_pit_rim_rebound.prm
  CHECKS "mean_particle_velocity_x=0.8660254:4e-3,mean_particle_velocity_z=0.5:1e-2,particle_kinetic_energy=5.235987756e-06:1e-3,duration(contacts)=7.6e-6:2e-2,max(max_overlap)=2.107e-6:2e-3")
vofdem_reference_test(dem/pit_fill PRM scenes/dem_pit_fill.prm
  CHECKS "particles=920:0,particle_centroid_z=-0.0171011681245142:1e-9,particle_centroid_x=0.881096789726396:1e-9,max_overlap<=1e-4,particle_kinetic_energy@0.35:0.4<=1e-6")
vofdem_reference_test(dem/pit_fill_np2 PRM scenes/dem_pit_fill.prm RANKS 2
  CHECKS "particles=920:0,particle_centroid_z=-0.0171011681245142:1e-6,particle_centroid_x=0.881096789726396:1e-6,max_overlap<=1e-4,particle_kinetic_energy@0.35:0.4<=1e-6")
vofdem_reference_test(dem/settle_damping PRM scenes/dem_settle_damping.prm
  CHECKS "mean_particle_velocity_z=-0.62011027:3e-4")
vofdem_scene_test(dem/bed_settle PRM scenes/dem_bed_settle.prm OUTPUT scenes/dem_bed_settle.output
  IGNORE "wall_time" EVERY 2000)
set_tests_properties(dem/bed_settle PROPERTIES FIXTURES_SETUP dem_bed)
vofdem_reference_test(dem/bed_settle_translational PRM scenes/dem_bed_settle_translational.prm
  CHECKS "step=19519:0")
vofdem_reference_test(dem/bed_reuse_np2 PRM scenes/dem_bed_reuse.prm RANKS 2
  CHECKS "particles=355:0,particle_centroid_z=0.0035364580167277:1e-3")
set_tests_properties(dem/bed_reuse_np2 PROPERTIES FIXTURES_REQUIRED dem_bed)
vofdem_scene_test(dem/pour_np2 PRM scenes/dem_pour.prm RANKS 2 OUTPUT scenes/dem_pour.output
  IGNORE "wall_time" EVERY 400)
vofdem_scene_test(scenes/dem_rolling PRM scenes/dem_rolling.prm OUTPUT scenes/dem_rolling.output
  EVERY 2000)
# Chung & Ooi (2011) impact tests 1-3 through vofdem's DEM loop (neighbour lists, the pair and
# wall contacts, velocity Verlet), Hertz-Mindlin, each with the physics (Chung & Ooi's values,
# within 1e-3: their 4 digits and, for the contact time, a resolution of one step) and the
# whole table as a regression (every 100th step, strict). Measured: test 1 overlap 274.113e-6 m,
# contact 40.32e-6 s, energy kept to 1.7e-9; test 2 49.7187e-6 m, 731.6e-6 s, rebound 0.2 to
# 9e-10; test 3 rebound 1.55968 m/s (e v = 1.56).
vofdem_reference_test(dem/chung_ooi_1 PRM scenes/dem_chung_ooi_1.prm
  CHECKS "max(max_overlap)=274.1e-6:1e-3,duration(contacts)=40.34e-6:1e-3,particle_kinetic_energy=1.17286125734019:1e-8,contacts=0:0"
  EXPECTED scenes/dem_chung_ooi_1.output EVERY 100)
vofdem_reference_test(dem/chung_ooi_2 PRM scenes/dem_chung_ooi_2.prm
  CHECKS "max(max_overlap)=49.72e-6:1e-3,duration(contacts)=731.6e-6:1e-3,mean_particle_velocity_z=0.2:1e-8,contacts=0:0"
  EXPECTED scenes/dem_chung_ooi_2.output EVERY 100)
vofdem_reference_test(dem/chung_ooi_3 PRM scenes/dem_chung_ooi_3.prm
  CHECKS "mean_particle_velocity_z=1.56:1e-3,contacts=0:0"
  EXPECTED scenes/dem_chung_ooi_3.output EVERY 100)

# --- fluid ---------------------------------------------------------------------------
# Manufactured solutions (tests/scripts/mms_forcing.py): observed orders of the two finest
# levels. 2D has variable alpha_f, mu and an exchange term. Stabilised Q1/Q1: pressure 3/2
# in theory (observed 1.65). 3D Q2/Q1 pressure superconverges on these uniform meshes
# (observed 2.9 at 8^3 cells), so it is checked as "at least 2".
# Periodic boundaries (`Periodic boundaries` in `subsection Mesh`). A channel periodic in x,
# driven by a body force, no-slip bed and slip lid: u = 10 (2 y - y^2) is in the Q2 space, so
# the errors are at solver tolerance, the bed's force is f H L = 4 and the flow rate through
# the periodic faces 20/3; with one face pair refined on one side only (hanging nodes across
# the periodic boundary); in 3D periodic in x and y, on 1 and 2 ranks.
set(_periodic_exact "velocity_error_l2@1:1<=1e-12,pressure_error_l2@1:1<=1e-12,force_x=4:1e-12,flow_rate_xmax=6.666666666666667:1e-12,flow_rate_xmin=-6.666666666666667:1e-12")
vofdem_reference_test(fluid/periodic_channel PRM scenes/fluid_periodic_channel.prm
  CHECKS "${_periodic_exact}")
vofdem_reference_test(fluid/periodic_channel_amr PRM scenes/fluid_periodic_channel_amr.prm
  CHECKS "${_periodic_exact},cells=44:0")
vofdem_reference_test(fluid/periodic_channel_3d PRM scenes/fluid_periodic_channel_3d.prm
  CHECKS "${_periodic_exact},|flow_rate_ymin|<=1e-12")
vofdem_reference_test(fluid/periodic_channel_3d_np2 PRM scenes/fluid_periodic_channel_3d.prm RANKS 2
  CHECKS "${_periodic_exact},|flow_rate_ymin|<=1e-12")
# Turbulence, `Model = mixing-length`: the steady open channel against the ODE of its shear
# stress (tests/scripts/mixing_length_channel.py: flow rate 0.0108696328 m^2/s). Measured at
# 2 x 64 cells -0.74 % (the discrete value is checked to 1e-6 too, on 1 and 2 ranks), at
# 2 x 128 cells -0.195 %; in time (BDF2, nu_t lagged a step) the steady value to 1.4e-6.
set(_mixing_length "flow_rate_xmax=0.0108696328:0.009,flow_rate_xmax=0.0107897099:1e-6,force_x=0.009:1e-7")
vofdem_reference_test(turbulence/mixing_length PRM scenes/turbulence_mixing_length.prm
  CHECKS "${_mixing_length}")
vofdem_reference_test(turbulence/mixing_length_np2 PRM scenes/turbulence_mixing_length.prm RANKS 2
  CHECKS "${_mixing_length}")
vofdem_reference_test(turbulence/mixing_length_fine PRM scenes/turbulence_mixing_length_fine.prm
  CHECKS "flow_rate_xmax=0.0108696328:0.0025")
vofdem_reference_test(turbulence/mixing_length_transient PRM scenes/turbulence_mixing_length_transient.prm
  CHECKS "flow_rate_xmax=0.0107897099:1e-5,force_x=0.009:1e-5")
# The `bed shear stress` postprocessor without grains (the floor is the bed): its momentum
# balance f h - rho dq/dt against the wall's own stress (forces on ymin, per 0.01 m). Steady:
# both 0.9 Pa. In time, as the flow slows from the log law: the first step's 0.954026 Pa is the
# wall's to 1e-14 (BDF1 and the backward difference of q agree), later steps differ by the
# BDF2 weights (1.1 % at t = 1 s, 0.07 % at 2.5 s), and both reach 0.9 Pa.
vofdem_reference_test(turbulence/bed_shear_stress PRM scenes/turbulence_bed_shear_stress.prm
  CHECKS "bed_shear_stress=0.9:1e-9,force_x=0.009:1e-7,bed_level=0:0,shields_number=0:0")
vofdem_reference_test(turbulence/bed_shear_stress_transient PRM scenes/turbulence_bed_shear_stress_transient.prm
  CHECKS "max(bed_shear_stress)=0.954026156101:1e-9,max(force_x)=0.00954026156101:1e-9,bed_shear_stress=0.9:1e-5")
# `Model = smagorinsky` in a plane Couette flow: nu_t = (C_s Delta)^2 gamma exactly, and the
# bed's force L rho (nu + nu_t) gamma = 1.180625e-3 (laminar 1e-3).
vofdem_reference_test(turbulence/smagorinsky_couette PRM scenes/turbulence_smagorinsky_couette.prm
  CHECKS "force_x=1.180625e-3:1e-12,eddy_viscosity_max=1.80625e-4:1e-12")
# `Wall damping = van Driest`: the same flow at U = 10 m/s on 8 x 8 cells, nu_t = (C_s Delta
# (1 - exp(-y+/A+)))^2 gamma per row, u_tau from the bed's du/dy: the fixed point of the rows
# (tests/scripts/smagorinsky_van_driest_couette.py; undamped 4.515625e-4 and 1.4515625e-2),
# on 1 and 2 ranks (the wall faces and their u_tau gathered across the ranks).
set(_van_driest "force_x=1.0952343715552398e-2:1e-11,eddy_viscosity_max=1.9982646578496405e-4:1e-11")
vofdem_reference_test(turbulence/smagorinsky_van_driest PRM scenes/turbulence_smagorinsky_van_driest.prm
  CHECKS "${_van_driest}")
vofdem_reference_test(turbulence/smagorinsky_van_driest_np2 PRM scenes/turbulence_smagorinsky_van_driest.prm
  RANKS 2 CHECKS "${_van_driest}")
# `Model = k-omega-sst`: the wall-resolved channel at Re_tau = 395 (steady, half the channel)
# against the DNS of Moser, Kim & Mansour (C_f = 6.50e-3 within 5 %; 6.384e-3 at these 48
# cells, the discrete value to 1e-5 too: 1 and 2 ranks differ by 2e-6, the steady cycles by 5e-6 from 60 to 120), on 1 and 2 ranks; the shipped scene (96 cells:
# 6.657e-3, +2.4 %). No node of k or omega is clipped (the M-matrix keeps them >= 0 and > 0).
set(_sst_channel "friction_coefficient=6.50e-3:0.05,bulk_velocity=17.69949:1e-5,friction_reynolds_number=395:1e-9,turbulence_clipped_nodes<=0,turbulent_kinetic_energy_min>=0")
vofdem_reference_test(turbulence/sst_channel PRM scenes/turbulence_sst_channel.prm
  CHECKS "${_sst_channel}")
vofdem_reference_test(turbulence/sst_channel_np2 PRM scenes/turbulence_sst_channel.prm RANKS 2
  CHECKS "${_sst_channel}")
vofdem_reference_test(turbulence/turbulent_channel_shipped PRM ../prm/turbulent-channel.prm
  CHECKS "friction_coefficient=6.50e-3:0.03,bulk_velocity=17.33323:1e-6,turbulence_clipped_nodes<=0")
# k-omega SST under stress: a sudden start at Re_h = 5e4 on a coarse mesh, CFL up to 7.7,
# k = 0 at t = 0: k >= 0, omega >= its wall value 0.512 and no node clipped in every step
# (the test fails if the discrete upwinding is taken out: k then goes negative); and the
# same run resumed from a checkpoint (k, omega and the fluid bit for bit).
vofdem_reference_test(turbulence/sst_sudden_start PRM scenes/turbulence_sst_sudden_start.prm
  CHECKS "turbulence_clipped_nodes<=0,turbulent_kinetic_energy_min>=0,specific_dissipation_rate_min>=0.5,eddy_viscosity_max>=0,turbulent_kinetic_energy_max=0.015:1e-12")
vofdem_restart_test(turbulence/sst_restart_np1 PRM scenes/turbulence_sst_restart.prm RANKS 1 SPLIT_STEP 10)
set(_sst_amr "turbulence_clipped_nodes<=0,turbulent_kinetic_energy_min>=0,cells=610:0,eddy_viscosity_max=0.002340853381011:1e-6")
vofdem_reference_test(turbulence/sst_amr PRM scenes/turbulence_sst_amr.prm CHECKS "${_sst_amr}")
vofdem_reference_test(turbulence/sst_amr_np2 PRM scenes/turbulence_sst_amr.prm RANKS 2 CHECKS "${_sst_amr}")
# The SST with the free surface: a still water surface stays still (no spurious velocity,
# the water volume kept) and the interface damping takes nu_t at the surface from 1e-4 to
# 2.1e-5 m^2/s in 0.5 s (without it: 9.9e-5; without the outlet's hydrostatic `Fluid
# pressure` the water runs out at 31 m/s).
set(_sst_still "max_velocity<=1e-6,water_volume=0.04:1e-9,turbulence_clipped_nodes<=0,turbulent_kinetic_energy_min>=0,eddy_viscosity_surface_max=2.142e-5:0.01")
vofdem_reference_test(turbulence/sst_still_surface PRM scenes/turbulence_sst_still_surface.prm CHECKS "${_sst_still}")
vofdem_reference_test(turbulence/sst_still_surface_np2 PRM scenes/turbulence_sst_still_surface.prm RANKS 2 CHECKS "${_sst_still}")
# The weir scour demo (prm/default.prm) for 0.02 s (scenes/weir_scour_short.prm.in): no grain
# lost, the water balance with the inlet's and outlet's fluxes to 1e-9 (measured 1.3e-10),
# Newton's third law of the coupling to round-off, the velocity bounded (0.58 m/s measured),
# the SST clips at most 16 nodes a step (10 of about 6 000 at the first, the hanging nodes of the
# refined mesh; 0 after); the water volume as a regression (1e-6). The demo
# includes prm/weir-scour.prm by a path from the project root: the work folder gets one.
set(_weir_scour "particles=6494:0,particles_removed<=0,water_volume_error<=1e-9,water_volume_error>=-1e-9,momentum_balance_error<=1e-12,max_velocity<=2,turbulence_clipped_nodes<=16,water_volume=0.00314009353755787:1e-6")
vofdem_reference_test(coupling/weir_scour_short PRM scenes/weir_scour_short.prm CHECKS "${_weir_scour}"
  TOUCH "prm/weir-scour.prm=include ${CMAKE_SOURCE_DIR}/prm/weir-scour.prm")
vofdem_reference_test(coupling/weir_scour_short_np2 PRM scenes/weir_scour_short.prm RANKS 2 CHECKS "${_weir_scour}"
  TOUCH "prm/weir-scour.prm=include ${CMAKE_SOURCE_DIR}/prm/weir-scour.prm")
# The SST with the coupling's alpha_f (scenes/turbulence_sst_grains.prm.in): the settling
# grain at the Koch-Hill balance (0.18444 m/s) within 0.3 %, k >= 0, no node clipped.
set(_sst_grains "particles=1:0,mean_particle_velocity_z=-0.18444:3e-3,turbulent_kinetic_energy_min>=0,turbulence_clipped_nodes<=0")
vofdem_reference_test(turbulence/sst_grains PRM scenes/turbulence_sst_grains.prm CHECKS "${_sst_grains}")
vofdem_reference_test(turbulence/sst_grains_np2 PRM scenes/turbulence_sst_grains.prm RANKS 2 CHECKS "${_sst_grains}")
# prm/weir-flow.prm reduced (scenes/weir_flow_reduced.prm.in): the free surface over the
# weir with the SST, its first 0.5 s. The air's velocity stays below 8 m/s in every step
# (measured 5.2; without the outlet's backflow term it reaches 200 m/s at t = 0.44 s on the
# shipped mesh); the values of the last step (upstream level, the jet 6 cm behind the weir)
# within 1-2 % of this build's. The adapted mesh's hanging nodes break the SST's M-matrix
# (doc/models.md): up to 4 of its 2400 k/omega nodes reach the floor in 1 step of 5
# (measured); more than 8 in a step fails.
set(_weir_flow "max_velocity<=8,turbulence_clipped_nodes<=8,turbulent_kinetic_energy_min>=0,water_volume_error<=1e-6,alpha_max<=1,alpha_min>=-1e-12,surface_elevation_1=0.167447:0.01,jet_velocity_max_1=1.40415:0.02,water_volume=0.168916:1e-3")
vofdem_reference_test(turbulence/weir_flow_reduced PRM scenes/weir_flow_reduced.prm CHECKS "${_weir_flow}")
# 2 ranks: the same values within 5e-5 (measured; the jet 1.40408 against 1.40415)
vofdem_reference_test(turbulence/weir_flow_reduced_np2 PRM scenes/weir_flow_reduced.prm RANKS 2
  CHECKS "${_weir_flow}")
vofdem_reference_test(turbulence/sst_3d PRM scenes/turbulence_sst_3d.prm
  CHECKS "turbulence_clipped_nodes<=0,turbulent_kinetic_energy_min>=0,specific_dissipation_rate_min>=0.5,eddy_viscosity_max=0.00109217986915785:1e-6")
vofdem_reference_test(turbulence/sst_3d_np2 PRM scenes/turbulence_sst_3d.prm RANKS 2
  CHECKS "turbulence_clipped_nodes<=0,turbulent_kinetic_energy_min>=0,specific_dissipation_rate_min>=0.5,eddy_viscosity_max=0.00109217986915785:1e-6")
# The Taylor-Green vortex in a doubly periodic box (BDF2, Q2/Q1): convection and pressure
# across the periodic faces. Observed orders of levels 4 -> 5 at t = 1: velocity 4.0, pressure
# 2.1; the kinetic energy at t = 1 is pi^2 exp(-0.2) = 8.08055 within 5e-4 at 16 x 16 cells
# (8.07754 seen) on 1 and 2 ranks.
vofdem_convergence_test(fluid/taylor_green PRM scenes/fluid_taylor_green.prm LEVELS "3 4 5"
  ORDERS "velocity_error_l2>=3,pressure_error_l2=2")
vofdem_reference_test(fluid/taylor_green_energy PRM scenes/fluid_taylor_green.prm
  CHECKS "fluid_kinetic_energy=8.080548643885654:5e-4,velocity_error_l2<=0.0126")
vofdem_restart_test(fluid/taylor_green_restart_np1 PRM scenes/fluid_taylor_green_restart.prm RANKS 1 SPLIT_STEP 4)
# On 2 ranks with the tolerances of fluid/restart_np2 (its MUMPS solve is not bitwise
# reproducible under load either; bit for bit in most runs). The converged Newton residual
# is round-off (1e-13 to 4e-15): under load it differed by 1.4e-16 (2 % of 4e-15), so it is
# compared to 1e-14 absolute only.
vofdem_restart_test(fluid/taylor_green_restart_np2 PRM scenes/fluid_taylor_green_restart.prm RANKS 2 SPLIT_STEP 6
  TOLERANCES "-2 -r 1e-10 -a 1e-9" COLUMN_TOLERANCES "fluid_residual:-r 1e300 -a 1e-14")
vofdem_reference_test(fluid/taylor_green_energy_np2 PRM scenes/fluid_taylor_green.prm RANKS 2
  CHECKS "fluid_kinetic_energy=8.080548643885654:5e-4,velocity_error_l2<=0.0126")
vofdem_convergence_test(fluid/mms_2d_taylor_hood PRM scenes/mms_2d.prm LEVELS "2 3 4 5"
  ORDERS "velocity_error_l2=3,velocity_error_h1=2,pressure_error_l2=2")
vofdem_convergence_test(fluid/mms_2d_q1q1 PRM scenes/mms_2d_q1q1.prm LEVELS "3 4 5 6"
  ORDERS "velocity_error_l2=2,velocity_error_h1=1,pressure_error_l2=1.5")
vofdem_convergence_test(fluid/mms_2d_q2q2 PRM scenes/mms_2d_q2q2.prm LEVELS "3 4 5"
  ORDERS "velocity_error_l2=3,velocity_error_h1=2,pressure_error_l2=2")
vofdem_convergence_test(fluid/mms_3d_taylor_hood PRM scenes/mms_3d.prm LEVELS "1 2 3"
  ORDERS "velocity_error_l2=3,velocity_error_h1=2,pressure_error_l2>=2")
# Poiseuille flow, velocity- and pressure-driven: exact in the Q2 space, so the errors are
# those of the solvers (measured: velocity L2 2.5e-12 with the direct solver's Newton
# tolerance, 1.5e-13 with GMRES at 1e-12; velocity_error_h1 1.2e-8 is the finite-difference
# gradient of the parsed exact solution): bounds on them and on p*, Q, plus the whole table as
# a regression (default strict tolerances: 1 rank repeats every digit).
set(_poiseuille_exact "velocity_error_l2@1:1<=1e-11,pressure_error_l2@1:1<=1e-10,pressure_difference=0.8:1e-10,flow_rate_inflow=-0.666666666666667:1e-12,flow_rate_outflow=0.666666666666667:1e-12")
# The columns at round-off (errors against the exact solution, divergence, residual) depend
# on the BLAS kernels the CPU gets (MUMPS): between an Intel Xeon and an AMD EPYC they were
# up to 3.2e-16 apart (1.5e-5 relative). They are compared absolutely, 1e-14 (fluid_residual
# 1e-15); the CHECKS bound them; every other number strictly.
set(_poiseuille_roundoff "fluid_residual:-r 1e300 -a 1e-15,divergence_l2:-r 1e300 -a 1e-14,velocity_error_l2:-r 1e300 -a 1e-14,velocity_error_h1:-r 1e300 -a 1e-14,pressure_error_l2:-r 1e300 -a 1e-14")
vofdem_reference_test(fluid/poiseuille PRM scenes/poiseuille.prm CHECKS "${_poiseuille_exact}"
  EXPECTED scenes/poiseuille.output
  COLUMN_TOLERANCES "${_poiseuille_roundoff}")
vofdem_reference_test(fluid/poiseuille_pressure PRM scenes/poiseuille_pressure.prm
  CHECKS "${_poiseuille_exact}" EXPECTED scenes/poiseuille_pressure.output
  COLUMN_TOLERANCES "${_poiseuille_roundoff}")
# Two still layers (density ratio 833) with the interface on cell faces stay at rest: the
# spurious velocity below 1e-11 m/s on every row (measured 5.1e-12), and the table as a
# regression (strict: newton_iterations and the round-off velocities included).
# The velocities are round-off and so are the Newton and linear iteration counts (the
# residual sits at the tolerance): between an Intel Xeon and an AMD EPYC (other BLAS
# kernels) a step took 1 Newton iteration instead of 2. Those columns absolutely (a
# velocity 1e-11, an iteration or two); cells and dofs exactly.
vofdem_reference_test(fluid/two_layers PRM scenes/two_layers.prm CHECKS "max_velocity<=1e-11"
  EXPECTED scenes/two_layers.output IGNORE "wall_time,fluid_residual"
  COLUMN_TOLERANCES "newton_iterations:-r 1e300 -a 2,linear_iterations:-r 1e300 -a 3,jacobian_updates:-r 1e300 -a 1,fluid_kinetic_energy:-r 1e300 -a 1e-22,divergence_l2:-r 1e300 -a 1e-10,max_velocity:-r 1e300 -a 1e-11,cfl:-r 1e300 -a 2e-12")
# A smooth stratification: spurious currents vanish at least at the pressure order (2);
# observed 2.8 (the L2-type velocity error gains an order over the pressure error).
vofdem_convergence_test(fluid/stratification PRM scenes/stratification.prm LEVELS "0 1 2 3"
  ORDERS "max_velocity>=2")
# A short transient (Re = 100 start-up, CFL-adaptive BDF2, Kelly refinement) on 1 and 2
# ranks (strict: both tolerances hold for every number). Direct solver: measured at most
# 1.6e-11 relative apart, but 3.4e-10 in force_y and lift_coefficient (values of 4e-6 and
# 7e-5, 1.2e-15 absolute): 1e-10 relative and 1e-11 absolute, and 5e-9 relative in those two.
# Q1/Q1 with GMRES-ILU (relative tolerance 1e-10): measured 7.7e-11 relative at most
# (pressure_2), checked at 1e-9 and 1e-10 absolute.
vofdem_compare_test(fluid/transient_np1_np2 PRM scenes/fluid_transient.prm RANKS_A 1 RANKS_B 2
  IGNORE "wall_time,fluid_residual" TOLERANCES "-2 -r 1e-10 -a 1e-11"
  COLUMN_TOLERANCES "force_y:-r 5e-9,lift_coefficient:-r 5e-9")
vofdem_compare_test(fluid/transient_q1_gmres_np1_np2 PRM scenes/fluid_transient_q1.prm
  RANKS_A 1 RANKS_B 2 IGNORE "wall_time,fluid_residual,linear_iterations"
  TOLERANCES "-2 -r 1e-9 -a 1e-10")
# Restart = unbroken run, bit for bit (wall time aside), at a checkpoint step.
vofdem_restart_test(fluid/restart_np1 PRM scenes/fluid_transient.prm RANKS 1 SPLIT_STEP 10)
# On 2 ranks the fluid's direct solve (MUMPS, whose dynamic scheduling of the fronts between
# the processes depends on their load) is not reproducible to the last bit, as for
# coupling/settling_restart_np2. Seen: the final Newton residual (about 1e-12, below the
# tolerance 1e-11) 1.0e-20 apart in 1 of 3 loaded runs (session 14); in a CI run (session
# 17) the last two rows 7.6e-18 apart in that residual (7.8e-6 relative) and every other
# column within 7.4e-12 relative (the largest in the small pressure-probe values, 2.6e-12 in
# the forces). Every column to 1e-10 relative, fluid_residual to 1e-4 relative: an error of
# the restart (a lost BDF2 history is one first-order step, local error ~dt^2 u_tt with
# dt = 0.02) is orders of magnitude above that.
vofdem_restart_test(fluid/restart_np2 PRM scenes/fluid_transient.prm RANKS 2 SPLIT_STEP 15
  TOLERANCES "-2 -r 1e-10 -a 1e-9" COLUMN_TOLERANCES "fluid_residual:-r 1e-4")
# Temporal orders with variable dt (CFL-controlled, every dt halves with the CFL number).
vofdem_convergence_test(fluid/bdf2_order PRM scenes/bdf_order.prm VARY "Fluid/Maximum CFL"
  VALUES "0.2 0.1 0.05 0.025" ORDERS "velocity_error_l2=2")
vofdem_convergence_test(fluid/bdf1_order PRM scenes/bdf1_order.prm VARY "Fluid/Maximum CFL"
  VALUES "0.2 0.1 0.05 0.025" ORDERS "velocity_error_l2=1")
# DFG 2D-1 against Schaefer & Turek's reference values: the shipped scene (level 3, ~5 s:
# c_D 8.97e-7, c_L 1.64e-4, dp 2.06e-3; the README claims c_D to 9e-7 and c_L to 1.6e-4, so
# those are checked at 1e-6 and 1.7e-4, dp at 2.5e-3, plus the measured values to 1e-12 as
# a regression) and one level coarser (c_D 1.2e-5, c_L 1.4e-3), at about twice its error.
vofdem_reference_test(fluid/dfg_2d_1 PRM ../prm/dfg-2d-1.prm
  CHECKS "drag_coefficient=5.57953523384:1e-6,lift_coefficient=0.010618948146:1.7e-4,pressure_difference=0.11752016697:2.5e-3,drag_coefficient=5.57953023032427:1e-12,lift_coefficient=0.0106172105944081:1e-12,pressure_difference=0.117762598274037:1e-12")
vofdem_reference_test(fluid/dfg_2d_1_level2 PRM scenes/dfg_2d_1_level2.prm
  CHECKS "drag_coefficient=5.57953523384:3e-5,lift_coefficient=0.010618948146:3e-3,pressure_difference=0.11752016697:2e-2")
# The short transient as a regression (cells, dofs, iterations, forces, CFL): fails if the
# Kelly indicator, the CFL step control or the solution transfer change. Default strict
# tolerances (1 rank repeats every printed digit), but the direct solver's round-off depends
# on the CPU's BLAS kernels: between an Intel Xeon and an AMD EPYC 9e-12 relative apart,
# 5.2e-11 in force_y and lift_coefficient (small values): those of transient_np1_np2.
vofdem_scene_test(fluid/transient PRM scenes/fluid_transient.prm OUTPUT scenes/fluid_transient.output
  IGNORE "wall_time,fluid_residual" TOLERANCES "-2 -r 1e-10 -a 1e-11"
  COLUMN_TOLERANCES "force_y:-r 5e-9,lift_coefficient:-r 5e-9")
# Slip walls (plug flow exact, KLU; measured velocity L2 error 8.6e-15, pressure 4.4e-13),
# and the table as a regression. Picard, grad-div, steady cycles with Kelly refinement.
vofdem_reference_test(fluid/slip_channel PRM scenes/slip_channel.prm
  CHECKS "velocity_error_l2@1:1<=1e-13,pressure_error_l2@1:1<=1e-11,max_velocity=1:1e-12,flow_rate_inflow=-1:1e-12,flow_rate_outflow=1:1e-12"
  EXPECTED scenes/slip_channel.output)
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
# The grains' volume conserved to round-off (README: 1.4e-15 over 5001 steps, 4.5e-15 through
# adaptation on 2 ranks; measured 1.25e-15 and 4.3e-15): bounds 5e-15 and 2e-14.
vofdem_reference_test(coupling/void_fraction PRM scenes/coupling_void_fraction.prm
  CHECKS "void_fraction_conservation_error<=5e-15,particles=355:0")
vofdem_reference_test(coupling/void_fraction_amr_np2 PRM scenes/coupling_void_fraction_amr.prm RANKS 2
  CHECKS "void_fraction_conservation_error<=2e-14,particles=500:0")
# The settling sphere to 0.15 s. Physics: within 0.2 % of the Koch-Hill balance at the
# grain's void fraction (0.18444 m/s at 0.9987; measured +0.08 %), the momentum balance to
# round-off (measured 4.7e-15 at most). Regression of the same run: the velocity to 1e-12
# (measured: 1 and 2 ranks the same digits; `updated` -0.184587575102424). Re-recorded in
# session 14 when the coupled step was put in order (the grains feel the fluid of the step
# just solved): -0.184584469221224 and -0.184544266823635 before.
set(_settling "particles=1:0,momentum_balance_error<=1e-14,mean_particle_velocity_z=-0.18444:2e-3")
vofdem_reference_test(coupling/settling_sphere PRM scenes/coupling_settling.prm
  CHECKS "${_settling},mean_particle_velocity_z=-0.184591072276331:1e-12")
vofdem_reference_test(coupling/settling_sphere_np2 PRM scenes/coupling_settling.prm RANKS 2
  CHECKS "${_settling},mean_particle_velocity_z=-0.184591072276331:1e-12")
vofdem_reference_test(coupling/settling_sphere_updated PRM scenes/coupling_settling_updated.prm
  CHECKS "${_settling},mean_particle_velocity_z=-0.184587575102424:1e-12")
# The README's number: the shipped prm/settling-sphere.prm (0.3 s, about 25 s, so `long`)
# settles at 0.18464 m/s (5 digits: within 3e-5) at the void fraction 0.9987 at the grain,
# and to 1e-12 of the measured -0.184643082952247 m/s (session 14, the coupled step in order;
# -0.184632691287214 before, when the grains felt the fluid of the step before).
vofdem_reference_test(coupling/settling_sphere_shipped PRM ../prm/settling-sphere.prm LABEL long
  CHECKS "${_settling},mean_particle_velocity_z=-0.18464:3e-5,void_fraction_min=0.9987:1e-4,mean_particle_velocity_z=-0.184643082952247:1e-12")
vofdem_restart_test(coupling/settling_restart_np1 PRM scenes/coupling_settling_restart.prm RANKS 1 SPLIT_STEP 30)
# On 2 ranks the parallel direct solve of the fluid is not reproducible to the last bit (as
# for vof/dam_break). Measured in two runs: every column within 5e-13 relative (the largest
# in the lateral grain velocity, itself round-off of 1e-10 m/s) but fluid_residual (1.9e-7
# and 8.7e-6 of 2e-17) and momentum_balance_error (round-off of 5e-20, 0.5 apart): strict
# 1e-11 relative (the old "-a 1e-12 -r 1e-7" passed a grain velocity of 1e-6 m/s changed by
# 1e-6 of itself), fluid_residual to 1e-4 relative, momentum_balance_error to 1e-18 absolute.
vofdem_restart_test(coupling/settling_restart_np2 PRM scenes/coupling_settling_restart.prm RANKS 2 SPLIT_STEP 30
  TOLERANCES "-2 -r 1e-11 -a 1e-9"
  COLUMN_TOLERANCES "fluid_residual:-r 1e-4,momentum_balance_error:-r 1e300 -a 1e-18")
# The coupled step in order: a grain at rest feels, in the DEM sub-steps of the first step,
# the pressure gradient and the drag of the fluid that this step solved (analytic values
# within 2e-3; the grain's velocity also to 1e-9 of the value measured when written). The
# order of session 13 (forces before the fluid) gives 0 here.
vofdem_reference_test(coupling/first_step PRM scenes/coupling_first_step.prm
  CHECKS "mean_particle_velocity_x=0.00474221:2e-3,total_drag_force=9.71542e-6:2e-3,total_pressure_force=5.23599e-5:2e-3,mean_particle_velocity_x=0.00474409778610354:1e-9")
vofdem_reference_test(coupling/first_step_np2 PRM scenes/coupling_first_step.prm RANKS 2
  CHECKS "mean_particle_velocity_x=0.00474221:2e-3,total_drag_force=9.71542e-6:2e-3,total_pressure_force=5.23599e-5:2e-3,mean_particle_velocity_x=0.00474409778610354:1e-9")
# A lift model added as one file (doc/extending.md's example, `Lift model = constant`): the
# grain in fluid at rest feels the lift alone (analytic to 1e-12; the sum of the lift over the
# grains in its column).
vofdem_reference_test(coupling/constant_lift PRM scenes/coupling_constant_lift.prm
  CHECKS "mean_particle_velocity_z=7.63943726841098e-05:1e-12,total_lift_force=1e-6:1e-14,total_drag_force<=1e-20")
# The bed's lifts (seed eqs. 12-13) in the coupling, on one fixed grain in plane Poiseuille
# flow (doc/models.md). chepil: a single grain's |F_L| = 0.85 |F_D| whatever its direction, so
# total_lift_force = 0.85 x 7.3175565624969e-05 (the measured drag) = 6.21992307812237e-05 to
# 1e-12 (measured 2e-15 apart).
vofdem_reference_test(coupling/chepil_lift PRM scenes/coupling_chepil_lift.prm
  CHECKS "total_lift_force=6.21992307812237e-05:1e-12,total_drag_force=7.3175565624969e-05:1e-12")
# The same grain outside the void fraction band of the bed surface: no lift, 0 surface grains.
vofdem_reference_test(coupling/chepil_lift_band PRM scenes/coupling_chepil_lift_band.prm
  CHECKS "bed_surface_grains=0:0,total_lift_force<=0,total_drag_force=7.3175565624969e-05:1e-12")
# Three phases: the grain under a free surface (in water) has the lift, 0.85 of its drag
# along the bed (6e-11 below 0.85 x the whole drag 7.31761249260015e-05: the flow's small
# vertical part; the drag 5e-6 from the one-phase scene's);
# above it (in air, here as viscous as the water) none, though it feels the air's drag.
vofdem_reference_test(coupling/chepil_lift_water PRM scenes/coupling_chepil_lift_water.prm
  CHECKS "bed_surface_grains=1:0,total_lift_force=6.21992307812237e-05:1e-4,total_drag_force=7.3175565624969e-05:1e-4,total_lift_force=6.21997061835e-05:1e-11,total_drag_force=7.31761249260015e-05:1e-12")
vofdem_reference_test(coupling/chepil_lift_water_np2 PRM scenes/coupling_chepil_lift_water.prm RANKS 2
  CHECKS "bed_surface_grains=1:0,total_lift_force=6.21997061835e-05:1e-10,total_drag_force=7.31761249260015e-05:1e-10")
vofdem_reference_test(coupling/chepil_lift_air PRM scenes/coupling_chepil_lift_air.prm
  CHECKS "bed_surface_grains=0:0,total_lift_force<=0,total_drag_force=7.3175565624969e-05:1e-3,total_drag_force=7.31553076599675e-05:1e-12")
# zanke lift with Zanke's drag fluctuation and the saffman-mei shear lift: the formulas are
# checked to 1e-14 in unit/lift_models; here the shear lift within 8 % of Saffman-Mei in the
# undisturbed flow (u_r = 0.0075 m/s, |omega| = 1 1/s: 3.82768e-7 N; measured -7.0 %: the one-way
# fluid's flow around the grain's own void fraction changes du/dy at its centre by about
# u grad(alpha_f) / alpha_f^2), and regressions of the three forces to 1e-12.
vofdem_reference_test(coupling/zanke_lift PRM scenes/coupling_zanke_lift.prm
  CHECKS "total_shear_lift_force=3.82768e-7:0.08,total_shear_lift_force=3.56121199350063e-07:1e-12,total_lift_force=2.05550149901116e-09:1e-12,total_drag_force=7.16492441551759e-05:1e-12")
# Newton's third law with the lifts: the settling sphere (two-way) for 20 steps with Zanke's
# fluctuation, Zanke's lift (Prefactor 2.5) and the shear lift, the grain launched sideways
# at 0.05 m/s (the bed lifts take the drag along the bed: total_lift_force 3.8e-5 N at first,
# a third of the weight); the fluid feels minus drag and lifts: momentum_balance_error
# <= 1e-14 on every row (measured at most 4.1e-15), and on 2 ranks the same velocity (n
# depends on the grain's id and the step only).
vofdem_reference_test(coupling/lift_third_law PRM scenes/coupling_lift_third_law.prm
  CHECKS "momentum_balance_error<=1e-14,mean_particle_velocity_z=-0.0137535732643622:1e-12")
vofdem_reference_test(coupling/lift_third_law_np2 PRM scenes/coupling_lift_third_law.prm RANKS 2
  CHECKS "momentum_balance_error<=1e-14,mean_particle_velocity_z=-0.0137535732643622:1e-10")
# A restart repeats the run bit for bit: n depends on the step number, which the checkpoint
# keeps; the lifts' reaction is spread again from the grains' reaction_force slot.
vofdem_restart_test(coupling/lift_restart PRM scenes/coupling_lift_restart.prm RANKS 1 SPLIT_STEP 10)
vofdem_reference_test(coupling/virtual_mass PRM scenes/coupling_virtual_mass.prm
  CHECKS "mean_particle_velocity_z=-0.00491235872154980:1e-6,mean_particle_velocity_z=-0.00491235970791238:1e-12")
# Pressure-gradient and viscous forces on fixed grains in Poiseuille flow (last row: each within
# 1 % of 4 V_p 2 mu U / h^2; their sum, the stress force, below 6e-9 N = 1.4 % of either, which
# fails if either has the wrong sign).
vofdem_reference_test(coupling/poiseuille_forces PRM scenes/coupling_poiseuille_forces.prm
  CHECKS "total_pressure_force=4.18879e-7:0.01,total_viscous_force=4.18879e-7:0.01,total_stress_force=5.5e-10:10")
# Packed bed: bed generation (fixture), then the fixed bed with upward flow on 1 and 2 ranks.
vofdem_reference_test(coupling/bed_column PRM scenes/coupling_bed_column.prm
  CHECKS "particles=4800:0,particle_centroid_z=0.0416188471954555:1e-4")
set_tests_properties(coupling/bed_column PROPERTIES FIXTURES_SETUP coupling_bed)
# Incipient motion (prm/incipient-motion.prm): the bed generation as shipped (fixture), then
# the scene shortened to 0.6 s, on 1 and 2 ranks. Below the onset (f h at theta = 0.02; the
# flow slowing from its initial profile raises the bed's stress to theta = 0.057 at 0.1 s,
# then 0.028): at most 2 % of the 180 surface grains move a diameter (1 seen). Far above it
# (f h at theta = 0.3 at once; the accelerating flow takes most of it: theta 0.060-0.061 at
# the bed from 0.3 s on, above the onset 0.046 of the scene's 3 mm cells; it was 0.09-0.13 on
# the 6 mm cells before session 17): none has moved within 0.1 s, 32-33 % have at 0.6 s.
# The first row's Shields number is f h's (dq/dt = 0 there).
vofdem_reference_test(coupling/incipient_bed PRM scenes/coupling_incipient_bed.prm
  CHECKS "particles=1300:0,particle_centroid_z=0.00446379523398714:1e-4")
set_tests_properties(coupling/incipient_bed PROPERTIES FIXTURES_SETUP incipient_bed)
foreach(_ranks 1 2)
  set(_suffix "")
  if(_ranks EQUAL 2)
    set(_suffix "_np2")
  endif()
  vofdem_reference_test(coupling/incipient_motion_below${_suffix}
    PRM scenes/coupling_incipient_motion_below.prm RANKS ${_ranks}
    CHECKS "moving_fraction<=0.02,surface_grains@0.1:0.6>=150,particles=1300:0,shields_number@0:0>=0.0199,shields_number@0:0<=0.0201")
  vofdem_reference_test(coupling/incipient_motion_above${_suffix}
    PRM scenes/coupling_incipient_motion_above.prm RANKS ${_ranks}
    CHECKS "moving_fraction@0:0.1<=0,moving_fraction@0.6:0.6>=0.2,particles=1300:0,shields_number@0:0>=0.2999,shields_number@0.3:0.6>=0.055")
  set_tests_properties(coupling/incipient_motion_below${_suffix} coupling/incipient_motion_above${_suffix}
    PROPERTIES FIXTURES_REQUIRED incipient_bed)
endforeach()
# prm/bedload.prm at a reduced size (0.3 s at theta = 0.3; the shipped entries through
# scenes/bedload_body.prm, the file without its include line): no grain lost through the
# periodic boundaries, the first row's Shields number f h's, and grains carried downstream
# from 0.1 s on (bedload_rate >= 5e-5 m^2/s on every row from 0.1 s: measured 1.0e-4 to 1.3e-4,
# q* 0.3-0.4; the measured theta falls from f h = 0.3 to 0.23 as the flow accelerates).
file(READ ${VOFDEM_SOURCE_DIR}/prm/bedload.prm _bedload)
string(REGEX REPLACE "\ninclude [^\n]*\n" "\n" _bedload "${_bedload}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/scenes/bedload_body.prm "${_bedload}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${VOFDEM_SOURCE_DIR}/prm/bedload.prm)
vofdem_reference_test(coupling/bedload PRM scenes/coupling_bedload.prm
  CHECKS "particles=1300:0,shields_number@0:0>=0.2999,shields_number@0:0<=0.3001,bedload_rate@0.1:0.3>=5e-5")
set_tests_properties(coupling/bedload PROPERTIES FIXTURES_REQUIRED incipient_bed)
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
# Physics: the slab's gradient within 0.8 % of Koch-Hill at its void fraction (the README's
# claim; measured +0.71 %, +0.62 % with the superficial inlet). Regressions to 1e-11 (1 and 2
# ranks agree to 13 digits), balances a few times above the measured 5.9e-15 and 3.4e-16.
set(_bed_balances "momentum_balance_error<=5e-14,void_fraction_conservation_error<=1e-14,particles=4800:0")
_bed_test_1_2(coupling/packed_bed scenes/coupling_packed_bed.prm
  "slab_pressure_gradient=2000.93:0.008,slab_pressure_gradient=2015.15809379457:1e-11,slab_void_fraction=0.442602713997321:1e-12,${_bed_balances},pressure_drop=97.5021101313797:1e-11,bed_height=0.058237694390911:1e-12,bed_void_fraction=0.447610192861959:1e-12")
# The same bed on the bottom boundary with a superficial-velocity inlet, 1 and 2 ranks.
_bed_test_1_2(coupling/packed_bed_superficial scenes/coupling_packed_bed_superficial.prm
  "flow_rate_zmin=-6.25e-6:1e-12,flow_rate_zmax=6.25e-6:1e-12,slab_pressure_gradient=2000.93:0.008,slab_pressure_gradient=2013.24570497126:1e-11,pressure_drop=104.192953309408:1e-11,${_bed_balances}")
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
# Physics: within 3 % of Koch-Hill at its void fraction (measured +2.33 %) and, the README's
# claim, within 1.3 % of the uniform mesh's 2015.158 Pa/m (measured +0.97 %); regression of
# the gradient to 1e-11.
vofdem_reference_test(coupling/packed_bed_adaptive PRM scenes/coupling_packed_bed_adaptive.prm
  CHECKS "cells=132:0,slab_pressure_gradient=1988.39:0.03,slab_pressure_gradient=2015.15809379457:0.013,slab_pressure_gradient=2034.79852813271:1e-11,slab_void_fraction=0.443192495658155:1e-12,${_bed_balances}")
set_tests_properties(coupling/packed_bed_adaptive PROPERTIES FIXTURES_REQUIRED coupling_bed)

# DEM materials: per-pair restitution with the walls and between grains
vofdem_reference_test(dem/two_materials_wall PRM scenes/dem_two_materials_wall.prm
  CHECKS "mean_particle_velocity_z=0.6:1e-3")
vofdem_reference_test(dem/two_materials_pair PRM scenes/dem_two_materials_pair.prm
  CHECKS "particle_kinetic_energy=3.7699e-06:2e-3")
vofdem_reference_test(dem/region_random PRM scenes/dem_region_random.prm
  CHECKS "particles=300:0,max_overlap<=0,contacts<=0")

# --- free surface (VOF) ------------------------------------------------------------------
# Transport alone in the single vortex: water volume to 1e-15, bounds to 1e-15, fluxes
# in discrete continuity (relative cell residual of the CG correction, 1e-11), the shape error
# at T (0.0108639 measured; physics at 2 %, and to 1e-12 as a regression). The same on 2
# ranks, and on an adaptive mesh. Measured (relative volume error, alpha_min): 2.0e-16 and
# -1.0e-17 on 1 and 2 ranks, 3.7e-15 and -1.4e-17 adaptive (bound 2e-14), continuity 1.5e-12.
set(_vof_bounds "alpha_min>=-1e-15,alpha_max<=1.000000000000001")
vofdem_reference_test(vof/vortex PRM scenes/vof_vortex.prm
  CHECKS "|water_volume_error|<=1e-15,${_vof_bounds},vof_continuity_error<=1e-11,phase_fraction_error_l1=0.0108639:0.02,phase_fraction_error_l1=0.0108638913571807:1e-12")
vofdem_reference_test(vof/vortex_np2 PRM scenes/vof_vortex.prm RANKS 2
  CHECKS "|water_volume_error|<=1e-15,${_vof_bounds},vof_continuity_error<=1e-11,phase_fraction_error_l1=0.0108639:0.02,phase_fraction_error_l1=0.0108638913571807:1e-12")
vofdem_reference_test(vof/vortex_amr_np2 PRM scenes/vof_vortex_amr.prm RANKS 2
  CHECKS "|water_volume_error|<=2e-14,${_vof_bounds},phase_fraction_error_l1=0.0062:0.25,phase_fraction_error_l1=0.00616082017037789:1e-12")
# A prescribed (alpha_f, u) pair in continuity, through an inflow and an outflow.
# Measured: volume 1.8e-16, alpha_min -1.1e-17; the full case stays 1 to the printed digits.
vofdem_reference_test(vof/moving_void_fraction PRM scenes/vof_moving_void_fraction.prm
  CHECKS "|water_volume_error|<=1e-15,${_vof_bounds}")
vofdem_reference_test(vof/moving_void_fraction_full PRM scenes/vof_moving_void_fraction_full.prm
  CHECKS "alpha_min>=0.999999999999999,${_vof_bounds}")
# The dam break, short (tau = 1.1), with the fluid: volume, bounds, front; 1 and 2 ranks;
# restart = unbroken run on 1 rank (the phase fraction and its fluid volumes are checkpointed
# exactly). On 2 ranks two unbroken runs of this Q1/Q1 scene already differ at 1e-9 in
# fluid_residual from step 1 (the parallel direct solve), so no bit-identical 2-rank restart here.
# Measured: volume error 0 on every row, water_volume 1.5e-15 from a (2a) = 0.006532245 m^2,
# alpha_min -2.6e-19; front at 0.0871629 (physics 1 %, regression 1e-12).
vofdem_reference_test(vof/dam_break PRM scenes/vof_dam_break.prm
  CHECKS "|water_volume_error|<=1e-15,water_volume=0.006532245:1e-14,${_vof_bounds},front_position=0.0871662:0.01,front_position=0.0871629316666144:1e-12")
# 1 and 2 ranks measured 4.8e-12 relative apart at most; alpha_min (round-off undershoots
# from 1e-44 to 2.6e-19, different on 1 and 2 ranks) compared absolutely, to 1e-17 (the
# reference test vof/dam_break bounds it by -1e-15).
vofdem_compare_test(vof/dam_break_np1_np2 PRM scenes/vof_dam_break.prm RANKS_A 1 RANKS_B 2
  IGNORE "wall_time,fluid_residual,vof_correction_iterations,vof_continuity_error"
  TOLERANCES "-2 -r 1e-10 -a 1e-10" COLUMN_TOLERANCES "alpha_min:-r 1e300 -a 1e-17")
vofdem_restart_test(vof/dam_break_restart_np1 PRM scenes/vof_dam_break_restart.prm RANKS 1 SPLIT_STEP 17)
# README: still water under air stays at rest to 2.5e-11 m/s (measured 2.69e-11 at most).
vofdem_reference_test(vof/two_layers PRM scenes/vof_two_layers.prm
  CHECKS "max_velocity<=3e-11,|water_volume_error|<=1e-15,${_vof_bounds}")
vofdem_restart_test(vof/vortex_amr_restart_np2 PRM scenes/vof_vortex_amr.prm RANKS 2 SPLIT_STEP 53)
# Free-surface elevation along vertical lines (`surface elevation` postprocessor), 2 ranks: a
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
  CHECKS "|water_volume_error|<=2e-15,bubble_center_y=0.568503:0.02,rise_velocity=0.201282:0.02,circularity=1.01697:0.02")
# Weakly imposed no-slip (Nitsche): consistent, so Q2 Poiseuille stays exact (errors at
# solver tolerance, as fluid/poiseuille); with Q1/Q1 the errors converge at the orders of
# strong no-slip.
vofdem_reference_test(fluid/poiseuille_weak PRM scenes/poiseuille_weak.prm
  CHECKS "${_poiseuille_exact}" EXPECTED scenes/poiseuille_weak.output
  COLUMN_TOLERANCES "${_poiseuille_roundoff}")
vofdem_convergence_test(fluid/poiseuille_weak_q1 PRM scenes/poiseuille_weak_q1.prm
  LEVELS "2 3 4 5" ORDERS "velocity_error_l2=2,velocity_error_h1=1")

# --- three phases (VOF and coupling together) ---------------------------------------------
# prm/grain-through-surface.prm: a 2 mm glass grain falls through a flat free surface into
# still water. In air (0.05 s, 0.8 cm above the surface): the velocity of the ODE
# m dv/dt = -(m - rho_a V) g - gamma(|v|) v with Koch-Hill gamma at alpha_f = 0.9987 in air
# (RK4, -0.489057 m/s; free fall without drag -0.490265, 2.5e-3 away) within 2e-4
# (measured -0.489077, 4e-5), and the air's buoyancy rho_a V_p g = 4.931e-8 N
# (total_pressure_force: 4.9385e-8 at 0.01 s, 5.35e-8 at 0.05 s with the pressure gradient of
# the air the grain drags along; within 15 %, and below 6e-8 on every row: water's would be
# 4.1e-5). In water (0.25 s): the Koch-Hill terminal
# velocity at the grain's alpha_f 0.9987, 0.18416 m/s, within 3 % (measured 0.184236,
# +0.04 %), the water's buoyancy 4.109e-5 N; water volume drift 0 on every row (bound 1e-12),
# alpha_1 in [0, 1] to round-off. Regression: the velocity to 1e-12.
set(_three_phase "particles=1:0,|water_volume_error|<=1e-12,${_vof_bounds}")
vofdem_reference_test(vof/grain_in_air PRM scenes/vof_grain_in_air.prm
  CHECKS "${_three_phase},mean_particle_velocity_z=-0.489057:2e-4,total_pressure_force=4.931e-8:0.15,total_pressure_force@0.001:0.05<=6e-8")
vofdem_reference_test(vof/grain_through_surface PRM scenes/vof_grain_through_surface.prm
  CHECKS "${_three_phase},mean_particle_velocity_z=-0.18416:0.03,total_pressure_force=4.109e-5:0.01,mean_particle_velocity_z=-0.184235707004387:1e-12")
vofdem_reference_test(vof/grain_through_surface_np2 PRM scenes/vof_grain_through_surface.prm RANKS 2
  CHECKS "${_three_phase},mean_particle_velocity_z=-0.18416:0.03,total_pressure_force=4.109e-5:0.01,mean_particle_velocity_z=-0.184235707004387:1e-8")
vofdem_restart_test(vof/grain_through_surface_restart_np1 PRM scenes/vof_grain_through_surface_restart.prm RANKS 1 SPLIT_STEP 40)
# Adaptive: the interface and the grain's void fraction indicators combined, 2 cm cells
# refined once. Measured: water volume drift 1.9e-16 at most (the coarsening's averages),
# alpha_1 in [0, 1] to 1.2e-16, the velocity at 0.15 s -0.184951 m/s (uniform 1 cm mesh:
# -0.185061, 6e-4 apart). Restart on one rank bit-identical through the adaptations.
vofdem_reference_test(vof/grain_through_surface_amr PRM scenes/vof_grain_through_surface_amr.prm
  CHECKS "${_three_phase},mean_particle_velocity_z=-0.185061:2e-3,mean_particle_velocity_z=-0.184950640331414:1e-12")
vofdem_restart_test(vof/grain_through_surface_amr_restart_np1 PRM scenes/vof_grain_through_surface_amr_restart.prm RANKS 1 SPLIT_STEP 50)
# The restarts on 2 ranks: the fluid's MUMPS solve is not bitwise reproducible there (as for
# fluid/restart_np2), so every column to 1e-10 relative and fluid_residual to 1e-4.
vofdem_restart_test(vof/grain_through_surface_restart_np2 PRM scenes/vof_grain_through_surface_restart.prm RANKS 2 SPLIT_STEP 40
  TOLERANCES "-2 -r 1e-10 -a 1e-9" COLUMN_TOLERANCES "fluid_residual:-r 1e-4")
vofdem_restart_test(vof/grain_through_surface_amr_restart_np2 PRM scenes/vof_grain_through_surface_amr_restart.prm RANKS 2 SPLIT_STEP 50
  TOLERANCES "-2 -r 1e-10 -a 1e-9" COLUMN_TOLERANCES "fluid_residual:-r 1e-4")
# The adaptive scene on 2 ranks (the mesh may differ by a few cells where a partition
# boundary splits a family: physics checks only).
vofdem_reference_test(vof/grain_through_surface_amr_np2 PRM scenes/vof_grain_through_surface_amr.prm RANKS 2
  CHECKS "${_three_phase},mean_particle_velocity_z=-0.185061:2e-3")

# The refinement-study driver (scripts/study.py) on the Taylor-Green vortex, levels 3-5 on 2
# ranks: the observed order of the velocity error 4.3 (checked in 3.5-5), the Richardson
# estimates (error below the finest's; kinetic energy within 5e-4 of the exact 8.08055: 8.08084
# seen, the time step is not refined), --reuse, an unknown column (tests/scripts/check_study.py).
add_test(NAME scripts/study_taylor_green_np2
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_study.py
    ${VOFDEM_SOURCE_DIR}/scripts/study.py $<TARGET_FILE:vofdem>
    ${CMAKE_CURRENT_SOURCE_DIR}/scenes/fluid_taylor_green.prm
    ${CMAKE_CURRENT_BINARY_DIR}/work/scripts/study_taylor_green_np2 2)
_vofdem_labels(scripts/study_taylor_green_np2 2 quick)
