# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking). Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_slope25_off
description: 25 deg rise of 90 m at 2 m/s and 8 m altitude, VBS off (the issue's touching case)
duration_s: 400.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 292.0]
      body_velocity: [2.0, 0.0, 0.0]
      thrust: 125.6
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 300.0}
      - {type: incline, slope_deg: 25.0, start: 150.0, end: 343.0}
autopilot:
  vbs: {strategy: 'off'}
command: {mode: altitude, altitude: 8.0, heading_deg: 0.0, speed: 2.0}
events: []
