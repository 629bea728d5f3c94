# Fig 3.15: heading step to 10 deg with X mixing
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: fig3.15_heading
description: Heading 0 to 10 deg at 30 s at 2 m/s (PID 3/0.1/3)
duration_s: 120.0
sensors: perfect               # the thesis assumes perfect sensors
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 50.0]
      body_velocity: [2.0, 0.0, 0.0]
      thrust: 125.6
autopilot:
  # the thesis' controller: its fixed gains and its altitude keeping (pitch set point 0, the
  # altimeter alone); the envelope scenarios fly today's autopilot
  gain_schedule: {enabled: false}
  fins: {mix: thesis}             # each X diagonal clipped alone (Eqs. 3.3-3.4)
  speed_assist: {enabled: false}
  terrain: {guidance: false}
command: {mode: manual, speed: 2.0, pitch_deg: 0.0, heading_deg: 0.0}
events:
- {type: command, t: 30.0, mode: manual, speed: 2.0, pitch_deg: 0.0, heading_deg: 10.0}
checks:
  # timing budgets, on the autopilot's CPU time in lockstep: a few overruns remain from the host
  # (the virtual CPU's steal time and page faults count as the thread's time)
  - {metric: overruns, kind: max, limit: 50}            # measured 0-26 per run (4k-150k ticks)
  - {metric: task_attitude_p99_us, kind: max, limit: 200.0}
  - {metric: task_vbs_p99_us, kind: max, limit: 400.0}
  - {metric: energy_total_kj, kind: max, limit: 61.3}   # measured 52.4 kJ, +15 % +1
  # speed, contact and ballast (docs/metrics.md): measured plus the margin stated. Speed within
  # 0.1 m/s of the set point everywhere is the envelope issue's target, met since the thruster brakes
  - {metric: speed_rms_err_mps, kind: max, limit: 0.016}   # measured 0.004 m/s, +20 % +0.01
  - {metric: seabed_contact_s, kind: max, limit: 0.0}   # never on the seabed
