# Section 6.3.4: level at 4000 m, negatively buoyant, VBS off
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: s6.3.4_novbs
description: Deep level flight, VBS strategy off
duration_s: 1500.0
sensors: perfect               # the thesis assumes perfect sensors
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 4000.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 4200.0}
autopilot:
  # the thesis' controller: its fixed gains and its altitude keeping (pitch set point 0, the
  # altimeter alone); the envelope scenarios fly today's autopilot
  gain_schedule: {enabled: false}
  fins: {mix: thesis}             # each X diagonal clipped alone (Eqs. 3.3-3.4)
  speed_assist: {enabled: false}
  terrain: {guidance: false}
  vbs: {strategy: 'off'}
command: {mode: depth, depth: 4000.0, speed: 1.5}
events: []
checks:
  # timing budgets, on the autopilot's CPU time in lockstep: a few overruns remain from the host
  # (the virtual CPU's steal time and page faults count as the thread's time)
  - {metric: overruns, kind: max, limit: 50}            # measured 0-26 per run (4k-150k ticks)
  - {metric: task_attitude_p99_us, kind: max, limit: 200.0}
  - {metric: task_vbs_p99_us, kind: max, limit: 400.0}
  - {metric: energy_total_kj, kind: max, limit: 367.4}   # measured 318.6 kJ, +15 % +1
  - {metric: depth_rms_m, kind: max, limit: 0.12}   # measured 0.063 m, +10 % +0.05
  # speed, contact and ballast (docs/metrics.md): measured plus the margin stated. Speed within
  # 0.1 m/s of the set point everywhere is the envelope issue's target, met since the thruster brakes
  - {metric: speed_rms_err_mps, kind: max, limit: 0.011}   # measured 0.000 m/s, +20 % +0.01
  - {metric: seabed_contact_s, kind: max, limit: 0.0}   # never on the seabed
