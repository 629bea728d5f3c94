# Issue 36 target: a +20 deg rising seabed at 0.8 m/s taking on 30 kg at 0.1 kg/s, coupled VBS
# Schema: configs/schema/scenario.yaml.
name: low_rise20_gain
description: "a +20 deg rising seabed at 0.8 m/s taking on 30 kg at 0.1 kg/s, coupled VBS"
duration_s: 600.0
plant:
  plant: {initial: {position_ned: [0.0, 0.0, 292.0], body_velocity: [0.8, 0.0, 0.0], thrust: 20.0}}
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
        - {type: flat, depth: 300.0}
        - {type: incline, slope_deg: 20.0, start: 150.0, end: 350.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 8.0, heading_deg: 0.0, speed: 0.8}
events: 
  - {t: 150.0, type: payload_rate, name: cable, rate: 0.1}
  - {t: 450.0, type: payload_rate, name: cable, rate: 0.0}
checks:
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: failsafe_first, kind: equals, value: none}
