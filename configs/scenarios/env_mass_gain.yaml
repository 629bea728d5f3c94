# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking). Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_mass_gain
description: 40 kg taken on at 0.1 kg/s over a 10 deg climb at 1.5 m/s, coupled VBS
duration_s: 900.0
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
      - {type: incline, slope_deg: 10.0, start: 300.0, end: 1000000.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 10.0, heading_deg: 0.0, speed: 1.5}
events:
- {t: 50.0, type: payload_rate, name: cable, rate: 0.1}
- {t: 450.0, type: payload_rate, name: cable, rate: 0.0}
