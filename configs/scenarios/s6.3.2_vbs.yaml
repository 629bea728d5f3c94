# Section 6.3.2: 15 deg incline at 1.2 m/s, VBS coupled
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: s6.3.2_vbs
description: Reduced speed on the incline, VBS strategy coupled
duration_s: 900.0
sensors: perfect               # the thesis assumes perfect sensors
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 420.0]
      body_velocity: [1.2, 0.0, 0.0]
      thrust: 45.2
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 430.0}
      - {type: incline, slope_deg: 15.0, start: 200.0, end: 1000000.0}
autopilot:
  # the thesis' controller: its fixed gains and its altitude keeping (pitch set point 0, the
  # altimeter alone); the envelope scenarios fly today's autopilot
  gain_schedule: {enabled: false}
  fins: {mix: thesis}             # each X diagonal clipped alone (Eqs. 3.3-3.4)
  speed_assist: {enabled: false}
  terrain: {guidance: false}
  vbs: {strategy: coupled, trim: {enabled: false}, speed_hold: {enabled: false}}
  # the thesis' law runs away here in this model (22.9 kg a tank light, 11.8 m too shallow and rising
  # at 860-890 s: issue 41's reversal); the failsafe says so, and the thesis' system, which had none,
  # flies on as it did
  failsafe: {vbs_runaway: {action: warn}}
command: {mode: altitude, altitude: 10.0, speed: 1.2}
events: []
checks:
  # timing budgets, on the autopilot's CPU time in lockstep: a few overruns remain from the host
  # (the virtual CPU's steal time and page faults count as the thread's time)
  - {metric: overruns, kind: max, limit: 50}            # measured 0-26 per run (4k-150k ticks)
  - {metric: task_attitude_p99_us, kind: max, limit: 200.0}
  - {metric: task_vbs_p99_us, kind: max, limit: 400.0}
  - {metric: energy_total_kj, kind: max, limit: 351.6}   # measured 304.892: at the true 1.2 m/s (it had glided at ~1.65), +15 % +1
  - {metric: altitude_rms_m, kind: max, limit: 4.829}   # measured 4.345: at the true 1.2 m/s the planes have 0.6 of the authority they had; fore planes saturated 185 s (docs/model.md), +10 % +0.05
  # speed, contact and ballast (docs/metrics.md): measured plus the margin stated. Speed within
  # 0.1 m/s of the set point everywhere is the envelope issue's target, met since the thruster brakes
  - {metric: speed_rms_err_mps, kind: max, limit: 0.1}   # measured 0.013, the issue's 0.1 m/s (braking)
  - {metric: seabed_contact_s, kind: max, limit: 0.0}   # never on the seabed
  - {metric: thrust_zero_s, kind: max, limit: 244.5}   # measured 228.080, +5 % +5 s
  - {metric: vbs_at_limit_s, kind: max, limit: 106.9}   # measured 92.620, +10 % +5 s
