# Plugins that are broken on purpose: each must be refused or reported with a clear message
# (tests/cli_test.cpp, tests/plugin_loader_test.cpp; wrong_jacobian and wrong_symmetry load but
# fail `swimcont check-plugin`, tests/check_plugin_test.cpp). The last five have one defect each in their
# description (defective_info.hpp), refused at load by the table validation. They land in
# <build>/test_plugins, off the default plugin search path (so `--explain` and "did you mean"
# never offer them), and are never installed.
set(SWIMCONT_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins)
foreach(name wrong_abi abi_version_1 autonomous_oscillator no_table nan_oscillator wrong_jacobian wrong_symmetry
             null_state_names null_parameter_name duplicate_parameter_names zero_states default_outside_bounds)
  swimcont_add_model(swimcont_model_${name} NAME ${name} SOURCES ${name}.cpp TEST_ONLY)
  set_target_properties(swimcont_model_${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SWIMCONT_TEST_PLUGIN_DIR})
endforeach()
