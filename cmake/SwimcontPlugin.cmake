# swimcont_add_model(<target> SOURCES <files...> [NAME <plugin name>] [TEST_ONLY])
# Builds a swimcont model plugin: a shared library named swimcont_model_<name>.so that
# `swimcont` finds by <name> on its plugin search path. Used in tree and by the installed SDK.
# TEST_ONLY: a model for the test suite only (for example one that fails on purpose): built,
# never installed.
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
  set_target_properties(${target} PROPERTIES
    PREFIX "" OUTPUT_NAME "swimcont_model_${ARG_NAME}"
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(DEFINED SWIMCONT_BUILD_PLUGIN_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SWIMCONT_BUILD_PLUGIN_DIR})
  endif()
  if(DEFINED SWIMCONT_PLUGIN_INSTALL_DIR AND NOT ARG_TEST_ONLY)
    install(TARGETS ${target} LIBRARY DESTINATION ${SWIMCONT_PLUGIN_INSTALL_DIR})
  endif()
endfunction()
