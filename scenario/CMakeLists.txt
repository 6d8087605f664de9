# The scenario language: value type, strict YAML, --set overrides, built-in
# families as SUMO plain XML, and the compiler to SUMO inputs (netconvert as a
# child process). No libsumo: studies validate scenarios without SUMO.
trajfuse_library(trajfuse_scenario PUBLIC trajfuse_formats trajfuse_common)
