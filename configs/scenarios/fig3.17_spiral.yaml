# Fig 3.17: the 1000 m dive of Fig 3.16 drawn in 3D as a "circular spiral descent" (Section 3.4). The
# thesis gives no numbers and does not say what turned the vehicle; here the waypoints of a mission
# (Section 3.5) on a 400 m circle at 1001 m turn it while the large-depth-change strategy (pitch -45 deg
# beyond 50 m of depth error, bow planes neutral) dives it, with the thesis' controller and mixing. At
# 2 m/s as fig3.16 (at 1.5 m/s the stern planes saturate holding -45 deg). Ours does not make the
# circle: the turn takes the X diagonals' pitch share (docs/model.md "Fig 3.17"); the report says so.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: fig3.17_spiral
description: "Spiral descent to 1000 m at 2 m/s, circling 400 m waypoints (thesis Fig 3.17)"
duration_s: 1500.0
sensors: perfect               # the thesis assumes perfect sensors
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 1.0]
      body_velocity: [2.0, 0.0, 0.0]
      thrust: 125.6
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 3000.0}
autopilot:
  gain_schedule: {enabled: false}
  fins: {mix: thesis}             # each X diagonal clipped alone (Eqs. 3.3-3.4)
  speed_assist: {enabled: false}
  terrain: {guidance: false}
  waypoints: {guidance: aim, sequencing: radius}   # the thesis' guidance: the line of sight to each waypoint
                                  # (Eq. 3.15), taken by its radii only (Eqs. 3.18-3.21)
  mission_end: {action: depth_hold}  # the thesis' figures end holding depth (no end action)
command: {mode: mission, speed: 2.0}
mission:
  - {north: 153.1, east: 30.4, kind: depth, value: 1001.0}
  - {north: 282.8, east: 117.2, kind: depth, value: 1001.0}
  - {north: 369.6, east: 246.9, kind: depth, value: 1001.0}
  - {north: 400.0, east: 400.0, kind: depth, value: 1001.0}
  - {north: 369.6, east: 553.1, kind: depth, value: 1001.0}
  - {north: 282.8, east: 682.8, kind: depth, value: 1001.0}
  - {north: 153.1, east: 769.6, kind: depth, value: 1001.0}
  - {north: 0.0, east: 800.0, kind: depth, value: 1001.0}
  - {north: -153.1, east: 769.6, kind: depth, value: 1001.0}
  - {north: -282.8, east: 682.8, kind: depth, value: 1001.0}
  - {north: -369.6, east: 553.1, kind: depth, value: 1001.0}
  - {north: -400.0, east: 400.0, kind: depth, value: 1001.0}
  - {north: -369.6, east: 246.9, kind: depth, value: 1001.0}
  - {north: -282.8, east: 117.2, kind: depth, value: 1001.0}
  - {north: -153.1, east: 30.4, kind: depth, value: 1001.0}
  - {north: -0.0, east: 0.0, kind: depth, value: 1001.0}
  - {north: 153.1, east: 30.4, kind: depth, value: 1001.0}
  - {north: 282.8, east: 117.2, kind: depth, value: 1001.0}
  - {north: 369.6, east: 246.9, kind: depth, value: 1001.0}
  - {north: 400.0, east: 400.0, kind: depth, value: 1001.0}
  - {north: 369.6, east: 553.1, kind: depth, value: 1001.0}
  - {north: 282.8, east: 682.8, kind: depth, value: 1001.0}
  - {north: 153.1, east: 769.6, kind: depth, value: 1001.0}
  - {north: 0.0, east: 800.0, kind: depth, value: 1001.0}
  - {north: -153.1, east: 769.6, kind: depth, value: 1001.0}
  - {north: -282.8, east: 682.8, kind: depth, value: 1001.0}
  - {north: -369.6, east: 553.1, kind: depth, value: 1001.0}
  - {north: -400.0, east: 400.0, kind: depth, value: 1001.0}
  - {north: -369.6, east: 246.9, kind: depth, value: 1001.0}
  - {north: -282.8, east: 117.2, kind: depth, value: 1001.0}
  - {north: -153.1, east: 30.4, kind: depth, value: 1001.0}
  - {north: -0.0, east: 0.0, kind: depth, value: 1001.0}
events: []
checks:
  # timing budgets, on the autopilot's CPU time in lockstep (as the other scenarios)
  - {metric: overruns, kind: max, limit: 50}
  - {metric: task_attitude_p99_us, kind: max, limit: 200.0}
  - {metric: energy_total_kj, kind: max, limit: 411.1}   # measured 356.6 kJ, +15 % +1
  - {metric: speed_rms_err_mps, kind: max, limit: 0.011}   # measured 0.0008 m/s, +20 % +0.01
  - {metric: depth_final_m, kind: min, limit: 560.0}   # measured 627.5 m at 1500 s, -10 %: the turn slows the dive
  - {metric: seabed_contact_s, kind: max, limit: 0.0}   # never on the seabed
