# The highway family as a perception stack would see it: the histories of
# every sample and neighbour carry Gaussian position noise (the futures used
# for scoring stay exact). Everything not listed keeps the family's default
# (scenarios/highway.yaml).
name: highway_noisy
family: highway
description: "highway with 0.2 m position noise on the recorded histories"
perception:
  position_sigma: 0.2    # m, on x and y independently
  drop_probability: 0.0
  latency: 0.0
