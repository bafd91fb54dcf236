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
# The sweep across MPI ranks: the launcher swimcont_mpi (apps/mpi/launcher.cpp), which links no
# MPI and none of our libraries, and the module it opens, swimcont_mpi_sweep.so (apps/mpi/mpi_sweep.cpp,
# api/mpi/mpi_workers.cpp), which links both: where the Open MPI runtime is missing, the launcher
# says so instead of the dynamic loader. The module sits beside the launcher in the build tree and
# in <libdir>/swimcont when installed; the launcher looks in both, relative to itself.
if(MPI_CXX_FOUND)
  add_library(swimcont_mpi_sweep MODULE mpi/mpi_sweep.cpp ${PROJECT_SOURCE_DIR}/api/mpi/mpi_workers.cpp)
  # MPI first: the sequential MUMPS under Ipopt defines MPI_Comm_rank and friends as stubs
  # (rank 0 always), and the first library that defines a symbol wins.
  target_link_libraries(swimcont_mpi_sweep PRIVATE MPI::MPI_CXX swimcont_app)
  # Only the entry point is exported (apps/mpi/mpi_module.hpp), not our static libraries' symbols.
  set_target_properties(swimcont_mpi_sweep PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  target_link_options(swimcont_mpi_sweep PRIVATE -Wl,--exclude-libs,ALL)
  set_property(SOURCE sweep_command.cpp APPEND PROPERTY COMPILE_DEFINITIONS SWIMCONT_HAVE_MPI)
  set(SWIMCONT_MPI_MODULE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/swimcont)
  file(RELATIVE_PATH SWIMCONT_MPI_MODULE_RELATIVE_DIR ${CMAKE_INSTALL_FULL_BINDIR}
       ${CMAKE_INSTALL_FULL_LIBDIR}/swimcont)
  # this_executable() from apps/child_process.cpp, compiled in rather than linking swimcont_app.
  add_executable(swimcont_mpi mpi/launcher.cpp child_process.cpp)
  target_include_directories(swimcont_mpi PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(swimcont_mpi PRIVATE SWIMCONT_MPI_MODULE_FILE="$<TARGET_FILE_NAME:swimcont_mpi_sweep>"
    SWIMCONT_MPI_MODULE_RELATIVE_DIR="${SWIMCONT_MPI_MODULE_RELATIVE_DIR}")
  target_link_libraries(swimcont_mpi PRIVATE ${CMAKE_DL_LIBS})
  add_dependencies(swimcont_mpi swimcont_mpi_sweep)  # built together: one is no use without the other
  install(TARGETS swimcont_mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS swimcont_mpi_sweep LIBRARY DESTINATION ${SWIMCONT_MPI_MODULE_INSTALL_DIR})
  # Installed, so built by the quick start's target: `cmake --install` after it must find them.
  add_dependencies(swimcont_installable swimcont_mpi swimcont_mpi_sweep)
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
