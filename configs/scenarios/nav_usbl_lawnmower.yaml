# Navigation (issue 18): the lawnmower of nav_dr_lawnmower with a support vessel's USBL fix every
# 10 s over the acoustic link (noise 0.5 % of the slant range, at least 0.3 m, per axis; 5 %
# dropouts; the acoustic travel time and 1 s of processing as latency). The vessel stands over the
# middle of the survey. Twenty minutes: with fixes the error no longer grows with time, and the
# error over the last third (nav_error_rms_late_m) says so beside the whole run's.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: nav_usbl_lawnmower
description: Lawnmower at 1.5 m/s on DVL dead reckoning with USBL fixes every 10 s
duration_s: 1200.0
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
  sensors:
    usbl: {enabled: true, interval_s: 10.0, ship_ned: [600.0, 600.0, 0.0]}
command: {mode: mission, speed: 1.5}
mission:
  - {north: 100.0, east: 0.0, kind: depth, value: 20.0}
  - {north: 1100.0, east: 0.0, kind: depth, value: 20.0}
  - {north: 1100.0, east: 400.0, kind: depth, value: 20.0}
  - {north: 100.0, east: 400.0, kind: depth, value: 20.0}
  - {north: 100.0, east: 800.0, kind: depth, value: 20.0}
  - {north: 1100.0, east: 800.0, kind: depth, value: 20.0}
events: []
checks:
  - {metric: overruns, kind: max, limit: 50}
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: failsafe_first, kind: equals, value: none}
  # the issue's target: below 3 m RMS whatever the time
  - {metric: nav_error_rms_m, kind: max, limit: 3.0}        # measured 1.05 m
  - {metric: nav_error_rms_late_m, kind: max, limit: 3.0}   # measured 0.73 m
