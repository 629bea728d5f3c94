# Declared decisions (issue 37): 3.5 m altitude over rough ground (two sinusoids, 4.2 m peak to peak)
# at 1.0 m/s. The vehicle cannot hold 3.5 m over it (its floor is 3 m): terrain guidance chose
# "stop and climb" and surfaced while the summary said failsafe_first: none. A commanded altitude
# it cannot hold is raised to the lowest it can hold over the measured roughness, and said.
# Schema: configs/schema/scenario.yaml.
name: rough_low_altitude
description: 3.5 m altitude over 4.2 m peak-to-peak rough ground at 1.0 m/s
duration_s: 900.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 93.0]
      body_velocity: [1.0, 0.0, 0.0]
      thrust: 31.4
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 100.0}
      - {type: sinusoid, amplitude: 1.2, wavelength: 23.0, phase_deg: 0.0}
      - {type: sinusoid, amplitude: 0.9, wavelength: 9.1, phase_deg: 40.0}
command: {mode: altitude, altitude: 3.5, speed: 1.0}
events: []
# Raised (terrain.rough_margin, rough_follow_s) from 3.5 m in steps to 9.0 m as the sounder saw
# more of it (the bumps read 5.5 m peak to peak at 4 sigma: its noise grows with its range).
checks:
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}     # the hull's lowest point; measured 4.4 m
  - {metric: failsafe_first, kind: equals, value: none}
  - {metric: final_mode, kind: equals, value: altitude}         # flown to the end: no stop and climb
  - {metric: decision_first, kind: equals, value: altitude_raised}
  - {metric: decision_altitude_raised, kind: equals, value: 1}
