# Issue 36 target: 180 -> 120 m at 0.8 m/s in a mission with turns, coupled VBS (the depth change of
# low_depth_change.yaml flown on waypoint legs: the heading must turn while the planes and the VBS
# climb). Schema: configs/schema/scenario.yaml.
name: low_depth_change_mission
description: "180 -> 120 m at 0.8 m/s on a mission with two 90 deg turns, coupled VBS"
duration_s: 1800.0
plant:
  plant: {initial: {position_ned: [0.0, 0.0, 180.0], body_velocity: [0.8, 0.0, 0.0], thrust: 20.0}}
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
        - {type: flat, depth: 400.0}
autopilot:
  vbs: {strategy: coupled}
  # deep water: water track only, a current never observed (as env_mission_dive)
  failsafe: {nav: {sigma_max_m: 0.0}}
command: {mode: mission, speed: 0.8}
events: []
mission:
- {north: 300.0, east: 0.0, kind: depth, value: 120.0, speed: 0.8}
- {north: 300.0, east: 400.0, kind: depth, value: 120.0, speed: 0.8}
- {north: 700.0, east: 400.0, kind: depth, value: 120.0, speed: 0.8}
checks:
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: failsafe_first, kind: equals, value: none}
  # every item's leg ended with the item acquired; item 0's corner is turned 89 m before it (the fly-by
  # turn anticipation, issue 37) at 263 s, 3.3 m above its depth (the change still under way): acquired,
  # not "reached" within mission_tolerance_m (2 of 3 reached; the corner flown to, 355 s, had 3 of 3)
  - {metric: items_acquired, kind: min, limit: 3}
  - {metric: items_missed, kind: equals, value: 0}
  - {metric: depth_after_arrive_max_err_m, kind: max, limit: 2.0}  # the issue's 2 m
  - {metric: depth_arrive_s, kind: max, limit: 400.0}
