# Schema of a SIL scenario (configs/scenarios/*.yaml).
name: {type: str, doc: "Short name, used for files and plots"}
description: {type: str, doc: "What the scenario shows (one or two sentences)"}
duration_s: {type: float, unit: s, min: 1.0, max: 1000000.0, doc: "Simulated time"}
kind: {type: str, choices: [vehicle, tank_bench], default: vehicle, doc: "vehicle: plant and autopilot over the bus; tank_bench: one VBS tank at a fixed sea pressure (Figs 5.10, 5.18)"}
bench:
  type: any
  default: {}
  doc: "tank_bench only: {test: cycle, modes: [...], pressures_mpa: [...]} (Fig 5.10) or {test: mass_step, air_mode, p_sw_mpa, target_kg, t_up, t_down} (Fig 5.18)"
line_min_length_m: {type: float, unit: m, min: 0.0, max: 1.0e7, default: 500.0, doc: "Line keeping (line_rms_m): only mission legs at least this long are survey lines; a shorter one joins two lines (the vehicle turns on it)"}
line_run_in_m: {type: float, unit: m, min: 0.0, max: 100000.0, default: 200.0, doc: "Line keeping (line_rms_m): each mission leg's cross-track is counted beyond this far along it (the turn onto the line is not the line)"}
sensors: {type: str, choices: [vehicle, perfect], default: vehicle, doc: "vehicle: the sensors of configs/sensors.yaml (a mid-grade survey AUV's); perfect: every sensor error zeroed (the thesis' assumption), the scenario's own plant.sensors overrides on top"}
plant: {type: any, default: {}, doc: "Overrides of the plant's files, keyed plant / vehicle / vbs / environment / sensors (each validated against its schema)"}
autopilot: {type: any, default: {}, doc: "Overrides of configs/autopilot.yaml (gains, VBS strategy, task table)"}
command:
  mode: {type: str, choices: [idle, depth, altitude, manual, mission, surface], doc: "Mode commanded after the first exchange"}
  depth: {type: float, unit: m, min: 0.0, max: 11000.0, default: 10.0, doc: "Depth set point (mode depth)"}
  altitude: {type: float, unit: m, min: 0.0, max: 1000.0, default: 10.0, doc: "Altitude set point (mode altitude)"}
  heading_deg: {type: float, unit: deg, min: -360.0, max: 360.0, default: 0.0, doc: "Heading set point"}
  pitch_deg: {type: float, unit: deg, min: -80.0, max: 80.0, default: 0.0, doc: "Pitch set point"}
  speed: {type: float, unit: m/s, min: 0.0, max: 5.0, default: 1.5, doc: "Speed set point"}
  use_planes: {type: bool, default: true, doc: "False: planes neutral, depth and pitch left to the VBS"}
mission:
  type: list
  min_length: 0
  max_length: 256
  default: []
  doc: "Waypoints for mode mission: north, east (m) and a depth or an altitude; speed 0 = cruise speed"
  items:
    north: {type: float, unit: m, min: -1.0e7, max: 1.0e7, doc: "North of the origin"}
    east: {type: float, unit: m, min: -1.0e7, max: 1.0e7, doc: "East of the origin"}
    kind: {type: str, choices: [depth, altitude], doc: "What 'value' holds"}
    value: {type: float, unit: m, min: 0.0, max: 11000.0, doc: "Depth or altitude at this waypoint"}
    speed: {type: float, unit: m/s, min: 0.0, max: 5.0, default: 0.0, doc: "Speed to it (0: cruise)"}
events:
  type: list
  min_length: 0
  max_length: 256
  doc: "Timed events, applied before the plant step at their time"
  items:
    type: union
    variants:
      command:
        t: {type: float, unit: s, min: 0.0, max: 1000000.0, doc: "When"}
        mode: {type: str, choices: [idle, depth, altitude, manual, surface], doc: "New mode"}
        depth: {type: float, unit: m, min: 0.0, max: 11000.0, default: 10.0, doc: "Depth set point"}
        altitude: {type: float, unit: m, min: 0.0, max: 1000.0, default: 10.0, doc: "Altitude set point"}
        heading_deg: {type: float, unit: deg, min: -360.0, max: 360.0, default: 0.0, doc: "Heading set point"}
        pitch_deg: {type: float, unit: deg, min: -80.0, max: 80.0, default: 0.0, doc: "Pitch set point"}
        speed: {type: float, unit: m/s, min: 0.0, max: 5.0, default: 1.5, doc: "Speed set point"}
        use_planes: {type: bool, default: true, doc: "Planes active"}
      payload_rate:
        t: {type: float, unit: s, min: 0.0, max: 1000000.0, doc: "When"}
        name: {type: str, doc: "Payload name (vehicle.yaml payload)"}
        rate: {type: float, unit: kg/s, min: -100.0, max: 100.0, doc: "Mass rate (negative: paid out)"}
      current:
        t: {type: float, unit: s, min: 0.0, max: 1000000.0, doc: "When"}
        ned: {type: vec3, unit: m/s, min: -5.0, max: 5.0, doc: "Water current from then on"}
      altimeter_range:
        t: {type: float, unit: s, min: 0.0, max: 1000000.0, doc: "When"}
        range: {type: float, unit: m, min: 0.0, max: 1000.0, doc: "Altimeter range from then on (small: the altimeter sees nothing)"}
      sonar_range:
        t: {type: float, unit: s, min: 0.0, max: 1000000.0, doc: "When"}
        sonar: {type: str, choices: [dvl, forward], doc: "The DVL's four beams (bottom lock) or the forward echo sounder"}
        range: {type: float, unit: m, min: 0.0, max: 1000.0, doc: "Its range from then on (small: it sees nothing)"}
      sensor_fault:
        t: {type: float, unit: s, min: 0.0, max: 1000000.0, doc: "When"}
        channel: {type: str, choices: [depth, altitude, attitude, rates, velocity, position, dvl, fwd], doc: "Which sensor (dvl: the DVL's beam ranges, fwd: the forward echo sounder)"}
        noise_std: {type: float, unit: SI unit of the channel, min: 0.0, max: 1000.0, default: 0.0, doc: "White noise from then on"}
        bias: {type: float, unit: SI unit of the channel, min: -1.0e6, max: 1.0e6, default: 0.0, doc: "Bias from then on"}
        dropout: {type: float, unit: "-", min: 0.0, max: 1.0, default: 0.0, doc: "Probability a sample is invalid (1: the sensor is dead)"}
      pump_failure:
        t: {type: float, unit: s, min: 0.0, max: 1000000.0, doc: "When"}
        tank: {type: str, choices: [fore, aft], doc: "Which VBS's pump stops delivering"}
      leak:
        t: {type: float, unit: s, min: 0.0, max: 1000000.0, doc: "When the pressure hull's leak sensor gets wet"}
        where: {type: str, choices: [hull], default: hull, doc: "Which leak sensor"}
      air_leak:
        t: {type: float, unit: s, min: 0.0, max: 1000000.0, doc: "When"}
        tank: {type: str, choices: [fore, aft], doc: "Which VBS"}
        from: {type: str, choices: [tank, charge], doc: "The VBS tank's air or its charge tank's"}
        rate: {type: float, unit: kg/s, min: 0.0, max: 10.0, doc: "Air lost per second"}
      inject:
        t: {type: float, unit: s, min: 0.0, max: 1000000.0, doc: "When (autopilot-side fault injection)"}
        task: {type: str, choices: [nav, failsafe, mode, attitude, thrust, vbs, output, heartbeat, telemetry], doc: "Task made slow"}
        busy_us: {type: int, unit: us, min: 0, max: 100000, doc: "Extra execution time of that task from then on (0: off)"}
checks:
  type: list
  min_length: 0
  max_length: 256
  doc: "Pass/fail checks on the run's metrics (summary.json names, docs/metrics.md): 'max' (metric <= limit), 'min' (metric >= limit), 'equals' (metric == value, for text metrics such as final_mode) or 'in' (metric one of values). A check naming no known metric is refused before the run"
  items:
    metric: {type: str, doc: "Metric name, see docs/metrics.md"}
    kind: {type: str, choices: [max, min, equals, in], doc: "max: metric <= limit; min: metric >= limit; equals: metric == value; in: metric in values"}
    limit: {type: float, unit: metric's, min: -1.0e12, max: 1.0e12, default: null, nullable: true, doc: "The limit (max, min)"}
    value: {type: scalar, default: null, doc: "The value (equals)"}
    values: {type: scalars, default: [], doc: "The allowed values (in)"}
mission_tolerance_m:
  type: float
  unit: m
  min: 0.01
  max: 1000.0
  default: 2.0
  doc: "A mission item counts as reached (metric item_N_reached) only when the autopilot acquired it and its depth or altitude was within this of the item's at that time"
