# Schema of configs/plant.yaml: which files make the plant, its step, its initial state.
integrator: {type: str, choices: [heun, ab2], doc: "heun: explicit trapezoidal RK2, two force evaluations a step; ab2: Adams-Bashforth 2, one (both second order)"}
dt_us: {type: int, unit: us, min: 1000, max: 100000, doc: "Fixed plant step; simulation time is step_index * dt_us"}
vehicle: {type: path, doc: "Vehicle config (schema vehicle)"}
vbs: {type: path, doc: "VBS config (schema vbs)"}
environment: {type: path, doc: "Environment config (schema environment)"}
sensors: {type: path, doc: "Sensor config (schema sensors)"}
initial:
  position_ned: {type: vec3, unit: m, min: -1.0e7, max: 11000.0, doc: "North, east, depth of the body origin"}
  euler_deg: {type: vec3, unit: deg, min: -360.0, max: 360.0, doc: "Roll, pitch, yaw"}
  body_velocity: {type: vec3, unit: m/s, min: -20.0, max: 20.0, doc: "u, v, w"}
  body_rates: {type: vec3, unit: rad/s, min: -10.0, max: 10.0, doc: "p, q, r"}
  thrust: {type: float, unit: N, min: -5000.0, max: 20000.0, doc: "Thrust already developed at t = 0"}
