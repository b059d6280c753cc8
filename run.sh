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
name="$(basename "${scene%.*}")"
echo "Running $scene into out/$name"
./build/caisson-sim "$scene" --output "out/$name" "$@"
echo "Results: out/$name (summary.json, timeseries.csv, particles.xdmf, PNG plots)"
