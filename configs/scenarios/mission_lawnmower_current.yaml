# Missions (issue 37): a lawnmower in a 0.35 m/s cross current, lines 1000 m long and 300 m apart
# (the turning circle at 1.5 m/s is ~360 m: the turn onto a cross leg overshoots it). With the
# radius test alone a waypoint passed outside the close-enough radius was never taken and the
# vehicle followed the leg's extension for kilometres; along-track sequencing ends each leg where
# its end is passed (a missed waypoint: a note), and the survey goes on.
# Schema: configs/schema/scenario.yaml.
name: mission_lawnmower_current
description: Lawnmower, lines 300 m apart, 0.35 m/s cross current at 1.5 m/s
duration_s: 3600.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 20.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    seabed:
      components:
      - {type: flat, depth: 100.0}
command: {mode: mission, speed: 1.5}
mission:
  - {north: 100.0, east: 0.0, kind: depth, value: 20.0}
  - {north: 1100.0, east: 0.0, kind: depth, value: 20.0}
  - {north: 1100.0, east: 300.0, kind: depth, value: 20.0}
  - {north: 100.0, east: 300.0, kind: depth, value: 20.0}
  - {north: 100.0, east: 600.0, kind: depth, value: 20.0}
  - {north: 1100.0, east: 600.0, kind: depth, value: 20.0}
  - {north: 1100.0, east: 900.0, kind: depth, value: 20.0}
  - {north: 100.0, east: 900.0, kind: depth, value: 20.0}
events:
  - {t: 0.0, type: current, ned: [0.0, 0.35, 0.0]}
checks:
  - {metric: failsafe_first, kind: equals, value: none}
  - {metric: final_mode, kind: equals, value: depth}           # the mission ended (every leg ended)
  - {metric: items_acquired, kind: min, limit: 5.0}            # measured 5 (radius alone: 2, then 3.4 km off the line)
  # the three cross legs' ends are passed outside the close-enough radius (a 300 m leg, a ~360 m
  # turning circle; no turn anticipation yet): missed, each a note, the next leg taken
  - {metric: items_missed, kind: max, limit: 3.0}
  - {metric: cross_track_max_m, kind: max, limit: 150.0}       # measured 130 m (radius alone: 3360 m)
  - {metric: line_max_m, kind: max, limit: 15.0}               # on the four survey lines: measured 9.7 m
