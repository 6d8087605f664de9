# The urban_grid family with noisy histories (0.2 m) and occasional dropped
# observations; futures stay exact. Unlisted keys keep the family's defaults.
name: urban_grid_noisy
family: urban_grid
description: "urban grid with 0.2 m position noise and 5 % dropped observations"
perception:
  position_sigma: 0.2
  drop_probability: 0.05
  latency: 0.0
