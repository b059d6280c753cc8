#!/usr/bin/env bash
# Installs the Debian packages the project needs, if any is missing (idempotent).
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libdeal.ii-dev          # deal.II 9.4 with MPI, Trilinos, p4est, HDF5 (OpenMPI build)
  libeigen3-dev
  libhdf5-openmpi-dev     # the HDF5 build that deal.II links; used for particle output
  openmpi-bin
  catch2                  # Catch2 2.13 for the tests
  libbenchmark-dev        # Google Benchmark for the speed benchmarks
  python3 python3-matplotlib python3-h5py   # plots (PNG) and the output checks
  # ParaView's VTK for the output checks (tests/scenes/check_outputs.py): vtkXdmf3Reader,
  # vtkXdmfReader and vtkPVDReader, which Debian's python3-vtk9 lacks (and conflicts with)
  python3-paraview
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "Installing: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y "${missing[@]}"
fi
