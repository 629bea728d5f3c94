# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking). Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_slow_climb
description: 10 deg climb at 1.0 m/s, 10 m altitude, coupled VBS (unstable before speed scheduling)
duration_s: 900.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 420.0]
      body_velocity: [1.0, 0.0, 0.0]
      thrust: 31.4
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 430.0}
      - {type: incline, slope_deg: 10.0, start: 150.0, end: 1000000.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 10.0, heading_deg: 0.0, speed: 1.0}
events: []
