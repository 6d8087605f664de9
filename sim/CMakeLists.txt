# The SUMO harness: libsumo session, scenarios, recorder, closed loop, sweeps.
file(GLOB TRAJFUSE_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(TRAJFUSE_SIM_SOURCES)
  add_library(trajfuse_sim ${TRAJFUSE_SIM_SOURCES})
  target_link_libraries(trajfuse_sim PUBLIC trajfuse_eval trajfuse_predictor SUMO::libsumocpp
    PRIVATE yaml-cpp trajfuse_warnings)
else()
  add_library(trajfuse_sim INTERFACE)
  target_link_libraries(trajfuse_sim INTERFACE trajfuse_eval SUMO::libsumocpp)
endif()
