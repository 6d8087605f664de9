# Studies: sweeps, shards, Slurm scripts, merge, the closed-loop study, the
# `trajfuse run` pipeline and the regression suite. Every simulation runs as a
# child `trajfuse` process, so nothing here links libsumo.
trajfuse_library(trajfuse_studies PUBLIC trajfuse_closedloop trajfuse_eval trajfuse_scenario)
# Unity builds (the fuzz build, Makefile) merge sources into one translation
# unit; these repeat a file-local helper of another source (issue 18, one of
# each: number formatting, path joining, YAML line locations), so they stay apart.
set_source_files_properties(stress_report.cpp study_pipeline.cpp sweep_grid.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
