# Failsafe: leak. The pressure hull's leak sensor reads wet at 30 s; the failsafe latches within a failsafe-task period and the emergency surface (planes up, thrust, VBS blowing) brings the vehicle up.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: failsafe_leak
description: 'Leak sensor wet at 30 s: the leak failsafe surfaces the vehicle'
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
- {t: 30.0, type: leak}
checks:
- {metric: failsafe_bits, kind: min, limit: 64}
- {metric: failsafe_bits, kind: max, limit: 64}
- {metric: failsafe_delay_s, kind: max, limit: 0.3}
- {metric: surface_after_failsafe_s, kind: max, limit: 300.0}
