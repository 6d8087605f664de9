# Scoring: metrics, regimes, collision warnings, reports and figures, the
# regression gate's comparison. No libsumo.
trajfuse_library(trajfuse_eval PUBLIC trajfuse_formats)
