# The sensors of a mid-grade survey AUV: the navigation sensors' systematic errors (AHRS heading, DVL
# scale and misalignment) and the DVL's noise, with their sources; the other channels are ideal
# (their errors are the failsafe and robustness scenarios' to set). The thesis assumed perfect
# sensors: its scenarios say `sensors: perfect` (every key the schema marks as an error set to 0).
# Schema: configs/schema/sensors.yaml.
seed: 1
altimeter_max_range: 200.0      # m
altimeter_rate_hz: 10.0       # a sonar altimeter's ping rate
altimeter_beam: body_down
ahrs:                           # attitude and heading reference: NAV_ATTITUDE's yaw is its heading
  heading_bias_deg: 0.1         # after calibration. A fibre-optic AHRS (iXblue Octans): 0.1 deg sec(lat);
                                #   a magnetic/MEMS one (TCM, Xsens): 0.5-1 deg
  magnetic_variation_deg: 0.0   # a magnetic heading reads true - variation (the autopilot adds it back)
dvl:                            # the DVL's four Janus beams, fore/aft/port/starboard in the hull's frame
  beam_angle_deg: 30.0          # from the hull's z axis (RDI Workhorse and Nortek DVL1000: 30 deg)
  max_range: 150.0              # m, bottom lock (a 300 kHz unit: ~150-200 m)
  min_beams: 3                  # bottom lock: at least this many beams with a return (3 solve the velocity)
  scale_factor: 0.002           # velocity scale error, a fraction (RDI Workhorse 600 kHz: 0.2 %, Nortek
                                #   DVL1000: 0.1 %); bottom and water track alike
  misalignment_deg: 0.05        # DVL-to-AHRS yaw after calibration (0.05-0.1 deg)
gps:                            # at the surface only: the antenna out of the water
  rate_hz: 1.0
  antenna_depth_m: 0.6          # the antenna is clear of the water at depths above this (the depth sensor
                                #   on the centreline: the hull's radius 0.37 m and a 0.25 m mast)
  time_to_fix_s: 30.0           # from breaking the surface to the first fix (a warm start: 25-35 s)
  noise_m: 2.5                  # 1-sigma per axis (a single-frequency receiver: CEP ~2.5 m)
usbl:                           # fixes from a support vessel's USBL, sent to the vehicle by acoustic modem
  enabled: false
  interval_s: 10.0
  ship_ned: [0.0, 0.0, 0.0]     # the vessel's transducer (m, NED)
  noise_fraction: 0.005         # 1-sigma per axis as a fraction of the slant range (Sonardyne Ranger 2: 0.1-0.5 %)
  noise_min_m: 0.3
  latency_s: 1.0                # processing and modem time on top of the acoustic travel time
  dropout: 0.05                 # a fix that never arrives (multipath, the modem)
  sound_speed: 1500.0           # m/s
forward_sonar:                  # a forward-looking sonar for obstacle avoidance: a vertical fan of beams
  depressions_deg: [0.0, 8.0, 16.0]   # each beam below the hull's x axis (0: straight ahead, a wall;
                                #   8 deg: the seabed ~57 m ahead of 8 m altitude)
  max_range: 120.0              # m
channels:
  depth:         {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  altitude:      {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  attitude:      {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  rates:         {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  velocity:      {noise_std: 0.003, bias: 0.0, latency_ms: 0.0, dropout: 0.0}   # DVL bottom track, m/s
                                # (a 600 kHz DVL at 1.5 m/s: ~3 mm/s a sample after its averaging)
  water_velocity: {noise_std: 0.005, bias: 0.0, latency_ms: 0.0, dropout: 0.0}  # DVL water track, m/s
                                # (the water layer's own turbulence on top)
  position:      {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  tank_pressure: {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  water_volume:  {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  flow:          {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
  dvl_beams:     {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}   # each beam's range, m
  forward_range: {noise_std: 0.0, bias: 0.0, latency_ms: 0.0, dropout: 0.0}
