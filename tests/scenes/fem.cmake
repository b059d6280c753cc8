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

# (bad input: tests/input/cases.txt)

# ---- FE-SPH coupling ----------------------------------------------------------------------
# Water column on a clamped elastic plate (validation.md, "Water column on a clamped elastic
# plate"), at dx = 0.04 (25 x 25 particles, ~5 s on one thread): mid-span deflection against
# Timoshenko's clamped strip under q = W/L, bound 5% (measured 1.0%), and the mean contact force
# on the plate against the water weight, bound 2%: measured 1.17% with the hydrostatic-referenced
# eq 23 (the side walls pull the water down by 1.0% of W at the corners); the plain eq 23 gave
# 0.59% because its one-sided average made the water at the plate lighter and so cancelled part
# of that corner share; without eq 23 2.1%.
caisson_scene_test(elastic_plate elastic_plate.prm
  SET ElasticPlate/dx=0.04 Output/particle_interval=1.0
  CHECK --expect "errors.deflection_rel < 0.05" --expect "errors.contact_force_rel < 0.02"
        --columns mid_deflection,contact_force,water_weight --png elastic_plate.png
  TIMEOUT 300)
