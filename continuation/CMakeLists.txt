# continuation: pseudo-arclength continuation, test functions, special points, branch
# switching, two-parameter continuation, optimisation. Depends on core only.
file(GLOB SWIMCONT_CONTINUATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SWIMCONT_CONTINUATION_SOURCES)
  add_library(swimcont_continuation STATIC ${SWIMCONT_CONTINUATION_SOURCES})
else()
  add_library(swimcont_continuation INTERFACE)
endif()
if(SWIMCONT_CONTINUATION_SOURCES)
  # Ipopt (gait_optimisation.cpp) stays private: its headers are not part of the interface.
  target_link_libraries(swimcont_continuation PUBLIC swimcont_core PRIVATE PkgConfig::IPOPT)
else()
  target_link_libraries(swimcont_continuation INTERFACE swimcont_core)
endif()
set_target_properties(swimcont_continuation PROPERTIES EXPORT_NAME continuation)
