# The Python module (docs/python.md): the compiled extension _swimcont on the library API
# (swimcont_api) and the pure-Python package python/swimcont/, assembled in <build>/python/swimcont
# so that PYTHONPATH=<build>/python imports the build tree's module; `cmake --install` puts the
# package into SWIMCONT_PYTHON_INSTALL_DIR.
set(SWIMCONT_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/swimcont)

# NO_EXTRAS: no link-time optimisation (it would double the build's link time for a layer that
# only converts); the symbols stay hidden as pybind11 advises.
pybind11_add_module(_swimcont MODULE NO_EXTRAS swimcont_module.cpp)
set_target_properties(_swimcont PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(_swimcont PRIVATE swimcont_output swimcont_api)
set_target_properties(_swimcont PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SWIMCONT_PYTHON_PACKAGE_DIR})
# The module finds the build tree's plugins only when it is the build tree's module
# (swimcont_module.cpp, default_search_path).
target_compile_definitions(_swimcont PRIVATE
  SWIMCONT_PYTHON_BUILD_DIR="${SWIMCONT_PYTHON_PACKAGE_DIR}"
  SWIMCONT_BUILD_PLUGIN_DIR="${SWIMCONT_BUILD_PLUGIN_DIR}"
  SWIMCONT_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${SWIMCONT_PLUGIN_INSTALL_DIR}")

# The pure-Python files (swimcont/*.py and the plotting package swimcont/plot/, which `swimcont
# plot` runs), copied beside the extension at every build (copy_if_different).
file(GLOB_RECURSE SWIMCONT_PYTHON_SOURCES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/swimcont CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/swimcont/*.py)
set(SWIMCONT_PYTHON_COPIES)
foreach(name ${SWIMCONT_PYTHON_SOURCES})
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/swimcont/${name})
  add_custom_command(OUTPUT ${SWIMCONT_PYTHON_PACKAGE_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${SWIMCONT_PYTHON_PACKAGE_DIR}/${name}
    DEPENDS ${source} VERBATIM)
  list(APPEND SWIMCONT_PYTHON_COPIES ${SWIMCONT_PYTHON_PACKAGE_DIR}/${name})
  get_filename_component(subfolder ${name} DIRECTORY)
  install(FILES ${source} DESTINATION ${SWIMCONT_PYTHON_INSTALL_DIR}/swimcont/${subfolder})
endforeach()
add_custom_target(swimcont_python_package ALL DEPENDS ${SWIMCONT_PYTHON_COPIES})
add_dependencies(_swimcont swimcont_python_package)
add_custom_target(swimcont_python DEPENDS _swimcont swimcont_python_package)
add_dependencies(swimcont_installable swimcont_python)
# `swimcont plot` runs this package: the build tree's binary finds it here, an installed one
# relative to itself (apps/plot_command.cpp).
add_dependencies(swimcont swimcont_python)

install(TARGETS _swimcont LIBRARY DESTINATION ${SWIMCONT_PYTHON_INSTALL_DIR}/swimcont)

# The tests (pytest, Debian's python3-pytest) need the binary and the plugins they compare with.
if(SWIMCONT_BUILD_TESTS)
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYDEVD_DISABLE_FILE_VALIDATION=1;PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};SWIMCONT_BINARY=$<TARGET_FILE:swimcont>;SWIMCONT_SOURCE_DIR=${PROJECT_SOURCE_DIR};SWIMCONT_TEST_PLUGIN_DIR=${CMAKE_BINARY_DIR}/test_plugins;SWIMCONT_BUILD_PLUGIN_DIR=${SWIMCONT_BUILD_PLUGIN_DIR};SWIMCONT_BUILD_DIR=${CMAKE_BINARY_DIR};CMAKE_COMMAND=${CMAKE_COMMAND}"
    TIMEOUT 300 LABELS python)
endif()
