# The postprocessors (`subsection Postprocess`); the scenes are in tests/postprocess/.

# Bed profile on hand-made steps of grains at rest on a lattice (2 layers for x < 12 mm,
# 4 beyond): the heights are the tops of the grains, 4 mm and 8 mm, exactly (see the scenes);
# the CSV files are checked row by row against the analytic values.
vofdem_reference_test(postprocess/bed_step_2d PRM postprocess/bed_step_2d.prm
  CHECKS "bed_profile_min=0.004:1e-12,bed_profile_max=0.008:1e-12,bed_profile_mean=0.006:1e-12"
  FILES "bed_profile.csv=postprocess/bed_step_2d.bed_profile.csv")
vofdem_reference_test(postprocess/bed_step_3d_np2 PRM postprocess/bed_step_3d.prm RANKS 2
  CHECKS "bed_profile_min=0.004:1e-12,bed_profile_max=0.008:1e-12,bed_profile_mean=0.006:1e-12"
  FILES "bed_profile.csv=postprocess/bed_step_3d.bed_profile.csv")
vofdem_reference_test(postprocess/bed_step_3d_averaged PRM postprocess/bed_step_3d_averaged.prm
  CHECKS "bed_profile_min=0.004:1e-12,bed_profile_max=0.008:1e-12"
  FILES "bed_profile.csv=postprocess/bed_step_3d_averaged.bed_profile.csv")

# A settled bed (the fixture of dem/bed_settle): flat to within one grain diameter (measured:
# 0.83 mm over its 9 columns, mean 6.774 mm).
vofdem_reference_test(postprocess/bed_settled PRM postprocess/bed_settled.prm
  CHECKS "bed_profile_max-bed_profile_min<=0.002,bed_profile_mean=0.00677388:1e-3,particles=355:0")
set_tests_properties(postprocess/bed_settled PROPERTIES FIXTURES_REQUIRED dem_bed)
# The settled bed of prm/bed-column.prm (the fixture of coupling/bed_column) with the shipped
# scene's bed profile: mean 70.04 mm; tilted by its partial top layer (see the scene), it spans
# 3.3 mm over 36 columns, below two diameters. The same numbers on 1 and 2 ranks, bit for bit
# (statistics and bed_profile.csv).
vofdem_reference_test(postprocess/bed_column PRM postprocess/bed_column.prm
  CHECKS "bed_profile_mean=0.0700448:1e-3,bed_profile_max-bed_profile_min<=0.004,particles=4800:0")
set_tests_properties(postprocess/bed_column PROPERTIES FIXTURES_REQUIRED coupling_bed)
vofdem_compare_test(postprocess/bed_column_np1_np2 PRM postprocess/bed_column.prm
  RANKS_A 1 RANKS_B 2 TOLERANCES "-r 0 -a 0" FILES bed_profile.csv)
set_tests_properties(postprocess/bed_column_np1_np2 PROPERTIES FIXTURES_REQUIRED coupling_bed)

# Restart: stopped off the output schedule and resumed, bed_profile.csv as the unbroken run's.
vofdem_restart_test(postprocess/bed_restart_np1 PRM postprocess/bed_restart.prm RANKS 1
  SPLIT_STEP 600 FILES bed_profile.csv)
vofdem_restart_test(postprocess/bed_restart_np2 PRM postprocess/bed_restart.prm RANKS 2
  SPLIT_STEP 600 FILES bed_profile.csv)

# Schedules of their own: forces every step, the pressure probes every 0.05 s, the flow
# rates every 0.03 s (tests/postprocess/intervals.prm); stopped at the checkpoint of step 10
# (t = 0.1187 s, off both schedules) and resumed, statistics.csv bit for bit as the unbroken
# run's.
vofdem_restart_test(postprocess/intervals_restart PRM postprocess/intervals.prm RANKS 1
  SPLIT_STEP 10)

# Bad input: a bed profile needs grains.
vofdem_error_test(postprocess/bed_profile_without_particles
  PRM postprocess/bed_profile_without_particles.prm
  MESSAGE "The `bed profile` postprocessor in `List` of `subsection Postprocess` needs grains")
# `grain motion`: 8 surface grains (the top row of a lattice), 4 of which rise at 1 m/s
# (prescribed motion): moving_fraction 0 until they have moved one diameter (0.1 s), then 0.5;
# their mean displacement 0.15 at 0.3 s. On 1 and 2 ranks, and through a restart (the
# reference positions are particle properties).
set(_grain_motion "moving_fraction@0:0.09<=0,moving_fraction=0.5:0,surface_grains=8:0,surface_displacement=0.15:1e-12,particles=32:0")
vofdem_reference_test(postprocess/grain_motion PRM scenes/postprocess_grain_motion.prm
  CHECKS "${_grain_motion}")
vofdem_reference_test(postprocess/grain_motion_np2 PRM scenes/postprocess_grain_motion.prm RANKS 2
  CHECKS "${_grain_motion}")
vofdem_restart_test(postprocess/grain_motion_restart PRM scenes/postprocess_grain_motion.prm
  RANKS 1 SPLIT_STEP 15)

# Scour metrics (`Scour metrics = true`) on a hand-made bed whose four top grains move one
# column along x (tests/postprocess/scour_shift.prm.in): depth and deposition of one layer
# spacing at the two columns' centres, eroded = deposited = four grains, exactly; on 2 ranks
# too, and through a restart between two profiles (the reference is in the checkpoint).
set(_scour "scour_depth_max=0.0025:1e-9,scour_x_max=0.0125:1e-12,deposition_height_max=0.0025:1e-9,deposition_x_max=0.0175:1e-12,eroded_volume=1.67551608191456e-08:1e-9,deposited_volume=1.67551608191456e-08:1e-9,particles=60:0")
vofdem_reference_test(postprocess/scour_shift PRM postprocess/scour_shift.prm CHECKS "${_scour}")
vofdem_reference_test(postprocess/scour_shift_np2 PRM postprocess/scour_shift.prm RANKS 2 CHECKS "${_scour}")
vofdem_restart_test(postprocess/scour_shift_restart PRM postprocess/scour_shift_restart.prm RANKS 1 SPLIT_STEP 250)

# `wall friction` on a laminar half channel (tests/postprocess/wall_friction_channel.prm):
# periodic in x, no-slip bed, slip lid at h = 0.5, body force f = 6, rho = 2, mu = 0.1, on
# 4 x 16 cells graded by 1.1 from the bed (`Grading`, `Grade towards = min`). The velocity is
# in the Q2 space, so the exact tau_w = f h = 3 Pa, U_b = f h^2 / (3 mu) = 5 m/s,
# u_tau = sqrt(1.5), C_f = 2 tau_w / (rho U_b^2) = 0.12 and Re_tau = 10 sqrt(1.5) hold to the
# solver's tolerance: measured within 3e-14 relative (1 and 2 ranks), checked at 1e-10; with
# `forces` on the same wall (tau_w L = 6 N/m).
set(_wall_friction "wall_shear_stress=3:1e-10,bulk_velocity=5:1e-10,friction_velocity=1.224744871391589:1e-10,friction_coefficient=0.12:1e-10,friction_reynolds_number=12.24744871391589:1e-10,force_x=6:1e-10,velocity_error_l2@1:1<=1e-11,jet_velocity_max_1=7.5:1e-10,jet_height_1=0.5:1e-12,jet_velocity_max_2=7.5:1e-10,jet_height_2=0.5:1e-12")
# The `velocity profile` of the same run against u = 30 (y - y^2), v = 0 at 11 points (1e-12;
# measured 1.4e-14 relative), on 1 and 2 ranks (a point on a partition boundary taken once);
# the `jet` (the largest |u| on vertical lines, no VOF: every point) 7.5 at the lid y = 0.5.
vofdem_reference_test(postprocess/wall_friction_channel PRM postprocess/wall_friction_channel.prm
  CHECKS "${_wall_friction}"
  FILES "velocity_profile.csv=postprocess/wall_friction_channel.velocity_profile.csv"
  FILE_TOLERANCES "-r 1e-12 -a 1e-12")
vofdem_reference_test(postprocess/wall_friction_channel_np2 PRM postprocess/wall_friction_channel.prm
  RANKS 2 CHECKS "${_wall_friction}"
  FILES "velocity_profile.csv=postprocess/wall_friction_channel.velocity_profile.csv"
  FILE_TOLERANCES "-r 1e-12 -a 1e-12")
