# Validation scenes (label "validation"), bad-input messages (label "input") and stability
# cases (label "stability"), all through the caisson-sim executable.  Scenes run at a coarse
# resolution so that the whole suite stays well inside its time budget.
set(CAISSON_PYTHON /usr/bin/python3)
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
# TEXT (the exact message a user sees).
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

# Dam break at a/20 (800 particles): surge front against Martin & Moyce (1952), bound 5%.
caisson_scene_test(dam_break dam_break.prm
  SET DamBreak/dx=0.0028575
  CHECK --expect "errors.front_rel_l2 < 0.05" --columns front_x,column_height
        --png dam_break_front.png)

# ---- bad input ----------------------------------------------------------------------------
set(HS ${CAISSON_SCENES}/hydrostatic.prm)
caisson_input_test(input:negative_density 2
  "Parameter 'Water/reference_density' = -1000 is out of the allowed range (0, inf) [kg/m^3]."
  ${HS} --set Water/reference_density=-1000 --output ${CAISSON_TEST_OUT}/bad)
caisson_input_test(input:smoothing_ratio 2
  "Parameter 'Kernel/smoothing_ratio' = 5 is out of the allowed range [1, 3]."
  ${HS} --set Kernel/smoothing_ratio=5 --output ${CAISSON_TEST_OUT}/bad)
caisson_input_test(input:unknown_key 2
  "Unknown parameter 'Water/densty' (line 6 of unknown_key.prm) for scene type 'hydrostatic'"
  ${CMAKE_CURRENT_SOURCE_DIR}/data/unknown_key.prm --output ${CAISSON_TEST_OUT}/bad)
caisson_input_test(input:unknown_set 2
  "Unknown parameter 'Water/densty' given with --set"
  ${HS} --set Water/densty=1 --output ${CAISSON_TEST_OUT}/bad)
caisson_input_test(input:missing_file 2 "Scene file 'no_such_scene.prm' not found."
  no_such_scene.prm)
caisson_input_test(input:not_a_number 2
  "Parameter 'Hydrostatic/dx' = 'abc' is not a real number; allowed range (0, inf) [m]."
  ${HS} --set Hydrostatic/dx=abc --output ${CAISSON_TEST_OUT}/bad)
caisson_input_test(input:fixed_dt 2
  "The fixed time step Time/fixed_dt = 0.01 s exceeds the stable limit"
  ${HS} --set Time/fixed_dt=0.01 --output ${CAISSON_TEST_OUT}/bad)
caisson_input_test(input:scene_type 2 "Parameter 'Scene/type' = 'nope' is not one of:"
  ${HS} --set Scene/type=nope --output ${CAISSON_TEST_OUT}/bad)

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
# Bui et al. (2008) column collapse at dx = 5 mm (800 particles): the first sliding wedge's slip
# surface within 15% of the Rankine plane 45 + phi/2 = 54.9 deg (measured 47.8), and a run-out
# of more than the column width.
caisson_scene_test(column_collapse column_collapse.prm
  SET ColumnCollapse/dx=0.005 Output/particle_interval=0.25
  CHECK --expect "failure_angle_initial_deg > 46.7" --expect "failure_angle_initial_deg < 63.1"
        --expect "runout_normalised > 0.5" --columns runout,height
        --png column_collapse_profile.png)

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
# Terzaghi consolidation, 20 rows, to T_v = 0.2: u(z)/u0 against the series, L2 in units of
# u0, bound 0.1 (measured 0.035, 0.047, 0.079 at T_v = 0.05, 0.1, 0.2).
caisson_scene_test(consolidation consolidation.prm
  SET Consolidation/end_time_factor=0.2 "Consolidation/compare_at=0.05,0.1,0.2"
      Output/particle_interval=1
  CHECK --expect "errors.u_l2_Tv_0.05 < 0.1" --expect "errors.u_l2_Tv_0.1 < 0.1"
        --expect "errors.u_l2_Tv_0.2 < 0.1" --expect "errors.U_l2 < 0.1"
        --columns T_v,U,U_reference --png consolidation.png)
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
