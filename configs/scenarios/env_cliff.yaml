# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking). Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_cliff
description: A 20 m cliff (80 deg) under a 10 m altitude at 1.5 m/s, coupled VBS
duration_s: 400.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 290.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - type: piecewise
        points:
        - [0.0, 300.0]
        - [200.0, 300.0]
        - [203.5, 280.0]
        - [2000.0, 280.0]
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 10.0, heading_deg: 0.0, speed: 1.5}
events: []
