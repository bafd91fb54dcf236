# output: the files of an output folder, written and read in one place (number formats, the
# branch table branches.csv, the labelled orbits profiles/label_<k>.{csv,json}, the reader of a
# whole folder). The command line, the Python module and the sweep runner all go through it.
file(GLOB SWIMCONT_OUTPUT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(swimcont_output STATIC ${SWIMCONT_OUTPUT_SOURCES})
target_link_libraries(swimcont_output PUBLIC swimcont_api swimcont_continuation swimcont_core nlohmann_json::nlohmann_json)
# Installed with the library API (component api): swimcont::output.
set_target_properties(swimcont_output PROPERTIES EXPORT_NAME output)
