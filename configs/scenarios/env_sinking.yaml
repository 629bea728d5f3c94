# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking).
# Before (the thesis' controller on this code: no guidance, fixed gains, no braking, no manoeuvre gate):
#   contact 0.0 s, clearance 223.4 m, altitude RMS None m, speed RMS error 0.016 m/s, fore planes saturated 17.0 s, first failsafe depth_loss.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_sinking
description: '150 kg taken on at 1 kg/s at 200 m, beyond the VBS: the depth-loss failsafe surfaces'
duration_s: 600.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 200.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 1000.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: depth, depth: 200.0, heading_deg: 0.0, speed: 1.5}
events:
- {t: 60.0, type: payload_rate, name: cable, rate: 1.0}
- {t: 210.0, type: payload_rate, name: cable, rate: 0.0}
checks:
  # timing budgets, on the autopilot's CPU time in lockstep (as the other scenarios)
  - {metric: overruns, kind: max, limit: 50}
  - {metric: task_mode_p99_us, kind: max, limit: 1000.0}
  # the envelope's bounds: never on the seabed, never below the altitude floor (3 m)
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: speed_rms_err_mps, kind: max, limit: 0.1}   # measured 0.016 m/s; the issue's 0.1 m/s
  - {metric: energy_total_kj, kind: max, limit: 82.4}   # measured 70.7 kJ, +15 % +1
  - {metric: failsafe_first, kind: equals, value: depth_loss}   # at 134.0 s, 74 s after the mass gain began
  - {metric: depth_max_err_m, kind: max, limit: 15.0}   # measured 12.6 m before the failsafe surfaced it
  - {metric: final_mode, kind: equals, value: surface}
