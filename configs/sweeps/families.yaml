# A realistic study grid (docs/sweeps.md): every built-in family, two levels
# of injected hard braking, seeds 1-4, 150 s recorded each: 48 runs of
# `trajfuse simulate`, about what the README's first study records. On a
# cluster: `trajfuse sweep --config configs/sweeps/families.yaml --emit slurm --out DIR`.
format: trajfuse.sweep-config/1
name: families
command: simulate
scenarios:
  highway: ../../scenarios/highway.yaml
  stop_and_go: ../../scenarios/stop_and_go.yaml
  onramp_merge: ../../scenarios/onramp_merge.yaml
  urban_grid: ../../scenarios/urban_grid.yaml
  curves: ../../scenarios/curves.yaml
  roundabout: ../../scenarios/roundabout.yaml
parameters:
  stressors.hard_braking.rate: [10, 30]   # events per vehicle-hour
seeds: "1..4"
args: [--duration, "150"]
job:
  timeout: 3600
  retries: 1
summary:
  samples: counts.samples
  vehicles: counts.vehicles
  cv: counts.regimes.counts.cv
  accel: counts.regimes.counts.accel
  decel: counts.regimes.counts.decel
  left: counts.regimes.counts.left
  right: counts.regimes.counts.right
  stationary: counts.regimes.counts.stationary
  collisions: events.collisions
  teleports: events.teleports
slurm:
  shards: 8
  cpus_per_task: 4
  mem: 8G
  time: "04:00:00"
  partition: ""
  account: ""
  merge_mem: 1G
  merge_time: "00:15:00"
