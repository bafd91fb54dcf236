# Plugins that are broken on purpose, for the tests of issue 4 (part 2): each must be refused
# or reported with a clear message. They land in <build>/test_plugins, off the default plugin
# search path (so `--explain` and "did you mean" never offer them), and are never installed.
set(SWIMCONT_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins)
foreach(name wrong_abi no_table nan_oscillator)
  swimcont_add_model(swimcont_model_${name} NAME ${name} SOURCES ${name}.cpp TEST_ONLY)
  set_target_properties(swimcont_model_${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SWIMCONT_TEST_PLUGIN_DIR})
endforeach()
