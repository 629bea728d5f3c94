# Navigation (issue 18): a one-hour lawnmower at 1.5 m/s on DVL dead reckoning alone (bottom lock
# all the way: 80 m over a flat seabed), no fix of any kind, with the mid-grade sensors of
# configs/sensors.yaml (heading bias 0.1 deg, DVL scale 0.2 %, misalignment 0.05 deg, noise).
# Lines north-south, 1000 m long and 400 m apart (the turning circle at 1.5 m/s is ~360 m).
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: nav_dr_lawnmower
description: One hour of lawnmower at 1.5 m/s on DVL dead reckoning, mid-grade sensors, no fixes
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
  - {north: 1100.0, east: 400.0, kind: depth, value: 20.0}
  - {north: 100.0, east: 400.0, kind: depth, value: 20.0}
  - {north: 100.0, east: 800.0, kind: depth, value: 20.0}
  - {north: 1100.0, east: 800.0, kind: depth, value: 20.0}
  - {north: 1100.0, east: 1200.0, kind: depth, value: 20.0}
  - {north: 100.0, east: 1200.0, kind: depth, value: 20.0}
events: []
checks:
  - {metric: overruns, kind: max, limit: 50}
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: failsafe_first, kind: equals, value: none}
  # the issue's target: drift below 0.5 % of the distance travelled, and within the bound the
  # configured sensor errors imply (nav_drift_bound_pct, docs/metrics.md)
  - {metric: nav_drift_pct, kind: max, limit: 0.5}             # measured 0.070 % (3.9 m of 5550 m)
  - {metric: nav_drift_margin_pct, kind: min, limit: 0.0}       # bound 0.464 %: margin 0.394 %
  - {metric: nav_distance_m, kind: min, limit: 5000.0}     # an hour at 1.5 m/s: 5.4 km
