#!/bin/sh
# Quick start on a fresh Debian machine: install what is missing, build swimcont (Release, in
# build/), simulate the paper's case 1 (examples/case1_simulate.yaml) and print its summary.
# Works from any current directory. SWIMCONT_BUILD_DIR overrides the build folder.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${SWIMCONT_BUILD_DIR:-$root/build}
jobs=$(nproc 2>/dev/null || echo 2)

"$root/scripts/install_dependencies.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
# swimcont_installable: the program and every installed plugin, no test or benchmark (those are
# what scripts/test.sh adds), so `cmake --install build --prefix P` works on this tree too.
cmake --build "$build" -j "$jobs" --target swimcont_installable

cd "$root"
"$build/apps/swimcont" simulate examples/case1_simulate.yaml --force
echo
echo "== out/case1/summary.json (paper case 1: the last simulated period)"
cat out/case1/summary.json
echo
echo "The trajectory and the per-period table are in $root/out/case1 (trajectory.csv, periods.csv)."
# The Python module (docs/python.md), built by swimcont_installable when pybind11 was found.
if [ -d "$build/python/swimcont" ]; then
  echo "Python: PYTHONPATH=$build/python /usr/bin/python3 -c 'import swimcont' (README.md, From Python)."
fi
echo "To install: cmake --install $build --prefix \$HOME/swimcont (README.md, Building and installing)."
