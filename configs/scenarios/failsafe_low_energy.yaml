# Failsafe: low energy. A small battery so that it runs low within the run.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: failsafe_low_energy
description: 'A 60 kJ battery: below 15 % the low-energy failsafe surfaces the vehicle'
duration_s: 900.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 30.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.0
  vehicle:
    power: {hotel_load: 0.0, battery_capacity_kj: 60.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: depth, depth: 30.0, speed: 1.5, heading_deg: 0.0}
events: []
checks:
- {metric: failsafe_bits, kind: min, limit: 128}
- {metric: failsafe_bits, kind: max, limit: 128}
- {metric: failsafe_first_s, kind: max, limit: 600.0}
- {metric: surface_after_failsafe_s, kind: max, limit: 300.0}
