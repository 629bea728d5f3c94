# Section 6.3.4: level at 4000 m, negatively buoyant, VBS guard
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: s6.3.4_guard
description: Deep level flight, VBS strategy guard
duration_s: 1500.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 4000.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 4200.0}
autopilot:
  vbs: {strategy: guard}
command: {mode: depth, depth: 4000.0, speed: 1.5}
events: []
checks: []
