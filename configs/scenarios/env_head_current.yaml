# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking).
# Before (the thesis' controller on this code: no guidance, fixed gains, no braking, no manoeuvre gate):
#   contact 0.0 s, clearance 0.75 m, altitude RMS 1.97 m, speed RMS error 0.008 m/s, fore planes saturated 3.6 s, first failsafe none.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_head_current
description: 20 deg rise at 1.5 m/s into a 0.3 m/s head current, coupled VBS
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
      - {type: incline, slope_deg: 20.0, start: 150.0, end: 315.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 8.0, heading_deg: 0.0, speed: 1.5}
events:
- t: 0.0
  type: current
  ned: [-0.3, 0.0, 0.0]
checks:
  # timing budgets, on the autopilot's CPU time in lockstep (as the other scenarios)
  - {metric: overruns, kind: max, limit: 50}
  - {metric: task_mode_p99_us, kind: max, limit: 1000.0}
  # the envelope's bounds: never on the seabed, never below the altitude floor (3 m)
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}   # measured 6.21 m
  - {metric: altitude_rms_m, kind: max, limit: 0.44}   # measured 0.28 m, +20 % +0.1
  - {metric: speed_rms_err_mps, kind: max, limit: 0.1}   # measured 0.002 m/s; the issue's 0.1 m/s
  - {metric: energy_total_kj, kind: max, limit: 196.8}   # measured 170.2 kJ, +15 % +1
  - {metric: failsafe_first, kind: equals, value: none}
