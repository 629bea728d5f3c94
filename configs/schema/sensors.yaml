# Schema of configs/sensors.yaml: noise, bias, latency and dropouts per sensor, all from one seed.
seed: {type: int, min: 0, max: 4294967295, doc: "Seed of the sensor noise generator"}
altimeter_max_range: {type: float, unit: m, min: 1.0, max: 1000.0, doc: "Altimeter range; beyond it the altitude is invalid"}
altimeter_rate_hz: {type: float, unit: Hz, min: 0.1, max: 1000.0, doc: "Ping rate of the altimeter: the range is measured this often and held in between"}
altimeter_beam: {type: str, choices: [body_down, vertical], doc: "body_down: the beam follows the hull's z axis; vertical: gimballed"}
dvl:
  beam_angle_deg: {type: float, unit: deg, min: 5.0, max: 60.0, doc: "Angle of each of the four Janus beams from the hull's z axis"}
  max_range: {type: float, unit: m, min: 1.0, max: 320.0, doc: "Bottom-lock range of the beams: beyond it a beam has no return (-1 on the bus)"}
forward_sonar:
  depressions_deg: {type: floats, unit: deg, min: -30.0, max: 60.0, min_length: 1, max_length: 8, doc: "The forward sonar's beams, each this far below the hull's x axis (a vertical fan; one NAV_FORWARD frame per beam)"}
  max_range: {type: float, unit: m, min: 1.0, max: 600.0, doc: "Range of the forward echo sounder: beyond it no return"}
channels:
  depth: &chan
    noise_std: {type: float, unit: SI unit of the channel, min: 0.0, max: 1000.0, doc: "Standard deviation of white Gaussian noise (depth m, altitude m, attitude rad, rates rad/s, velocity m/s, position m, pressure Pa, volume m^3, flow m^3/s)"}
    bias: {type: float, unit: SI unit of the channel, min: -1.0e6, max: 1.0e6, doc: "Constant bias"}
    latency_ms: {type: float, unit: ms, min: 0.0, max: 5000.0, doc: "Delay from the true value to the frame"}
    dropout: {type: float, unit: "-", min: 0.0, max: 1.0, doc: "Probability that one sample is invalid"}
  altitude: *chan
  attitude: *chan
  rates: *chan
  velocity: *chan
  position: *chan
  tank_pressure: *chan
  water_volume: *chan
  flow: *chan
  dvl_beams: *chan
  forward_range: *chan
