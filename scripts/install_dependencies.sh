#!/bin/sh
# Installs the Debian packages swimcont needs, skipping the ones already installed
# (dpkg-query), so that it costs nothing on a machine that has them. Needs root or sudo only
# when something is missing. Used by scripts/quickstart.sh and scripts/test.sh.
#   build-essential cmake pkg-config   compiler and build
#   libeigen3-dev                      dense linear algebra, automatic differentiation
#   libsuitesparse-dev                 UMFPACK and KLU sparse LU (collocation Newton)
#   coinor-libipopt-dev                Ipopt (gait optimisation)
#   libyaml-cpp-dev                    configuration files
#   libspdlog-dev                      logging
#   libgtest-dev libbenchmark-dev      tests and benchmarks
#   libcli11-dev                       command line
#   nlohmann-json3-dev                 JSON output
#   libboost-dev                       Boost.Odeint time integration
#   python3 python3-matplotlib         example checks and figures
#   python3-dev pybind11-dev python3-pybind11 python3-numpy
#                                      the Python module (python/, docs/python.md)
#   python3-pytest python3-nbclient python3-nbformat python3-ipykernel
#                                      its tests and the notebook run headless
#   python3-pandas python3-tqdm        to_dataframe() and progress bars (optional for the module)
#   libopenmpi-dev openmpi-bin         MPI: swimcont_mpi, `swimcont sweep` across ranks (optional for the build)
#   clang libclang-rt-dev              libFuzzer and its sanitizer runtimes (scripts/test.sh, stage fuzz)
set -eu
packages="build-essential cmake pkg-config libeigen3-dev libsuitesparse-dev coinor-libipopt-dev libyaml-cpp-dev
libspdlog-dev libgtest-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev libboost-dev python3 python3-matplotlib
python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-nbclient python3-nbformat
python3-ipykernel python3-pandas python3-tqdm
libopenmpi-dev openmpi-bin clang libclang-rt-dev"

missing=""
for package in $packages; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $package"
  fi
done
if [ -z "$missing" ]; then
  echo "swimcont: all required Debian packages are installed"
  exit 0
fi

echo "swimcont: installing the missing Debian packages:$missing"
if [ "$(id -u)" -eq 0 ]; then
  sudo=""
elif command -v sudo >/dev/null 2>&1; then
  sudo="sudo"
else
  echo "swimcont: these packages are missing and installing them needs root (or sudo):$missing" >&2
  exit 1
fi
$sudo apt-get update
# shellcheck disable=SC2086  # the package list is meant to split into words
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y $missing
