# Section 6.3.1's terrain (15 deg incline with a 2 m / 75 m sinusoid, 1.5 m/s, 10 m altitude) flown by
# today's autopilot: terrain guidance (pitch parallel to the seabed), gain schedule, manoeuvre gate,
# braking. s6.3.1_novbs is the thesis' controller over it.
name: env_s6.3.1_novbs
description: "Today's autopilot over Section 6.3.1's terrain: Incline with sinusoid at 1.5 m/s, hydroplanes only (thesis Fig 6.14)"
duration_s: 900.0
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
  vbs: {strategy: "off"}
command: {mode: altitude, altitude: 10.0, heading_deg: 0.0, speed: 1.5}
events: []
checks:
  # timing budgets, on the autopilot's CPU time in lockstep (as the other scenarios)
  - {metric: overruns, kind: max, limit: 50}
  - {metric: task_mode_p99_us, kind: max, limit: 1000.0}
  # the envelope's bounds: never on the seabed, never below the altitude floor (3 m)
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}   # measured 7.9 m
  - {metric: altitude_rms_m, kind: max, limit: 0.97}   # measured 0.73 m, +20 % +0.1
  - {metric: saturation_fore_s, kind: max, limit: 0.0}   # measured 0.0 s: no plane saturation
  - {metric: speed_rms_err_mps, kind: max, limit: 0.1}   # measured 0.005 m/s; the issue's 0.1 m/s
  - {metric: energy_total_kj, kind: max, limit: 192.3}   # measured 166.4 kJ, +15 % +1
  - {metric: failsafe_first, kind: equals, value: none}
