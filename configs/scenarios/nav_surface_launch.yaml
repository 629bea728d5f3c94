# Navigation at the surface (issue 37): a launch at the surface into an altitude leg up a 20 deg rise.
# Within 2 m of the surface the DVL has no lock: the estimate used to drift with the current alone
# while the vehicle moved ~15 m, and the leg ended 15.4 m off. Now the launch waits at the surface
# for a GPS fix (navigation.launch_fix_wait_s) and, without lock, dead-reckons on the speed its
# thrust gives through the water (navigation.thrust_drag_n_per_mps2) and its heading.
# Schema: configs/schema/scenario.yaml.
name: nav_surface_launch
description: A launch at the surface, waiting for a GPS fix, into an altitude leg up a 20 deg rise
duration_s: 900.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 0.5]
      body_velocity: [0.0, 0.0, 0.0]
      thrust: 0.0
  environment:
    current_ned: [0.0, 0.2, 0.0]
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 120.0}
      - {type: incline, slope_deg: 20.0, start: 500.0, end: 700.0}
autopilot: {mission_end: {action: loiter}}      # no surfacing (and fix) at the end
command: {mode: mission, speed: 1.5}
mission:
  - {north: 1100.0, east: 0.0, kind: altitude, value: 15.0}
events: []
checks:
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: failsafe_first, kind: equals, value: none}
  - {metric: items_acquired, kind: equals, value: 1}
  - {metric: nav_error_max_m, kind: max, limit: 5.0}           # the issue's 5 m, over the whole run
