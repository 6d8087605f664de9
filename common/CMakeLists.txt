# Pieces every non-predictor library shares: child processes (timeouts,
# process-group kill), SHA-256. No libsumo.
trajfuse_library(trajfuse_common PUBLIC trajfuse_predictor)
