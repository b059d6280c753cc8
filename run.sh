#!/usr/bin/env bash
# Sets up (Debian packages), builds into build/ and runs a scene into out/<scene>/.
#   ./run.sh                      the default scene
#   ./run.sh SCENE.prm [options]  any scene, options as for caisson-sim
set -euo pipefail
cd "$(dirname "$0")"
./scripts/install-dependencies.sh
./scripts/build.sh
scene="apps/scenes/caisson.prm"
if [ $# -gt 0 ] && [[ "$1" != -* ]]; then
  scene="$1"
  shift
fi
# OpenMP threads wait passively (sleep, not spin) unless the caller says otherwise: on a shared
# machine spinning threads made 2-thread runs slower than 1-thread ones; on an idle machine
# passive costs ~3% (docs/performance.md, "Threads and the wait policy").
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
name="$(basename "${scene%.*}")"
echo "Running $scene into out/$name"
./build/caisson-sim "$scene" --output "out/$name" "$@"
echo "Results: out/$name (summary.json, timeseries.csv, particles.xdmf, PNG plots)"
