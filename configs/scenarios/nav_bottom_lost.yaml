# Navigation (issue 18): bottom lock lost for ten minutes mid-mission. A straight line north at
# 20 m over a 100 m shelf cut by a canyon 400 m deep, its walls at 30 deg: for ~980 m over it
# the DVL (150 m range) has no bottom, and the filter goes on with the water track and the current it learnt on
# the shelf (0.2 m/s across the line). Over the canyon the current grows to 0.3 m/s, which the
# water track cannot see: the error grows (nav_error_water_track_growth_m), and so does the
# filter's uncertainty, until the navigation failsafe, configured here to warn at 10 m, trips.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: nav_bottom_lost
description: Ten minutes without bottom lock over a canyon, on water track and the current estimate
duration_s: 1400.0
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
  failsafe: {nav: {sigma_max_m: 10.0, action: warn}}
command: {mode: mission, speed: 1.5}
mission:
  - {north: 1900.0, east: 0.0, kind: depth, value: 20.0}
events:
- {t: 450.0, type: current, ned: [0.0, 0.3, 0.0]}
checks:
  - {metric: overruns, kind: max, limit: 50}
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: nav_water_track_s, kind: min, limit: 600.0}    # ten minutes without bottom lock (measured 726 s)
  - {metric: failsafe_first, kind: equals, value: nav}      # the uncertainty failsafe trips (warn; at 713 s)
  - {metric: items_reached, kind: min, limit: 1}            # and the mission goes on to its end
