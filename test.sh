#!/usr/bin/env bash
# Sets up (Debian packages), builds into build/ and runs every test (unit, validation, input,
# stability) through ctest.
set -euo pipefail
cd "$(dirname "$0")"
./scripts/install-dependencies.sh
./scripts/build.sh
cd build
ctest --output-on-failure -j"$(nproc)" "$@"
