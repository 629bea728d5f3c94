# Issue 36 target: 30 kg taken on at 0.3 kg/s (faster than the pumps) at 0.8 m/s over flat ground, 8 m altitude.
# The bow planes beyond half their limit, the vehicle sinking: the VBS takes the weight at its full
# rate (vbs.trim.unload_frac), outpaced the vehicle speeds up to 2 m/s until the tanks have it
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
  - {metric: seabed_contact_s, kind: max, limit: 0.0}       # before the unload: 113 s on the seabed, 8.2 kN
  - {metric: failsafe_first, kind: equals, value: none}
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}  # measured 3.78 m
  - {metric: altitude_rms_m, kind: max, limit: 2.0}          # measured 0.97 m
