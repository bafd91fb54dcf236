# Benchmarks (not run by the test suite): see docs/benchmarks.md for the commands and results.
file(GLOB SWIMCONT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
find_package(benchmark QUIET)
foreach(source ${SWIMCONT_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE swimcont_continuation swimcont_core)
  if(benchmark_FOUND)
    target_link_libraries(${name} PRIVATE benchmark::benchmark)
  endif()
  target_compile_definitions(${name} PRIVATE SWIMCONT_BUILD_PLUGIN_DIR="${SWIMCONT_BUILD_PLUGIN_DIR}"
    SWIMCONT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
