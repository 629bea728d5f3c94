# Sensor imperfections: all zero, so the autopilot sees the true state (as the thesis assumes).
# Schema: configs/schema/sensors.yaml.
seed: 1
altimeter_max_range: 200.0      # m
altimeter_rate_hz: 10.0       # a sonar altimeter's ping rate
altimeter_beam: body_down
dvl:                            # the DVL's four Janus beams, fore/aft/port/starboard in the hull's frame
  beam_angle_deg: 30.0          # from the hull's z axis (RDI Workhorse and Nortek DVL1000: 30 deg)
  max_range: 150.0              # m, bottom lock (a 300 kHz unit: ~150-200 m)
forward_sonar:                  # a forward-looking sonar for obstacle avoidance: a vertical fan of beams
  depressions_deg: [0.0, 8.0, 16.0]   # each beam below the hull's x axis (0: straight ahead, a wall;
                                #   8 deg: the seabed ~57 m ahead of 8 m altitude)
  max_range: 120.0              # m
channels:
  depth:         {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  altitude:      {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  attitude:      {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  rates:         {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  velocity:      {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  position:      {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  tank_pressure: {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  water_volume:  {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  flow:          {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  dvl_beams:     {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}   # each beam's range, m
  forward_range: {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
