# The SUMO harness: the libsumo session, one run (warm-up, stressors, ego,
# recorder), the lane graph, `trajfuse simulate`.
trajfuse_library(trajfuse_sim PUBLIC trajfuse_scenario SUMO::libsumocpp)
