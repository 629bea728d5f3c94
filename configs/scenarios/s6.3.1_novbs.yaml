# Section 6.3.1: 15 deg incline with a 2 m / 75 m sinusoid, 1.5 m/s, 10 m altitude, pitch 0,
# with the hydroplanes only (no VBS). Schema: configs/schema/scenario.yaml.
name: s6.3.1_novbs
description: "Incline with sinusoid at 1.5 m/s, hydroplanes only (thesis Fig 6.14)"
duration_s: 900.0
sensors: perfect               # the thesis assumes perfect sensors
plant:
  plant: {initial: {position_ned: [0.0, 0.0, 420.0], body_velocity: [1.5, 0.0, 0.0], thrust: 70.6}}
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
        - {type: flat, depth: 430.0}
        - {type: incline, slope_deg: 15.0, start: 200.0, end: 1.0e6}
        - {type: sinusoid, amplitude: 2.0, wavelength: 75.0, phase_deg: 0.0}
autopilot:
  # the thesis' controller: its fixed gains and its altitude keeping (pitch set point 0, the
  # altimeter alone); the envelope scenarios fly today's autopilot
  gain_schedule: {enabled: false}
  fins: {mix: thesis}             # each X diagonal clipped alone (Eqs. 3.3-3.4)
  speed_assist: {enabled: false}
  terrain: {guidance: false}
  vbs: {strategy: "off"}
command: {mode: altitude, altitude: 10.0, heading_deg: 0.0, speed: 1.5}
events: []
checks:
  # budgets: measured values of this scenario plus the margin stated
  # timing budgets, on the autopilot's CPU time in lockstep: a few overruns remain from the host
  # (the virtual CPU's steal time and page faults count as the thread's time); p99s are 13-63 us
  # against 200-1000 us budgets
  - {metric: overruns, kind: max, limit: 50}            # measured 0-26 per run (4k-150k ticks)
  - {metric: task_attitude_p99_us, kind: max, limit: 200.0}
  - {metric: task_vbs_p99_us, kind: max, limit: 400.0}
  - {metric: altitude_rms_m, kind: max, limit: 2.3}        # measured 2.05 m, +10 %
  - {metric: saturation_fore_s, kind: min, limit: 100.0}    # the point: it saturates (measured 211 s)
  - {metric: energy_total_kj, kind: max, limit: 200.0}      # measured 175 kJ, +15 %
  # speed, contact and ballast (docs/metrics.md): measured plus the margin stated. Speed within
  # 0.1 m/s of the set point everywhere is the envelope issue's target, met since the thruster brakes
  - {metric: speed_rms_err_mps, kind: max, limit: 0.029}   # measured 0.015 m/s, +20 % +0.01
  - {metric: seabed_contact_s, kind: max, limit: 0.0}   # never on the seabed
