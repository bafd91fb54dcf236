#!/bin/sh
# Builds everything (Release, in build/) and runs the whole test suite: unit tests, end-to-end
# tests, the examples against their expected results and the SDK install test. Exits non-zero
# when anything fails. Works from any current directory; SWIMCONT_BUILD_DIR overrides the
# build folder. .ci/run calls this script.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${SWIMCONT_BUILD_DIR:-$root/build}
jobs=$(nproc 2>/dev/null || echo 2)

"$root/scripts/install_dependencies.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$jobs"
cd "$build"
ctest --output-on-failure -j "$jobs"
