# Fig 6.12: coupled VBS with the Bessel 0.01 rad/s filter over the sinusoid
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: fig6.12_bessel
description: coupled VBS with the Bessel 0.01 rad/s filter over the sinusoid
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
    coupled: {filter: bessel}
command: {mode: altitude, altitude: 10.0, speed: 1.5}
events: []
checks: []
