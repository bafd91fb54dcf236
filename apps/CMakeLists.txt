# apps: the `swimcont` command line. swimcont_app holds everything but main(), so tests can
# call the commands and the config validation directly.
#
# SWIMCONT_FUZZ (clang only): also the libFuzzer targets of the configuration loader,
# swimcont_config_fuzzer (apps/fuzz/config_fuzzer.cpp), of whole runs, swimcont_run_fuzzer
# (apps/fuzz/run_fuzzer.cpp), and of the plugin table validation, swimcont_plugin_table_fuzzer
# (apps/fuzz/plugin_table_fuzzer.cpp), with this folder's code instrumented for coverage.
# Combine with SWIMCONT_SANITIZE; scripts/test.sh builds and runs them.
option(SWIMCONT_FUZZ "Build the libFuzzer target of the configuration loader (needs clang)" OFF)
if(SWIMCONT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SWIMCONT_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

file(GLOB SWIMCONT_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SWIMCONT_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(swimcont_app STATIC ${SWIMCONT_APP_SOURCES})
target_link_libraries(swimcont_app PUBLIC swimcont_output swimcont_api swimcont_continuation swimcont_core yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog)
target_compile_definitions(swimcont_app PUBLIC SWIMCONT_VERSION="${PROJECT_VERSION}"
  SWIMCONT_SHARE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(swimcont main.cpp)
target_link_libraries(swimcont PRIVATE swimcont_app)
install(TARGETS swimcont RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The sweep across MPI ranks (apps/mpi/main.cpp, api/mpi/mpi_workers.cpp).
if(MPI_CXX_FOUND)
  add_executable(swimcont_mpi mpi/main.cpp ${PROJECT_SOURCE_DIR}/api/mpi/mpi_workers.cpp)
  # MPI first: the sequential MUMPS under Ipopt defines MPI_Comm_rank and friends as stubs
  # (rank 0 always), and the first library that defines a symbol wins.
  target_link_libraries(swimcont_mpi PRIVATE MPI::MPI_CXX swimcont_app)
  set_property(SOURCE sweep_command.cpp APPEND PROPERTY COMPILE_DEFINITIONS SWIMCONT_HAVE_MPI)
  install(TARGETS swimcont_mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # Installed, so built by the quick start's target: `cmake --install` after it must find it.
  add_dependencies(swimcont_installable swimcont_mpi)
endif()
# CLI11 is header only; link its target when Debian's package provides one.
if(TARGET CLI11::CLI11)
  target_link_libraries(swimcont_app PRIVATE CLI11::CLI11)
endif()
# `swimcont plot` runs the Python package (python/); where it finds it is set beside the
# package's option in the top-level CMakeLists.txt.

if(SWIMCONT_FUZZ)
  add_executable(swimcont_config_fuzzer fuzz/config_fuzzer.cpp)
  target_link_libraries(swimcont_config_fuzzer PRIVATE swimcont_app)
  target_link_options(swimcont_config_fuzzer PRIVATE -fsanitize=fuzzer)
  # Whole runs from fuzzed configurations (apps/fuzz/run_fuzzer.cpp), on the cheap test models.
  add_executable(swimcont_run_fuzzer fuzz/run_fuzzer.cpp)
  target_link_libraries(swimcont_run_fuzzer PRIVATE swimcont_app)
  target_link_options(swimcont_run_fuzzer PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(swimcont_run_fuzzer PRIVATE SWIMCONT_FUZZ_PLUGIN_DIR="${SWIMCONT_BUILD_PLUGIN_DIR}")
  add_dependencies(swimcont_run_fuzzer swimcont_model_duffing swimcont_model_linear_oscillator)
  # The plugin table validation (core/plugin_loader.cpp) and the Model built from it: compiled
  # here from their sources, so they are instrumented for coverage like this folder's code.
  add_executable(swimcont_plugin_table_fuzzer fuzz/plugin_table_fuzzer.cpp
    ${PROJECT_SOURCE_DIR}/core/plugin_loader.cpp ${PROJECT_SOURCE_DIR}/core/model.cpp)
  target_include_directories(swimcont_plugin_table_fuzzer PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(swimcont_plugin_table_fuzzer PRIVATE swimcont_sdk Eigen3::Eigen ${CMAKE_DL_LIBS})
  target_link_options(swimcont_plugin_table_fuzzer PRIVATE -fsanitize=fuzzer)
endif()
