# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking). Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_mission_dive
description: 'Mission 20 -> 150 -> 30 m at 1.5 m/s, coupled VBS: large depth changes the VBS does not read as trim'
duration_s: 1200.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 20.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 1000.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: mission, speed: 1.5}
events: []
mission:
- {north: 300.0, east: 0.0, kind: depth, value: 20.0}
- {north: 800.0, east: 0.0, kind: depth, value: 150.0}
- {north: 1400.0, east: 0.0, kind: depth, value: 30.0}
- {north: 1800.0, east: 0.0, kind: depth, value: 30.0}
