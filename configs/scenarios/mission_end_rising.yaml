# Missions (issue 37): Section 6.3.1's terrain (a 15 deg incline with a 2 m sinusoid) flown as a
# mission line at 10 m altitude in a 0.3 m/s cross current, the mission ending on the incline.
# Before the end action the vehicle held depth after the last item and drove on up the slope:
# the predictive min-altitude failsafe fired 17 s later and the hull still touched (0.85 kN).
# The end action (mission_end.action: surface, the default) surfaces it there.
# Schema: configs/schema/scenario.yaml.
name: mission_end_rising
description: A mission at 10 m altitude ending over Section 6.3.1's rising seabed, in a cross current
duration_s: 1100.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 420.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 430.0}
      - {type: incline, slope_deg: 15.0, start: 200.0, end: 1000000.0}
      - {type: sinusoid, amplitude: 2.0, wavelength: 75.0, phase_deg: 0.0}
command: {mode: mission, speed: 1.5}
mission:
  - {north: 600.0, east: 0.0, kind: altitude, value: 10.0}
  - {north: 1300.0, east: 0.0, kind: altitude, value: 10.0}
events:
  - {t: 0.0, type: current, ned: [0.0, 0.3, 0.0]}
checks:
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}
  - {metric: items_acquired, kind: equals, value: 2}
  - {metric: final_mode, kind: equals, value: surface}
  - {metric: failsafe_first, kind: equals, value: none}
