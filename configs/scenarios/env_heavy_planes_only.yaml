# Envelope scenario (issue 15): today's autopilot with the VBS off, taking on the VBS's whole
# capacity (56 kg) over a 10 deg climb: the planes alone cannot carry it at 1.5 m/s, and the speed
# assist (docs/guidance.md "Too slow for the planes") takes the vehicle to 2.0 m/s, where they can.
# Before the speed assist: on the seabed 302 s (from 326 s), the minimum-altitude failsafe 1.6 s
# before contact; sped up only once the bow planes were pinned, it could not accelerate and sank.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: env_heavy_planes_only
description: 56 kg taken on at 0.14 kg/s over a 10 deg climb at 1.5 m/s, VBS off (planes alone)
duration_s: 900.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 292.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.6
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
      - {type: flat, depth: 300.0}
      - {type: incline, slope_deg: 10.0, start: 300.0, end: 1000000.0}
autopilot:
  vbs: {strategy: "off"}
command: {mode: altitude, altitude: 10.0, heading_deg: 0.0, speed: 1.5}
events:
- {t: 50.0, type: payload_rate, name: cable, rate: 0.14}
- {t: 450.0, type: payload_rate, name: cable, rate: 0.0}
checks:
  # timing budgets, on the autopilot's CPU time in lockstep (as the other scenarios)
  - {metric: overruns, kind: max, limit: 50}
  - {metric: task_mode_p99_us, kind: max, limit: 1000.0}
  # the envelope's bounds: never on the seabed, never below the altitude floor (3 m)
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}   # measured 5.85 m
  - {metric: altitude_rms_m, kind: max, limit: 1.03}   # measured 0.77 m, +20 % +0.1
  # measured 0.421 m/s: the vehicle flies at 2.0 m/s for the rest of the run on purpose (a note says
  # so), against the 1.5 m/s commanded; the limit is that, not speed control failing: +10 %
  - {metric: speed_rms_err_mps, kind: max, limit: 0.47}
  - {metric: energy_total_kj, kind: max, limit: 620.0}   # measured 538 kJ, +15 % +1
  - {metric: failsafe_first, kind: equals, value: none}
