# core: model ABI wrapper, plugin loader, ODE integration, collocation, sparse Newton,
# Floquet multipliers. Knows nothing of swimmers; depends on no other swimcont layer.
file(GLOB SWIMCONT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(swimcont_core STATIC ${SWIMCONT_CORE_SOURCES})
find_package(Threads REQUIRED)  # core/thread_pool.cpp
target_include_directories(swimcont_core PUBLIC ${PROJECT_SOURCE_DIR} ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(swimcont_core PUBLIC swimcont_sdk Eigen3::Eigen Boost::headers spdlog::spdlog
  ${KLU_LIBRARY} ${UMFPACK_LIBRARY} ${BTF_LIBRARY} ${AMD_LIBRARY} ${COLAMD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY}
  ${CMAKE_DL_LIBS} Threads::Threads)
target_compile_definitions(swimcont_core PRIVATE
  SWIMCONT_BUILD_PLUGIN_DIR="${SWIMCONT_BUILD_PLUGIN_DIR}"
  SWIMCONT_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${SWIMCONT_PLUGIN_INSTALL_DIR}")
