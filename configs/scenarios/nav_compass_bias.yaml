# Navigation consistency (issue 37): nav_dr_lawnmower with a 2.5 deg compass bias (an AHRS not
# calibrated: sensors' ahrs.heading_bias_deg) on dead reckoning alone. The filter assumed only the
# mid-grade sensors' 0.25 % a metre: 122 m of error (3.1 %) against a sigma of 15 m (error over
# sigma 8), and the navigation failsafe never tripped. Told of the compass's 2.5 deg
# (navigation.heading_bias_deg), its sigma grows with it, and the error stays within 2 sigma.
# A bias the configuration does not admit is not observable on dead reckoning alone (no fix):
# the filter cannot be consistent about an error it is not told of.
# Schema: configs/schema/scenario.yaml.
name: nav_compass_bias
description: One hour of lawnmower on DVL dead reckoning with a 2.5 deg compass bias the filter is told of
duration_s: 3600.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 20.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    seabed:
      components:
      - {type: flat, depth: 100.0}
  sensors:
    ahrs: {heading_bias_deg: 2.5}
autopilot:
  navigation: {heading_bias_deg: 2.5}
command: {mode: mission, speed: 1.5}
mission:
  - {north: 100.0, east: 0.0, kind: depth, value: 20.0}
  - {north: 1100.0, east: 0.0, kind: depth, value: 20.0}
  - {north: 1100.0, east: 400.0, kind: depth, value: 20.0}
  - {north: 100.0, east: 400.0, kind: depth, value: 20.0}
  - {north: 100.0, east: 800.0, kind: depth, value: 20.0}
  - {north: 1100.0, east: 800.0, kind: depth, value: 20.0}
  - {north: 1100.0, east: 1200.0, kind: depth, value: 20.0}
  - {north: 100.0, east: 1200.0, kind: depth, value: 20.0}
events: []
checks:
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: nav_distance_m, kind: min, limit: 3500.0}
  - {metric: nav_within_2sigma_pct, kind: min, limit: 95.0}   # the error within its 2-sigma bound
  - {metric: nav_error_over_sigma_max, kind: max, limit: 2.5}
