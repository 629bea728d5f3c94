# Issue 36 target: a +20 deg rising seabed at 0.8 m/s taking on 30 kg at 0.1 kg/s, coupled VBS.
# At 0.8 m/s the planes climb 0.16 m/s against the slope's 0.29 and the pumps less the payload leave
# 0.07 kg/s: the guidance speeds up to terrain.fast_speed_mps (1.5) to climb it, and stays there
# until the VBS has taken the payload's weight (vbs.trim.unload_*). The issue's "speed held" is not:
# sped up 170-540 s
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
  - {metric: seabed_contact_s, kind: max, limit: 0.0}        # before: 14.3 s on the seabed, stop and climb
  - {metric: failsafe_first, kind: equals, value: none}
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}   # measured 3.83 m
  - {metric: altitude_rms_m, kind: max, limit: 3.0}           # the issue's bound; measured 1.05 m
