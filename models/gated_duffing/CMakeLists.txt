# A test plugin (gated_duffing.cpp): in <build>/test_plugins with the broken ones, never installed.
swimcont_add_model(swimcont_model_gated_duffing NAME gated_duffing SOURCES gated_duffing.cpp TEST_ONLY)
set_target_properties(swimcont_model_gated_duffing PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test_plugins)
