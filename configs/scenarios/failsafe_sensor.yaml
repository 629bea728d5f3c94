# Failsafe: sensor. Velocity samples flagged invalid from 30 s; after sensor_timeout_s (1 s) the failsafe surfaces.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: failsafe_sensor
description: 'The DVL (body velocity) dies at 30 s: the sensor failsafe surfaces the vehicle'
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
- {t: 30.0, type: sensor_fault, channel: velocity, dropout: 1.0}
checks:
- {metric: failsafe_bits, kind: min, limit: 2}
- {metric: failsafe_bits, kind: max, limit: 2}
- {metric: failsafe_delay_s, kind: max, limit: 1.3}
- {metric: surface_after_failsafe_s, kind: max, limit: 300.0}
