# Terrain guard (issue 37): depth hold at 10 m over the flat part of Section 6.3.1's terrain, then its
# 15 deg incline at 1.5 m/s. Depth hold had no terrain guard: it drove on at its depth and only
# the min-altitude failsafe stood between it and the seabed. The guard (terrain.depth_guard_m, 5 m)
# raises the depth set point where the seabed under or ahead comes within 5 m (a climb planned as
# altitude keeping plans it) and pitches the vehicle up the slope: a declared decision.
# Schema: configs/schema/scenario.yaml.
name: guard_depth_rising
description: "Depth hold at 1.5 m/s into Section 6.3.1's 15 deg incline, the terrain guard climbing it"
duration_s: 600.0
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
command: {mode: depth, depth: 420.0, speed: 1.5}
events: []
checks:
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}
  - {metric: failsafe_first, kind: equals, value: none}
  - {metric: decision_first, kind: equals, value: depth_raised}
  - {metric: final_mode, kind: equals, value: depth}
