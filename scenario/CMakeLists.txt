# The scenario language: value type, strict YAML, --set overrides, built-in
# families as SUMO plain XML, and the compiler to SUMO inputs (netconvert as a
# child process). No libsumo: studies validate scenarios without SUMO.
trajfuse_library(trajfuse_scenario PUBLIC trajfuse_formats trajfuse_common)
# Unity builds (the fuzz build, Makefile) merge sources into one translation
# unit; these repeat a file-local helper of another source (issue 18, one of
# each: number formatting, whole-millisecond checks), so they stay apart.
set_source_files_properties(routes_writer.cpp sim_config.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
