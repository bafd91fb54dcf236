# One GoogleTest executable per *_test.cpp, so that one broken file does not hide the rest.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB SWIMCONT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# Suites whose SetUpTestSuite computes one whole case-4 run that all their tests read: one ctest
# entry each (named after the suite), so that run is made once, not once per test process (a
# minute each under the sanitizers). Every other test is its own ctest entry.
set(SWIMCONT_SHARED_RUN_SUITES continuation_test:Case4Diagram output_test:OutputFolderTest)
foreach(source ${SWIMCONT_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE swimcont_app swimcont_continuation swimcont_core GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SWIMCONT_BUILD_PLUGIN_DIR="${SWIMCONT_BUILD_PLUGIN_DIR}"
    SWIMCONT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SWIMCONT_BINARY_DIR="${PROJECT_BINARY_DIR}"
    SWIMCONT_EXECUTABLE="$<TARGET_FILE:swimcont>")
  add_dependencies(${name} swimcont)
  set(shared_suites "")
  foreach(entry ${SWIMCONT_SHARED_RUN_SUITES})
    if(entry MATCHES "^${name}:(.+)$")
      list(APPEND shared_suites ${CMAKE_MATCH_1})
      add_test(NAME ${CMAKE_MATCH_1} COMMAND ${name} --gtest_filter=${CMAKE_MATCH_1}.*)
      # A renamed suite would match no test, and GoogleTest passes an empty run: fail it.
      set_tests_properties(${CMAKE_MATCH_1} PROPERTIES TIMEOUT 900 FAIL_REGULAR_EXPRESSION "\\[==========\\] 0 tests from")
    endif()
  endforeach()
  if(shared_suites)
    list(TRANSFORM shared_suites APPEND ".*")
    list(JOIN shared_suites ":" excluded)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${excluded}" PROPERTIES TIMEOUT 900)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  endif()
endforeach()
# Every model plugin must be built before tests run.
foreach(plugin swimcont_model_nlink swimcont_model_magnetic swimcont_model_duffing swimcont_model_linear_oscillator swimcont_model_failing_oscillator swimcont_model_phase_oscillator
               swimcont_model_wrong_abi swimcont_model_abi_version_1 swimcont_model_autonomous_oscillator swimcont_model_no_table swimcont_model_nan_oscillator
               swimcont_model_null_state_names swimcont_model_null_parameter_name
               swimcont_model_duplicate_parameter_names swimcont_model_zero_states swimcont_model_default_outside_bounds
               swimcont_model_wrong_jacobian swimcont_model_wrong_symmetry)
  foreach(source ${SWIMCONT_TEST_SOURCES})
    get_filename_component(name ${source} NAME_WE)
    add_dependencies(${name} ${plugin})
  endforeach()
endforeach()
# The plugin SDK end to end: install this tree into a temporary prefix, build the out-of-tree
# plugin tests/external_plugin against it, run the installed swimcont on it (sdk_install_test.sh).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME sdk_install
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/sdk_install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/sdk_install ${Python3_EXECUTABLE})
set_tests_properties(sdk_install PROPERTIES TIMEOUT 900)
# `swimcont plot` draws with the Python package (python/): its figure tests need it built; without
# it (under SWIMCONT_SANITIZE) plot_test checks the message that says how to build it instead.
if(SWIMCONT_BUILD_PYTHON)
  foreach(name plot_test plot_body_geometry_test)
    target_compile_definitions(${name} PRIVATE SWIMCONT_PLOT_PACKAGE_BUILT=1)
    add_dependencies(${name} swimcont_python)
  endforeach()
endif()
# The MPI test of `swimcont sweep` (tests/sweep_cli_test.cpp) runs swimcont_mpi under mpiexec.
if(TARGET swimcont_mpi AND TARGET sweep_cli_test)
  target_compile_definitions(sweep_cli_test PRIVATE SWIMCONT_MPI_EXECUTABLE="$<TARGET_FILE:swimcont_mpi>"
                                                    SWIMCONT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(sweep_cli_test swimcont_mpi)
endif()
# The MPI launcher's failures (tests/mpi_launcher_test.cpp): the launcher copied alone (no
# module), and beside a stand-in module whose own library (as Open MPI's for the real module) is
# not found: the module's only search path is its own folder ($ORIGIN), the library lives elsewhere.
if(TARGET swimcont_mpi AND TARGET mpi_launcher_test)
  add_library(swimcont_test_mpi_dependency SHARED mpi_launcher/dependency.cpp)
  add_library(swimcont_test_mpi_module MODULE mpi_launcher/module.cpp)
  target_include_directories(swimcont_test_mpi_module PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(swimcont_test_mpi_module PRIVATE swimcont_test_mpi_dependency)
  set_target_properties(swimcont_test_mpi_module PROPERTIES PREFIX "" OUTPUT_NAME swimcont_mpi_sweep
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/mpi_launcher
    BUILD_WITH_INSTALL_RPATH ON INSTALL_RPATH "$ORIGIN")
  target_compile_definitions(mpi_launcher_test PRIVATE
    SWIMCONT_MPI_EXECUTABLE="$<TARGET_FILE:swimcont_mpi>"
    SWIMCONT_MPI_MODULE="$<TARGET_FILE:swimcont_mpi_sweep>"
    SWIMCONT_TEST_MPI_MODULE="$<TARGET_FILE:swimcont_test_mpi_module>"
    SWIMCONT_TEST_MPI_DEPENDENCY="$<TARGET_FILE:swimcont_test_mpi_dependency>")
  add_dependencies(mpi_launcher_test swimcont_mpi swimcont_test_mpi_module)
endif()
