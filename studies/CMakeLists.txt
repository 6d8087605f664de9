# Studies: sweeps, shards, Slurm scripts, merge, the closed-loop study, the
# `trajfuse run` pipeline and the regression suite. Every simulation runs as a
# child `trajfuse` process, so nothing here links libsumo.
trajfuse_library(trajfuse_studies PUBLIC trajfuse_closedloop trajfuse_eval trajfuse_scenario)
