#!/usr/bin/env bash
# Installs safedock's build and test dependencies from Debian 12's packages.
# Idempotent: only packages that are missing are installed; nothing is downloaded
# outside apt. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config ccache git
  libeigen3-dev
  libsundials-dev
  coinor-libipopt-dev
  libompl-dev libboost-filesystem-dev libboost-system-dev libboost-serialization-dev
  libboost-graph-dev
  catch2
  libcli11-dev
  nlohmann-json3-dev
  libyaml-cpp-dev
  libbenchmark-dev
  libfcl-dev
  gnuplot-nox
  # scripts/fuzz.sh (run by CI): clang, libFuzzer's runtime (a recommends of
  # clang-14, which we do not install by default) and llvm-symbolizer for its reports
  clang libclang-rt-14-dev llvm-14
  # the Python module (python/, docs/python.md): Debian's python3, pybind11 and NumPy;
  # PyYAML for DockingScenario.to_dict/from_dict (python3-torch, optional, runs
  # examples/python/reinforce_torch.py)
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-yaml
  # MPI for `mpirun -np N safedock verify|experiment` (docs/cluster.md) and its tests
  libopenmpi-dev openmpi-bin
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
