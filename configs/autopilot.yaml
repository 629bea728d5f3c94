# The autopilot: task table, the thesis' gains (Chapter 3) and limits. Schema: configs/schema/autopilot.yaml.
tick_hz: 50.0
tasks:
  #   name       rate Hz  budget us  priority
  - {name: nav,       rate_hz: 50.0, budget_us: 300,  priority: 0}
  - {name: failsafe,  rate_hz: 10.0, budget_us: 300,  priority: 1}
  - {name: mode,      rate_hz: 10.0, budget_us: 1000, priority: 2}
  - {name: attitude,  rate_hz: 50.0, budget_us: 800,  priority: 3}
  - {name: thrust,    rate_hz: 50.0, budget_us: 200,  priority: 4}
  - {name: vbs,       rate_hz: 10.0, budget_us: 800,  priority: 5}
  - {name: output,    rate_hz: 50.0, budget_us: 500,  priority: 6}
  - {name: heartbeat, rate_hz: 1.0,  budget_us: 500,  priority: 9}
  - {name: telemetry, rate_hz: 50.0, budget_us: 1500, priority: 10}   # the ground link, after the outputs
start_armed: true               # SIL scenarios fly from t = 0; a vehicle's config says false and arms from the GCS
vehicle_length: 7.4             # m
fins:
  fore: [0, 1]                  # DBC fin0 fore_0, fin1 fore_180
  aft_1: [2, 3]                 # fin2 aft_1_45, fin3 aft_1_225
  aft_2: [4, 5]                 # fin4 aft_2_135, fin5 aft_2_315
  limit_deg: 20.0
  mix: pitch_first              # at the limit the pitch share first, heading what is left (thesis: each clipped)
  yaw_reserve_deg: 3.0          # ... but the heading keeps up to this of each diagonal (it must not freeze at low speed)
thrust: {kp: 1000.0, ki: 200.0, min: -150.0, max: 400.0,   # min < 0: brakes (vehicle.yaml thruster) ...
         brake_margin_mps: 0.05}                          # ... once this much over the set speed
depth: {kp_deg_per_m: 4.0, ki_deg_per_m_s: 0.05, kd_deg_s_per_m: 4.0}
pitch: {kp: 1.5, ki: 0.05, kd: 4.0}
heading: {kp: 3.0, ki: 0.1, kd: 3.0}
gain_schedule:
  # A plane's force goes with u^2: the depth, pitch and heading gains above are the thesis' (tuned
  # at 1.5-2 m/s) and are scaled by (reference/u)^2 within [min_scale, max_scale]; the VBS coupling
  # gains by (u/reference)^2 (a degree of plane is that much less force to trim away). Off, the
  # gains are the thesis' at every speed (the Chapter 3 figures reproduce them so).
  enabled: true
  reference_speed_mps: 1.5
  min_scale: 0.5
  max_scale: 4.0
  speed_tau_s: 5.0
  depth_max_scale: 2.0          # the depth loop's gains at most this scale (its bow planes' 1 deg/s, as the heading's)
  heading_kp_exponent: 0.0      # below the reference speed the heading's P and I go with (u_ref/u)^this and its
  heading_kd_exponent: 2.0      #   D with (u_ref/u)^this, at most heading_kd_max_scale: its fins move 1 deg/s at
  heading_kd_max_scale: 8.0     #   any speed (docs/guidance.md "Heading at low speed")
large_depth_change: {threshold_m: 50.0, hysteresis_m: 2.0, pitch_deg: 45.0}
speed_assist:
  # the planes' force goes with u^2: where they cannot move the vehicle at its set speed, it speeds
  # up (docs/guidance.md "Too slow for the planes"); never the VBS filled for a descent
  enabled: true
  descend_speed_mps: 1.2        # too shallow by error_m, not closing for after_s: up to this (below it only) ...
  error_m: 3.0                  # ... back once the error is half of this
  after_s: 10.0
  climb_speed_mps: 2.0          # too deep, the bow planes lifting at climb_planes of their limit for
  climb_planes: 0.8             #   climb_after_s and the VBS unable to lift: up to this (56 kg on the
  climb_after_s: 6.0            #   planes alone is held at 2.0 m/s, not at 1.5) ...
  release_planes: 0.3           # ... back once they would be at most this at the set speed, for after_s
                                #   (0.5 let a vehicle still taking on mass slow down and sink: it could
                                #   not accelerate again once heavy)
waypoints:
  hit_radius_lengths: 2.0
  close_radius_lengths: 4.0
  guidance: ilos                    # ilos: hold the line between waypoints (integral line of sight);
                                    #   aim: steer at the waypoint from wherever the vehicle is (Eq. 3.15)
  lookahead_lengths: 4.0            # ilos: Delta, in vehicle lengths (30 m)
  ilos_gain: 0.2                    # ilos: sigma, the integral's weight (takes up a cross current's crab)
  sequencing: along_track           # a leg also ends when its end is passed, whatever the cross-track: the
                                    #   waypoint is missed (a note), the next leg taken; radius: the thesis' r0/r1 only
  turn_radius_lengths: 12.0         # turn anticipation (along_track): the turn onto the next leg starts
                                    #   R tan(dchi/2) before the corner (at most 2 R), R = 12 lengths (89 m): this
                                    #   plant's 90 deg advance at full rudder, 78-91 m at 0.8-2.0 m/s (it skids:
                                    #   26 deg of sideslip at 1.5 m/s, docs/guidance.md); 0: fly to each waypoint
mission_end:                        # after the last item (a MAVLink mission ending in NAV_LOITER_UNLIM loiters)
  action: surface                   # surface: a surfacing (not an emergency); loiter: circle the last item at its
                                    #   depth or altitude (terrain guidance on); depth_hold: hold the depth and
                                    #   heading it ends at and drive on (the thesis' figures; 5 km in one case)
  loiter_radius_lengths: 50.0       # loiter: the circle's radius (370 m: flown 392-425 m in a 0.3 m/s current;
                                    #   a 222 m one 250-550 m: the full-rudder circle is ~150 m, its skid large)
navigation:                         # the position estimate (autopilot/navigation.py): DVL dead reckoning,
                                    #   the water current, GPS and USBL fixes
  start_north_m: 0.0                # the launch point, as the operator enters it before the dive (the
  start_east_m: 0.0                 #   SIL harness sets it from the scenario's start), and its 1-sigma
  start_sigma_m: 1.0
  magnetic_variation_deg: 0.0       # added to the AHRS heading (0: an AHRS that gives true heading)
  dvl_sigma_mps: 0.01               # the bottom-track velocity error per axis the filter assumes (1-sigma)
  water_sigma_mps: 0.03             # the water track's
  current_walk: 0.001               # m/s per sqrt(s): how fast the current may change
  current_sigma_mps: 0.3            # the current's 1-sigma before anything is known of it
  fix_gate: 13.8                    # a fix whose normalised innovation exceeds this is refused (chi-square,
                                    #   2 degrees of freedom: 99.9 %)
  drift_fraction: 0.0025            # the sensors' systematic error, per axis, a fraction of the distance run:
                                    #   the mid-grade sensors of configs/sensors.yaml (heading 0.1 deg + DVL
                                    #   misalignment 0.05 deg across, scale 0.2 % along) make 0.33 % DRMS
  no_lock_sigma_mps: 0.5            # no DVL lock of any kind (near the surface): the vehicle is taken to drift
                                    #   with the current, each axis' sigma growing this much a second
  thrust_drag_n_per_mps2: 31.4      # no lock: the speed through the water from the measured thrust, T = k u^2
                                    #   (this hull: 70.6 N at 1.5 m/s); 0: drift with the current only ...
  surface_speed_sigma_mps: 0.3      # ... each axis' sigma growing this much a second on it (a fifth of 1.5 m/s)
  heading_bias_deg: 0.0             # a heading bias beyond drift_fraction's sensors (an uncalibrated compass):
                                    #   in the filter's drift, sin(bias)/sqrt(2) per axis in quadrature
  launch_fix_wait_s: 120.0          # a mission begun at the surface waits up to this for a GPS fix (0: no wait)
altitude:
  floor_m: 3.0
  floor_pitch_deg: 15.0
  dropout_timeout_s: 2.0
  dropout_action: hold_depth
  max_step_m: 2.0
  seabed_rate_tau_s: 2.0
terrain:
  # Seeing and following the seabed ahead (autopilot/terrain.py, docs/guidance.md). With guidance,
  # altitude hold and altitude legs fly parallel to the seabed (slope from the DVL's beams), climb
  # early for what the forward sounder sees, slow down where the terrain is steeper than the
  # vehicle can follow and, as the last resort, stop and climb (VBS blowing). Off: the thesis'
  # altitude keeping (pitch set point as commanded, the altimeter alone).
  guidance: true
  depth_guard_m: 5.0            # with guidance, depth holds and a mission's depth legs keep this over the seabed under
                                #   and ahead (a depth raised is a declared decision); 0: off
  dvl_beam_angle_deg: 30.0      # the DVL's Janus beams from the hull's z axis (sensors.yaml dvl)
  slope_tau_s: 1.0              # low-pass on the fitted seabed slope
  memory_m: 150.0               # forward-sonar points remembered this far ahead
  wall_beam_deg: 5.0            # a return from a beam within this of level is a wall of unseen height ...
  wall_margin_m: 10.0           # ... remembered this much higher than where the beam met it
  clear_fraction: 0.7           # the planned path keeps this much of the wanted altitude over each point ahead
  climb_fraction: 0.6           # the planned climb over terrain ahead, a fraction of the steepest
  max_pitch_deg: 45.0           # the steepest pitch the planes hold at gain_schedule.reference_speed_mps
                                #   (sin of it scales with u^2: the stern planes' moment). Measured on
                                #   the plant: 20 deg held at 1.0 m/s, planes saturated -> ~50 deg at 1.5
  pitch_lag_s: 3.0              # the pitch loop answers after this ...
  pitch_rate_deg_s: 1.0         # ... and turns at this rate (Fig. 3.14: 10 deg in about 15 s): paths
                                #   over the terrain ahead are planned with these turns
  max_dive_deg: 25.0            # never steeper nose down: a descent must end in a pull-up the forward
                                #   sounder has seen room for (a steeper falling seabed is followed late)
  dive_fraction: 0.55           # dives at most this fraction of the steepest pitch at the speed ...
  dive_floor_deg: 15.0          # ... but up to this whatever the speed, the planes permitting (25 deg
                                #   from 1.6 m/s, 15 deg at 1.2, the planes' 11.6 deg at 0.8)
  gate_pitch_deg: 2.0           # pitch this far from the guidance's: a manoeuvre for the VBS (vbs.manoeuvre_gate)
  descent_lead: 0.5             # the depth loop's set point at most as far below the vehicle as gives half a
                                #   full plane from its P term (2.5 m at 1.5 m/s, 0.7 m at 0.8); climbs are not limited
  depth_to_pitch_m: 40.0        # a depth error adds atan(error / this) of pitch
  slow_speed_mps: 0.8           # speed while the terrain ahead is steeper than the vehicle can follow
  fast_speed_mps: 1.5           # below it, a climb the planes hold only faster: up to this, not stop and climb (0: never)
  avoid_clearance_m: 1.5        # predicted clearance below this at the steepest climb: stop and climb ...
  stop_range_m: 15.0            # ... stopped (braking) while the forward sonar sees terrain this close;
                                #   a wall whose top is not seen: slow down within the stopping distance
                                #   (u^2 / 2 brake_decel + this) at this speed, stop within the slow speed's
  brake_decel_mps2: 0.05        # braking: -150 N on ~2500 kg (with added mass) and the drag, conservative
  resume_after_s: 20.0          # the terrain followable again this long: back to the set speed
  raise_step_m: 1.0             # an altitude it cannot hold over this seabed (a stop and climb with no wall
  raise_max_m: 10.0             #   ahead, or under its floor) is raised a step at a time, at most this much
                                #   over the commanded one (a declared decision), instead of stopping
  rough_margin: 0.5             # ... and at once to the floor + (0.5 + this) x the seabed's roughness under it
                                #   (4 sigma about its line over the last 30 s, from the altimeter)
authority:
  # what the planes and the VBS can do at this speed (autopilot/authority.py): shared by the terrain
  # guidance (how steep a path can be flown) and the VBS (how much of it to carry)
  plane_share: 0.8              # the planes are planned to give at most this of their vertical speed
  tank_rate_kg_s: 0.15          # both tanks together, pumping (5 L/min each at 300 m, eta_v 0.74)
  bow_lift_n_per_deg_m2_s2: 16.0  # the bow planes' lift per degree and (m/s)^2: +20 deg lifted 205 N at 0.8 m/s
  heave:                        # net weight dW = k_lift u w + k_cross w |w| at speed u, vertical speed w:
    k_lift_n_s2_m2: 900.0       #   measured on the plant (docs/guidance.md "The authority model"):
    k_cross_n_s2_m2: 120.0      #   100 N heavy sinks 0.37 m/s at 0.3 m/s, 0.13 at 0.8, 0.09 at 1.2
limits: {max_depth_m: 6000.0, min_depth_m: 1.0}
cruise_speed: 1.5               # m/s
surface: {pitch_deg: 20.0, speed: 1.0, done_depth_m: 0.5}
vbs:
  strategy: "off"               # off for Chapter 3; the scenarios choose (coupled is the thesis' Section 6.2)
  air_mode: regen               # Section 5.2.3: the least energy of the four
  regen_policy: reserve         # see docs/model.md: Fig. 5.8 as drawn costs more than air assist at 30 MPa
  min_signal: 0.02
  free_flow_dp_kpa: 275.0
  sustain_kpa: 400.0
  vent_above_kpa: 33000.0
  water_density: 1025.0
  reference_water_l: [30.0, 30.0]
  mass_limit_kg: 28.0
  mass_pd: {kp_per_kg: 1.0, kd_s_per_kg: 0.1}
  depth_pid: {kp_kg_per_m: 0.3, ki_kg_per_m_s: 0.0, kd_kg_s_per_m: 6.0}
  pitch_pid: {kp_kg_per_deg: 1.0, ki_kg_per_deg_s: 0.01, kd_kg_s_per_deg: 20.0}
  coupled:
    fore_kp_kg_per_deg: 6.0
    fore_ki_kg_per_deg_s: 0.01
    aft_kp_kg_per_deg: 2.0
    filter: bessel
    filter_rad_s: 0.01
  manoeuvre_gate:
    # coupled and guard read plane deflection as a trim error; during a commanded manoeuvre (a
    # large depth change, a depth error beyond depth_error_m that the planes close at more than
    # closing_rate_mps, a climb the guidance ordered) it is not one: the ballast holds, and for
    # settle_s after. An error the planes do not close is a trim error: the VBS acts on it
    enabled: true
    depth_error_m: 5.0
    closing_rate_mps: 0.1
    settle_s: 20.0
  trim:
    # coupled and guard beyond the thesis (docs/guidance.md "The VBS does not fight manoeuvres"):
    # the thesis' PI on a 100 s-filtered plane angle, with the tanks' ~0.1 kg/s, overshoots the
    # trim after a slope at low speed; these bound it. The thesis scenarios turn it off
    enabled: true
    mass_deadband_kg: 0.5         # each tank moves water once its set point is this far, until within a tenth (bursts)
    band_deg: 0.0                 # coupled: water only for the part of the planes' mean angle beyond this (energy;
                                  #   4 deg at 0.8 m/s left the 57 N light vehicle untrimmed and lost the -20 deg slope)
    set_rate_kg_s: 0.2            # about twice the tanks' flow at 300 m: a bound on jumps, not on the tanks
    lead_kg: 3.0                  # the set point at most this far from the tanks' mass
    lift_assist: true             # too deep, bow planes full up, not rising: empty at the tanks' full rate ...
    lift_error_m: 2.0             # ... too deep by more than this (at 0.8 m/s the bow planes reach their limit
                                  #   for a 1.5 m error: a lift on that set the depth hunting +-3 m with the tanks)
    lift_after_s: 10.0            # ... once that has lasted this long (a climb's transient saturation is not)
    unload_frac: 0.5              # the bow planes beyond half their limit holding a weight (not a manoeuvre, not a carry)
    unload_after_s: 5.0           #   this long: the depth share takes the load at the tanks' full rate (a payload taken
    unload_release_frac: 0.1      #   on at 0.3 kg/s saturated them in 40 s while the 100 s filter moved 4 kg) until within this
    unload_rate_mps: 0.02         # ... and only while the vehicle does not move the way the planes push faster than this
  speed_hold:
    # the VBS keeps the net buoyancy along the path within what speed control can hold
    # (docs/guidance.md "Speed held whatever the ballast"): the thruster brakes, but a light
    # vehicle climbing glides (its weight and lift push it along the path) and braking costs energy
    enabled: true
    path_deg: 2.0                 # on a flight path this far from level (the ballast's weight pushes along it)
    after_s: 5.0                  # coasting this long: the ballast goes the other way until the thrust is back
  carry:
    # where the path needs a vertical speed the planes cannot give at this speed (plane force goes
    # with u^2), the VBS carries the vehicle: a share of ballast on top of the trim, heavy to descend,
    # light to climb, from the authority model (autopilot/authority.py, docs/guidance.md "The VBS
    # carries the vehicle"), corrected by the vertical speed actually made; back to trim after.
    # coupled and guard; at cruise speed the planes give ~1 m/s and the carry never acts
    enabled: true
    max_kg: 15.0                  # the carry share at most this in each tank (each holds +-28 kg about its reference)
    tau_s: 20.0                   # a depth error asks for error / tau_s of vertical speed ...
    max_rate_mps: 0.5             # ... up to this
    ki_kg_per_m: 0.5              # the vertical speed not made, integrated (kg per m of it)
    from_neutral: true            # the carry's weight counted from the neutral ballast the bow planes' angle says
    kp: 1.0                       # and the weight the heave model says corrects its error now, x this
    preview_min_m: 40.0           # over terrain, the carry share at most what the tanks take back flying the farthest
                                  #   point seen ahead, or this far if nearer (the sonar sees ~40-60 m down a slope)
    brake_share: 0.5              # depth hold: the share at most this of what the tanks take back while closing the error
    lead_s: 20.0                  # over terrain: the seabed ahead planned this long beyond the tanks' time
  guard:
    band_deg: 8.0
    filter_rad_s: 0.05
    fore_kp_kg_per_deg: 6.0
    fore_ki_kg_per_deg_s: 0.1
    aft_kp_kg_per_deg: 2.0
    aft_ki_kg_per_deg_s: 0.0
failsafe:
  # Checks that latch once, record why and act (autopilot/failsafe.py). Actions: warn, hold_depth, surface,
  # and for the VBS's faults planes_only.
  plant_timeout_s: 0.4          # no frame from the plant this long (noticed within 0.5 s: task at 10 Hz)
  plant_action: surface
  sensor_timeout_s: 1.0         # depth, attitude or velocity silent or flagged invalid this long
  sensor_action: surface
  depth_gate_m: 1.0             # a depth sample further than this from the one predicted (the last taken, moved
  depth_gate_rate_mps: 1.0      #   on by the DVL's vertical speed) plus this much a second since it is rejected,
                                #   counted; rejected for sensor_timeout_s, the sensor failsafe latches
  altitude_gate_m: 2.0          # an altimeter range longer than the last by more than this plus
  altitude_gate_rate_mps: 3.0   #   this much a second (and the vehicle's climb) is rejected: a seabed falling
                                #   away faster than ~55 deg at 2 m/s; a shorter range is always taken
  altimeter_timeout_s: 10.0     # altimeter invalid this long while keeping altitude (the mode's own
  altimeter_action: surface     #   dropout_action covers shorter losses)
  gcs_timeout_s: 30.0           # no ground-station heartbeat this long, once one was heard
  gcs_action: warn              # an AUV goes on without its link; surface or hold_depth if it must not
  max_depth_m: 6100.0           # beyond this: surface
  min_altitude_m: 1.5           # closer to the seabed than this: surface (altitude.floor_m climbs first) ...
  min_altitude_lead_s: 12.0     # ... or closer within this time at the closing rate, when not keeping
                               #   altitude (then the floor climbs first); 0: the bare threshold
  altitude_rate_tau_s: 2.0      # time constant of the closing-rate filter over altimeter pings
  leak_action: surface
  low_energy_pct: 15.0          # battery below this: low_energy_action
  low_energy_action: surface
  vbs_no_flow_s: 20.0           # a pump runs (level >= 0.2) and less than vbs_min_flow_l_min flows this long
  vbs_min_flow_l_min: 0.2
  tank_pressure_min_kpa: 50.0   # a VBS tank's air outside this range
  tank_pressure_max_kpa: 70000.0
  charge_min_kpa: 1000.0        # air assist/regen: the charge tank below this (its air spent or leaked) ...
  charge_exhausted_s: 10.0      # ... this long: charge air exhausted (below the sea at depth is physics, not a fault)
  vbs_pump_degraded_s: 10.0     # a pump commanded (level >= 0.2) this long in all, moving no water: degraded
  vbs_action: planes_only       # VBS faults: the VBS holds its water and the planes fly on (or surface,
                                #   hold_depth, warn); depth_loss surfaces if the planes cannot hold
  depth_loss:                   # too deep by more than error_m, the bow planes full up and the vehicle
    error_m: 5.0                #   not rising, for time_s: it is sinking out of control
    time_s: 15.0
    rising: false               # also too shallow and rising with the planes or pitch at their limit nose down
    action: surface
  vbs_runaway:                  # the tanks beyond kg a tank from the neutral ballast the way that drives the vehicle
    kg: 10.0                    #   off its depth set point, beyond error_m from it and moving away, for time_s
    error_m: 10.0               #   (light and rising too shallow, heavy and sinking too deep): the law's or the
    time_s: 30.0                #   hardware's runaway (autopilot/failsafe.py); vbs_neutral: the law stops, the
    action: vbs_neutral         #   tanks go to the neutral ballast and hold, the planes fly on
  overruns: 25                  # this many control-task overruns ...
  overrun_window_s: 5.0         # ... within this window
  overrun_action: surface
  bus_action: surface           # the bus's integrity (configs/wire/e2e.py): another node sending the autopilot's
                                #   ids, the plant reporting the same of its own, or protected frames failing
  bus_e2e_errors: 3             #   their CRC or counter checks this many times
  debounce_s: 1.0               # depth, altitude, battery and tank-pressure limits must hold this long
  nav:                          # the navigation's horizontal uncertainty (sigma_h, DRMS) in a mission
    sigma_max_m: 100.0          # beyond this (for debounce_s): the action; 0: never
    action: warn                # warn, hold_depth, surface, or surface_fix: surface, wait at the surface for
                                #   fixes (GPS) to bring sigma_h below fix_sigma_m, then resume or end the mission
    resume: true                # surface_fix: after the fix, back to the mission at the item it left
    fix_sigma_m: 10.0           # surface_fix: the fix is good once sigma_h is below this
    fix_timeout_s: 300.0        # surface_fix: at the surface this long without it: stay there, mission ended
  drop_weight:
    enabled: false              # the vehicle carries a drop weight (vehicle.yaml payload 'drop_weight')
    no_ascent_s: 60.0           # surfacing in a failsafe and risen less than min_ascent_m in this long:
    min_ascent_m: 2.0           #   release it (the last resort)
log:                            # the flight log (autopilot/flightlog.py; --log-dir DIR rotates there)
  max_file_mb: 256              # a new file beyond this size (and at each arming)
  max_files: 50                 # the oldest removed beyond this many
  ring_kb: 1024                 # the buffer between the tick and the writer thread: a full one drops records
mavlink:
  # The ground link (MAVLink 2, autopilot/gcs/). "none" turns it off; `autopilot run --gcs` overrides.
  endpoint: "udpout:127.0.0.1:14550"   # QGroundControl and MAVProxy listen here; serial: /dev/ttyS0,57600
  system_id: 1
  component_id: 1
  gcs_system_ids: [255]               # only these system ids may command, set parameters or upload missions
  origin_lat_deg: 17.0                # the NED origin for GLOBAL_POSITION_INT and missions (the environment's
  origin_lon_deg: -162.0              #   T/S profile is for 17 N 162 W)
  max_sends_per_tick: 4               # telemetry spread over ticks: the link task stays inside its budget
  max_msgs_per_s: 100.0               # the link's bandwidth on the wall clock (a 57600 baud radio: ~100-150);
                                      #   replies wait and stream samples are skipped beyond it (0: no limit)
  max_receives_per_tick: 16
  mission_timeout_s: 5.0              # an upload waiting this long for its next item is abandoned
  max_param_sets_per_s: 20.0          # PARAM_SETs taken a wall-clock second (a flood beyond is counted, not taken)
  param_save_period_s: 1.0            # the parameter file is written at most this often (and at exit)
  signing_key_file: ""                # "": unsigned; else the 32-byte key (raw, 64 hex digits, or a passphrase
                                      #   hashed with SHA-256 as MAVProxy's `signing setup`); mode 0600
  signing_state_file: ""              # the signing timestamps kept across restarts (JSON, written atomically);
                                      #   "": signing-state.json beside the --params file, none without one
  signing_save_period_s: 1.0          # the state is written at most this often while it changes (and at exit)
  rates_hz:
    heartbeat: 1.0
    sys_status: 1.0
    attitude: 10.0
    local_position_ned: 5.0
    global_position_int: 5.0
    vfr_hud: 4.0
    scaled_pressure: 2.0
    distance_sensor: 5.0
    battery_status: 1.0
    servo_output_raw: 2.0
    vbs: 1.0                          # NAMED_VALUE_FLOAT set of both tanks (docs/ground-link.md)
    mission_current: 1.0
    estimator_status: 1.0             # the navigation's health: sigma_h and its ratio to failsafe.nav.sigma_max_m
