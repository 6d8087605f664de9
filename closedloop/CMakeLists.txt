# The closed loop. trajfuse_closedloop is the pure part (config, ego
# controller and planner, run-folder output, oracle truth), which the studies
# read without SUMO; trajfuse_closedloop_sumo is the loop that drives libsumo.
trajfuse_library(trajfuse_closedloop EXCLUDE closed_loop.cpp PUBLIC trajfuse_eval trajfuse_scenario)
if(TRAJFUSE_WITH_SUMO)
  trajfuse_library(trajfuse_closedloop_sumo SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop.cpp
    PUBLIC trajfuse_closedloop trajfuse_sim)
endif()
