# Failsafe: sustained overruns. Fault injection makes the attitude task overrun its 800 us budget on every run.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: failsafe_overrun
description: 'The attitude task takes 2 ms more from 30 s to 40 s (fault injection): sustained overruns surface the vehicle, which stays surfaced after they stop'
duration_s: 300.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 30.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.0
autopilot:
  vbs: {strategy: coupled}
command: {mode: depth, depth: 30.0, speed: 1.5, heading_deg: 0.0}
events:
- {t: 30.0, type: inject, task: attitude, busy_us: 2000}
# the fault clears at 40 s, 9.5 s after the failsafe took it (30.5 s): the failsafe must stay latched
# and surface the vehicle though the overruns stopped (the checks below). In lockstep an overrun
# changes nothing but the counters (every due task runs), so the flight is the same as under a fault
# to the end, which cost the regression 27 s of CPU in a busy loop
- {t: 40.0, type: inject, task: attitude, busy_us: 0}
checks:
- {metric: failsafe_bits, kind: min, limit: 2048}
- {metric: failsafe_bits, kind: max, limit: 2048}
- {metric: failsafe_delay_s, kind: max, limit: 1.5}
- {metric: surface_after_failsafe_s, kind: max, limit: 300.0}
# latched: still surfacing at the end, at the surface, though the overruns stopped at 40 s
- {metric: final_mode, kind: equals, value: surface}
- {metric: depth_final_m, kind: max, limit: 1.0}
