# core: model ABI wrapper, plugin loader, ODE integration, collocation, sparse Newton,
# Floquet multipliers. Knows nothing of swimmers; depends on no other swimcont layer.
file(GLOB SWIMCONT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(swimcont_core STATIC ${SWIMCONT_CORE_SOURCES})
find_package(Threads REQUIRED)  # core/thread_pool.cpp
# Installed, the headers of the library API live in <prefix>/include/swimcont/{core,continuation}
# (the root CMakeLists.txt lists them), found as "core/model.hpp" as in this tree.
target_include_directories(swimcont_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/swimcont>)
# Boost (odeint) is used in the sources only: not a dependency of the installed package.
# SuiteSparse is private (no header of core includes it); the installed static library still
# links it, by the imported target the package finds again (cmake/SwimcontSuiteSparse.cmake).
target_link_libraries(swimcont_core PUBLIC swimcont_sdk Eigen3::Eigen $<BUILD_INTERFACE:Boost::headers> spdlog::spdlog
  ${CMAKE_DL_LIBS} Threads::Threads PRIVATE swimcont::suitesparse)
target_compile_definitions(swimcont_core PRIVATE
  SWIMCONT_BUILD_PLUGIN_DIR="${SWIMCONT_BUILD_PLUGIN_DIR}"
  SWIMCONT_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${SWIMCONT_PLUGIN_INSTALL_DIR}")
set_target_properties(swimcont_core PROPERTIES EXPORT_NAME core)
