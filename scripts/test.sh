#!/bin/sh
# The whole test suite, the single test command (.ci/run calls it). Works from any current
# directory; exits non-zero when anything fails. Three stages, each in its own build folder:
#   release   Release build in $build: every test (unit tests; end-to-end tests of the real
#             binary: bad input, broken plugins, numerical failure, SIGTERM and --resume;
#             the examples against their expected results; the SDK install test).
#   sanitize  AddressSanitizer + UndefinedBehaviorSanitizer build (gcc, SWIMCONT_SANITIZE) in
#             $build/sanitize: the unit and end-to-end tests, but not the examples and the SDK
#             install test, which rerun the paper's cases end to end (minutes under the
#             sanitizers; stage 1 runs them), to keep CI within its budget.
#   fuzz      libFuzzer build (clang, SWIMCONT_FUZZ with the sanitizers) in $build/fuzz: the
#             configuration loader for $SWIMCONT_FUZZ_SECONDS (45) seconds from apps/fuzz/corpus,
#             whole runs (simulate, continue, optimise through the command line) for
#             $SWIMCONT_FUZZ_RUN_SECONDS (45) from apps/fuzz/run_corpus, and plugin tables for
#             $SWIMCONT_FUZZ_TABLE_SECONDS (20); a crash, a sanitizer report or an unexpected
#             exception fails it and leaves the input in $build/fuzz/crash-*.
# Environment: SWIMCONT_BUILD_DIR (default build/), SWIMCONT_TEST_STAGES (default
# "release sanitize fuzz"), SWIMCONT_FUZZ_SECONDS, SWIMCONT_FUZZ_RUN_SECONDS, SWIMCONT_FUZZ_TABLE_SECONDS.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${SWIMCONT_BUILD_DIR:-$root/build}
stages=${SWIMCONT_TEST_STAGES:-release sanitize fuzz}
fuzz_seconds=${SWIMCONT_FUZZ_SECONDS:-45}
fuzz_run_seconds=${SWIMCONT_FUZZ_RUN_SECONDS:-45}
fuzz_table_seconds=${SWIMCONT_FUZZ_TABLE_SECONDS:-20}
jobs=$(nproc 2>/dev/null || echo 2)
summary=""

now() { date +%s; }
# The sanitize stage's tests. intercept_tls_get_addr=0: LeakSanitizer's tracking of dynamic TLS
# misreads a plugin's block when glibc places it in the static TLS surplus (a bogus range, and
# the exit scan crashes: "Tracer caught signal 11"; Continuation.NewtonFailureHalvesTheStepThen-
# StopsWithTheBranchSaved whenever its output went to a pipe). Leaks are still found: such
# blocks are scanned with the static TLS, the others are heap blocks reachable from the DTV.
sanitize_tests() {
  (cd "$build/sanitize" &&
   ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:intercept_tls_get_addr=0 \
   UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
   ctest --output-on-failure -j "$jobs" -E '^(example\.|sdk_install$)')
}
stage_done() { summary="$summary$(printf '  %-9s %5s s' "$1" "$(($(now) - $2))")
"; }

"$root/scripts/install_dependencies.sh"

for stage in $stages; do
  start=$(now)
  case $stage in
    release)
      echo "== stage release: build $build and run every test"
      # Tests and benchmarks on explicitly: a build/ configured without them keeps the cache value.
      cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSWIMCONT_BUILD_TESTS=ON -DSWIMCONT_BUILD_BENCH=ON
      cmake --build "$build" -j "$jobs"
      (cd "$build" && ctest --output-on-failure -j "$jobs")
      ;;
    sanitize)
      echo "== stage sanitize: AddressSanitizer + UndefinedBehaviorSanitizer build in $build/sanitize"
      # -O1 -g1: the sanitizers' usual level, with line tables for the reports; a third faster to
      # compile than -O2 -g. The nlink and magnetic plugins uninstrumented (CMakeLists.txt says why):
      # the model tests compile their code in under the sanitizers; the end-to-end runs go 10x faster.
      cmake -S "$root" -B "$build/sanitize" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSWIMCONT_SANITIZE=ON \
            -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
            -DSWIMCONT_BUILD_BENCH=OFF -DSWIMCONT_SANITIZE_SWIMMER_PLUGINS=OFF
      cmake --build "$build/sanitize" -j "$jobs"
      # Any report fails the test that triggered it (halt, non-zero exit); leaks included. Left to
      # stage 1: the examples and the SDK install test (they rerun the paper's cases end to end).
      sanitize_tests
      ;;
    fuzz)
      echo "== stage fuzz: libFuzzer on the configuration loader ($fuzz_seconds s), whole runs ($fuzz_run_seconds s) and plugin tables ($fuzz_table_seconds s), in $build/fuzz"
      cmake -S "$root" -B "$build/fuzz" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
            -DCMAKE_CXX_COMPILER=clang++ -DSWIMCONT_FUZZ=ON -DSWIMCONT_SANITIZE=ON -DSWIMCONT_BUILD_TESTS=OFF \
            -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
            -DSWIMCONT_BUILD_BENCH=OFF
      cmake --build "$build/fuzz" -j "$jobs" --target swimcont_config_fuzzer swimcont_run_fuzzer swimcont_plugin_table_fuzzer
      mkdir -p "$build/fuzz/corpus" "$build/fuzz/run_corpus" "$build/fuzz/plugin_table_corpus"
      (cd "$build/fuzz" &&
       ./apps/swimcont_config_fuzzer -max_total_time="$fuzz_seconds" -max_len=4096 -timeout=10 \
         -rss_limit_mb=2048 -print_final_stats=1 -dict="$root/apps/fuzz/config.dict" \
         corpus "$root/apps/fuzz/corpus" &&
       # Whole runs: at most 4000 inputs (a process that runs thousands of commands grows by
       # about 20 kB each under the sanitizers), and killed if libFuzzer itself ever hangs.
       timeout -s KILL $((fuzz_run_seconds + 120)) \
       ./apps/swimcont_run_fuzzer -max_total_time="$fuzz_run_seconds" -runs=4000 -max_len=2048 -timeout=20 \
         -rss_limit_mb=2048 -print_final_stats=1 -dict="$root/apps/fuzz/config.dict" \
         run_corpus "$root/apps/fuzz/run_corpus" &&
       ./apps/swimcont_plugin_table_fuzzer -max_total_time="$fuzz_table_seconds" -max_len=512 -timeout=10 \
         -rss_limit_mb=2048 -print_final_stats=1 plugin_table_corpus)
      ;;
    *)
      echo "scripts/test.sh: unknown stage '$stage' (release, sanitize, fuzz)" >&2
      exit 2
      ;;
  esac
  stage_done "$stage" "$start"
done

echo "== all stages passed; time per stage:"
printf '%s' "$summary"
