# Validation scenes (label "validation") and stability cases (label "stability"), all through
# the caisson-sim executable; the bad-input messages are the corpus of tests/input/.  Scenes run at a coarse
# resolution so that the whole suite stays well inside its time budget.
# CAISSON_PYTHON: the interpreter of the checks (the cache entry of apps/CMakeLists.txt)
set(CAISSON_SCENES ${PROJECT_SOURCE_DIR}/apps/scenes)
set(CAISSON_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check_run.py)
set(CAISSON_EXPECT_FAILURE ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.py)
set(CAISSON_TEST_OUT ${PROJECT_BINARY_DIR}/test-runs)

# caisson_scene_test(NAME SCENE [SET k=v...] [CHECK args...] [LABELS l...] [TIMEOUT s])
# Runs SCENE with the --set overrides into test-runs/NAME, then checks the run with
# check_run.py and the CHECK arguments (--expect 'errors.x < bound', --columns, --png).
function(caisson_scene_test name scene)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SET;CHECK;LABELS" ${ARGN})
  set(sets)
  foreach(s ${ARG_SET})
    list(APPEND sets --set ${s})
  endforeach()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS validation)
  endif()
  add_test(NAME ${name}:run
           COMMAND $<TARGET_FILE:caisson-sim> ${CAISSON_SCENES}/${scene} --output
                   ${CAISSON_TEST_OUT}/${name} ${sets})
  add_test(NAME ${name}:check
           COMMAND ${CAISSON_PYTHON} ${CAISSON_CHECK} ${CAISSON_TEST_OUT}/${name} ${ARG_CHECK})
  set_tests_properties(${name}:run PROPERTIES FIXTURES_SETUP ${name} LABELS "${ARG_LABELS}"
                                              TIMEOUT ${ARG_TIMEOUT}
                                              ENVIRONMENT "${CAISSON_TEST_ENVIRONMENT}")
  set_tests_properties(${name}:check PROPERTIES FIXTURES_REQUIRED ${name}
                                                LABELS "${ARG_LABELS}")
endfunction()

# caisson_input_test(NAME CODE TEXT args...): caisson-sim args... must exit with CODE and print
# TEXT (the exact message a user sees); used for the runs that must stop as unstable.
function(caisson_input_test name code text)
  add_test(NAME ${name}
           COMMAND ${CAISSON_PYTHON} ${CAISSON_EXPECT_FAILURE} ${code} ${text} --
                   $<TARGET_FILE:caisson-sim> ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS input TIMEOUT 120
                                           ENVIRONMENT "${CAISSON_TEST_ENVIRONMENT}")
endfunction()

# ---- water --------------------------------------------------------------------------------
# Hydrostatic column, 20 x 20 particles: reference rho g (H - y), bound 2% (issue: default
# resolution; the coarse run measures 0.7%).
caisson_scene_test(hydrostatic hydrostatic.prm
  SET Hydrostatic/dx=0.05 Output/particle_interval=1.0
  CHECK --expect "errors.pressure_rel_l2 < 0.02"
        --columns kinetic_energy,pressure_error --png hydrostatic_pressure.png)

# The same with the hydrostatic split of the pressure term (Water/hydrostatic_split, the
# caisson's setting; issue 13): the exact body force leaves only the excess to the pair sum, so
# the lattice error of the uncorrected gradient goes (measured 0.083%, against 0.68% without).
caisson_scene_test(hydrostatic_split hydrostatic.prm
  SET Hydrostatic/dx=0.05 Output/particle_interval=0 Output/plots=false
      Water/hydrostatic_split=true
  CHECK --expect "errors.pressure_rel_l2 < 0.002" --no-particles)

# Dam break at a/20 (800 particles): surge front against Martin & Moyce (1952), bound 5%.
caisson_scene_test(dam_break dam_break.prm
  SET DamBreak/dx=0.0028575
  CHECK --expect "errors.front_rel_l2 < 0.05" --columns front_x,column_height
        --png dam_break_front.png)

# ---- bad input: tests/input/cases.txt (the input corpus, label "input") -------------------

# ---- stability: a run that goes unstable stops with a message naming the cause -------------
# c_f = 0.3 m/s is far below the flow speed: the water is crushed against the back wall.
caisson_input_test(stability:dam_break_low_sound_speed 3 "density ratio rho/rho0"
  ${CAISSON_SCENES}/dam_break.prm --set Water/sound_speed=0.3 --set DamBreak/dx=0.0028575
  --output ${CAISSON_TEST_OUT}/unstable)
set_tests_properties(stability:dam_break_low_sound_speed PROPERTIES LABELS stability)

include(${CMAKE_CURRENT_SOURCE_DIR}/fem.cmake)

# ---- soil ---------------------------------------------------------------------------------
# Geostatic dry layer, 20 x 20 particles: sigma'_v and sigma'_h = K0 sigma'_v, bound 3%.
caisson_scene_test(geostatic geostatic.prm
  SET Geostatic/dx=0.5 Output/particle_interval=0.5
  CHECK --expect "errors.sigma_v_rel_l2 < 0.03" --expect "errors.sigma_h_rel_l2 < 0.03"
        --expect "k_mid_depth > 0.397" --expect "k_mid_depth < 0.422"
        --columns sigma_v_error,k_mid --png geostatic_stress.png)
# From zero stress under gravity (damped): the laterally confined elastic answer is
# K0 = nu/(1 - nu) = 0.4286; bound 3%.
caisson_scene_test(geostatic_gravity_loading geostatic.prm
  SET Geostatic/dx=0.5 Geostatic/initial_state=gravity_loading Soil/damping=0.05
      Time/end_time=2 Output/particle_interval=1
  CHECK --expect "errors.sigma_v_rel_l2 < 0.03" --expect "k_mid_depth > 0.4157"
        --expect "k_mid_depth < 0.4414")
# Bui et al. (2008) column collapse at dx = 5 mm (800 particles), Coulomb floor (delta = phi):
# the first sliding wedge's slip surface within 20% of the Rankine plane 45 + phi/2 = 54.9 deg
# (measured 46.1 at 5 mm, 48.7 at 2.5 mm: the slip band is 2-3 particles wide), a run-out of
# more than the column width.  The run-out (the toe where the deposit is 1 cm thick, its
# thickness averaged over 1 cm) measured 0.374 m at 5 mm, 0.385 and 0.384 m at 2.5 and 1.25 mm:
# bounds 0.355-0.39 m (a longer one, e.g. the inviscid 0.399-0.402 m of Soil/artificial_viscosity
# = 0, fails; Lube et al.'s 0.32 m is out of this material's reach, docs/validation.md).  The
# toe one smoothing length above the floor, which sees the thin tail, short of 0.45 m (measured
# 0.419; no-slip 0.491).
caisson_scene_test(column_collapse column_collapse.prm
  SET ColumnCollapse/dx=0.005 Output/particle_interval=0.25
  CHECK --expect "failure_angle_initial_deg > 43.9" --expect "failure_angle_initial_deg < 65.9"
        --expect "runout_normalised > 0.5" --expect "runout > 0.355" --expect "runout < 0.39"
        --expect "runout_gauge_one_h < 0.45" --columns runout,height
        --png column_collapse_profile.png)

# ---- earth pressure on a rigid wall (issue 14) ----------------------------------------------
# Reduced size: H = 10 m at dx = 1 m (10 rows, 300 particles), bins of 1 m.  The contact-force
# thrust coefficient converges at about first order (docs/validation.md: at rest 8.5%, 4.2%,
# 2.5% at dx = 1, 0.5, 0.25 m), so the bounds at dx = 1 m are the measured errors at that size
# with a margin, not the issue's bounds at the default size (K0 5%, K_a 10%, K_p 15%, met at
# dx = 0.5 m).
set(EARTH_PRESSURE_SMALL EarthPressure/dx=1 EarthPressure/bin_width=1 Output/plots=false)
# At rest (smooth wall, smooth floor): K0 = 1 - sin(36.2) = 0.409; measured 8.5% at dx = 1 m.
# The wall-face stress three spacings into the soil agrees with the contact thrust within 0.3%
# (0.15% and 0.6% at dx = 0.5 and 0.25 m).
caisson_scene_test(earth_pressure_at_rest earth_pressure.prm
  SET ${EARTH_PRESSURE_SMALL}
  CHECK --expect "errors.k0 < 0.12" --expect "errors.profile_l2 < 0.25"
        --expect "errors.stress_vs_contact < 0.03"
        --expect "odd_even_offset_max < 0.01" --columns k_contact,k_stress)
# Active, smooth wall: Rankine K_a at the plane-strain flow angle (34.0 deg), 0.283; measured
# 2.7% at dx = 1 m.  Half of the drop from K0 to K_a takes 0.0004 H of wall travel at dx = 1 m
# (0.0002-0.0004 H at every dx; the usual fraction for the whole drop is 0.001-0.004 H); the 90%
# point is noisy at this size (0.02 H at dx = 1 m, 0.002 H at 0.5 m), so the check takes the 50%.
caisson_scene_test(earth_pressure_active earth_pressure.prm
  SET ${EARTH_PRESSURE_SMALL} EarthPressure/mode=active
  CHECK --expect "errors.ka < 0.10" --expect "mobilisation_u50_over_h < 0.002"
        --columns wall_displacement,k_contact)
# Passive, rough wall (Contact/soil_friction = 0.472, delta = 25.3 deg) on a rough floor:
# Lancellotta's K_p = 6.27 (plane Coulomb would be 9.35); measured 4.5% at dx = 1 m.
caisson_scene_test(earth_pressure_passive_rough earth_pressure.prm
  SET ${EARTH_PRESSURE_SMALL} EarthPressure/mode=passive EarthPressure/travel=0.1
      EarthPressure/floor=no_slip Contact/soil_friction=0.472
  CHECK --expect "errors.kp < 0.15" --expect "wall_shear_over_thrust > 0.3"
        --columns wall_displacement,k_contact)

# ---- soil stability -----------------------------------------------------------------------
# 100 times stiffer soil (E = 4.5 GPa): the automatic step follows the 10 times faster P-wave.
caisson_scene_test(stability_stiff_soil geostatic.prm
  SET Geostatic/dx=0.5 Soil/youngs_modulus=4.5e9 Time/end_time=0.2 Output/plots=false
  CHECK --expect "errors.sigma_v_rel_l2 < 0.03" LABELS stability)
# A 45-degree free slope of phi = 36.2 sand fails and must come to rest without blowing up.
caisson_scene_test(stability_sand_slope column_collapse.prm
  SET ColumnCollapse/width=20 ColumnCollapse/height=10 ColumnCollapse/floor_length=40
      ColumnCollapse/dx=0.5 ColumnCollapse/slope_angle=45 Soil/grain_density=2704
      Soil/porosity=0.422 Soil/youngs_modulus=45e6 Soil/friction_angle=36.2 Time/end_time=4
      Output/plots=false
  CHECK --expect "runout > 20" LABELS stability)

# ---- saturated soil -----------------------------------------------------------------------
# Saturated layer under a water table, 20 x 20 particles per phase: pore pressure hydrostatic,
# effective stress geostatic, bound 3% (measured 0.4%, 1.5%, 0.8%).
caisson_scene_test(saturated_column saturated_column.prm
  SET SaturatedColumn/dx=0.5 Time/end_time=0.5 Output/particle_interval=0.25
  CHECK --expect "errors.pwp_rel_l2 < 0.03" --expect "errors.sigma_v_rel_l2 < 0.03"
        --expect "errors.sigma_h_rel_l2 < 0.03" --columns pwp_error,sigma_v_error
        --png saturated_column.png)
# Terzaghi consolidation, 20 rows, to T_v = 0.2: u(z)/u0 (u0 of the carried load) against the
# series, L2 in units of u0, bound 0.03 (issue 13, item 5d asks 0.05; measured 0.016, 0.020,
# 0.020 at T_v = 0.05, 0.1, 0.2 and U 0.016 with the mixture's acoustic step; 0.039, 0.022,
# 0.019 at the phases' step; 0.035, 0.050, 0.079 before the Shepard porosity and the removal of
# the wall drag rows); the carried load within 10% of the applied one (measured 1.053).
caisson_scene_test(consolidation consolidation.prm
  SET Consolidation/end_time_factor=0.2 "Consolidation/compare_at=0.05,0.1,0.2"
      Output/particle_interval=1
  CHECK --expect "errors.u_l2_Tv_0.05 < 0.03" --expect "errors.u_l2_Tv_0.1 < 0.03"
        --expect "errors.u_l2_Tv_0.2 < 0.03" --expect "errors.U_l2 < 0.03"
        --expect "load_carried_over_applied < 1.1" --expect "load_carried_over_applied > 0.9"
        --columns T_v,U,U_reference --png consolidation.png)
# The 40-row column to T_v = 0.05 (validation.md, Terzaghi): at the phases' own acoustic step its
# top rows went unstable (velocities of 2-6 m/s; this test then measured u L2 0.055 at T_v =
# 0.05 and q_c = 1.124 q); with Time/mixture_acoustic (the undrained P-wave, consolidation.prm)
# 0.0086 and 1.026 q (9720 steps, 30 s).  Bounds 0.03 and 1.06.
caisson_scene_test(consolidation_40rows consolidation.prm
  SET Consolidation/dx=0.025 Consolidation/end_time_factor=0.05 "Consolidation/compare_at=0.05"
      Output/particle_interval=0 Output/plots=false
  CHECK --expect "errors.u_l2_Tv_0.05 < 0.03" --expect "load_carried_over_applied < 1.06")
# The undrained oedometric split with the caisson's numerics (issue 13, items 5b and 5c;
# validation.md): k = 1e-9 m/s, loaded over 0.1 s, held to 0.47 s; per row the pore water's share
# of the total vertical stress change against 1 / (1 + n M / K_f(z)) with the Tait tangent K_f at
# the row's hydrostatic pressure, over the middle half of the column, bound 5% (measured 0.57%
# with 40 rows at c_f = 30 m/s, 1.1% with 20 rows at 1480 m/s; 13% low before the slip-wall
# continuity fix).
set(UNDRAINED_CAISSON_NUMERICS Soil/youngs_modulus=45e6 Soil/porosity=0.422
    Water/gradient_correction=false Water/hydrostatic_split=true Mixture/pore_water_diffusion=0
    Kernel/smoothing_ratio=1.41 Mixture/hydraulic_conductivity=1e-9 Output/plots=false
    Output/particle_interval=0)
caisson_scene_test(undrained_split_cf30 consolidation.prm
  SET ${UNDRAINED_CAISSON_NUMERICS} Water/sound_speed=30 Consolidation/dx=0.025
      Consolidation/end_time_factor=1e-7 "Consolidation/compare_at=1e-7"
  CHECK --expect "errors.split_rel_max_Tv_1e-07 < 0.05")
caisson_scene_test(undrained_split_cf1480 consolidation.prm
  SET ${UNDRAINED_CAISSON_NUMERICS} Water/sound_speed=1480
      Consolidation/end_time_factor=3e-6 "Consolidation/compare_at=3e-6"
  CHECK --expect "errors.split_rel_max_Tv_3e-06 < 0.05")
# The ends of the permeability range at the automatic step: k = 1e-2 m/s (weak drag) and
# 1e-9 m/s (the drag relaxation time 2e-10 s, 6e5 times below the acoustic step).
caisson_scene_test(stability_permeability_high consolidation.prm
  SET Consolidation/dx=0.1 Mixture/hydraulic_conductivity=1e-2
      Consolidation/end_time_factor=4 "Consolidation/compare_at=1" Output/plots=false
  CHECK --expect "steps > 100" LABELS stability)
caisson_scene_test(stability_permeability_low consolidation.prm
  SET Consolidation/dx=0.1 Mixture/hydraulic_conductivity=1e-9
      Consolidation/end_time_factor=2e-6 "Consolidation/compare_at=1e-6" Output/plots=false
  CHECK --expect "steps > 1000" LABELS stability)

# ---- structure contact --------------------------------------------------------------------
# Smooth rigid strip footing into weightless cohesive soil (validation.md section 5), dx = B/20
# (1500 particles): q_u / c against Prandtl's N_c = 5.142, bound 10% (measured 5.44, 5.7%).
caisson_scene_test(footing footing.prm
  SET Output/particle_interval=2
  CHECK --expect "errors.bearing_capacity_rel < 0.10" --columns settlement,q_over_c
        --png footing_load_settlement.png)

# ---- the caisson (reduced size: 72 m x 48 m soil, outer face at 21.6 m, dx = 2.4 m) ------------
set(CAISSON_SMALL Caisson/soil_width=72 Caisson/soil_depth=48 Structure/Geometry/x_outer=21.6
    Structure/Geometry/height=24 "Structure/Motion/tip_position=21.6,48"
    Caisson/excavation_start=4.8 Output/particle_interval=0 Output/timeseries_interval=0.2)
# At rest (issue 13, item 1): the caisson held 12 m above the soil for 8 s in a 72 m x 108 m
# domain (full depth: the background pressure of 1 MPa drives the lattice mode), every water
# particle's |EPWP| below 2 kPa at every time-series row (measured 1.55 kPa, at the far wall's
# top; with Kernel/smoothing_ratio = 1.3 and no hydrostatic split it grew to 178 kPa by 8 s,
# 202 kPa by 9.4 s at the foot of the far wall).
caisson_scene_test(caisson_at_rest caisson.prm
  SET Caisson/soil_width=72 Structure/Geometry/x_outer=21.6 Structure/Geometry/height=24
      "Structure/Motion/tip_position=21.6,120" "Structure/Motion/velocity_schedule=0:0,8:-100"
      Caisson/final_depth=0.1 "Caisson/report_depths=0.1" Output/checkpoint_interval=0
      Output/plots=false Output/particle_interval=0 Output/timeseries_interval=0.2
  CHECK --columns epwp_abs_max,water_level TIMEOUT 600)
add_test(NAME caisson_at_rest:epwp
         COMMAND ${CAISSON_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_at_rest.py
                 ${CAISSON_TEST_OUT}/caisson_at_rest 8 2000)
set_tests_properties(caisson_at_rest:epwp PROPERTIES FIXTURES_REQUIRED caisson_at_rest
                     LABELS validation)
# Stiff pore water (issue 13, item 4): caisson_water.prm (c_f = 1480 m/s) on the reduced domain
# to 2 m, past the first blade contacts (0.7 s) and the blade tip's passing of the first particle
# row (1.3 s).  Bounds: the largest |EPWP| of any water particle at any row below 2 MPa (measured
# 0.70 MPa, a water particle against the bevel at 2 m) and the 99th percentile of |EPWP| beyond
# x = 48 m (26 m from the outer face) below 100 kPa (measured 41 kPa; with the default Shepard
# porosity instead of the scene's kernel_ratio: 0.84 MPa and 58 kPa).  With the porosity sums
# truncated by the structure and no pore-water diffusion (Mixture/porosity_truncation = true,
# Mixture/pore_water_diffusion = 0, the numerics before the fix) the same run reads 272 MPa at
# 1.4 s (the porosity jump where the tip passes between a soil particle and its water partner)
# and a far-field p99 of 9.1 MPa.
set(CAISSON_WATER_SMALL ${CAISSON_SMALL})
list(REMOVE_ITEM CAISSON_WATER_SMALL Output/timeseries_interval=0.2)
caisson_scene_test(caisson_water_small caisson_water.prm
  SET ${CAISSON_WATER_SMALL} Output/timeseries_interval=0.05 Caisson/final_depth=2
      "Caisson/report_depths=2" Output/checkpoint_interval=0 Output/plots=false
  CHECK --columns epwp_abs_max,epwp_blade TIMEOUT 600)
add_test(NAME caisson_water_small:epwp
         COMMAND ${CAISSON_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_stiff_water.py
                 ${CAISSON_TEST_OUT}/caisson_water_small d2m 2e6 48 1e5)
set_tests_properties(caisson_water_small:epwp PROPERTIES FIXTURES_REQUIRED caisson_water_small
                     LABELS validation)
# Sinking with excavation to 6.5 m (excavation from 4.8 m): the run completes, soil is removed, the water replenishment
# conserves momentum (eq 27) to round-off, the blade resistance is positive, EPWP under the
# blade is positive (compression under the advancing blade).
set(CAISSON_SMALL_RUN ${CAISSON_SMALL} Caisson/final_depth=6.5 "Caisson/report_depths=4,6.5"
    Output/checkpoint_interval=3)
caisson_scene_test(caisson_small caisson.prm
  SET ${CAISSON_SMALL_RUN}
  CHECK --expect "removed_soil_particles > 10" --expect "excavation_momentum_error < 1e-6"
        --expect "reports.d6.5m.blade_resistance > 0" --expect "reports.d4m.epwp_blade > 0"
        # the sidewall stress measure and the bevel-normal profile are sampled (not NaN); the
        # water level stays within 0.5 m of the soil surface (48 m): the wall's 23 m^2 spread
        # over the 47 m outside it would raise it by 0.5 m at most (measured 48.013 m)
        --expect "reports.d6.5m.peak_sidewall_stress > 0" --expect "reports.d6.5m.epwp_normal_peak > 0"
        --expect "reports.d6.5m.water_level > 47.5" --expect "reports.d6.5m.water_level < 48.5"
        --columns depth,total_resistance,epwp_blade,soil_particles
        --png caisson_sidewall_pressure.png --png caisson_resistance.png
        --png caisson_epwp_depth.png
  TIMEOUT 900)
# The band statistics of summary.json (mean and spread over Caisson/report_band before each
# report depth) recomputed from resistance.csv.
add_test(NAME caisson_small:band
         COMMAND ${CAISSON_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_band.py
                 ${CAISSON_TEST_OUT}/caisson_small)
set_tests_properties(caisson_small:band PROPERTIES FIXTURES_REQUIRED caisson_small
                     LABELS validation)
# The sidewall earth pressure's cause (issue 14, item 3; docs/caisson.md, "Sidewall earth
# pressure: the installation"), on the reduced domain without excavation, the stress measure's
# thrust over the K0 thrust on its bins (reports.dXm.sidewall_stress_k0_ratio).  A wished-in-place
# caisson (Caisson/initial_depth = 7 m, held 6 s) reads the at-rest state: measured 1.25 (bins
# 1.08 / 1.18 / 1.32 of K0 sigma'_v from the surface to the tip; the deepest bin next to the
# blade).  The same wall pushed in from the surface to 7 m reads 4.24: the displaced wall volume
# pushes the soil sideways (docs/caisson.md).  Bounds: 0.8-1.6 at rest (the measure is within 5%
# of K0 on the earth-pressure scene's wall; the blade's bin is 30% above it), above 2.5 pushed in
# (the full-size run reads 4.5).  6 s CPU each on 1 thread.
set(CAISSON_SIDEWALL_SMALL ${CAISSON_SMALL} Caisson/excavation=false Output/checkpoint_interval=0
    Output/plots=false)
caisson_scene_test(caisson_sidewall_in_place caisson.prm
  SET ${CAISSON_SIDEWALL_SMALL} Caisson/initial_depth=7 "Structure/Motion/velocity_schedule=0:0,6:-1"
      Caisson/final_depth=7.5 "Caisson/report_depths=7"
  CHECK --expect "reports.d7m.sidewall_stress_k0_ratio > 0.8"
        --expect "reports.d7m.sidewall_stress_k0_ratio < 1.6"
  TIMEOUT 300)
caisson_scene_test(caisson_sidewall_pushed caisson.prm
  SET ${CAISSON_SIDEWALL_SMALL} Caisson/final_depth=7 "Caisson/report_depths=7"
  CHECK --expect "reports.d7m.sidewall_stress_k0_ratio > 2.5"
  TIMEOUT 300)
# Self-weight sinking (issue 18), caisson_self_weight.prm on the reduced domain (72 m x 48 m,
# dx = 2.4 m, 24 m wall: 79.92 m^2 of section), no ballast.
set(CAISSON_SELF_WEIGHT_SMALL ${CAISSON_SMALL} Caisson/ballast=0 Caisson/report_depths=1
    Output/plots=false)
# A light free block (Structure/density = 500: G = 0.39 MN/m) on the soil without excavation
# settles (at 1.27 m within 1 s) and comes to rest: over every 2 s event window at rest (mean
# speed below Caisson/rest_velocity = 0.01 m/s, the speed below rest_peak_velocity = 0.05 m/s at
# every step) the weight is balanced by the buoyancy and the contact forces within 1% (the
# issue's bound; the window's imbalance is M dv / (G T) <= 2 v_max / (g T) = 0.5% at most).
# The scene's Soil/damping = 0.01 damps the soil column's vertical ringing that the block's fall
# excites (T = 4 H / c_p = 1.1 s in the 48 m deposit; docs/caisson.md).  Measured 2026-12-18: 3
# windows at rest (of 4 still ones), 0.16%, the largest speed in them 0.033 m/s; 11 s CPU.
caisson_scene_test(caisson_free_at_rest caisson_self_weight.prm
  SET ${CAISSON_SELF_WEIGHT_SMALL} Structure/density=500 Caisson/excavation=false
      Caisson/final_depth=8 Time/end_time=12 Caisson/event_window=2 Output/checkpoint_interval=0
  CHECK --expect "errors.force_balance_at_rest < 0.01" --expect "self_weight.rest_windows >= 2"
        --columns depth,sinking_velocity,weight,buoyancy,resistance,sinking_coefficient
  TIMEOUT 300)
# The same without the damping: the block rides the ringing soil column (|v| up to 0.099 m/s,
# period 1.11 s, not decaying over 10 s) and is never at rest, although its window mean speed is
# below 1 cm/s (the still windows, whose imbalance is the chatter's inertia).  Measured
# 2026-12-18: 0 windows at rest, 4 still ones, 0.38% over them, the largest speed 0.099 m/s.
caisson_scene_test(caisson_free_chatter caisson_self_weight.prm
  SET ${CAISSON_SELF_WEIGHT_SMALL} Structure/density=500 Caisson/excavation=false
      Caisson/final_depth=8 Time/end_time=12 Caisson/event_window=2 Output/checkpoint_interval=0
      Soil/damping=0
  CHECK --expect "self_weight.rest_windows <= 0" --expect "self_weight.still_windows >= 3"
        --expect "self_weight.still_largest_speed > 0.05"
  TIMEOUT 300)
# The concrete wall (G = 1.96 MN/m) with the inner soil dug at 2 m/s to 1.2 m below the blade
# tip (Caisson/excavation_level = -1.2), the digging paused from 4 to 10 s: the caisson is at
# rest at the end of the pause (a stagnation: event windows of 1 s with a mean speed below
# Caisson/rest_velocity = 5 cm/s for 2 s) and advances by more than 1 m after it.  Measured
# 2026-12-18 (the scene's Soil/damping = 0.01): it outran the digging in its first fall (8.09 m
# at 3.0 s, the inner soil level at 6.0 m) and stood from 5.0 s through the pause (8.23 m at
# 10 s); after the digging resumed it reached 12 m at 12.5 s (3.8 m); 10.4 s CPU on 1 thread.
# Digging only to the tip (excavation_level = 0) does not free the damped caisson: 0.19 m in
# the 6 s after the pause (a stagnation while the digging goes on; without the damping the
# soil's ringing shook it free: 3.3 m).
set(CAISSON_SELF_WEIGHT_STAGNATION ${CAISSON_SELF_WEIGHT_SMALL} Caisson/final_depth=12
    Time/end_time=16 "Caisson/excavation_pause=4,10" Caisson/excavation_rate=2
    Caisson/excavation_level=-1.2 Caisson/rest_velocity=0.05 Output/checkpoint_interval=5)
caisson_scene_test(caisson_self_weight_stagnation caisson_self_weight.prm
  SET ${CAISSON_SELF_WEIGHT_STAGNATION}
  CHECK --columns depth,sinking_velocity,sinking_coefficient,inner_soil_depth
  TIMEOUT 300)
add_test(NAME caisson_self_weight_stagnation:events
         COMMAND ${CAISSON_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_stagnation.py
                 ${CAISSON_TEST_OUT}/caisson_self_weight_stagnation 4 10 1.0)
set_tests_properties(caisson_self_weight_stagnation:events PROPERTIES
                     FIXTURES_REQUIRED caisson_self_weight_stagnation LABELS validation)
# Its restart from the checkpoint at 10 s (in the stagnation, the digging about to resume) is a
# bit-for-bit continuation (check_restart.py: the schedule, the event windows and events, the
# given buoyancy in the checkpoint; measured 2026-12-18: identical, 5.8 s CPU).
set(CAISSON_SELF_WEIGHT_STAGNATION_ARGS)
foreach(s ${CAISSON_SELF_WEIGHT_STAGNATION})
  list(APPEND CAISSON_SELF_WEIGHT_STAGNATION_ARGS --set ${s})
endforeach()
add_test(NAME restart:caisson_self_weight
         COMMAND ${CAISSON_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_restart.py
                 ${CAISSON_TEST_OUT}/caisson_self_weight_stagnation
                 ${CAISSON_TEST_OUT}/restart_caisson_self_weight -- $<TARGET_FILE:caisson-sim>
                 ${CAISSON_SCENES}/caisson_self_weight.prm ${CAISSON_SELF_WEIGHT_STAGNATION_ARGS})
set_tests_properties(restart:caisson_self_weight PROPERTIES
                     FIXTURES_REQUIRED caisson_self_weight_stagnation LABELS validation
                     TIMEOUT 600 ENVIRONMENT "${CAISSON_TEST_ENVIRONMENT}")
# Stability (issue 6): sinking at 10 m/s, k = 1e-9 m/s, a 100 times stiffer soil.
caisson_scene_test(stability_caisson_fast caisson.prm
  SET ${CAISSON_SMALL} Caisson/final_depth=8 "Caisson/report_depths=8"
      "Structure/Motion/velocity_schedule=0:-10" Output/plots=false
  CHECK --expect "final_blade_depth > 7.99" LABELS stability TIMEOUT 900)
# k = 1e-9 m/s through the first excavation (4.8 m), with the overlapping-block preconditioner
# the full-size run uses (measured 2026-12-15: 11 s, 31-41 CG iterations per step before the
# excavation and 86 after; the disjoint blocks 24 s, 100-240 and ~800).
caisson_scene_test(stability_caisson_low_permeability caisson.prm
  SET ${CAISSON_SMALL} Caisson/final_depth=6 "Caisson/report_depths=6"
      Mixture/hydraulic_conductivity=1e-9 Mixture/drag_block_size=3 Mixture/drag_block_overlap=1
      Output/plots=false
  CHECK --expect "final_blade_depth > 5.99" --expect "removed_soil_particles > 0"
  LABELS stability TIMEOUT 900)
caisson_scene_test(stability_caisson_stiff_soil caisson.prm
  SET ${CAISSON_SMALL} Caisson/final_depth=0.5 "Caisson/report_depths=0.5"
      Soil/youngs_modulus=4.5e9 Output/plots=false
  CHECK --expect "final_blade_depth > 0.49" LABELS stability TIMEOUT 900)
# Rigid against deformable (issue 5): the same reduced scene to 2 m with the rigid caisson and
# with a very stiff FE caisson (E = 3e13 Pa, Newmark dynamics, gamma = 0.9), resistances
# averaged over the whole 2 m.  Measured 2026-12-15: EPWP under the blade 0.003% apart, total
# resistance 0.036% (with the hydrostatic-referenced eq 23: 0.002% and 0.004%, EPWP 1.3 kPa;
# and with Structure/FE/contact_velocity = frame: 0.0018% and 0.0026%;
# with the apparent-density eq 23 of the first version: 0.06% and 0.21%;
# with gamma = 0.6: 0.73% and 1.0%; quasi-static FE: 0.72% and 1.25%: the wall's unresolved
# high modes, excited by the impulsive contact forces, feed their velocity into the contact).
# Bound: 1% on both (the issue's).
set(CAISSON_MODE_CASE ${CAISSON_SMALL} Caisson/final_depth=2 "Caisson/report_depths=2"
    Caisson/averaging_window=2 Output/plots=false)
caisson_scene_test(caisson_mode_rigid caisson.prm SET ${CAISSON_MODE_CASE} Structure/kind=rigid
  CHECK --expect "final_blade_depth > 1.99" TIMEOUT 900)
set(CAISSON_FEM_STIFF ${CAISSON_MODE_CASE} Structure/kind=fem Structure/youngs_modulus=3e13
    Output/checkpoint_interval=1.2)
caisson_scene_test(caisson_mode_fem_stiff caisson.prm SET ${CAISSON_FEM_STIFF}
  CHECK --expect "final_blade_depth > 1.99" TIMEOUT 900)
add_test(NAME caisson_rigid_vs_fem:compare
         COMMAND ${CAISSON_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/compare_runs.py
                 ${CAISSON_TEST_OUT}/caisson_mode_rigid ${CAISSON_TEST_OUT}/caisson_mode_fem_stiff
                 reports.d2m.epwp_blade:0.01 reports.d2m.total_resistance:0.01)
set_tests_properties(caisson_rigid_vs_fem:compare PROPERTIES
                     FIXTURES_REQUIRED "caisson_mode_rigid;caisson_mode_fem_stiff"
                     LABELS validation)
set(CAISSON_SMALL_ARGS)
foreach(s ${CAISSON_MODE_CASE})
  list(APPEND CAISSON_SMALL_ARGS --set ${s})
endforeach()
# A soft FE caisson (E = 3e7 Pa, 24 m wall) stops with a message naming the cause (issue 5:
# bounded or a clear stop): its largest FE displacement passes Structure/FE/max_displacement_ratio
# = 0.05 of the wall's height (1.2 m) at 0.60 s (measured 2026-12-18, 1.28 m).  Before that stop
# existed the run ended in other stops whose time depended on round-off (2026-12-15: 1.65 s, the
# soft wall flapping with its tip 7 m off, 1% of the soil thrown out; with contact_velocity =
# full 0.97 s, a crushed water particle) and, with the drag tolerance 1e-4, ran to its end with
# the wall 2.3 m off its frame.  The quasi-static soft wall stops as well (below).  Concrete (E = 3e10 Pa) with the dynamic wall
# runs to the end: 0.87% from the rigid total resistance (tip 24 mm; no reference says how much
# that deflection should change the resistance: a regression bound, 3%; with contact_velocity
# = full it was 7%, bound 10%); EPWP under the blade: with the caisson's numerics of issue 13
# (h = 1.41 dx, split, corrected continuity) it is about -1 kPa at 2 m (-1.16 rigid, -0.97 kPa
# FE, measured 2026-12-18), a few particles in the box, so the bound is absolute: 0.5 kPa, 2%
# of the 26 kPa the box reads at 7 m.
caisson_input_test(stability:caisson_soft_fem 3 "Structure/FE/max_displacement_ratio"
  ${CAISSON_SCENES}/caisson.prm ${CAISSON_SMALL_ARGS} --set Structure/kind=fem
  --set Structure/youngs_modulus=3e7 --output ${CAISSON_TEST_OUT}/soft_fem_dynamic)
set_tests_properties(stability:caisson_soft_fem PROPERTIES LABELS stability TIMEOUT 600)
caisson_scene_test(caisson_mode_fem_concrete caisson.prm
  SET ${CAISSON_MODE_CASE} Structure/kind=fem Structure/youngs_modulus=3e10
  CHECK --expect "final_blade_depth > 1.99" TIMEOUT 900)
add_test(NAME caisson_rigid_vs_fem_concrete:compare
         COMMAND ${CAISSON_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/compare_runs.py
                 ${CAISSON_TEST_OUT}/caisson_mode_rigid ${CAISSON_TEST_OUT}/caisson_mode_fem_concrete
                 reports.d2m.epwp_blade:0.05:500 reports.d2m.total_resistance:0.03)
set_tests_properties(caisson_rigid_vs_fem_concrete:compare PROPERTIES
                     FIXTURES_REQUIRED "caisson_mode_rigid;caisson_mode_fem_concrete"
                     LABELS validation)
# The quasi-static FE wall (Structure/FE/dynamics = quasi_static) with a soft wall still stops with
# a message naming the cause (its displacement passes the small-displacement bound at 0.20 s;
# before that bound existed, the time step collapsed under the 'contact' criterion).
caisson_input_test(stability:caisson_soft_fem_quasi_static 3 "Structure/FE/max_displacement_ratio"
  ${CAISSON_SCENES}/caisson.prm ${CAISSON_SMALL_ARGS} --set Structure/kind=fem
  --set Structure/youngs_modulus=3e7 --set Structure/FE/dynamics=quasi_static
  --output ${CAISSON_TEST_OUT}/soft_fem)
set_tests_properties(stability:caisson_soft_fem_quasi_static PROPERTIES LABELS stability
                     TIMEOUT 600)

# ---- outputs (issue 16): every kind of output opened with VTK's own readers -----------------
# particles.xdmf with the three XDMF readers ParaView offers, the FE wall's structure.pvd and its
# VTUs; the blocks, their cells, every field docs/output.md lists, one value of each against the
# HDF5 (tests/scenes/check_outputs.py; ParaView's VTK from Debian's python3-paraview).
set(CAISSON_CHECK_OUTPUTS ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.py)
add_test(NAME outputs:caisson_rigid
         COMMAND ${CAISSON_PYTHON} ${CAISSON_CHECK_OUTPUTS} ${CAISSON_TEST_OUT}/caisson_small
                 ${PROJECT_SOURCE_DIR}/docs/output.md)
set_tests_properties(outputs:caisson_rigid PROPERTIES FIXTURES_REQUIRED caisson_small
                     LABELS output TIMEOUT 300)
add_test(NAME outputs:caisson_fem
         COMMAND ${CAISSON_PYTHON} ${CAISSON_CHECK_OUTPUTS} ${CAISSON_TEST_OUT}/caisson_mode_fem_stiff
                 ${PROJECT_SOURCE_DIR}/docs/output.md --fe)
set_tests_properties(outputs:caisson_fem PROPERTIES FIXTURES_REQUIRED caisson_mode_fem_stiff
                     LABELS output TIMEOUT 300)

# ---- restart (issue 6): a run continued from a checkpoint is bit-for-bit the uninterrupted one -
# caisson_restart_test(NAME BASE_TEST SETS...): continues BASE_TEST's run from its checkpoint
# before the end and compares everything with check_restart.py (exact equality: checkpoint
# datasets, time series, CSV results, summary).
set(CAISSON_CHECK_RESTART ${CMAKE_CURRENT_SOURCE_DIR}/check_restart.py)
function(caisson_restart_test name base)
  set(sets)
  foreach(s ${ARGN})
    list(APPEND sets --set ${s})
  endforeach()
  add_test(NAME ${name}
           COMMAND ${CAISSON_PYTHON} ${CAISSON_CHECK_RESTART} ${CAISSON_TEST_OUT}/${base}
                   ${CAISSON_TEST_OUT}/${name} -- $<TARGET_FILE:caisson-sim>
                   ${CAISSON_SCENES}/caisson.prm ${sets})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED ${base} LABELS validation
                                          TIMEOUT 600
                                          ENVIRONMENT "${CAISSON_TEST_ENVIRONMENT}")
endfunction()
# Rigid caisson, from the checkpoint at 6 m: soil has been removed at 4.8 and 5.4 m and is
# removed again in the first step after the restart.
caisson_restart_test(restart:caisson_rigid caisson_small ${CAISSON_SMALL_RUN})
# FE caisson (displacements, load sums and the FE solution in the checkpoint), from 1.2 m.
caisson_restart_test(restart:caisson_fem caisson_mode_fem_stiff ${CAISSON_FEM_STIFF})
