# Fig 3.16: 1000 m dive pointing at the depth (at 2 m/s: see docs/model.md)
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: fig3.16_dive
description: Large depth change, 1000 m at 2 m/s; bow planes neutral beyond 50 m
duration_s: 1150.0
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
  # the thesis' controller: its fixed gains and its altitude keeping (pitch set point 0, the
  # altimeter alone); the envelope scenarios fly today's autopilot
  gain_schedule: {enabled: false}
  fins: {mix: thesis}             # each X diagonal clipped alone (Eqs. 3.3-3.4)
  speed_assist: {enabled: false}
  terrain: {guidance: false}
command: {mode: depth, depth: 1.0, speed: 2.0}
events:
- {type: command, t: 30.0, mode: depth, depth: 1001.0, speed: 2.0}
checks:
  # timing budgets, on the autopilot's CPU time in lockstep: a few overruns remain from the host
  # (the virtual CPU's steal time and page faults count as the thread's time)
  - {metric: overruns, kind: max, limit: 50}            # measured 0-26 per run (4k-150k ticks)
  - {metric: task_attitude_p99_us, kind: max, limit: 200.0}
  - {metric: task_vbs_p99_us, kind: max, limit: 400.0}
  - {metric: energy_total_kj, kind: max, limit: 697.0}   # measured 605.2 kJ, +15 % +1
  - {metric: depth_rms_m, kind: max, limit: 531.382}   # measured 483.029 m, +10 % +0.05
  - {metric: depth_final_m, kind: min, limit: 999.0}   # 1000 m reached within 1150 s at 2 m/s
  # speed, contact and ballast (docs/metrics.md): measured plus the margin stated. Speed within
  # 0.1 m/s of the set point everywhere is the envelope issue's target, met since the thruster brakes
  - {metric: speed_rms_err_mps, kind: max, limit: 0.017}   # measured 0.005 m/s, +20 % +0.01
  - {metric: seabed_contact_s, kind: max, limit: 0.0}   # never on the seabed
