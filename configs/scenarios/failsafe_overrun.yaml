# Failsafe: sustained overruns. Fault injection makes the attitude task overrun its 800 us budget on every run.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: failsafe_overrun
description: 'The attitude task takes 2 ms more from 30 s (fault injection): sustained overruns surface the vehicle'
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
checks:
- {metric: failsafe_bits, kind: min, limit: 2048}
- {metric: failsafe_bits, kind: max, limit: 2048}
- {metric: failsafe_delay_s, kind: max, limit: 1.5}
- {metric: surface_after_failsafe_s, kind: max, limit: 300.0}
