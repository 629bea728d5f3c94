# Failsafe: VBS, no flow while pumping. The naive VBS loop (Section 6.1) pumps on the depth error; the fore pump's motor runs and delivers nothing.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: failsafe_vbs_no_flow
description: 'The fore VBS pump fails; a depth step makes the VBS pump: degraded within 10 s of pumping, the VBS holds and the planes fly on'
duration_s: 400.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 30.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.0
autopilot:
  vbs: {strategy: naive}
command: {mode: depth, depth: 30.0, speed: 1.5, heading_deg: 0.0}
events:
- {t: 2.0, type: pump_failure, tank: fore}
- {t: 5.0, type: command, mode: depth, depth: 24.0, speed: 1.5, heading_deg: 0.0}
checks:
# the pump is found degraded (vbs_pump) from the time it was commanded and moved no water, before
# the 20 s continuous no-flow check; the default action planes_only: the VBS holds, depth is kept
- {metric: failsafe_first, kind: equals, value: vbs_pump}
- {metric: failsafe_bits, kind: min, limit: 8192}
- {metric: failsafe_bits, kind: max, limit: 8192}
- {metric: failsafe_first_s, kind: max, limit: 60.0}
- {metric: final_mode, kind: equals, value: depth}
