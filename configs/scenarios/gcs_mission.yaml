# A ground-station session: the vehicle holds 10 m at 2 m/s heading north and waits; a ground
# station (MAVProxy in tests/gcs/test_mavproxy.py) reads and sets parameters, uploads a mission
# and starts it. Run it with a ground link: python -m sil run configs/scenarios/gcs_mission.yaml
# --pace 10 --gcs udpout:127.0.0.1:14550. Without a ground station the vehicle only holds depth.
name: gcs_mission
description: Depth hold at 10 m waiting for a mission from the ground station
duration_s: 420.0
plant:
  plant:
    initial:
      position_ned: [0.0, 0.0, 10.0]
      body_velocity: [2.0, 0.0, 0.0]
      thrust: 125.6
# the ground's mission ends holding its depth (not the default surfacing): the depth check judges
# the run against its command's 10 m, and sil's metrics do not know a mission sent from the ground
autopilot: {mission_end: {action: depth_hold}}
command: {mode: depth, depth: 10.0, speed: 2.0, heading_deg: 0.0}
events: []
checks:
  - {metric: overruns, kind: max, limit: 50}
  - {metric: depth_rms_m, kind: max, limit: 2.0}      # measured 0.0x m
