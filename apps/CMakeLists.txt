# apps: the `swimcont` command line. swimcont_app holds everything but main(), so tests can
# call the commands and the config validation directly.
file(GLOB SWIMCONT_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SWIMCONT_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(swimcont_app STATIC ${SWIMCONT_APP_SOURCES})
target_link_libraries(swimcont_app PUBLIC swimcont_continuation swimcont_core yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog)
target_compile_definitions(swimcont_app PUBLIC SWIMCONT_VERSION="${PROJECT_VERSION}"
  SWIMCONT_SHARE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(swimcont main.cpp)
target_link_libraries(swimcont PRIVATE swimcont_app)
install(TARGETS swimcont RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# CLI11 is header only; link its target when Debian's package provides one.
if(TARGET CLI11::CLI11)
  target_link_libraries(swimcont_app PRIVATE CLI11::CLI11)
endif()
