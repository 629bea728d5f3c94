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
# Raised (terrain.rough_margin: the floor + (0.5 + 0.5) x the roughness the altimeter measured under
# it, 4 sigma about its line over 30 s) from 3.5 m to 5.0 m at 15 s and in steps to 6.5 m at 43 s
# (the roughness read 1.9 -> 3.3 m as the 30 s filled). The sounder's points ahead were tried for
# it and read 5.5-17 m on slopes, a cliff and a seamount (their noise grows with range): not used.
checks:
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  # the hull's lowest point (the 3 m floor is the altimeter's, amidships): measured 2.3 m while still
  # low over the first bumps; the min-altitude failsafe's 1.5 m never reached
  - {metric: seabed_clearance_min_m, kind: min, limit: 2.0}
  - {metric: failsafe_first, kind: equals, value: none}
  - {metric: final_mode, kind: equals, value: altitude}         # flown to the end: no stop and climb
  - {metric: decision_first, kind: equals, value: altitude_raised}
  - {metric: decision_altitude_raised, kind: equals, value: 1}
