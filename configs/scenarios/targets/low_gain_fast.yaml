# Issue 36 target: 30 kg taken on at 0.3 kg/s (faster than the pumps) at 0.8 m/s over flat ground, 8 m altitude
# Schema: configs/schema/scenario.yaml.
name: low_gain_fast
description: "30 kg taken on at 0.3 kg/s (faster than the pumps) at 0.8 m/s over flat ground, 8 m altitude"
duration_s: 600.0
plant:
  plant: {initial: {position_ned: [0.0, 0.0, 292.0], body_velocity: [0.8, 0.0, 0.0], thrust: 20.0}}
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
        - {type: flat, depth: 300.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 8.0, heading_deg: 0.0, speed: 0.8}
events: 
  - {t: 100.0, type: payload_rate, name: cable, rate: 0.3}
  - {t: 200.0, type: payload_rate, name: cable, rate: 0.0}
checks:
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: failsafe_first, kind: equals, value: none}
