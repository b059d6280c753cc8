#!/usr/bin/env bash
# Sets up (Debian packages), builds into build/ and runs every test (unit, validation, input,
# stability) through ctest.
set -euo pipefail
cd "$(dirname "$0")"
./scripts/install-dependencies.sh
./scripts/build.sh
cd build
# One OpenMP thread per test: ctest runs as many tests side by side as there are cores.
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive DEAL_II_NUM_THREADS=1
ctest --output-on-failure -j"$(nproc)" "$@"
