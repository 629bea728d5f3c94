# Schema of configs/sensors.yaml: noise, bias, latency and dropouts per sensor, all from one seed.
# error: true marks a sensor error: a scenario's `sensors: perfect` sets each to 0 (configs.perfect_overrides).
seed: {type: int, min: 0, max: 4294967295, doc: "Seed of the sensor noise generator"}
altimeter_max_range: {type: float, unit: m, min: 1.0, max: 1000.0, doc: "Altimeter range; beyond it the altitude is invalid"}
altimeter_rate_hz: {type: float, unit: Hz, min: 0.1, max: 1000.0, doc: "Ping rate of the altimeter: the range is measured this often and held in between"}
altimeter_beam: {type: str, choices: [body_down, vertical], doc: "body_down: the beam follows the hull's z axis; vertical: gimballed"}
ahrs:
  heading_bias_deg: {error: true, type: float, unit: deg, min: -20.0, max: 20.0, doc: "Constant error of the AHRS heading (NAV_ATTITUDE yaw) after calibration"}
  magnetic_variation_deg: {type: float, unit: deg, min: -180.0, max: 180.0, doc: "Magnetic variation: the AHRS reports true heading minus this (the autopilot's navigation.magnetic_variation_deg adds it back)"}
dvl:
  min_beams: {type: int, min: 1, max: 4, doc: "Bottom lock: at least this many of the four beams with a return; otherwise NAV_DVL lock is water track"}
  scale_factor: {error: true, type: float, unit: "-", min: -0.1, max: 0.1, doc: "Velocity scale error of the DVL, a fraction (bottom and water track)"}
  misalignment_deg: {error: true, type: float, unit: deg, min: -10.0, max: 10.0, doc: "Yaw misalignment of the DVL to the AHRS after calibration"}
  beam_angle_deg: {type: float, unit: deg, min: 5.0, max: 60.0, doc: "Angle of each of the four Janus beams from the hull's z axis"}
  max_range: {type: float, unit: m, min: 1.0, max: 320.0, doc: "Bottom-lock range of the beams: beyond it a beam has no return (-1 on the bus)"}
gps:
  rate_hz: {type: float, unit: Hz, min: 0.1, max: 20.0, doc: "GPS fix rate at the surface"}
  antenna_depth_m: {type: float, unit: m, min: 0.0, max: 5.0, doc: "The antenna is out of the water (fixes possible) at depths above this"}
  time_to_fix_s: {type: float, unit: s, min: 0.0, max: 600.0, doc: "From breaking the surface to the first fix"}
  noise_m: {error: true, type: float, unit: m, min: 0.0, max: 100.0, doc: "1-sigma error of a fix per horizontal axis"}
usbl:
  enabled: {type: bool, doc: "A support vessel's USBL sends fixes over the acoustic link"}
  interval_s: {type: float, unit: s, min: 1.0, max: 3600.0, doc: "Time between USBL pings"}
  ship_ned: {type: vec3, unit: m, min: -1.0e7, max: 1.0e7, doc: "The vessel's transducer, NED"}
  noise_fraction: {error: true, type: float, unit: "-", min: 0.0, max: 0.1, doc: "1-sigma per axis as a fraction of the slant range"}
  noise_min_m: {error: true, type: float, unit: m, min: 0.0, max: 100.0, doc: "Smallest 1-sigma per axis"}
  latency_s: {type: float, unit: s, min: 0.0, max: 60.0, doc: "Processing and modem time on top of the acoustic travel time"}
  dropout: {error: true, type: float, unit: "-", min: 0.0, max: 1.0, doc: "Probability that a fix never arrives"}
  sound_speed: {type: float, unit: m/s, min: 1400.0, max: 1600.0, doc: "Sound speed for the acoustic travel time"}
forward_sonar:
  depressions_deg: {type: floats, unit: deg, min: -30.0, max: 60.0, min_length: 1, max_length: 8, doc: "The forward sonar's beams, each this far below the hull's x axis (a vertical fan; one NAV_FORWARD frame per beam)"}
  max_range: {type: float, unit: m, min: 1.0, max: 600.0, doc: "Range of the forward echo sounder: beyond it no return"}
channels:
  depth: &chan
    noise_std: {error: true, type: float, unit: SI unit of the channel, min: 0.0, max: 1000.0, doc: "Standard deviation of white Gaussian noise (depth m, altitude m, attitude rad, rates rad/s, velocity m/s, position m, pressure Pa, volume m^3, flow m^3/s)"}
    bias: {error: true, type: float, unit: SI unit of the channel, min: -1.0e6, max: 1.0e6, doc: "Constant bias"}
    latency_ms: {error: true, type: float, unit: ms, min: 0.0, max: 5000.0, doc: "Delay from the true value to the frame"}
    dropout: {error: true, type: float, unit: "-", min: 0.0, max: 1.0, doc: "Probability that one sample is invalid"}
  altitude: *chan
  attitude: *chan
  rates: *chan
  velocity: *chan
  water_velocity: *chan
  position: *chan
  tank_pressure: *chan
  water_volume: *chan
  flow: *chan
  dvl_beams: *chan
  forward_range: *chan
