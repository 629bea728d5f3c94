# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking). Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_seamount
description: A seamount 60 m high (20 deg flanks) at 1.5 m/s and 8 m altitude, guard VBS
duration_s: 600.0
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
      - type: piecewise
        points:
        - [0.0, 300.0]
        - [200.0, 300.0]
        - [365.0, 240.0]
        - [400.0, 240.0]
        - [565.0, 300.0]
        - [3000.0, 300.0]
autopilot:
  vbs: {strategy: guard}
command: {mode: altitude, altitude: 8.0, heading_deg: 0.0, speed: 1.5}
events: []
