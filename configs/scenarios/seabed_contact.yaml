# The plant's seabed contact in the loop: the failsafe_min_altitude dive (0.6 m/s onto a 100 m seabed) with the look-ahead off, so the threshold alone (1.5 m) trips too late and the hull hits the bottom. The contact force (environment.yaml: seabed.contact) stops it a few centimetres in; without it (enabled: false) the hull went 2.32 m into the bottom and flew on through it. The planes then lift it off and the vehicle surfaces.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: seabed_contact
description: 'Depth hold commanded to 99 m over a 100 m seabed with no look-ahead: the hull hits the bottom, which holds it, and the failsafe then surfaces'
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
  failsafe: {min_altitude_lead_s: 0.0}
command: {mode: depth, depth: 30.0, speed: 1.5, heading_deg: 0.0}
events:
- {t: 20.0, type: command, mode: depth, depth: 99.0, speed: 1.5, heading_deg: 0.0}
checks:
- {metric: failsafe_bits, kind: min, limit: 32}
- {metric: failsafe_bits, kind: max, limit: 32}
- {metric: seabed_clearance_min_m, kind: min, limit: -0.1}   # measured -0.049 m: the bottom holds it
- {metric: seabed_contact_s, kind: max, limit: 25.0}         # measured 20.9 s
- {metric: seabed_force_max_kn, kind: max, limit: 12.0}      # measured 9.9 kN, +20 %
- {metric: surface_after_failsafe_s, kind: max, limit: 400.0}
