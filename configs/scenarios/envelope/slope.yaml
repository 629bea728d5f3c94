# Envelope family: a seabed slope rising (or falling) 200 m along track, 8 m altitude. The sweep
# varies the slope, the speed and the VBS strategy:
#   python -m sil sweep configs/scenarios/envelope/slope.yaml \
#     --grid plant.environment.seabed.components.1.slope_deg=-30,-20,-10,0,10,20,30 \
#     --grid command.speed=0.8,1.2,1.6,2.0 --grid autopilot.vbs.strategy=off,coupled,guard \
#     --map slope_deg,speed,strategy --out out/envelope
# Schema: configs/schema/scenario.yaml. Today's autopilot: gain schedule and terrain guidance on.
name: envelope_slope
description: "Seabed slope over 200 m at 8 m altitude: the envelope family (slope x speed x strategy)"
duration_s: 600.0
plant:
  plant: {initial: {position_ned: [0.0, 0.0, 292.0], body_velocity: [1.5, 0.0, 0.0], thrust: 70.6}}
  environment:
    seabed:
      azimuth_deg: 0.0
      components:
        - {type: flat, depth: 300.0}
        - {type: incline, slope_deg: 20.0, start: 150.0, end: 350.0}
autopilot:
  vbs: {strategy: coupled}
command: {mode: altitude, altitude: 8.0, heading_deg: 0.0, speed: 1.5}
events: []
checks:
  # the envelope's bounds (the issue's): never on the seabed, never below the altitude floor (3 m),
  # altitude and speed errors bounded
  - {metric: seabed_contact_s, kind: max, limit: 0.0}
  - {metric: seabed_clearance_min_m, kind: min, limit: 3.0}
  - {metric: altitude_rms_m, kind: max, limit: 2.0}
  - {metric: speed_rms_err_mps, kind: max, limit: 0.15}
  - {metric: failsafe_first, kind: equals, value: none}
