# Issue 36 target: a -20 deg falling seabed at 0.8 m/s, 8 m altitude, coupled VBS
# Before the carry share (the envelope cell on f718ded): altitude RMS 13.7 m, speed RMS error 0.19 m/s.
# Schema: configs/schema/scenario.yaml.
name: low_fall20
description: "a -20 deg falling seabed at 0.8 m/s, 8 m altitude, coupled VBS"
duration_s: 600.0
plant:
  plant: {initial: {position_ned: [0.0, 0.0, 292.0], body_velocity: [0.8, 0.0, 0.0], thrust: 20.0}}
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
        - {type: flat, depth: 300.0}
        - {type: incline, slope_deg: -20.0, start: 150.0, end: 350.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 8.0, heading_deg: 0.0, speed: 0.8}
events: []
checks:
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: failsafe_first, kind: equals, value: none}
  - {metric: altitude_rms_m, kind: max, limit: 3.0}          # the issue's target (measured 2.09 m; planes alone 13.0 m)
  - {metric: speed_rms_err_mps, kind: max, limit: 0.15}      # speed held (measured 0.009 m/s; planes alone 0.25: they sped up)
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}  # measured 4.50 m
