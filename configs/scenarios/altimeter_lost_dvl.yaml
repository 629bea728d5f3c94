# The altimeter lost, the DVL's bottom lock kept: under terrain guidance the beams' fit gives the
# altitude (docs/guidance.md), the altitude is kept and no failsafe fires. failsafe_altimeter loses both.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: altimeter_lost_dvl
description: 'Altitude keeping at 10 m over a sinusoid; the altimeter sees nothing from 30 s: the DVL beams keep it'
duration_s: 300.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 90.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.0
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
        - {type: flat, depth: 100.0}
        - {type: sinusoid, amplitude: 2.0, wavelength: 75.0, phase_deg: 0.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 10.0, speed: 1.5, heading_deg: 0.0}
events:
- {t: 30.0, type: altimeter_range, range: 0.2}
checks:
- {metric: failsafe_first, kind: equals, value: none}
- {metric: final_mode, kind: equals, value: altitude}
- {metric: seabed_contact_s, kind: max, limit: 0.0}
