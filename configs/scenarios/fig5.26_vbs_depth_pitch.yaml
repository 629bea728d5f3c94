# Fig 5.26: VBS-only depth and pitch together, hovering
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: fig5.26_vbs_depth_pitch
description: VBS-only depth and pitch together, hovering (planes neutral)
duration_s: 800.0
sensors: perfect               # the thesis assumes perfect sensors
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 1.0]
      body_velocity: [0.0, 0.0, 0.0]
      thrust: 0.0
autopilot:
  # the thesis' controller: its fixed gains and its altitude keeping (pitch set point 0, the
  # altimeter alone); the envelope scenarios fly today's autopilot
  gain_schedule: {enabled: false}
  fins: {mix: thesis}             # each X diagonal clipped alone (Eqs. 3.3-3.4)
  speed_assist: {enabled: false}
  terrain: {guidance: false}
  vbs: {strategy: depth_pitch}
command: {mode: depth, depth: 1.0, speed: 0.0, use_planes: false}
events:
- {type: command, t: 30.0, mode: depth, speed: 0.0, use_planes: false, depth: 21.0, pitch_deg: 10.0}
checks:
  # timing budgets, on the autopilot's CPU time in lockstep: a few overruns remain from the host
  # (the virtual CPU's steal time and page faults count as the thread's time)
  - {metric: overruns, kind: max, limit: 50}            # measured 0-26 per run (4k-150k ticks)
  - {metric: task_attitude_p99_us, kind: max, limit: 200.0}
  - {metric: task_vbs_p99_us, kind: max, limit: 400.0}
  - {metric: energy_total_kj, kind: max, limit: 66.9}   # measured 57.319: holding speed 0 now brakes the drift (it had been 0.07 m/s), +15 % +1
  - {metric: depth_rms_m, kind: max, limit: 7.251}   # measured 6.546 m, +10 % +0.05
  # speed, contact and ballast (docs/metrics.md): measured plus the margin stated. Speed within
  # 0.1 m/s of the set point everywhere is the envelope issue's target, met since the thruster brakes
  - {metric: speed_rms_err_mps, kind: max, limit: 0.1}   # measured 0.021, the issue's 0.1 m/s (braking)
  - {metric: seabed_contact_s, kind: max, limit: 0.0}   # never on the seabed
