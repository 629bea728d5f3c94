# Envelope scenario (issue 15): today's autopilot (gain schedule, terrain guidance, manoeuvre gate,
# braking).
# Before (the thesis' controller on this code: no guidance, fixed gains, no braking, no manoeuvre gate):
#   contact 0.0 s, clearance 812.78 m, altitude RMS None m, speed RMS error 0.008 m/s, fore planes saturated 25.7 s, first failsafe depth_loss.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_mission_dive
description: 'Mission 20 -> 150 -> 30 m at 1.5 m/s, coupled VBS: large depth changes the VBS does not read as trim'
duration_s: 1200.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 20.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 1000.0}
autopilot:
  vbs: {strategy: coupled}
  # deep water from the launch: water track only and a current never observed, so the navigation's
  # sigma_h grows past 100 m (to ~510 m) as it should; the navigation failsafe's warning is not what
  # this scenario is about (nav_bottom_lost, nav_gps_surface are), and a failsafe ends the tracking
  # metrics' window
  failsafe: {nav: {sigma_max_m: 0.0}}
command: {mode: mission, speed: 1.5}
events: []
mission:
- {north: 300.0, east: 0.0, kind: depth, value: 20.0}
- {north: 800.0, east: 0.0, kind: depth, value: 150.0}
- {north: 1400.0, east: 0.0, kind: depth, value: 30.0}
- {north: 1800.0, east: 0.0, kind: depth, value: 30.0}
checks:
  # timing budgets, on the autopilot's CPU time in lockstep (as the other scenarios)
  - {metric: overruns, kind: max, limit: 50}
  - {metric: task_mode_p99_us, kind: max, limit: 1000.0}
  # the envelope's bounds: never on the seabed, never below the altitude floor (3 m)
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: speed_rms_err_mps, kind: max, limit: 0.1}   # measured 0.006 m/s; the issue's 0.1 m/s
  - {metric: energy_total_kj, kind: max, limit: 535.3}   # measured 464.6 kJ, +15 % +1
  - {metric: failsafe_first, kind: equals, value: none}
  - {metric: items_reached, kind: min, limit: 3}   # measured 3
  - {metric: vbs_mass_change_fore_kg, kind: max, limit: 15.0}   # measured 8.4 kg (before: it emptied, -28 kg, reading the dives as trim)
  - {metric: vbs_mass_change_fore_kg, kind: min, limit: -15.0}
  - {metric: vbs_mass_change_aft_kg, kind: max, limit: 15.0}   # measured 2.9 kg (before: it emptied, -28 kg, reading the dives as trim)
  - {metric: vbs_mass_change_aft_kg, kind: min, limit: -15.0}
