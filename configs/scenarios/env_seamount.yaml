# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking).
# Before (the thesis' controller on this code: no guidance, fixed gains, no braking, no manoeuvre gate):
#   contact 0.62 s, clearance -0.01 m, altitude RMS 1.95 m, speed RMS error 0.006 m/s, fore planes saturated 0.0 s, first failsafe min_altitude.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_seamount
description: A seamount 60 m high (20 deg flanks) at 1.5 m/s and 8 m altitude, guard VBS
duration_s: 600.0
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
      - type: piecewise
        points:
        - [0.0, 300.0]
        - [200.0, 300.0]
        - [365.0, 240.0]
        - [400.0, 240.0]
        - [565.0, 300.0]
        - [3000.0, 300.0]
autopilot:
  vbs: {strategy: guard}
command: {mode: altitude, altitude: 8.0, heading_deg: 0.0, speed: 1.5}
events: []
checks:
  # timing budgets, on the autopilot's CPU time in lockstep (as the other scenarios)
  - {metric: overruns, kind: max, limit: 50}
  - {metric: task_mode_p99_us, kind: max, limit: 1000.0}
  # the envelope's bounds: never on the seabed, never below the altitude floor (3 m)
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}   # measured 5.77 m
  - {metric: altitude_rms_m, kind: max, limit: 1.23}   # measured 0.94 m, +20 % +0.1 (5.08 m with 15 deg dives)
  # measured 0.136 m/s (0.003 with 15 deg dives): since dives go to 25 deg at 1.5 m/s, the guidance
  # slows to 0.8 m/s for 12 s to pull out at the foot of the back flank (a note says so). That is a
  # decision, not speed control failing; the limit is the measured value +20 % +0.04
  - {metric: speed_rms_err_mps, kind: max, limit: 0.2}
  - {metric: energy_total_kj, kind: max, limit: 145.6}   # measured 125.8 kJ, +15 % +1
  - {metric: failsafe_first, kind: equals, value: none}
