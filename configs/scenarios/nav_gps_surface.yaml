# Navigation (issue 18): nav_bottom_lost with the navigation failsafe set to surface for a fix.
# Over the canyon the filter's uncertainty passes 10 m; the vehicle surfaces (no VBS blow: not an
# emergency), waits for the GPS (30 s to the first fix after breaking the surface, 2.5 m per
# axis), and, the uncertainty below 5 m, dives back and resumes its mission. nav_fix_settle_s is
# the time from the first fix to an estimate within twice the GPS's DRMS of the truth.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: nav_gps_surface
description: The navigation failsafe surfaces for a GPS fix over a canyon, then resumes the mission
duration_s: 1650.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 20.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    current_ned: [0.0, 0.2, 0.0]
    seabed:
      azimuth_deg: 0.0
      components:
      - type: piecewise
        points: [[0.0, 100.0], [300.0, 100.0], [820.0, 400.0], [1000.0, 400.0], [1520.0, 100.0], [3000.0, 100.0]]
autopilot:
  failsafe: {nav: {sigma_max_m: 10.0, action: surface_fix, resume: true, fix_sigma_m: 5.0}}
command: {mode: mission, speed: 1.5}
mission:
  - {north: 1900.0, east: 0.0, kind: depth, value: 20.0}
events:
- {t: 450.0, type: current, ned: [0.0, 0.3, 0.0]}
checks:
  - {metric: overruns, kind: max, limit: 50}
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: failsafe_first, kind: equals, value: nav}
  - {metric: nav_recoveries, kind: min, limit: 1}          # the fix un-latched it ...
  - {metric: items_reached, kind: min, limit: 1}            # ... and the mission was resumed to its end
  - {metric: nav_fix_settle_s, kind: max, limit: 30.0}      # the issue's target: corrected within 30 s
                                                            # (measured 0.02 s: 43.6 m off, the first fix brings it within 7.1 m)
