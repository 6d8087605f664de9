# A one-lane road where a queue forms behind an ego whose speed is scripted
# (ego.speed_profile: random braking, hard stops, accelerations), so the
# followers' next 3 s depend on what the ego will do: the data for the
# ego-future ablation of issue #5 (docs/baselines.md, "The ego future").
# Only the targets within ego.sample_radius of the ego become samples.
name: ego_platoon
family: highway
description: "one-lane road, a platoon behind an ego with a scripted stop-and-go speed"
duration: 300            # s recorded
warmup: 40               # s; the ego enters at 5 s, its queue builds up meanwhile

road:
  length: 9000           # m: the ego stays on the road for the whole run
  lanes: 1               # no overtaking: every follower is bound by the ego
  speed_limit: 27.78     # m/s (100 km/h)

traffic:
  demand: 1400           # vehicles per hour entering
  truck_share: 0.0
  speed_dev: 0.1

stressors:
  drivers: {sigma: 0.3, tau: 1.0}
  hard_braking: {rate: 0.0}
  acceleration_bursts: {rate: 0.0}
  cut_ins: {rate: 0.0}

ego:
  id: ego
  depart: 5.0
  speed_profile:
    speed: [5.0, 25.0]   # m/s, target of a moving phase
    stop_share: 0.2      # share of phases that stop the ego
    accel: [1.0, 2.5]    # m/s^2 speeding up
    decel: [1.0, 7.0]    # m/s^2 slowing down (beyond 4.5: harder than SUMO's comfortable braking)
    hold: [1.0, 6.0]     # s a target is held
  sample_radius: 80.0    # m: samples of targets this close to the ego only
