
# Bad input: each must stop before any work with one line naming the entry (exit 1);
# particle_crosses_wall is a run error (exit 2) that says where and when.
vofdem_error_test(bad_input/adaptivity_levels_inverted PRM bad_input/adaptivity_levels_inverted.prm MESSAGE "`Minimum level` (3) exceeds `Maximum level` (2)" )
vofdem_error_test(bad_input/adaptivity_without_indicator PRM bad_input/adaptivity_without_indicator.prm MESSAGE "`Indicators` is empty" )
vofdem_error_test(bad_input/bad_function_expression PRM bad_input/bad_function_expression.prm MESSAGE "cannot be parsed" "subsection Function indicator" )
vofdem_error_test(bad_input/boundary_without_particle_condition PRM bad_input/boundary_without_particle_condition.prm MESSAGE "Boundary 'xmax' has no particle condition" "subsection Boundary conditions / subsection xmax" )
vofdem_error_test(bad_input/box_corner_too_few_coordinates PRM bad_input/box_corner_too_few_coordinates.prm MESSAGE "`Lower corner`" "2 comma-separated values" )
vofdem_error_test(bad_input/box_corners_inverted PRM bad_input/box_corners_inverted.prm MESSAGE "`Upper corner` must exceed `Lower corner`" )
vofdem_error_test(bad_input/dimension_out_of_range PRM bad_input/dimension_out_of_range.prm MESSAGE "Dimension" "4" )
vofdem_error_test(bad_input/duplicate_boundary_name PRM bad_input/duplicate_boundary_name.prm MESSAGE "'wall'" "unique" )
vofdem_error_test(bad_input/insertion_outside_mesh PRM bad_input/insertion_outside_mesh.prm MESSAGE "1 of the 2 insertion points" "outside the mesh" )
vofdem_error_test(bad_input/missing_mesh_file PRM bad_input/missing_mesh_file.prm MESSAGE "no-such-mesh.msh" "`File name`" )
vofdem_error_test(bad_input/misspelled_entry PRM bad_input/misspelled_entry.prm MESSAGE "Directroy" "Line <4>" "Did you mean `Directory` in `subsection Output`?" )
vofdem_error_test(bad_input/output_folder_holds_a_run PRM bad_input/output_folder_holds_a_run.prm MESSAGE "already holds a run (statistics.csv)" "`Overwrite = true`" TOUCH "output/statistics.csv=step,time\\n0,0\\n")
# A folder with checkpoints but no statistics is a run too (it was overwritten); a
# statistics.csv with its header only (a run that failed before its first row) is not
# (it blocked the rerun): test scenes/rerun_after_failed_start.
vofdem_error_test(bad_input/output_folder_holds_checkpoints PRM bad_input/output_folder_holds_a_run.prm MESSAGE "already holds a run (checkpoints)" TOUCH output/checkpoint.last)
vofdem_error_test(bad_input/particle_crosses_wall PRM bad_input/particle_crosses_wall.prm MESSAGE "crossed the wall boundary 'xmin'" "At step" EXIT_CODE 2)
vofdem_error_test(bad_input/resume_without_checkpoint PRM bad_input/resume_without_checkpoint.prm MESSAGE "`Resume = true`" "no complete checkpoint" )
vofdem_error_test(bad_input/time_step_not_a_number PRM bad_input/time_step_not_a_number.prm MESSAGE "Time step" "fast" )
vofdem_error_test(bad_input/time_step_zero PRM bad_input/time_step_zero.prm MESSAGE "`Time step`" "greater than zero" )
vofdem_error_test(bad_input/unknown_boundary_key PRM bad_input/unknown_boundary_key.prm MESSAGE "zmin" "Boundary names" )
vofdem_error_test(bad_input/unknown_boundary_subsection PRM bad_input/unknown_boundary_subsection.prm MESSAGE "inlet" "The subsections there are: xmax, xmin, ymax, ymin." )
vofdem_error_test(bad_input/unknown_indicator PRM bad_input/unknown_indicator.prm MESSAGE "Indicators" "kely" "kelly" )
vofdem_error_test(bad_input/unknown_subsection PRM bad_input/unknown_subsection.prm MESSAGE "Outptu" "Did you mean `Output`?" )
vofdem_error_test(bad_input/wrong_number_of_components PRM bad_input/wrong_number_of_components.prm MESSAGE "has 1 components" "2 are needed" )
vofdem_error_test(bad_input/diverging_run PRM bad_input/diverging_run.prm EXIT_CODE 2 MESSAGE "diverged at step 3" "non-finite position" FILE output/checkpoint.last output/checkpoint-0/metadata)
vofdem_error_test(bad_input/dem_time_step_above_contact_limit PRM bad_input/dem_time_step_above_contact_limit.prm MESSAGE "`Time step` in `subsection DEM` is above the limit")
vofdem_error_test(bad_input/dem_in_2d PRM bad_input/dem_in_2d.prm MESSAGE "needs `Dimension = 3`")
vofdem_error_test(bad_input/dem_cells_narrower_than_skin PRM bad_input/dem_cells_narrower_than_skin.prm RANKS 2 MESSAGE "is narrower than the largest grain plus the `Skin` of `subsection DEM`" "Use a coarser mesh")
# Fluid.
vofdem_error_test(bad_input/fluid_boundary_without_condition PRM bad_input/fluid_boundary_without_condition.prm MESSAGE "Boundary 'top' has no fluid condition" "subsection Boundary conditions / subsection top")
vofdem_error_test(bad_input/fluid_velocity_components PRM bad_input/fluid_velocity_components.prm MESSAGE "subsection inflow / subsection Fluid velocity" "has 3 components" "2 are needed")
vofdem_error_test(bad_input/fluid_taylor_hood_degree_1 PRM bad_input/fluid_taylor_hood_degree_1.prm MESSAGE "`Element = taylor-hood`" "`Velocity degree` >= 2")
vofdem_error_test(bad_input/fluid_gmres_taylor_hood PRM bad_input/fluid_gmres_taylor_hood.prm MESSAGE "`Method = gmres`" "`Element = equal-order`")
vofdem_error_test(bad_input/fluid_laplacian_variable_viscosity PRM bad_input/fluid_laplacian_variable_viscosity.prm MESSAGE "`Viscous term = laplacian`" "constant viscosity")
vofdem_error_test(bad_input/fluid_newton_not_converging PRM bad_input/fluid_newton_not_converging.prm EXIT_CODE 2 MESSAGE "did not converge at step 3 (t = 0.3 s) in 6 iterations; residuals: 50" "last good checkpoint is kept" FILE output/poiseuille/checkpoint.last output/poiseuille/checkpoint-0/metadata)
vofdem_error_test(bad_input/fluid_nan PRM bad_input/fluid_nan.prm EXIT_CODE 2 MESSAGE "not finite at step 3 (t = 0.3 s)" "first in the cell at (1.375 0.125)" FILE output/poiseuille/checkpoint.last output/poiseuille/checkpoint-0/metadata)
vofdem_error_test(bad_input/kelly_without_fluid PRM bad_input/kelly_without_fluid.prm MESSAGE "`Indicators = kelly`" "no fluid")
vofdem_error_test(bad_input/steady_with_particles PRM bad_input/steady_with_particles.prm MESSAGE "`Method = steady`" "no steady state")
vofdem_error_test(bad_input/fluid_pressure_point_coordinates PRM bad_input/fluid_pressure_point_coordinates.prm MESSAGE "`Pressure points` in `subsection Postprocess / subsection Pressure probes`" "needs 2 comma-separated coordinates")
vofdem_error_test(bad_input/fluid_force_boundary_unknown PRM bad_input/fluid_force_boundary_unknown.prm MESSAGE "subsection Postprocess / subsection Forces" "'cylinder'" "its boundaries are")
vofdem_error_test(bad_input/fluid_reference_density_zero PRM bad_input/fluid_reference_density_zero.prm MESSAGE "`Reference density`" "set it > 0")
vofdem_error_test(bad_input/fluid_reference_density_word PRM bad_input/fluid_reference_density_word.prm MESSAGE "`Reference density`" "'water'")
vofdem_error_test(bad_input/dem_region_too_full PRM bad_input/dem_region_too_full.prm MESSAGE "asks for" "but the box holds only" "`Volume fraction`")
vofdem_error_test(bad_input/dem_overlapping_grains PRM bad_input/dem_overlapping_grains.prm MESSAGE "The inserted grains overlap by up to 0.001 m")
vofdem_error_test(bad_input/dem_spread_missing PRM bad_input/dem_spread_missing.prm MESSAGE "`Diameter distribution = normal`" "`Diameter spread` > 0")
vofdem_error_test(bad_input/dem_pouring_without_interval PRM bad_input/dem_pouring_without_interval.prm MESSAGE "`Pouring interval`" "must be > 0")
vofdem_error_test(bad_input/coupling_cells_too_small PRM bad_input/coupling_cells_too_small.prm MESSAGE "narrower than `Cell size factor`" "Coarsen the mesh")
vofdem_error_test(bad_input/coupling_minimum_void_fraction PRM bad_input/coupling_minimum_void_fraction.prm MESSAGE "`Minimum void fraction`" "must lie in (0, 1)")
vofdem_error_test(bad_input/coupling_filter_too_long PRM bad_input/coupling_filter_too_long.prm MESSAGE "`Filter length`" "exceeds the smallest cell")
vofdem_error_test(bad_input/coupling_gravity_mismatch PRM bad_input/coupling_gravity_mismatch.prm MESSAGE "`Gravity` differs between `subsection DEM` and `subsection Fluid`")
vofdem_error_test(bad_input/dem_material_out_of_range PRM bad_input/dem_material_out_of_range.prm MESSAGE "A grain has material 2" "lists 2 material(s)")
vofdem_error_test(bad_input/dem_restitution_table_asymmetric PRM bad_input/dem_restitution_table_asymmetric.prm MESSAGE "The table `Restitution`" "must be symmetric")
vofdem_error_test(bad_input/coupling_refinement_limit PRM bad_input/coupling_refinement_limit.prm MESSAGE "`Maximum level` 2 of `subsection Adaptivity` lets cells shrink to" "Lower `Maximum level`")
# VOF.
vofdem_error_test(bad_input/vof_initial_outside PRM bad_input/vof_initial_outside.prm MESSAGE "`subsection Initial phase fraction`" "outside [0, 1]")
vofdem_error_test(bad_input/vof_compression_negative PRM bad_input/vof_compression_negative.prm MESSAGE "`Compression coefficient`" "must be >= 0")
vofdem_error_test(bad_input/vof_elevation_point PRM bad_input/vof_elevation_point.prm MESSAGE "`Surface elevation points` in `subsection Postprocess / subsection Surface elevation`" "is not an x coordinate")
vofdem_error_test(bad_input/vof_elevation_outside PRM bad_input/vof_elevation_outside.prm MESSAGE "`Surface elevation points` in `subsection Postprocess / subsection Surface elevation`" "passes no cell of the mesh")
vofdem_error_test(bad_input/vof_density_zero PRM bad_input/vof_density_zero.prm MESSAGE "`Air density`" "must be greater than zero")
vofdem_error_test(bad_input/vof_without_fluid PRM bad_input/vof_without_fluid.prm MESSAGE "`Velocity = fluid`" "has no fluid")
vofdem_error_test(bad_input/interface_without_vof PRM bad_input/interface_without_vof.prm MESSAGE "`Indicators = interface`" "no phase fraction")
vofdem_error_test(bad_input/vof_courant_above_one PRM bad_input/vof_courant_above_one.prm MESSAGE "`Maximum Courant number`" "must lie in (0, 1)")
vofdem_error_test(bad_input/vof_surface_tension_negative PRM bad_input/vof_surface_tension_negative.prm MESSAGE "`Surface tension coefficient`" "must be >= 0")
vofdem_error_test(bad_input/vof_band_wider_than_domain PRM bad_input/vof_band_wider_than_domain.prm MESSAGE "`Band` in `subsection Adaptivity / subsection Interface indicator`" "wider than the domain")
# Beds: DEM planes, the measurement slab, the pressure drop.
vofdem_error_test(bad_input/dem_plane_malformed PRM bad_input/dem_plane_malformed.prm MESSAGE "`Planes` in `subsection DEM`" "x, y, z : nx, ny, nz")
vofdem_error_test(bad_input/coupling_slab_inverted PRM bad_input/coupling_slab_inverted.prm MESSAGE "`Measurement slab` in `subsection Postprocess / subsection Bed statistics`" "z1 < z2")
vofdem_error_test(bad_input/fluid_pressure_drop_one_boundary PRM bad_input/fluid_pressure_drop_one_boundary.prm MESSAGE "`Pressure drop boundaries` in `subsection Postprocess / subsection Pressure probes` needs two boundary names")
vofdem_error_test(bad_input/coupling_bed_bottom_not_a_number PRM bad_input/coupling_bed_bottom_not_a_number.prm MESSAGE "`Bed bottom` in `subsection Postprocess / subsection Bed statistics` must be `auto` or a height")
vofdem_error_test(bad_input/load_balancing_negative_imbalance PRM bad_input/load_balancing_negative_imbalance.prm MESSAGE "entry named Maximum imbalance does not match" )
vofdem_error_test(bad_input/load_balancing_negative_contact_weight PRM bad_input/load_balancing_negative_contact_weight.prm MESSAGE "entry named Contact weight does not match" )
vofdem_error_test(bad_input/fluid_weak_no_slip_penalty_zero PRM bad_input/fluid_weak_no_slip_penalty_zero.prm MESSAGE "`Weak no-slip penalty`" "must be > 0")
vofdem_error_test(bad_input/fluid_force_on_weak_no_slip PRM bad_input/fluid_force_on_weak_no_slip.prm MESSAGE "Boundary 'top' (`subsection Postprocess / subsection Forces`) has `Fluid = weak no-slip`" "Fluid = no-slip")
# The moved postprocessing entries: listed without their physics, a one-line error naming
# the postprocessor and the physics; at their old place, deal.II's error for an unknown entry.
vofdem_error_test(bad_input/postprocess_bubble_without_vof PRM bad_input/postprocess_bubble_without_vof.prm MESSAGE "The `bubble` postprocessor in `List` of `subsection Postprocess` needs the free surface" "`subsection VOF`")
vofdem_error_test(bad_input/postprocess_negative_interval PRM bad_input/postprocess_negative_interval.prm MESSAGE "`Interval` in `subsection Postprocess / subsection Flow rates` must be a time >= 0")
# A number that is not finite (parse_number, every hand-converted prm number).
vofdem_error_test(bad_input/dem_not_finite PRM bad_input/dem_not_finite.prm MESSAGE "`Young's modulus` in `subsection DEM`: 'inf' is not a number")
vofdem_error_test(bad_input/fluid_pressure_points_old_place PRM bad_input/fluid_pressure_points_old_place.prm MESSAGE "No entry with name <Pressure points>" "Did you mean `Pressure points` in `subsection Postprocess / subsection Pressure probes`?")
# The coupling's force models: a name no model is registered under is refused with the allowed ones.
vofdem_error_test(bad_input/coupling_unknown_force PRM bad_input/coupling_unknown_force.prm MESSAGE "entry named Forces" "pressure gradient|saffman-mei|virtual mass|viscous")
vofdem_error_test(bad_input/coupling_unknown_lift PRM bad_input/coupling_unknown_lift.prm MESSAGE "entry named Lift model" "none|chepil|constant|zanke")
# The bed's turbulence (seed eqs. 8-13): a negative prefactor or ratio, h/d <= 1, a bed lift
# without a fluid or without gravity (no direction where grad alpha_f vanishes).
vofdem_error_test(bad_input/coupling_zanke_negative_prefactor PRM bad_input/coupling_zanke_negative_prefactor.prm MESSAGE "`Prefactor` in `subsection Coupling / subsection Zanke lift` must not be negative")
vofdem_error_test(bad_input/coupling_chepil_negative_ratio PRM bad_input/coupling_chepil_negative_ratio.prm MESSAGE "`Lift to drag ratio` in `subsection Coupling / subsection Chepil lift` must not be negative")
vofdem_error_test(bad_input/coupling_depth_ratio PRM bad_input/coupling_depth_ratio.prm MESSAGE "`Depth to diameter ratio`" "must be larger than 1")
vofdem_error_test(bad_input/coupling_bed_band_reversed PRM bad_input/coupling_bed_band_reversed.prm MESSAGE "`Minimum void fraction` exceeds `Maximum void fraction`" "subsection Bed surface")
vofdem_error_test(bad_input/coupling_lift_without_fluid PRM bad_input/coupling_lift_without_fluid.prm MESSAGE "the scene has no fluid")
vofdem_error_test(bad_input/coupling_lift_without_gravity PRM bad_input/coupling_lift_without_gravity.prm MESSAGE "needs a `Gravity`")
# Three phases (VOF and coupling together): one source of alpha_f.
vofdem_error_test(bad_input/vof_void_fraction_with_coupling PRM bad_input/vof_void_fraction_with_coupling.prm MESSAGE "`subsection Void fraction` in `subsection VOF` is for `Velocity = function`" "from the grains of `subsection Coupling`): remove it.")
vofdem_error_test(bad_input/vof_fluid_void_fraction PRM bad_input/vof_fluid_void_fraction.prm MESSAGE "`subsection Void fraction` in `subsection Fluid` prescribes alpha_f")
# Periodic boundaries.
vofdem_error_test(bad_input/periodic_with_fluid_condition PRM bad_input/periodic_with_fluid_condition.prm MESSAGE "Boundary 'xmax' is periodic" "remove `Fluid = no-slip`")
vofdem_error_test(bad_input/periodic_fluid_without_pair PRM bad_input/periodic_fluid_without_pair.prm MESSAGE "`Fluid = periodic` in `subsection Boundary conditions / subsection ymax`" "`Periodic boundaries` in `subsection Mesh`")
vofdem_error_test(bad_input/periodic_faces_do_not_match PRM bad_input/periodic_faces_do_not_match.prm MESSAGE "'xmin:ymax' of `Periodic boundaries`" "do not match face by face")
vofdem_error_test(bad_input/periodic_with_vof PRM bad_input/periodic_with_vof.prm MESSAGE "`subsection VOF` does not take periodic boundaries yet")
vofdem_error_test(bad_input/periodic_pair_twice PRM bad_input/periodic_pair_twice.prm MESSAGE "each boundary may be in one pair only")
# Turbulence.
vofdem_error_test(bad_input/turbulence_without_fluid PRM bad_input/turbulence_without_fluid.prm MESSAGE "`Model` in `subsection Turbulence` needs the fluid")
vofdem_error_test(bad_input/turbulence_laplacian PRM bad_input/turbulence_laplacian.prm MESSAGE "`Viscous term = laplacian`" "use `Viscous term = stress`")
vofdem_error_test(bad_input/turbulence_smagorinsky_zero PRM bad_input/turbulence_smagorinsky_zero.prm MESSAGE "`Smagorinsky constant` in `subsection Turbulence` must be > 0")
vofdem_error_test(bad_input/turbulence_van_driest_zero PRM bad_input/turbulence_van_driest_zero.prm MESSAGE "`Van Driest constant` in `subsection Turbulence` must be > 0")
vofdem_error_test(bad_input/sst_without_fluid PRM bad_input/sst_without_fluid.prm MESSAGE "`Model = k-omega-sst` in `subsection Turbulence` needs the fluid")
vofdem_error_test(bad_input/sst_negative_constant PRM bad_input/sst_negative_constant.prm MESSAGE "`beta_star` in `subsection Turbulence / subsection k-omega SST / subsection Model constants` must be > 0")
vofdem_error_test(bad_input/sst_variable_viscosity PRM bad_input/sst_variable_viscosity.prm MESSAGE "takes a fluid of constant density and viscosity")
vofdem_error_test(bad_input/sst_initial_omega_zero PRM bad_input/sst_initial_omega_zero.prm MESSAGE "`subsection Initial specific dissipation rate` in `subsection Turbulence / subsection k-omega SST` must be > 0")
vofdem_error_test(bad_input/sst_length_scale_zero PRM bad_input/sst_length_scale_zero.prm MESSAGE "`Inlet length scale` in `subsection Turbulence / subsection k-omega SST` must be > 0")
vofdem_error_test(bad_input/dem_periodic_np2 PRM bad_input/dem_periodic_np2.prm RANKS 2 MESSAGE "`Particles = periodic`" "runs on one MPI rank only")
vofdem_error_test(bad_input/particles_periodic_without_pair PRM bad_input/particles_periodic_without_pair.prm MESSAGE "`Particles = periodic` in `subsection Boundary conditions / subsection zmax` needs the boundary in a pair")
vofdem_error_test(bad_input/particles_outflow_on_periodic PRM bad_input/particles_outflow_on_periodic.prm MESSAGE "`Particles = outflow` in `subsection Boundary conditions / subsection xmin` cannot be")
# Postprocessors of the bed scenes, and the statistics interval.
vofdem_error_test(bad_input/bed_shear_stress_not_periodic PRM bad_input/bed_shear_stress_not_periodic.prm MESSAGE "`Flow boundary` in `subsection Postprocess / subsection Bed shear stress` ('ymax') must be one side of a pair of `Periodic boundaries`")
vofdem_error_test(bad_input/bed_shear_stress_lid_not_a_number PRM bad_input/bed_shear_stress_lid_not_a_number.prm MESSAGE "`Lid height` in `subsection Postprocess / subsection Bed shear stress` must be a height in m" "'top'")
vofdem_error_test(bad_input/grain_motion_region PRM bad_input/grain_motion_region.prm MESSAGE "`Region` in `subsection Postprocess / subsection Grain motion` needs two corners")
vofdem_error_test(bad_input/grain_motion_bed_bottom PRM bad_input/grain_motion_bed_bottom.prm MESSAGE "`Bed bottom` in `subsection Postprocess / subsection Grain motion` must be `auto` or a height in m" "'floor'")
vofdem_error_test(bad_input/statistics_interval_zero PRM bad_input/statistics_interval_zero.prm MESSAGE "Statistics interval")
vofdem_error_test(bad_input/bedload_not_periodic PRM bad_input/bedload_not_periodic.prm MESSAGE "`Flow boundary` in `subsection Postprocess / subsection Bedload` ('ymax') must be one side of a pair of `Periodic boundaries`")
vofdem_error_test(bad_input/bedload_without_boundary PRM bad_input/bedload_without_boundary.prm MESSAGE "The `bedload` postprocessor needs `Flow boundary`")
vofdem_error_test(bad_input/bedload_without_grains PRM bad_input/bedload_without_grains.prm MESSAGE "The `bedload` postprocessor in `List` of `subsection Postprocess` needs grains")
# The scene files themselves: an include cycle (it crashed in deal.II's recursion), an include
# of a directory and an empty scene (both ran the defaults).
vofdem_error_test(bad_input/include_self PRM bad_input/include_self.prm MESSAGE "The scene's `include`s form a cycle" "include_self.prm' again")
vofdem_error_test(bad_input/include_cycle PRM bad_input/include_cycle_a.prm MESSAGE "The scene's `include`s form a cycle" "include_cycle_b.prm' includes")
vofdem_error_test(bad_input/include_directory PRM bad_input/include_directory.prm MESSAGE "is not a file (a directory?)")
vofdem_error_test(bad_input/empty_scene PRM bad_input/empty_scene.prm MESSAGE "sets nothing (it is empty or all comments)")
# Bed files (`Method = file`) with a defect, on 1 and 2 ranks (rank 0 reads; every rank stops):
# truncated (fewer Atoms than the header says), a non-numeric velocity, a grain id twice.
vofdem_error_test(bad_input/bed_file_truncated PRM bad_input/bed_file_truncated.prm MESSAGE "says 3 atoms in its header but has 2 Atoms lines: is it truncated?")
vofdem_error_test(bad_input/bed_file_truncated_np2 PRM bad_input/bed_file_truncated.prm RANKS 2 MESSAGE "says 3 atoms in its header but has 2 Atoms lines")
vofdem_error_test(bad_input/bed_file_bad_velocity PRM bad_input/bed_file_bad_velocity.prm MESSAGE "has a Velocities line that is not `id vx vy vz [wx wy wz]` (numbers): '2 0.5 fast 0 0 0 0'")
vofdem_error_test(bad_input/bed_file_duplicate_id PRM bad_input/bed_file_duplicate_id.prm MESSAGE "has two Atoms lines for the grain id 2")
# A mesh that cannot fit in memory: an estimate and an error before the refinement (it ended in
# bad_alloc and MPI_Abort), on 1 and 2 ranks.
vofdem_error_test(bad_input/mesh_too_large PRM bad_input/mesh_too_large.prm MESSAGE "`Initial global refinement` = 12 in `subsection Mesh` makes 6.87e+10 cells" "refine only where needed")
vofdem_error_test(bad_input/mesh_too_large_np2 PRM bad_input/mesh_too_large.prm RANKS 2 MESSAGE "makes 6.87e+10 cells")
# A DEM run whose contacts are too stiff for its time step (the check bypassed by a low
# `Characteristic velocity`) stops at the `Overlap limit` with the cause (exit code 2).
vofdem_error_test(bad_input/dem_overlap_limit PRM bad_input/dem_overlap_limit.prm EXIT_CODE 2 MESSAGE "of grain 0 with the wall of boundary 'zmin' at (0.005, 0.005, " "more than `Overlap limit` (25 %) in `subsection DEM`" "raise `Characteristic velocity` there to the grains' real impact speed")
# Graded boxes (`Grading`, `Grade towards` in `subsection Mesh / subsection Box`): a ratio per
# axis, >= 1, and one of min, max, both per axis.
vofdem_error_test(bad_input/mesh_grading_count PRM bad_input/mesh_grading_count.prm MESSAGE "`Grading` in `subsection Mesh / subsection Box` needs 2 comma-separated ratios >= 1" "(it has 1)")
vofdem_error_test(bad_input/mesh_grading_below_one PRM bad_input/mesh_grading_below_one.prm MESSAGE "`Grading` in `subsection Mesh / subsection Box`: the ratio of axis y is 0.9; give a ratio >= 1")
vofdem_error_test(bad_input/mesh_grade_towards_word PRM bad_input/mesh_grade_towards_word.prm MESSAGE "`Grade towards` in `subsection Mesh / subsection Box`: 'bottom' (axis y) is not one of min, max, both.")
# The `wall friction` postprocessor: its boundaries, `Half height` > 0, a constant viscosity,
# and the one boundary the fluid measures the force on (shared with `forces`).
vofdem_error_test(bad_input/wall_friction_without_wall_boundary PRM bad_input/wall_friction_without_wall_boundary.prm MESSAGE "needs `Wall boundary` in `subsection Postprocess / subsection Wall friction`")
vofdem_error_test(bad_input/wall_friction_unknown_boundary PRM bad_input/wall_friction_unknown_boundary.prm MESSAGE "`Flow boundary` in `subsection Postprocess / subsection Wall friction` names boundary 'outlet'" "its boundaries are")
vofdem_error_test(bad_input/wall_friction_half_height_zero PRM bad_input/wall_friction_half_height_zero.prm MESSAGE "`Half height` in `subsection Postprocess / subsection Wall friction` must be a length > 0 in m" "it is '0'")
vofdem_error_test(bad_input/wall_friction_variable_viscosity PRM bad_input/wall_friction_variable_viscosity.prm MESSAGE "needs a constant `Density` and `Viscosity` in `subsection Fluid`")
vofdem_error_test(bad_input/wall_friction_forces_other_boundary PRM bad_input/wall_friction_forces_other_boundary.prm MESSAGE "the fluid measures it on one boundary only" "('ymax')" "('ymin') must name the same boundary")
vofdem_error_test(bad_input/wall_friction_with_vof PRM bad_input/wall_friction_with_vof.prm MESSAGE "needs one fluid of constant density and viscosity, and the VOF's mixture replaces those of `subsection Fluid`")
