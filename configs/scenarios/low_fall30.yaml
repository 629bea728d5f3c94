# Issue 36 target: a -30 deg falling seabed at 0.8 m/s, 8 m altitude, coupled VBS
# Planes alone (envelope slope cell, off): altitude RMS 36.9 m; before the carry share, coupled 40.3 m.
# Schema: configs/schema/scenario.yaml.
name: low_fall30
description: "a -30 deg falling seabed at 0.8 m/s, 8 m altitude, coupled VBS"
duration_s: 600.0
plant:
  plant: {initial: {position_ned: [0.0, 0.0, 292.0], body_velocity: [0.8, 0.0, 0.0], thrust: 20.0}}
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
        - {type: flat, depth: 300.0}
        - {type: incline, slope_deg: -30.0, start: 150.0, end: 350.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 8.0, heading_deg: 0.0, speed: 0.8}
events: []
checks:
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: failsafe_first, kind: equals, value: none}
  - {metric: altitude_rms_m, kind: max, limit: 18.4}         # the issue's: at most half planes alone's 36.9 m (measured 13.1 m)
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}  # measured 4.52 m
