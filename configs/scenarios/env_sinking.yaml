# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking). Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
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
