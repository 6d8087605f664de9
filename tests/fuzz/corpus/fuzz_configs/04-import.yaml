# trajfuse import nuscenes|csv: recorded data -> samples (docs/datasets.md).
# Units: metres, seconds, radians. Every key is optional; an unknown key is an
# error.
windows:                    # tracks -> samples (method.md section 1), as in configs/sim.yaml
  dt: 0.5                   # s between sample points (nuScenes key frames are 2 Hz)
  history: 8                # H points, oldest first, the last is "now"
  horizon: 6                # T future points
  stride: 0.5               # s between consecutive windows of one agent
  neighbors:
    radius: 50.0            # m, other agents this close at "now" are neighbours
    history: 8              # points of each neighbour's history, at most
  regime:                   # method.md section 9, labelled from the truth
    stationary_speed: 0.5   # m/s
    min_heading_step: 0.10  # m
    turn_threshold: 0.26    # rad
    accel_threshold: 0.5    # m/s^2

nuscenes:
  keyframe_period: 0.5      # s; key frame k of a scene (0-based, from first_sample_token) is at t = k * this
  agents:                   # VEHICLE agents as Trajectron++'s process_data.py selects them
    vehicle_category: vehicle                        # category name must contain this
    excluded_category_words: [bicycle, motorcycle]   # ... and none of these
    excluded_attributes: [vehicle.parked]            # an annotation with any of these is dropped
  ego:
    channel: LIDAR_TOP      # the key frame's sample_data on this channel gives the ego pose
    agent: ego              # agent id of the ego's track (a neighbour, never a target)
    length: 4.084           # m, the ego's footprint for collision warnings
    width: 1.730            # m
  held_out:                 # scene-level carve of train for checkpoint selection (docs/datasets.md)
    fraction: 0.1           # round-half-up(fraction * listed train scenes) scenes
    seed: 0

csv:                        # generic recorded tracks; defaults read INTERACTION-style files
  columns:                  # quantity: input column name ("" = the file has none)
    scene: ""               # without it all rows are one scene (--scene, else the file name)
    agent: track_id
    time: timestamp_ms
    x: x
    y: y
    heading: psi_rad
    speed: ""               # without it, |(vx, vy)| when both are mapped
    vx: vx
    vy: vy
    length: length
    width: width
    type: agent_type
  time_unit: ms             # ms or s
  max_gap_periods: 1.5      # rows further apart than this many periods (1/--rate) are a gap
  types: []                 # agent types kept; [] keeps all (INTERACTION vehicles: [car])
