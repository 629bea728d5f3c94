# The plant process: its step and the files that describe the vehicle and its world.
dt_us: 20000                    # 50 Hz, the autopilot's fast-loop rate
integrator: ab2                 # one force evaluation a step; heun (RK2) takes two
vehicle: vehicle.yaml
vbs: vbs.yaml
environment: environment.yaml
sensors: sensors.yaml
initial:
  position_ned: [0.0, 0.0, 10.0]
  euler_deg: [0.0, 0.0, 0.0]
  body_velocity: [0.0, 0.0, 0.0]
  body_rates: [0.0, 0.0, 0.0]
  thrust: 0.0
