# The closed loop. trajfuse_closedloop is the pure part (config, ego
# controller and planner, per-tick decision and bookkeeping, run-folder
# output, oracle truth and fixed point), which the studies read without
# SUMO; trajfuse_closedloop_sumo is the loop that drives libsumo and the
# replay built on it, and `trajfuse live` (live.cpp, on sim/run.hpp's run).
set(TRAJFUSE_CLOSEDLOOP_SUMO_SOURCES closed_loop.cpp closed_loop_replay.cpp live.cpp)
trajfuse_library(trajfuse_closedloop EXCLUDE ${TRAJFUSE_CLOSEDLOOP_SUMO_SOURCES}
  PUBLIC trajfuse_eval trajfuse_scenario)
if(TRAJFUSE_WITH_SUMO)
  list(TRANSFORM TRAJFUSE_CLOSEDLOOP_SUMO_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  trajfuse_library(trajfuse_closedloop_sumo SOURCES ${TRAJFUSE_CLOSEDLOOP_SUMO_SOURCES}
    PUBLIC trajfuse_closedloop trajfuse_sim)
endif()
