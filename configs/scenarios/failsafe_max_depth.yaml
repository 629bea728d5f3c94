# Failsafe: maximum depth, and the drop weight as the last resort. The vehicle carries a 60 kg drop weight (trimmed neutral with it) and takes on 60 kg more; the planes and the VBS cannot hold it, it sinks past failsafe.max_depth_m = 45 m, the emergency surface cannot lift 120 kg extra, the ascent stalls and the weight goes.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: failsafe_max_depth
description: '60 kg taken on over 120 s at 30 m: too heavy for the planes and the VBS; beyond 45 m the failsafe
  surfaces and, the ascent stalling, drops the weight'
duration_s: 900.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 30.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.0
  vehicle:
    payload:
    - name: cable
      mass: 0.0
      volume_l: 0.0
      position: [0.0, 0.0, 0.0]
    - name: drop_weight
      mass: 60.0
      volume_l: 0.0
      position: [0.0, 0.0, 0.1]
autopilot:
  vbs: {strategy: coupled}
  # the failsafe chain is what this tests: with the speed assist, the VBS emptying at its full rate
  # (vbs.trim.unload_frac) and the planes at 2 m/s hold the 60 kg (issue 36), and nothing fails
  speed_assist: {enabled: false}
  failsafe:
    max_depth_m: 45.0
    drop_weight: {enabled: true, no_ascent_s: 60.0, min_ascent_m: 2.0}
command: {mode: depth, depth: 30.0, speed: 1.5, heading_deg: 0.0}
events:
- {t: 10.0, type: payload_rate, name: cable, rate: 0.5}
- {t: 130.0, type: payload_rate, name: cable, rate: 0.0}
checks:
- {metric: failsafe_bits, kind: min, limit: 16}
- {metric: failsafe_first_s, kind: max, limit: 400.0}
- {metric: drop_weight_released_s, kind: max, limit: 800.0}
- {metric: surface_after_failsafe_s, kind: max, limit: 800.0}
