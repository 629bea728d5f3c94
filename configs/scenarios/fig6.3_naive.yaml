# Fig 6.3: planes and VBS on the same depth and pitch errors, 15 deg incline
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: fig6.3_naive
description: planes and VBS on the same depth and pitch errors, 15 deg incline
duration_s: 900.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 420.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 430.0}
      - {type: incline, slope_deg: 15.0, start: 200.0, end: 1000000.0}
autopilot:
  vbs: {strategy: naive}
command: {mode: altitude, altitude: 10.0, speed: 1.5}
events: []
checks: []
