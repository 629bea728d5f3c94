# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking).
# Before (the thesis' controller on this code: no guidance, fixed gains, no braking, no manoeuvre gate):
#   contact 0.0 s, clearance 6.57 m, altitude RMS 0.57 m, speed RMS error 0.001 m/s, fore planes saturated 0.0 s, first failsafe none.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_mass_gain
description: 40 kg taken on at 0.1 kg/s over a 10 deg climb at 1.5 m/s, coupled VBS
duration_s: 900.0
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
      - {type: incline, slope_deg: 10.0, start: 300.0, end: 1000000.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 10.0, heading_deg: 0.0, speed: 1.5}
events:
- {t: 50.0, type: payload_rate, name: cable, rate: 0.1}
- {t: 450.0, type: payload_rate, name: cable, rate: 0.0}
checks:
  # timing budgets, on the autopilot's CPU time in lockstep (as the other scenarios)
  - {metric: overruns, kind: max, limit: 50}
  - {metric: task_mode_p99_us, kind: max, limit: 1000.0}
  # the envelope's bounds: never on the seabed, never below the altitude floor (3 m)
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}   # measured 7.62 m
  - {metric: altitude_rms_m, kind: max, limit: 0.41}   # measured 0.26 m, +20 % +0.1
  - {metric: speed_rms_err_mps, kind: max, limit: 0.1}   # measured 0.001 m/s; the issue's 0.1 m/s
  - {metric: energy_total_kj, kind: max, limit: 287.9}   # measured 249.5 kJ, +15 % +1
  - {metric: failsafe_first, kind: equals, value: none}
