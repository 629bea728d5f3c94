# Issue 36: a depth change from 180 to 120 m at 0.8 m/s, coupled VBS. At this speed the stern planes
# hold ~11.6 deg of pitch (the large-depth-change pitch of 45 deg is out of reach) and give ~0.13 m/s
# of climb. This file flown on f718ded: depth RMS 31.6 m, the vehicle rising past 120 m and hunting
# 5-7 m above it with five speed-ups to 1.2 m/s. Schema: configs/schema/scenario.yaml.
name: low_depth_change
description: "180 -> 120 m at 0.8 m/s in depth mode, coupled VBS: the VBS carries the climb the planes cannot"
duration_s: 1200.0
plant:
  plant: {initial: {position_ned: [0.0, 0.0, 180.0], body_velocity: [0.8, 0.0, 0.0], thrust: 20.0}}
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
        - {type: flat, depth: 400.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: depth, depth: 120.0, heading_deg: 0.0, speed: 0.8}
events: []
checks:
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: failsafe_first, kind: equals, value: none}
  - {metric: speed_rms_err_mps, kind: max, limit: 0.15}
  - {metric: depth_after_arrive_max_err_m, kind: max, limit: 2.0}  # the issue's 2 m (measured 1.999 m: at the edge)
  - {metric: depth_arrive_s, kind: max, limit: 400.0}              # measured 269 s 
  - {metric: heading_late_max_err_deg, kind: max, limit: 1.0}      # heading held (measured 0.10 deg)
