# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking).
# Before (the thesis' controller on this code: no guidance, fixed gains, no braking, no manoeuvre gate):
#   contact 261.04 s, clearance -1.13 m, altitude RMS 0.45 m, speed RMS error 1.295 m/s, fore planes saturated 0.0 s, first failsafe none.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_cliff
description: A 20 m cliff (80 deg) under a 10 m altitude at 1.5 m/s, coupled VBS
duration_s: 400.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 290.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - type: piecewise
        points:
        - [0.0, 300.0]
        - [200.0, 300.0]
        - [203.5, 280.0]
        - [2000.0, 280.0]
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 10.0, heading_deg: 0.0, speed: 1.5}
events: []
checks:
  # timing budgets, on the autopilot's CPU time in lockstep (as the other scenarios)
  - {metric: overruns, kind: max, limit: 50}
  - {metric: task_mode_p99_us, kind: max, limit: 1000.0}
  # the envelope's bounds: never on the seabed, never below the altitude floor (3 m)
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}   # measured 5.83 m
  - {metric: altitude_rms_m, kind: max, limit: 4.36}   # measured 3.55 m, +20 % +0.1
  - {metric: speed_rms_err_mps, kind: max, limit: 0.342}   # measured 0.276 m/s: the guidance slows to 0.8 m/s before the wall, +20 % +0.01
  - {metric: energy_total_kj, kind: max, limit: 145.1}   # measured 125.3 kJ, +15 % +1
  - {metric: failsafe_first, kind: equals, value: none}
