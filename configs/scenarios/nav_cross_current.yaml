# Navigation (issue 18): survey lines in a 0.3 m/s cross current (east, across lines that run
# north-south). Integral line of sight (waypoints.guidance ilos, the default) takes up the crab
# angle (11.5 deg at 1.5 m/s); line_rms_m is the true track's distance from each line beyond its
# first 200 m (the turn onto it). Mid-grade sensors, bottom lock, no fixes.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: nav_cross_current
description: Lawnmower lines held in a 0.3 m/s cross current
duration_s: 1900.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 20.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    current_ned: [0.0, 0.3, 0.0]
    seabed:
      components:
      - {type: flat, depth: 100.0}
command: {mode: mission, speed: 1.5}
mission:
  - {north: 100.0, east: 0.0, kind: depth, value: 20.0}
  - {north: 1100.0, east: 0.0, kind: depth, value: 20.0}
  - {north: 1100.0, east: 400.0, kind: depth, value: 20.0}
  - {north: 100.0, east: 400.0, kind: depth, value: 20.0}
events: []
checks:
  - {metric: overruns, kind: max, limit: 50}
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: failsafe_first, kind: equals, value: none}
  - {metric: line_rms_m, kind: max, limit: 5.0}             # the issue's target (measured 2.63 m)
  - {metric: items_reached, kind: min, limit: 4}
