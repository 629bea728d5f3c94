# Missions (issue 37): a 5.7 km lawnmower in a 0.35 m/s cross current, lines 1000 m long and 300 m
# apart, on dead reckoning with a 2 min DVL gap (water track only) and no fixes. With the radius
# test alone a waypoint passed outside the close-enough radius was never taken and the vehicle
# followed the leg's extension for kilometres (2 of 8 items, 3.4 km off the line). Along-track
# sequencing ends each leg where its end is passed; turn anticipation (waypoints.turn_radius_lengths,
# 12: 89 m) starts each turn where the next leg can be joined, and the waypoint is reached by it.
# The turn onto each return line overshoots it (this plant's 180 deg transfer is ~290 m at 1.5
# m/s, and the current carries the vehicle 0.35 m/s downstream through a ~300 s turn): the lines
# are judged beyond a 300 m run-in.
# Schema: configs/schema/scenario.yaml.
name: mission_lawnmower_current
description: Lawnmower, lines 300 m apart, 0.35 m/s cross current at 1.5 m/s, a 2 min DVL gap
duration_s: 3600.0
line_run_in_m: 300.0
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
  - {t: 1200.0, type: sonar_range, sonar: dvl, range: 0.5}     # a 2 min gap in bottom lock (on line 3) ...
  - {t: 1320.0, type: sonar_range, sonar: dvl, range: 150.0}   # ... and back
checks:
  - {metric: failsafe_first, kind: equals, value: none}
  - {metric: final_mode, kind: equals, value: surface}         # the mission ended (every leg), its end action
  - {metric: items_acquired, kind: equals, value: 8}           # every item reached (radius alone: 2)
  - {metric: items_missed, kind: equals, value: 0}
  - {metric: leg_overrun_max_m, kind: max, limit: 0.0}         # no leg followed past its end
  - {metric: nav_distance_m, kind: min, limit: 5000.0}
  - {metric: nav_water_track_s, kind: min, limit: 110.0}       # the gap was flown
  - {metric: cross_track_max_m, kind: max, limit: 120.0}       # the turn onto a return line (radius alone: 3360 m)
  - {metric: line_max_m, kind: max, limit: 20.0}               # on the four survey lines beyond the run-in
