# A small sweep for tests and a first try (docs/sweeps.md): 2 scenarios x
# 2 demands x 2 seeds, one combination excluded, one extra job included:
# 7 short `trajfuse simulate` runs of 10 s recorded after a 10 s warm-up.
format: trajfuse.sweep-config/1
name: smoke
command: simulate
scenarios:                      # name: scenario file (relative to this file)
  highway: ../../scenarios/highway.yaml
  curves: ../../scenarios/curves.yaml
parameters:                     # scenario keys (as `simulate --set`), one grid axis each
  traffic.demand: [1500, 3000]
seeds: [1, 2]                   # or "1..4"; each job's seed is its grid value
exclude:                        # grid jobs matching every key of an entry are dropped
  - {scenario: curves, traffic.demand: 3000}
include:                        # extra jobs, added after exclude
  - {scenario: curves, seed: 7, traffic.demand: 800}
args: [--duration, "10", --warmup, "10"]   # passed to every job
job:
  timeout: 300                  # s per attempt
  retries: 1                    # further attempts after a runtime failure or timeout
summary:                        # label: [file.json:]key.path in each job's folder (default manifest.json)
  samples: counts.samples
  vehicles: counts.vehicles
  accel: counts.regimes.counts.accel
  decel: counts.regimes.counts.decel
  left: counts.regimes.counts.left
  right: counts.regimes.counts.right
  collisions: events.collisions
slurm:                          # sweep --emit slurm
  shards: 3
  cpus_per_task: 1
  mem: 1G
  time: "00:10:00"
  partition: ""
  account: ""
  merge_mem: 1G
  merge_time: "00:05:00"
