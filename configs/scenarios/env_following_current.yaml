# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking).
# Before (the thesis' controller on this code: no guidance, fixed gains, no braking, no manoeuvre gate):
#   contact 220.82 s, clearance -0.04 m, altitude RMS 5.89 m, speed RMS error 0.284 m/s, fore planes saturated 84.1 s, first failsafe min_altitude.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_following_current
description: '20 deg fall at 1.5 m/s with a 0.3 m/s following current, coupled VBS (the guard touches here, see docs/guidance.md)'
duration_s: 500.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 292.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 300.0}
      - {type: incline, slope_deg: -20.0, start: 150.0, end: 315.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 8.0, heading_deg: 0.0, speed: 1.5}
events:
- t: 0.0
  type: current
  ned: [0.3, 0.0, 0.0]
checks:
  # timing budgets, on the autopilot's CPU time in lockstep (as the other scenarios)
  - {metric: overruns, kind: max, limit: 50}
  - {metric: task_mode_p99_us, kind: max, limit: 1000.0}
  # the envelope's bounds: never on the seabed, never below the altitude floor (3 m)
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}   # measured 4.44 m
  - {metric: altitude_rms_m, kind: max, limit: 7.29}   # measured 5.99 m, +20 % +0.1
  - {metric: speed_rms_err_mps, kind: max, limit: 0.1}   # measured 0.005 m/s; the issue's 0.1 m/s
  - {metric: energy_total_kj, kind: max, limit: 233.3}   # measured 202.0 kJ, +15 % +1
  - {metric: failsafe_first, kind: equals, value: none}
