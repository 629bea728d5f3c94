# Altitude keeping: 10 m over the 2 m / 75 m sinusoid at 1.5 m/s
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: altitude_sinusoid
description: Altitude keeping over a sinusoidal seabed, planes only
duration_s: 600.0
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
autopilot: {}
command: {mode: altitude, altitude: 10.0, speed: 1.5}
events: []
checks: []
