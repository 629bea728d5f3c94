# Fig 6.10: coupled VBS on raw plane angles over the sinusoid
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: fig6.10_raw
description: coupled VBS on raw plane angles over the sinusoid
duration_s: 900.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 90.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 100.0}
      - {type: sinusoid, amplitude: 2.0, wavelength: 75.0, phase_deg: 0.0}
autopilot:
  vbs:
    strategy: coupled
    coupled: {filter: none}
command: {mode: altitude, altitude: 10.0, speed: 1.5}
events: []
checks: []
