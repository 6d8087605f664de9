# Scoring: metrics, regimes, collision warnings, reports and figures, the
# regression gate's comparison. No libsumo.
trajfuse_library(trajfuse_eval PUBLIC trajfuse_formats)
# The evaluation's JSON cursor (the samples reader's inner loop) is compiled
# on its own: inside a unity batch the same code read samples 5-8 % slower
# (bench/README.md "Session 7: the readers after the unity build").
set_source_files_properties(evaluation_json.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
