# Fig 3.21: lawnmower at 2 m/s, four legs of 600 m, 400 m apart, at 20 m depth; r0 = 2 L = 14.8 m.
# Legs are 400 m apart because the turning circle at 2 m/s with full stern plane is ~360 m (docs/model.md).
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: fig3.21_lawnmower
description: Lawnmower survey at 2 m/s and 20 m depth; every hit zone entered
duration_s: 3000.0
sensors: perfect               # the thesis assumes perfect sensors
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 20.0]
      body_velocity: [2.0, 0.0, 0.0]
      thrust: 125.6
autopilot:
  waypoints: {guidance: aim, sequencing: radius}   # the thesis' guidance: the line of sight to each waypoint
                                  # (Eq. 3.15), taken by its radii only (Eqs. 3.18-3.21)
  mission_end: {action: depth_hold}  # the thesis' figures end holding depth (no end action)
  fins: {mix: thesis}             # each X diagonal clipped alone (Eqs. 3.3-3.4)
command: {mode: mission, speed: 2.0}
mission:
  - {north: 100.0, east: 0.0, kind: depth, value: 20.0}
  - {north: 700.0, east: 0.0, kind: depth, value: 20.0}
  - {north: 700.0, east: 400.0, kind: depth, value: 20.0}
  - {north: 100.0, east: 400.0, kind: depth, value: 20.0}
  - {north: 100.0, east: 800.0, kind: depth, value: 20.0}
  - {north: 700.0, east: 800.0, kind: depth, value: 20.0}
  - {north: 700.0, east: 1200.0, kind: depth, value: 20.0}
  - {north: 100.0, east: 1200.0, kind: depth, value: 20.0}
events: []
checks:
  # timing budgets, on the autopilot's CPU time in lockstep: a few overruns remain from the host
  # (the virtual CPU's steal time and page faults count as the thread's time)
  - {metric: overruns, kind: max, limit: 50}            # measured 0-26 per run (4k-150k ticks)
  - {metric: task_attitude_p99_us, kind: max, limit: 200.0}
  - {metric: final_mode_depth, kind: min, limit: 1.0}      # mission completed (then depth hold)
  - {metric: items_reached, kind: min, limit: 8.0}         # all eight waypoints acquired
  # speed, contact and ballast (docs/metrics.md): measured plus the margin stated. Speed within
  # 0.1 m/s of the set point everywhere is the envelope issue's target, met since the thruster brakes
  - {metric: speed_rms_err_mps, kind: max, limit: 0.019}   # measured 0.007 m/s, +20 % +0.01
  - {metric: seabed_contact_s, kind: max, limit: 0.0}   # never on the seabed
