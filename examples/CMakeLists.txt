# Examples are regression tests: each examples/<name>.yaml with an expected file beside it
# (<name>.expected.json) is run by ctest through tests/check_example.py (see docs/user-guide.md).
file(GLOB SWIMCONT_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.yaml)
find_package(Python3 COMPONENTS Interpreter REQUIRED)
foreach(example ${SWIMCONT_EXAMPLES})
  get_filename_component(name ${example} NAME_WE)
  set(expected ${CMAKE_CURRENT_SOURCE_DIR}/${name}.expected.json)
  if(EXISTS ${expected})
    add_test(NAME example.${name}
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/check_example.py
              $<TARGET_FILE:swimcont> ${example} ${expected} ${CMAKE_CURRENT_BINARY_DIR}/out/${name})
    set_tests_properties(example.${name} PROPERTIES TIMEOUT 1200)
  endif()
endforeach()
