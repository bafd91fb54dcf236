# Benchmarks (not run by the test suite): see docs/benchmarks.md for the commands and results.
# A benchmark written on Google Benchmark (it includes benchmark/benchmark.h) is built only when
# the library is found (Debian's libbenchmark-dev); the others always.
file(GLOB SWIMCONT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
find_package(benchmark QUIET)
foreach(source ${SWIMCONT_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  file(STRINGS ${source} uses_google_benchmark REGEX "#include <benchmark/benchmark.h>")
  if(uses_google_benchmark AND NOT benchmark_FOUND)
    message(STATUS "swimcont: ${name} skipped (Google Benchmark not found: apt-get install libbenchmark-dev)")
    continue()
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE swimcont_continuation swimcont_core)
  if(name STREQUAL "newton_bench")  # runs whole `swimcont continue` jobs in its process
    target_link_libraries(${name} PRIVATE swimcont_app)
  endif()
  if(uses_google_benchmark)
    target_link_libraries(${name} PRIVATE benchmark::benchmark)
  endif()
  target_compile_definitions(${name} PRIVATE SWIMCONT_BUILD_PLUGIN_DIR="${SWIMCONT_BUILD_PLUGIN_DIR}"
    SWIMCONT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
