# Missions (issue 37): a 5.7 km lawnmower in a 0.35 m/s cross current, lines 1000 m long and 300 m
# apart, on dead reckoning with a 2 min DVL gap (water track only) and no fixes. With the radius
# test alone a waypoint passed outside the close-enough radius was never taken and the vehicle
# followed the leg's extension for kilometres (2 of 8 items, 3.4 km off the line). Along-track
# sequencing ends each leg where its end is passed; turn anticipation (waypoints.turn_radius_lengths,
# 12: 89 m) starts each turn where the next leg can be joined, and the waypoint is reached by it.
# The turn onto each return line overshoots it (this plant's 180 deg transfer is ~290 m at 1.5
# m/s, and the current carries the vehicle 0.35 m/s downstream through a ~300 s turn): the lines
# are judged beyond a 300 m run-in.
# This one surfaces for a GPS fix mid-survey: the navigation failsafe's surface_fix once the
# filter's uncertainty passes 12 m (after the DVL gap), then resumes the mission where it was.
# Schema: configs/schema/scenario.yaml.
name: mission_lawnmower_gps
description: Lawnmower in a 0.35 m/s cross current, a 2 min DVL gap, a surfacing for a GPS fix mid-survey
duration_s: 4200.0
line_run_in_m: 300.0
autopilot:
  failsafe: {nav: {sigma_max_m: 12.0, action: surface_fix, resume: true, fix_sigma_m: 5.0}}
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
  - {metric: failsafe_first, kind: equals, value: nav}          # the surfacing for a fix ...
  - {metric: nav_recoveries, kind: min, limit: 1}             # ... un-latched by it, the survey resumed
  - {metric: final_mode, kind: equals, value: surface}         # the mission ended (every leg), its end action
  - {metric: items_acquired, kind: equals, value: 8}           # every item reached (radius alone: 2)
  - {metric: items_missed, kind: equals, value: 0}
  - {metric: leg_overrun_max_m, kind: max, limit: 0.0}         # no leg followed past its end
  - {metric: nav_distance_m, kind: min, limit: 5000.0}
  - {metric: nav_water_track_s, kind: min, limit: 110.0}       # the gap was flown
  # surfaced at 1897 s 40 m into line 3, 58 s at the surface for the fix, the current carried the
  # vehicle 235 m east of the line: the resumed leg rejoins the line from there (measured 150 m
  # from the mission's lines, 211 m on line 3 beyond its run-in; the line between is not flown
  # again: no rewind to where the survey was left)
  - {metric: cross_track_max_m, kind: max, limit: 165.0}
  - {metric: line_max_m, kind: max, limit: 230.0}
