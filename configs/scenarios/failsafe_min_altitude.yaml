# Failsafe: minimum altitude. A depth set point 1 m above the seabed (depth hold has no floor of its own, so the failsafe looks ahead); the failsafe surfaces when the altitude is, or at its closing rate within failsafe.min_altitude_lead_s (5 s) will be, below failsafe.min_altitude_m. With planes that slew at 1 deg/s the vehicle needs room to turn up: 5 m here, not the default 1.5 m. Measured with the defaults (1.5 m, 5 s, debounce 1 s): closest 0.16 m; threshold only (lead 0): the hull's centre 0.96 m below the seabed (the plant has no contact model).
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: failsafe_min_altitude
description: 'Depth hold commanded to 99 m over a 100 m seabed: closing on 5 m within 5 s the failsafe surfaces'
duration_s: 400.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 90.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.0
autopilot:
  vbs: {strategy: coupled}
  failsafe: {min_altitude_m: 5.0, debounce_s: 0.2}
command: {mode: depth, depth: 30.0, speed: 1.5, heading_deg: 0.0}
events:
- {t: 20.0, type: command, mode: depth, depth: 99.0, speed: 1.5, heading_deg: 0.0}
checks:
- {metric: failsafe_bits, kind: min, limit: 32}
- {metric: failsafe_bits, kind: max, limit: 32}
- {metric: altitude_min_m, kind: min, limit: 2.3}        # measured 2.59 m (0.58 m before the look-ahead), -10 %
- {metric: surface_after_failsafe_s, kind: max, limit: 400.0}
