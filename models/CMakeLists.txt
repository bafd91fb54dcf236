# models: plugins, one folder each. A plugin sees the model ABI and SDK headers only.
add_subdirectory(nlink)
add_subdirectory(duffing)
add_subdirectory(linear_oscillator)
add_subdirectory(failing_oscillator)
add_subdirectory(magnetic)
if(SWIMCONT_BUILD_TESTS)
  add_subdirectory(broken_plugins)
endif()
