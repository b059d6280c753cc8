# FE-only scenes (no particles), included from tests/scenes/CMakeLists.txt.

# ---- structure ----------------------------------------------------------------------------
# Timoshenko-Goodier cantilever (validation.md section 6), Q2, two meshes 8x2 and 16x4:
# relative tip deflection error on the finer mesh against the reference, bound 0.5% (the brief's
# bound; measured ~1e-5 with the exact support).
caisson_scene_test(cantilever cantilever.prm
  SET Study/meshes=8x2,16x4
  CHECK --expect "errors.tip_deflection_rel < 0.005" --no-particles
        --png cantilever_convergence.png
  TIMEOUT 300)

# ---- bad input ----------------------------------------------------------------------------
caisson_input_test(input:cantilever_youngs_modulus 2
  "Parameter 'Cantilever/youngs_modulus' = -3e+07 is out of the allowed range (0, inf) [Pa]."
  ${CAISSON_SCENES}/cantilever.prm --set Cantilever/youngs_modulus=-3e7
  --output ${CAISSON_TEST_OUT}/bad)
caisson_input_test(input:cantilever_meshes 2
  "Parameter 'Study/meshes' = '8x3': entry '8x3' has an odd NY; NY must be even"
  ${CAISSON_SCENES}/cantilever.prm --set Study/meshes=8x3 --output ${CAISSON_TEST_OUT}/bad)
