# Failsafe: altimeter lost, and with it the DVL's bottom lock (which stands in for a lost altimeter
# alone: scenario altimeter_lost_dvl). The altitude mode holds its last depth set point on the
# dropout; after altimeter_timeout_s (10 s) the failsafe surfaces.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: failsafe_altimeter
description: 'Altitude keeping at 10 m; the altimeter and the DVL see nothing from 30 s: hold depth, then surface'
duration_s: 300.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 90.0]
      body_velocity: [1.5, 0.0, 0.0]
      thrust: 70.0
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 10.0, speed: 1.5, heading_deg: 0.0}
events:
- {t: 30.0, type: altimeter_range, range: 0.2}
- {t: 30.0, type: sonar_range, sonar: dvl, range: 0.2}
checks:
- {metric: failsafe_bits, kind: min, limit: 4}
- {metric: failsafe_bits, kind: max, limit: 4}
- {metric: failsafe_delay_s, kind: max, limit: 10.4}
- {metric: surface_after_failsafe_s, kind: max, limit: 300.0}
