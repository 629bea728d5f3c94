# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking).
# Before (the thesis' controller on this code: no guidance, fixed gains, no braking, no manoeuvre gate):
#   contact 0.0 s, clearance 4.5 m, altitude RMS 10.92 m, speed RMS error 0.015 m/s, fore planes saturated 313.4 s, first failsafe none.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_slow_climb
description: 10 deg climb at 1.0 m/s, 10 m altitude, coupled VBS (unstable before speed scheduling)
duration_s: 900.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 420.0]
      body_velocity: [1.0, 0.0, 0.0]
      thrust: 31.4
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 430.0}
      - {type: incline, slope_deg: 10.0, start: 150.0, end: 1000000.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 10.0, heading_deg: 0.0, speed: 1.0}
events: []
checks:
  # timing budgets, on the autopilot's CPU time in lockstep (as the other scenarios)
  - {metric: overruns, kind: max, limit: 50}
  - {metric: task_mode_p99_us, kind: max, limit: 1000.0}
  # the envelope's bounds: never on the seabed, never below the altitude floor (3 m)
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}   # measured 8.63 m
  - {metric: altitude_rms_m, kind: max, limit: 0.37}   # measured 0.22 m, +20 % +0.1
  - {metric: speed_rms_err_mps, kind: max, limit: 0.1}   # measured 0.001 m/s; the issue's 0.1 m/s
  - {metric: energy_total_kj, kind: max, limit: 144.2}   # measured 124.5 kJ, +15 % +1
  - {metric: failsafe_first, kind: equals, value: none}
