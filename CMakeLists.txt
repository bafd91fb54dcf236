cmake_minimum_required(VERSION 3.20)
project(swimcont VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The options are documented in README.md (Building); SWIMCONT_FUZZ is in apps/CMakeLists.txt.
option(SWIMCONT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SWIMCONT_SANITIZE_SWIMMER_PLUGINS "Under SWIMCONT_SANITIZE, instrument the swimmer model plugins (nlink, magnetic) too" ON)
option(SWIMCONT_BUILD_TESTS "Build the test suite" ON)
option(SWIMCONT_BUILD_BENCH "Build the benchmarks" ON)

include(GNUInstallDirs)
set(SWIMCONT_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/swimcont/plugins")
# All plugins built in this tree land in one folder, so the binary finds them without installation.
# Only a binary running from this tree searches it (core/plugin_loader.cpp compares its own
# location with SWIMCONT_BUILD_APPS_DIR, set below); an installed or copied binary never does.
set(SWIMCONT_BUILD_PLUGIN_DIR "${CMAKE_BINARY_DIR}/plugins")

add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(SWIMCONT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.70 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
include(cmake/SwimcontSuiteSparse.cmake)  # swimcont::suitesparse, as the installed package finds it
if(NOT SWIMCONT_SUITESPARSE_FOUND)
  message(FATAL_ERROR "SuiteSparse (libsuitesparse-dev) not found: no ${SWIMCONT_SUITESPARSE_MISSING}")
endif()
find_package(CLI11 CONFIG QUIET)
# MPI (optional, Debian's libopenmpi-dev): when found, the swimcont_mpi executable, the MPI code
# path of `swimcont sweep` (apps/mpi/mpi_sweep.cpp says why it is apart from swimcont, and
# apps/mpi/launcher.cpp why it is a module behind a launcher).
# Not under the sanitizers: Open MPI's own allocations at exit are reported as leaks.
option(SWIMCONT_MPI "Build swimcont_mpi (the sweep across MPI ranks) when MPI is found" ON)
if(SWIMCONT_MPI AND NOT SWIMCONT_SANITIZE)
  find_package(MPI COMPONENTS CXX QUIET)
endif()

# The SDK: the model ABI and the C++ helper for writing models (installed, header only).
add_library(swimcont_sdk INTERFACE)
add_library(swimcont::sdk ALIAS swimcont_sdk)
target_include_directories(swimcont_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(swimcont_sdk INTERFACE Eigen3::Eigen)
target_compile_features(swimcont_sdk INTERFACE cxx_std_20)
# Installed as swimcont::sdk, the name SwimcontPlugin.cmake links out of tree.
set_target_properties(swimcont_sdk PROPERTIES EXPORT_NAME sdk)

# Everything `cmake --install` installs, and nothing else (no test, no benchmark): the binary and
# every plugin swimcont_add_model installs (it adds them, cmake/SwimcontPlugin.cmake).
# scripts/quickstart.sh builds this target, so its tree can be installed.
add_custom_target(swimcont_installable)
include(cmake/SwimcontPlugin.cmake)

add_subdirectory(core)
add_subdirectory(continuation)
add_subdirectory(api)
add_subdirectory(output)
add_subdirectory(models)
# The swimmer plugins uninstrumented (-O2, no sanitizers) in a sanitizer build: the end-to-end
# tests then check the framework around them in a tenth of the time (the model's fixed-size Eigen
# code runs about 50x slower under AddressSanitizer, 70-90% of such a test). Their code stays
# checked under the sanitizers where the tests compile it in (nlink_model_test,
# nlink_long_chain_test, magnetic_model_test). scripts/test.sh turns this off.
if(SWIMCONT_SANITIZE AND NOT SWIMCONT_SANITIZE_SWIMMER_PLUGINS)
  foreach(plugin swimcont_model_nlink swimcont_model_magnetic)
    target_compile_options(${plugin} PRIVATE -fno-sanitize=all -O2)
  endforeach()
endif()
add_subdirectory(apps)
add_dependencies(swimcont_installable swimcont)

# The Python module (python/, docs/python.md), for Debian's interpreter: /usr/bin/python3 has the
# Debian packages (numpy, pybind11, pytest) that another python3 on PATH may lack. On by default
# when pybind11 and Python's development files are found; off under the sanitizers (an
# instrumented extension needs the sanitizer runtime preloaded into the interpreter).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the Python module")
endif()
set(SWIMCONT_PYTHON_FOUND OFF)
if(NOT SWIMCONT_SANITIZE)
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 CONFIG QUIET)
    if(pybind11_FOUND)
      set(SWIMCONT_PYTHON_FOUND ON)
    endif()
  endif()
endif()
option(SWIMCONT_BUILD_PYTHON "Build the Python module (needs pybind11 and Python 3 development files)" ${SWIMCONT_PYTHON_FOUND})
if(SWIMCONT_BUILD_PYTHON)
  if(SWIMCONT_SANITIZE)
    message(FATAL_ERROR "SWIMCONT_BUILD_PYTHON is not available with SWIMCONT_SANITIZE (the interpreter would need the sanitizer runtime preloaded)")
  elseif(NOT SWIMCONT_PYTHON_FOUND)
    message(FATAL_ERROR "SWIMCONT_BUILD_PYTHON needs pybind11 (pybind11-dev) and Python 3 development files (python3-dev)")
  endif()
  # Where `cmake --install` puts the package: Debian's layout, <prefix>/lib/python3/dist-packages.
  set(SWIMCONT_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING "Install folder of the Python package")
  # `swimcont plot` runs the package (apps/plot_command.cpp): the installed one relative to the
  # binary, else the build tree's, else the one at the configured prefix.
  set_property(SOURCE apps/plot_command.cpp DIRECTORY apps APPEND PROPERTY COMPILE_DEFINITIONS
    SWIMCONT_PYTHON_BUILD_DIR="${CMAKE_BINARY_DIR}/python"
    SWIMCONT_PYTHON_INSTALL_DIR="${SWIMCONT_PYTHON_INSTALL_DIR}"
    SWIMCONT_PYTHON_INSTALL_FULL_DIR="${CMAKE_INSTALL_PREFIX}/${SWIMCONT_PYTHON_INSTALL_DIR}")
endif()
# The folder of the build-tree swimcont binary: the one location that trusts SWIMCONT_BUILD_PLUGIN_DIR
# (for the loader's source only, so the rest of core does not depend on it).
set_property(SOURCE core/plugin_loader.cpp DIRECTORY core APPEND PROPERTY COMPILE_DEFINITIONS
  SWIMCONT_BUILD_APPS_DIR="$<TARGET_FILE_DIR:swimcont>")

if(SWIMCONT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(examples)
endif()
if(SWIMCONT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SWIMCONT_BUILD_PYTHON)
  add_subdirectory(python)  # after enable_testing(): it registers the Python tests
endif()

# Installation: binary, plugins, SDK headers, the library API (include/swimcont/swimcont.hpp,
# the headers it includes, the static libraries behind it) and the CMake package: an out-of-tree
# program does find_package(swimcont) and links swimcont::api (tests/external_api).
install(DIRECTORY include/swimcont DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The headers swimcont.hpp includes, directly or not (the internal ones of continuation/, such as
# corrector.hpp or test_functions.hpp, stay out); the sdk install test compiles against them.
set(SWIMCONT_API_CORE_HEADERS collocation.hpp collocation_mesh.hpp errors.hpp floquet.hpp model.hpp
  ode_integrator.hpp orbit_observables.hpp plugin_loader.hpp settings_rules.hpp simulation.hpp sparse_linear_solver.hpp)
set(SWIMCONT_API_CONTINUATION_HEADERS branch.hpp continuation.hpp gait_optimisation.hpp pitchfork_curve.hpp)
# The output module (output/: the reader and writers of an output folder, swimcont::output).
set(SWIMCONT_API_OUTPUT_HEADERS branch_table.hpp diagram_files.hpp number_format.hpp orbit_files.hpp run_folder.hpp)
list(TRANSFORM SWIMCONT_API_OUTPUT_HEADERS PREPEND output/)
list(TRANSFORM SWIMCONT_API_CORE_HEADERS PREPEND core/)
list(TRANSFORM SWIMCONT_API_CONTINUATION_HEADERS PREPEND continuation/)
install(FILES ${SWIMCONT_API_CORE_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/swimcont/core)
install(FILES ${SWIMCONT_API_CONTINUATION_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/swimcont/continuation)
install(FILES ${SWIMCONT_API_OUTPUT_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/swimcont/output)
# Two export sets, one per component of the package (cmake/swimcontConfig.cmake.in): sdk, the
# header-only SDK (needs Eigen only), and api, the static libraries (their dependencies named by
# imported target, found again by the package on the consumer's machine).
install(TARGETS swimcont_sdk EXPORT swimcontSdkTargets)
install(TARGETS swimcont_core swimcont_continuation swimcont_api swimcont_output EXPORT swimcontApiTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(component Sdk Api)
  install(EXPORT swimcont${component}Targets NAMESPACE swimcont:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swimcont)
endforeach()
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/swimcontConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/swimcontConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swimcont)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/swimcontConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/swimcontConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/swimcontConfigVersion.cmake
              cmake/SwimcontPlugin.cmake cmake/SwimcontSuiteSparse.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swimcont)
