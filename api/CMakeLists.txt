# api: the library API of include/swimcont/swimcont.hpp, what every front end calls (the
# command line in apps/, the Python module, the sweep runner). Depends on continuation and core.
file(GLOB SWIMCONT_API_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(swimcont_api STATIC ${SWIMCONT_API_SOURCES})
target_link_libraries(swimcont_api PUBLIC swimcont_continuation swimcont_core)
# Installed as swimcont::api (with core and continuation): what an out-of-tree program links.
set_target_properties(swimcont_api PROPERTIES EXPORT_NAME api)
