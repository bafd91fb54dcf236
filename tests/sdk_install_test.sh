#!/bin/sh
# The plugin SDK as a user meets it:
#   1. install the built tree into a temporary prefix (cmake --install),
#   2. configure and build tests/external_plugin (a forced Duffing oscillator) against it with
#      find_package(swimcont) + swimcont_add_model, without a build type: the plugin must still
#      be compiled optimised (-O3 -DNDEBUG), while an explicit Debug configuration stays Debug,
#   3. run the INSTALLED swimcont on it, found through SWIMCONT_PLUGIN_PATH, and check
#      summary.json: converged, the symmetric orbit's zero mean, T = 2 pi / omega, and the same
#      numbers as the in-tree duffing plugin (the same equations) to 1e-12,
#   4. install the plugin into the prefix and run again without SWIMCONT_PLUGIN_PATH: the
#      installed swimcont finds <prefix>/lib/swimcont/plugins by itself,
#   5. build tests/external_api (a program on the library API: load_model, solve_orbit,
#      measures_of) against the installed package and check the d of case 1's orbit that it
#      prints against examples/case1_simulate.expected.json (value and tolerance from there);
#      and its read_folder (the installed output module: read_run_folder, read_labelled_orbit)
#      on the installed swimcont's case-4 run: the manifest's branches, the pitchforks, and the
#      first user point's d recomputed from its orbit, equal to the file's to the last digit,
#   6. build a copy of models/magnetic (the second swimmer, written as a user writes one) under
#      the name external_magnetic against the installed SDK with docs/plugin-guide.md's
#      CMakeLists.txt, check it with the installed `swimcont check-plugin`, and check that a short
#      simulation gives the same numbers as the installed in-tree magnetic plugin.
# Usage: sdk_install_test.sh BUILD_DIR SOURCE_DIR WORK_DIR PYTHON
set -eu
build=$1 source=$2 work=$3 python=$4

rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix"
echo "== install $build into $prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
for f in bin/swimcont lib/swimcont/plugins/swimcont_model_nlink.so lib/swimcont/plugins/swimcont_model_duffing.so \
         lib/cmake/swimcont/swimcontConfig.cmake lib/cmake/swimcont/SwimcontPlugin.cmake \
         include/swimcont/model_abi.h include/swimcont/model_sdk.hpp include/swimcont/swimcont.hpp \
         include/swimcont/core/model.hpp include/swimcont/continuation/continuation.hpp \
         lib/libswimcont_api.a lib/libswimcont_continuation.a lib/libswimcont_core.a; do
  if [ ! -e "$prefix/$f" ]; then echo "FAIL: the install lacks $f"; exit 1; fi
done
# Test-only models (swimcont_add_model TEST_ONLY: failing on purpose, broken on purpose) stay out.
for name in failing_oscillator wrong_abi no_table nan_oscillator; do
  if [ -e "$prefix/lib/swimcont/plugins/swimcont_model_$name.so" ]; then
    echo "FAIL: the test-only model $name was installed"; exit 1
  fi
done

# The MPI build: the installed launcher finds the installed module (<prefix>/lib/swimcont) and,
# through it, the installed plugins; one process (no mpirun), a two-cell sweep.
if [ -e "$build/apps/swimcont_mpi" ]; then
  echo "== installed swimcont_mpi"
  for f in bin/swimcont_mpi lib/swimcont/swimcont_mpi_sweep.so; do
    if [ ! -e "$prefix/$f" ]; then echo "FAIL: the install lacks $f"; exit 1; fi
  done
  "$prefix/bin/swimcont_mpi" --version | grep -q '^swimcont ' || { echo "FAIL: swimcont_mpi --version"; exit 1; }
  printf 'model:\n  plugin: duffing\nsweep:\n  job: orbit\n  values: {A: [0.5, 1.0]}\noutput: out\n' > "$work/mpi_sweep.yaml"
  env -u SWIMCONT_PLUGIN_PATH "$prefix/bin/swimcont_mpi" sweep "$work/mpi_sweep.yaml" -q -o "$work/run_mpi"
  if [ "$(wc -l < "$work/run_mpi/cells.csv")" -ne 3 ]; then echo "FAIL: swimcont_mpi sweep: not 2 cells"; exit 1; fi
  grep -q "\"path\": \"$prefix/lib/swimcont/plugins/swimcont_model_duffing.so\"" "$work/run_mpi/manifest.json" ||
    { echo "FAIL: swimcont_mpi did not use the installed duffing plugin"; exit 1; }
  echo "ok   the installed swimcont_mpi runs a sweep"
fi

# ---- begin: the installed CMake package, relocatable and minimal --------------------------
# (a) The exported targets name third-party libraries by imported target (found again by
#     swimcontConfig.cmake), never by a path found at build time: no absolute path at all in
#     swimcont*Targets*.cmake (the install prefix itself is ${_IMPORT_PREFIX} there).
# (b) A plugin-only consumer (COMPONENTS sdk) configures with none of the library API's
#     dependencies findable: spdlog, Threads and pkg-config (Ipopt) disabled; SuiteSparse is not
#     even looked for (no SWIMCONT_*_LIBRARY in its cache). The same switches make COMPONENTS api
#     fail, naming spdlog (so they do disable what they name), and an unknown component fails.
# (c) No component asked means both: swimcont::sdk and swimcont::api are defined.
echo "== the installed CMake package: no absolute path in its targets, components sdk and api"
package="$prefix/lib/cmake/swimcont"
targets=$(ls "$package"/swimcont*Targets*.cmake)
for t in swimcontSdkTargets.cmake swimcontApiTargets.cmake; do
  if [ ! -f "$package/$t" ]; then echo "FAIL: the install lacks lib/cmake/swimcont/$t"; exit 1; fi
done
# An absolute path: a "/" opening a quoted or ;-separated item (the lone "/" of the prefix check aside).
if grep -nE '(["; ])/[^"; ]' $targets; then
  echo "FAIL: absolute paths (above) in the installed targets"; exit 1
fi
echo "ok   no absolute path in $(echo $targets | wc -w) installed target files"
no_api_dependencies="-DCMAKE_DISABLE_FIND_PACKAGE_spdlog=ON -DCMAKE_DISABLE_FIND_PACKAGE_Threads=ON -DCMAKE_DISABLE_FIND_PACKAGE_PkgConfig=ON"
cmake -S "$source/tests/external_plugin" -B "$work/package_sdk_only" -DCMAKE_PREFIX_PATH="$prefix" \
      $no_api_dependencies > "$work/package_sdk_only.log" 2>&1 \
  || { cat "$work/package_sdk_only.log"; echo "FAIL: COMPONENTS sdk needs more than Eigen"; exit 1; }
api_cache_entries='^(SWIMCONT_SUITESPARSE_INCLUDE_DIR|SWIMCONT_[A-Z]+_LIBRARY|spdlog_DIR|PKG_CONFIG_EXECUTABLE)[:=]'
if grep -E "$api_cache_entries" "$work/package_sdk_only/CMakeCache.txt"; then
  echo "FAIL: COMPONENTS sdk looked for the library API's dependencies (above)"; exit 1
fi
echo "ok   COMPONENTS sdk configures with spdlog, Threads and pkg-config disabled, SuiteSparse not looked for"
if cmake -S "$source/tests/external_api" -B "$work/package_api_without" -DCMAKE_PREFIX_PATH="$prefix" \
         $no_api_dependencies > "$work/package_api_without.log" 2>&1; then
  echo "FAIL: COMPONENTS api configured with spdlog disabled"; exit 1
fi
grep -q spdlog "$work/package_api_without.log" || { cat "$work/package_api_without.log"; echo "FAIL: the api failure does not name spdlog"; exit 1; }
echo "ok   COMPONENTS api without spdlog fails, naming it"
mkdir -p "$work/package_default_src" "$work/package_unknown_src"
cat > "$work/package_default_src/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.20)
project(package_default LANGUAGES CXX)
find_package(swimcont REQUIRED)
if(NOT TARGET swimcont::sdk OR NOT TARGET swimcont::api OR NOT COMMAND swimcont_add_model)
  message(FATAL_ERROR "find_package(swimcont) without components lacks swimcont::sdk, swimcont::api or swimcont_add_model")
endif()
CMAKE
cmake -S "$work/package_default_src" -B "$work/package_default" -DCMAKE_PREFIX_PATH="$prefix" \
      > "$work/package_default.log" 2>&1 || { cat "$work/package_default.log"; echo "FAIL: the default components"; exit 1; }
# The cache entries the sdk-only consumer must lack are there when api is asked for.
if [ "$(grep -cE "$api_cache_entries" "$work/package_default/CMakeCache.txt")" -ne 9 ]; then
  grep -E "$api_cache_entries" "$work/package_default/CMakeCache.txt"
  echo "FAIL: the default consumer's cache lacks some of the 9 entries of the api dependencies (above)"; exit 1
fi
echo "ok   no component asked: swimcont::sdk, swimcont::api, swimcont_add_model, the api dependencies looked for"
printf 'cmake_minimum_required(VERSION 3.20)\nproject(package_unknown LANGUAGES CXX)\nfind_package(swimcont REQUIRED COMPONENTS python)\n' \
  > "$work/package_unknown_src/CMakeLists.txt"
if cmake -S "$work/package_unknown_src" -B "$work/package_unknown" -DCMAKE_PREFIX_PATH="$prefix" \
         > "$work/package_unknown.log" 2>&1; then
  echo "FAIL: an unknown component was accepted"; exit 1
fi
grep -q "no component 'python'" "$work/package_unknown.log" || { cat "$work/package_unknown.log"; echo "FAIL: the unknown component is not named"; exit 1; }
echo "ok   an unknown component fails, named"
# ---- end: the installed CMake package ------------------------------------------------------

echo "== build tests/external_plugin against the installed SDK, no build type given"
# As docs/plugin-guide.md (section 3) builds it, but without CMAKE_BUILD_TYPE, as a user may:
# swimcont_add_model must still optimise the plugin. A second folder, configured only (no
# build), checks that an explicit Debug stays Debug.
cmake -S "$source/tests/external_plugin" -B "$work/external" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON > "$work/configure.log"
cmake -S "$source/tests/external_plugin" -B "$work/external_debug" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_BUILD_TYPE=Debug -DCMAKE_EXPORT_COMPILE_COMMANDS=ON > "$work/configure_debug.log"
"$python" - "$work" <<'PY'
import json, shlex, sys
work = sys.argv[1]
def flags(folder):
    entries = [e for e in json.load(open(f"{work}/{folder}/compile_commands.json"))
               if e["file"].endswith("external_duffing.cpp")]
    if len(entries) != 1:
        sys.exit(f"FAIL: {folder}/compile_commands.json has {len(entries)} entries for external_duffing.cpp")
    return shlex.split(entries[0]["command"]) if "command" in entries[0] else entries[0]["arguments"]
def opt_levels(args):
    return [a for a in args if a.startswith("-O")]
failures = []
def expect(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
plain, debug = flags("external"), flags("external_debug")
# The last -O wins with GCC and Clang.
expect(opt_levels(plain)[-1:] == ["-O3"], f"no build type: the plugin is compiled with -O3 (got {opt_levels(plain)})")
expect("-DNDEBUG" in plain, "no build type: the plugin is compiled with -DNDEBUG")
expect(opt_levels(debug) in ([], ["-O0"]) and "-g" in debug and "-DNDEBUG" not in debug,
       f"explicit Debug stays Debug: -g, no optimisation, no NDEBUG (got {opt_levels(debug)})")
sys.exit(1 if failures else 0)
PY
cmake --build "$work/external" > "$work/build.log"
plugin="$work/external/swimcont_model_external_duffing.so"
if [ ! -f "$plugin" ]; then echo "FAIL: $plugin was not built"; cat "$work/build.log"; exit 1; fi

cd "$work"
config="$source/tests/external_plugin/external_duffing.yaml"
echo "== installed swimcont simulate, plugin from SWIMCONT_PLUGIN_PATH"
SWIMCONT_PLUGIN_PATH="$work/external" "$prefix/bin/swimcont" simulate "$config" --output "$work/run_external"
# The same run with the in-tree duffing plugin (installed with swimcont), for comparison.
sed 's/plugin: external_duffing/plugin: duffing/' "$config" > "$work/in_tree.yaml"
"$prefix/bin/swimcont" simulate "$work/in_tree.yaml" --output "$work/run_in_tree" --quiet

echo "== install the plugin into the prefix; run without SWIMCONT_PLUGIN_PATH"
cmake --install "$work/external" > "$work/install_plugin.log"
if [ ! -f "$prefix/lib/swimcont/plugins/swimcont_model_external_duffing.so" ]; then
  echo "FAIL: swimcont_add_model did not install the plugin into lib/swimcont/plugins"; exit 1
fi
env -u SWIMCONT_PLUGIN_PATH "$prefix/bin/swimcont" simulate "$config" --output "$work/run_installed" --quiet

"$python" - "$work" <<'PY'
import json, math, sys
work = sys.argv[1]
def load(name):
    return json.load(open(f"{work}/{name}/summary.json"))
ext, ref, inst = load("run_external"), load("run_in_tree"), load("run_installed")
failures = []
def expect(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
expect(ext["converged"] is True, "converged")
expect(ext["periods_run"] > 1, f"periods_run = {ext['periods_run']}")
expect(abs(ext["period"] - 2 * math.pi / 1.2) < 1e-14, f"period = {ext['period']} = 2 pi / 1.2")
expect(all(abs(m) < 1e-8 for m in ext["mean_phi"]), f"symmetric orbit: mean (x, v) = {ext['mean_phi']} ~ 0")
expect(all(a > 0.1 for a in ext["amplitude_phi"]), f"amplitudes {ext['amplitude_phi']}")
expect(ext["d"] is None, "no body velocity: d is null")
expect(ext["model"] == "external_duffing", "model name external_duffing")
for key in ("amplitude_phi", "final_state"):
    same = all(abs(a - b) <= 1e-12 * max(1.0, abs(b)) for a, b in zip(ext[key], ref[key]))
    expect(same, f"{key} equals the in-tree duffing plugin's: {ext[key]} vs {ref[key]}")
expect(ext["periods_run"] == ref["periods_run"], "same number of periods as the in-tree plugin")
expect(inst["final_state"] == ext["final_state"], "the installed plugin gives the same result")
manifest = json.load(open(f"{work}/run_installed/manifest.json"))
expect(manifest["model"]["path"].startswith(f"{work}/prefix/lib/swimcont/plugins/"),
       f"found in the install prefix: {manifest['model']['path']}")
sys.exit(1 if failures else 0)
PY
echo "== build tests/external_api against the installed library API"
cmake -S "$source/tests/external_api" -B "$work/external_api" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_BUILD_TYPE=Release > "$work/configure_api.log"
cmake --build "$work/external_api" > "$work/build_api.log"
SWIMCONT_PLUGIN_PATH="$prefix/lib/swimcont/plugins" "$work/external_api/case1_orbit" > "$work/case1_orbit.txt"
cat "$work/case1_orbit.txt"
"$python" - "$work/case1_orbit.txt" "$source/examples/case1_simulate.expected.json" <<'PY'
import json, sys
printed = open(sys.argv[1]).read().split()
check = json.load(open(sys.argv[2]))["expect"]["summary.json"]["d"]
if len(printed) != 3 or printed[:2] != ["d", "="]:
    sys.exit(f"FAIL: case1_orbit printed {printed}, not 'd = <value>'")
d, want, tol = float(printed[2]), check["value"], check["rel_tol"]
ok = abs(d - want) <= tol * abs(want)
print(("ok   " if ok else "FAIL ") + f"d of case 1 through the installed API: {d} (simulation: {want}, rel_tol {tol})")
sys.exit(0 if ok else 1)
PY
echo "== the installed output module reads the installed swimcont's case-4 folder"
"$prefix/bin/swimcont" continue "$source/examples/case4_continue.yaml" --output "$work/case4_run" --quiet
SWIMCONT_PLUGIN_PATH="$prefix/lib/swimcont/plugins" "$work/external_api/read_folder" "$work/case4_run" > "$work/read_folder.txt"
cat "$work/read_folder.txt"
"$python" - "$work/read_folder.txt" "$work/case4_run" <<'PY'
import json, sys
lines = open(sys.argv[1]).read().splitlines()
folder = sys.argv[2]
manifest = json.load(open(f"{folder}/manifest.json"))
specials = json.load(open(f"{folder}/special_points.json"))
want = sorted(s["parameters"]["omega"] for s in specials if s["type"] == "pitchfork" and s["formulation"] == "symmetric")
got = sorted(float(l.split()[2]) for l in lines if l.startswith("pitchfork = "))
user = [l.split() for l in lines if l.startswith("user d = ")]
failures = []
def expect(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
expect(f"branches = {len(manifest['branches'])}" in lines, f"the manifest's {len(manifest['branches'])} branches")
expect(got == want, f"the symmetric pitchforks {got} (special_points.json: {want})")
expect(len(user) == 1 and user[0][3] == user[0][5].rstrip(")"),
       f"the first user point's d recomputed from its orbit equals the file's: {user}")
sys.exit(1 if failures else 0)
PY
echo "== build a copy of models/magnetic against the installed SDK"
mkdir -p "$work/magnetic_src"
cp "$source/models/magnetic/magnetic_plugin.cpp" "$source/models/magnetic/magnetic_swimmer.hpp" "$work/magnetic_src/"
sed -i 's/name = "magnetic";/name = "external_magnetic";/' "$work/magnetic_src/magnetic_plugin.cpp"
if ! grep -q 'name = "external_magnetic";' "$work/magnetic_src/magnetic_plugin.cpp"; then
  echo "FAIL: could not rename the copy of models/magnetic (no 'name = \"magnetic\";' in magnetic_plugin.cpp)"; exit 1
fi
cat > "$work/magnetic_src/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.20)
project(external_magnetic LANGUAGES CXX)
find_package(swimcont REQUIRED COMPONENTS sdk)
swimcont_add_model(external_magnetic_plugin NAME external_magnetic SOURCES magnetic_plugin.cpp)
CMAKE
cmake -S "$work/magnetic_src" -B "$work/magnetic_build" -DCMAKE_PREFIX_PATH="$prefix" > "$work/magnetic_configure.log"
cmake --build "$work/magnetic_build" > "$work/magnetic_build.log"
SWIMCONT_PLUGIN_PATH="$work/magnetic_build" "$prefix/bin/swimcont" check-plugin external_magnetic --samples 5 \
  > "$work/magnetic_check.log" || { cat "$work/magnetic_check.log"; echo "FAIL: check-plugin external_magnetic"; exit 1; }
# examples/magnetic_simulate.yaml, cut to 10 periods (not to convergence), once per plugin.
sed -e 's/^  periods: .*/  periods: 10/' -e 's/^  until_converged: .*/  until_converged: false/' \
    "$source/examples/magnetic_simulate.yaml" > "$work/magnetic_in_tree.yaml"
sed 's/plugin: magnetic/plugin: external_magnetic/' "$work/magnetic_in_tree.yaml" > "$work/magnetic_external.yaml"
SWIMCONT_PLUGIN_PATH="$work/magnetic_build" "$prefix/bin/swimcont" simulate "$work/magnetic_external.yaml" \
  --output "$work/run_magnetic_external" --quiet
"$prefix/bin/swimcont" simulate "$work/magnetic_in_tree.yaml" --output "$work/run_magnetic_in_tree" --quiet

"$python" - "$work" <<'PY'
import json, sys
work = sys.argv[1]
ext = json.load(open(f"{work}/run_magnetic_external/summary.json"))
ref = json.load(open(f"{work}/run_magnetic_in_tree/summary.json"))
manifest = json.load(open(f"{work}/run_magnetic_external/manifest.json"))
failures = []
def expect(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
def close(a, b):  # the same source compiled twice: equal up to rounding
    return abs(a - b) <= 1e-12 * max(1.0, abs(b))
expect(manifest["model"]["path"].startswith(f"{work}/magnetic_build/"), f"the copy was loaded: {manifest['model']['path']}")
expect(ext["model"] == "external_magnetic" and ref["model"] == "magnetic", "model names external_magnetic and magnetic")
expect(ext["periods_run"] == ref["periods_run"] == 10, f"10 periods each ({ext['periods_run']}, {ref['periods_run']})")
for key in ("d", "V_bar", "theta_bar"):
    expect(ext[key] is not None and close(ext[key], ref[key]), f"{key}: {ext[key]} vs in-tree {ref[key]}")
for key in ("final_state", "mean_phi", "amplitude_phi"):
    expect(len(ext[key]) == 3 and all(close(a, b) for a, b in zip(ext[key], ref[key])),
           f"{key}: {ext[key]} vs in-tree {ref[key]}")
sys.exit(1 if failures else 0)
PY
echo "sdk install test passed"
