# Failsafe: charge air exhausted. 10.7 kg of charge air at 30 MPa leaks at 0.5 kg/s; with air assist (regen mode) the charge tank must stay above the sea.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: failsafe_vbs_charge
description: 'The fore charge tank leaks from 30 s: with no air to assist, the VBS failsafe holds the VBS and the planes fly on'
duration_s: 400.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 30.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.0
autopilot:
  vbs: {strategy: coupled}
command: {mode: depth, depth: 30.0, speed: 1.5, heading_deg: 0.0}
events:
- {t: 30.0, type: air_leak, tank: fore, from: charge, rate: 0.5}
checks:
- {metric: failsafe_bits, kind: min, limit: 1024}
- {metric: failsafe_bits, kind: max, limit: 1024}
- {metric: failsafe_delay_s, kind: max, limit: 40.0}
- {metric: final_mode, kind: equals, value: depth}    # planes_only (the default vbs_action): no surfacing
