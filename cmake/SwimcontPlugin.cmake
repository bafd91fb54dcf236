# swimcont_add_model(<target> SOURCES <files...> [NAME <plugin name>] [TEST_ONLY])
# Builds a swimcont model plugin: a shared library named swimcont_model_<name>.so that
# `swimcont` finds by <name> on its plugin search path. Used in tree and by the installed SDK.
# TEST_ONLY: a model for the test suite only (for example one that fails on purpose): built,
# never installed.
#
# Optimised by default (docs/plugin-guide.md, section 3): a project configured without
# CMAKE_BUILD_TYPE on a single-config generator gets CMake's empty configuration, which means no
# optimisation at all - and the AutoDiff Jacobians of model_sdk.hpp run some fifty times slower
# unoptimised, with Eigen's assertions on. So a plugin built in the empty configuration gets
# -O3 -DNDEBUG (what CMake's Release gives GCC and Clang) on its own target only, through a
# $<CONFIG:> generator expression. This is more robust than setting CMAKE_BUILD_TYPE from the
# package: it leaves the user's other targets alone, it works wherever find_package(swimcont) is
# called (a subdirectory's set() would not reach the top-level build type), it cannot be undone
# by a later set(), and it never applies once a build type is chosen: Debug stays Debug, and
# multi-config generators always have a configuration.
get_property(_swimcont_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(NOT _swimcont_multi_config AND NOT CMAKE_BUILD_TYPE)
  message(STATUS "swimcont: no CMAKE_BUILD_TYPE given; model plugins are built optimised "
                 "(-O3 -DNDEBUG). Configure with -DCMAKE_BUILD_TYPE=Debug to debug a plugin.")
endif()
unset(_swimcont_multi_config)

function(swimcont_add_model target)
  cmake_parse_arguments(ARG "TEST_ONLY" "NAME" "SOURCES" ${ARGN})
  if(NOT ARG_NAME)
    set(ARG_NAME ${target})
  endif()
  add_library(${target} MODULE ${ARG_SOURCES})
  if(TARGET swimcont_sdk)
    target_link_libraries(${target} PRIVATE swimcont_sdk)
  else()
    target_link_libraries(${target} PRIVATE swimcont::sdk)
  endif()
  # The empty configuration only (no build type given): see the comment at the top.
  target_compile_options(${target} PRIVATE
    $<$<AND:$<CONFIG:>,$<COMPILE_LANG_AND_ID:CXX,GNU,Clang,AppleClang>>:-O3>)
  target_compile_definitions(${target} PRIVATE $<$<CONFIG:>:NDEBUG>)
  set_target_properties(${target} PROPERTIES
    PREFIX "" OUTPUT_NAME "swimcont_model_${ARG_NAME}"
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(DEFINED SWIMCONT_BUILD_PLUGIN_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SWIMCONT_BUILD_PLUGIN_DIR})
  endif()
  if(DEFINED SWIMCONT_PLUGIN_INSTALL_DIR AND NOT ARG_TEST_ONLY)
    install(TARGETS ${target} LIBRARY DESTINATION ${SWIMCONT_PLUGIN_INSTALL_DIR})
    # In tree: everything `cmake --install` needs is one target (top-level CMakeLists.txt).
    if(TARGET swimcont_installable)
      add_dependencies(swimcont_installable ${target})
    endif()
  endif()
endfunction()
