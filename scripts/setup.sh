#!/usr/bin/env bash
# Installs every Debian package pmfrag needs. Idempotent: re-running only checks.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libboost-dev libhdf5-dev hdf5-tools
  libtomlplusplus-dev libgtest-dev googletest clang-format nlohmann-json3-dev
  # the sanitizer builds (scripts/sanitizers.sh): Clang, LLVM's OpenMP runtime and Archer
  clang libomp-dev libomp-14-dev
  libdeal.ii-dev libgmsh-dev
  python3 python3-numpy python3-h5py python3-matplotlib python3-scipy
  # the report test (tests/report/): reports rendered and screenshotted in headless Chromium
  chromium
  # the ParaView test (tests/paraview/): pvbatch, and an X server for its rendering
  paraview python3-paraview xvfb
  # the Python module (python/)
  python3-dev pybind11-dev python3-pybind11
)
# VTK's Python module for the fem output test (tests/fem/check_fem_output.py): ParaView's
# python3-paraview ships it; otherwise python3-vtk9 (the two conflict).
if ! dpkg-query -W -f='${Status}' python3-paraview 2>/dev/null | grep -q "install ok installed"; then
  PACKAGES+=(python3-vtk9)
fi
# Peer benchmark only (bench/run_bench.sh); not needed by the build or tests.
if [[ "${PMFRAG_WITH_PEERS:-0}" == "1" ]]; then
  PACKAGES+=(lammps time)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi
