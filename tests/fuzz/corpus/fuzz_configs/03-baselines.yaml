# Baseline predictors (the C_0 that fusion improves). Pick one by name with
# `trajfuse predict --predictor NAME`; command-line options override these.
cv: {}                    # constant velocity from the last two history points
file:
  path: ""                # predictions JSONL of an outside predictor, keyed by sample id
context_net:
  checkpoint: ""          # trained built-in baseline (trajfuse train-baseline)
external:
  command: ""             # a process speaking docs/external_predictor.md on stdin/stdout
  timeout_s: 5.0          # per tick
  startup_timeout_s: 20.0 # for the handshake
