# Failsafe: minimum altitude, with the default settings. A depth set point 1 m above the seabed (depth hold has no floor of its own, so the failsafe looks ahead): the failsafe surfaces when the altitude is, or at its closing rate within failsafe.min_altitude_lead_s (12 s) will be, below failsafe.min_altitude_m (1.5 m). With planes that slew at 1 deg/s the vehicle needs room to turn up; measured in this dive at 0.6 m/s, the hull's lowest point came within: lead 12 s +1.46 m, 10 s +0.26 m; with 8 s, 5 s or the threshold alone it hit the bottom (on it 16, 15, 21 s, pushed back with up to 5.5, 8.0, 9.9 kN; without the plant's contact force it would have gone 0.52, 1.31, 2.32 m into it).
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: failsafe_min_altitude
description: 'Depth hold commanded to 99 m over a 100 m seabed: closing on 1.5 m within 12 s the failsafe surfaces'
duration_s: 400.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 90.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.0
autopilot:
  vbs: {strategy: coupled}
  # commanded into the seabed on purpose: the terrain guard of depth holds off (it would keep the
  # vehicle 5 m over it, and this scenario is the last line's: the failsafe, the contact model)
  terrain: {depth_guard_m: 0.0}
command: {mode: depth, depth: 30.0, speed: 1.5, heading_deg: 0.0}
events:
- {t: 20.0, type: command, mode: depth, depth: 99.0, speed: 1.5, heading_deg: 0.0}
checks:
- {metric: failsafe_bits, kind: min, limit: 32}
- {metric: failsafe_bits, kind: max, limit: 32}
- {metric: altitude_min_m, kind: min, limit: 2.6}        # measured 2.89 m, -10 %
- {metric: seabed_clearance_min_m, kind: min, limit: 1.3}  # measured 1.46 m, -10 %
- {metric: seabed_contact_s, kind: max, limit: 0.0}
- {metric: surface_after_failsafe_s, kind: max, limit: 400.0}
