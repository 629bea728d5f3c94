# Sensor imperfections: all zero, so the autopilot sees the true state (as the thesis assumes).
# Schema: configs/schema/sensors.yaml.
seed: 1
altimeter_max_range: 200.0      # m
altimeter_rate_hz: 10.0       # a sonar altimeter's ping rate
altimeter_beam: body_down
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
