# Section 6.3.1: incline with sinusoid, the saturation guard (beyond the thesis)
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: s6.3.1_guard
description: Incline with sinusoid at 1.5 m/s, hydroplanes and the saturation-guard VBS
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
      - {type: sinusoid, amplitude: 2.0, wavelength: 75.0, phase_deg: 0.0}
autopilot:
  vbs: {strategy: guard}
command: {mode: altitude, altitude: 10.0, speed: 1.5}
events: []
checks: []
