# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking). Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_following_current
description: '20 deg fall at 1.5 m/s with a 0.3 m/s following current, coupled VBS (the guard touches here, see docs/guidance.md)'
duration_s: 500.0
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
      - {type: flat, depth: 300.0}
      - {type: incline, slope_deg: -20.0, start: 150.0, end: 315.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 8.0, heading_deg: 0.0, speed: 1.5}
events:
- t: 0.0
  type: current
  ned: [0.3, 0.0, 0.0]
