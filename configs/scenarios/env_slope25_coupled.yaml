# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking).
# Before (the thesis' controller on this code: no guidance, fixed gains, no braking, no manoeuvre gate):
#   contact 0.7 s, clearance -0.08 m, altitude RMS 2.03 m, speed RMS error 0.09 m/s, fore planes saturated 0.0 s, first failsafe min_altitude.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_slope25_coupled
description: 25 deg rise of 90 m at 2 m/s and 8 m altitude, VBS coupled (the issue's touching case)
duration_s: 400.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 292.0]
      body_velocity: [2.0, 0.0, 0.0]
      thrust: 125.6
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 300.0}
      - {type: incline, slope_deg: 25.0, start: 150.0, end: 343.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 8.0, heading_deg: 0.0, speed: 2.0}
events: []
checks:
  # timing budgets, on the autopilot's CPU time in lockstep (as the other scenarios)
  - {metric: overruns, kind: max, limit: 50}
  - {metric: task_mode_p99_us, kind: max, limit: 1000.0}
  # the envelope's bounds: never on the seabed, never below the altitude floor (3 m)
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}   # measured 6.13 m
  - {metric: altitude_rms_m, kind: max, limit: 1.15}   # measured 0.88 m, +20 % +0.1
  - {metric: speed_rms_err_mps, kind: max, limit: 0.1}   # measured 0.006 m/s; the issue's 0.1 m/s
  - {metric: energy_total_kj, kind: max, limit: 252.0}   # measured 218.3 kJ, +15 % +1
  - {metric: failsafe_first, kind: equals, value: none}
