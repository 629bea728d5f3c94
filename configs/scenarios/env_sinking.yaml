# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking).
# Before (the thesis' controller on this code: no guidance, fixed gains, no braking, no manoeuvre gate):
#   contact 0.0 s, clearance 223.4 m, altitude RMS None m, speed RMS error 0.016 m/s, fore planes saturated 17.0 s, first failsafe depth_loss.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_sinking
description: '150 kg taken on at 1 kg/s at 200 m, beyond the VBS: depth loss, the VBS blows, then the 120 kg drop weight goes'
duration_s: 600.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 200.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  vehicle:
    payload:
    - {name: cable, mass: 0.0, volume_l: 0.0, position: [0.0, 0.0, 0.0]}
    - {name: drop_weight, mass: 120.0, volume_l: 0.0, position: [0.0, 0.0, 0.1]}
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 1000.0}
autopilot:
  vbs: {strategy: coupled}
  failsafe:
    drop_weight: {enabled: true, no_ascent_s: 60.0, min_ascent_m: 2.0}
command: {mode: depth, depth: 200.0, heading_deg: 0.0, speed: 1.5}
events:
- {t: 60.0, type: payload_rate, name: cable, rate: 1.0}
- {t: 210.0, type: payload_rate, name: cable, rate: 0.0}
checks:
  # timing budgets, on the autopilot's CPU time in lockstep (as the other scenarios)
  - {metric: overruns, kind: max, limit: 50}
  - {metric: task_mode_p99_us, kind: max, limit: 1000.0}
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  # measured 0.016 m/s before issue 36's unload; now the speed assist takes the vehicle to 2 m/s
  # while the VBS empties at its full rate (0.176 m/s RMS to the first failsafe): the bound is that
  # speed-up, not a loss of speed control
  - {metric: speed_rms_err_mps, kind: max, limit: 0.25}
  - {metric: energy_total_kj, kind: max, limit: 115.9}   # measured 99.9 kJ, +15 % +1
  # the chain: depth loss 74 s after the gain began (12.5 m too deep by then), the VBS blows, the
  # ascent stalls for 60 s, the drop weight goes, the vehicle surfaces
  - {metric: failsafe_first, kind: equals, value: depth_loss}   # at 134.2 s
  - {metric: failsafe_first_s, kind: max, limit: 140.0}
  - {metric: depth_max_err_m, kind: max, limit: 15.0}   # measured 12.5 m before the failsafe surfaced it
  - {metric: drop_weight_released_s, kind: max, limit: 200.0}   # measured 194.2 s
  - {metric: surfaced_t_s, kind: max, limit: 580.0}   # measured 543.0 s
  - {metric: final_mode, kind: equals, value: surface}
