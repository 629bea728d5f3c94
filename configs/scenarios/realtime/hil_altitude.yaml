# Real time end to end across the HIL bridge (not in the lockstep regression: its figures are the
# wall clock's). The plant in real time on the simulation bus, the autopilot in real time on the
# target's bus, python -m hil_bridge between them:
#   python -m sil run configs/scenarios/realtime/hil_altitude.yaml --hil --sched-fifo 50 --cpus 1 --gc-freeze
# Target on the 2-core development machine, with those options: tick start lateness p99 <= 2 ms at
# 50 Hz, at most 3 overruns (this VM's CPU stalls, idle or loaded: docs/performance.md "Real time
# under load"; measured 65-215 us and 0-2 overruns with or without two CPU hogs).
name: hil_altitude
description: Altitude keeping over the 2 m / 75 m sinusoid in real time across the HIL bridge
duration_s: 30.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 90.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.0
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
        - {type: flat, depth: 100.0}
        - {type: sinusoid, amplitude: 2.0, wavelength: 75.0, phase_deg: 0.0}
command: {mode: altitude, altitude: 10.0, speed: 1.5, heading_deg: 0.0}
events: []
checks:
  - {metric: overruns, kind: max, limit: 3}                  # measured 0-2 with the options, 0-3 without; the VM's stalls
  - {metric: tick_lateness_p99_us, kind: max, limit: 2000.0}  # measured 65-215 us with the options; 3.3 ms without, loaded
  - {metric: altitude_rms_m, kind: max, limit: 2.0}           # lockstep gives 1.24 m over these 30 s
  - {metric: bridge_sim_to_target_dropped, kind: max, limit: 0}
  - {metric: bridge_target_to_sim_dropped, kind: max, limit: 0}
