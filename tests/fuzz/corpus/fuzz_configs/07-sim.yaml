# The SUMO harness (scenario/sim_config.hpp): what every scenario shares.
# Scenario-specific parameters live in scenarios/*.yaml.

sumo:
  step_length: 0.1          # s, SUMO's simulation step (--step-length)
  home: /usr/share/sumo     # SUMO_HOME used when the environment sets none
  lane_change_duration: 3.0 # s a lane change takes (--lanechange.duration); 0 = instant

recording:
  period: 0.5               # s between recorded points (2 Hz); a whole number of steps

windows:                    # tracks -> samples (method.md section 1)
  dt: 0.5                   # s between sample points; a whole number of recording periods
  history: 8                # H points, oldest first, the last is "now"
  horizon: 6                # T future points
  stride: 0.5               # s between consecutive windows of one agent
  neighbors:
    radius: 50.0            # m, other vehicles this close at "now" are neighbours
    history: 8              # points of each neighbour's history, at most
  regime:                   # method.md section 9, labelled from the truth
    stationary_speed: 0.5   # m/s
    min_heading_step: 0.10  # m
    turn_threshold: 0.26    # rad
    accel_threshold: 0.5    # m/s^2

map:                        # lane centrelines in each sample's "map"
  range: 50.0               # m ahead of the vehicle along every successor lane
  point_spacing: 2.0        # m between centreline points
