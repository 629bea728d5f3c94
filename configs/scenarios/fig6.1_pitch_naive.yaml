# Fig 6.1: planes and VBS on the same pitch error, 10 deg pitch step (Section 6.1); the thesis' caption says 20 deg, its text 10
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: fig6.1_pitch_naive
description: "Fig 6.1: planes and VBS on the same pitch error, 10 deg pitch step at 1.5 m/s"
duration_s: 600.0
sensors: perfect               # the thesis assumes perfect sensors
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 400.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    seabed:                    # at 10 deg the vehicle climbs 0.26 m/s: 150 m in the run
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 1000.0}
autopilot:
  # the thesis' controller: its fixed gains and its altitude keeping (pitch set point 0, the
  # altimeter alone); the envelope scenarios fly today's autopilot
  gain_schedule: {enabled: false}
  fins: {mix: thesis}             # each X diagonal clipped alone (Eqs. 3.3-3.4)
  speed_assist: {enabled: false}
  terrain: {guidance: false}
  vbs: {strategy: naive}
command: {mode: manual, speed: 1.5, pitch_deg: 0.0, heading_deg: 0.0}
events:
- {type: command, t: 30.0, mode: manual, speed: 1.5, pitch_deg: 10.0, heading_deg: 0.0}
checks:
  # timing budgets, on the autopilot's CPU time in lockstep: a few overruns remain from the host
  # (the virtual CPU's steal time and page faults count as the thread's time)
  - {metric: overruns, kind: max, limit: 50}            # measured 0-26 per run (4k-150k ticks)
  - {metric: task_attitude_p99_us, kind: max, limit: 200.0}
  - {metric: task_vbs_p99_us, kind: max, limit: 400.0}
  - {metric: energy_total_kj, kind: max, limit: 139.0}   # measured 120.0 kJ, +15 % +1
  - {metric: speed_rms_err_mps, kind: max, limit: 0.011}   # measured 0.0004 m/s, +20 % +0.01
  - {metric: seabed_contact_s, kind: max, limit: 0.0}   # never on the seabed
