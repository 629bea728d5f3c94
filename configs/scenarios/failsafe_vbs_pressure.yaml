# Failsafe: VBS tank pressure out of range. The tank's 0.036 kg of air leaks at 5 g/s.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: failsafe_vbs_pressure
description: 'Air leaks out of the fore VBS tank from 30 s: below 50 kPa the VBS failsafe surfaces'
duration_s: 300.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 30.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.0
autopilot:
  vbs: {strategy: coupled}
  failsafe: {vbs_action: surface}     # the surfacing path of a VBS fault (the default is planes_only)
command: {mode: depth, depth: 30.0, speed: 1.5, heading_deg: 0.0}
events:
- {t: 30.0, type: air_leak, tank: fore, from: tank, rate: 0.005}
checks:
- {metric: failsafe_bits, kind: min, limit: 512}
- {metric: failsafe_bits, kind: max, limit: 512}
- {metric: failsafe_delay_s, kind: max, limit: 8.0}
- {metric: surface_after_failsafe_s, kind: max, limit: 300.0}
