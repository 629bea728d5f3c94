# Schema of configs/autopilot.yaml: the task table, gains and limits of the autopilot.
tick_hz: {type: float, unit: Hz, min: 1.0, max: 1000.0, doc: "Base rate of the executive; load and skips are measured against its period"}
tasks:
  type: list
  min_length: 1
  max_length: 32
  doc: "The static task table (ArduPilot SCHED_TASK): name, rate, budget, priority (lower runs first)"
  items:
    name: {type: str, choices: [nav, failsafe, mode, attitude, thrust, vbs, output, heartbeat, telemetry], doc: "Task name"}
    rate_hz: {type: float, unit: Hz, min: 0.1, max: 1000.0, doc: "Rate; must divide the tick rate"}
    budget_us: {type: int, unit: us, min: 1, max: 1000000, doc: "Execution budget; over it counts an overrun"}
    priority: {type: int, min: 0, max: 255, doc: "Lower runs first"}
start_armed: {type: bool, doc: "Armed at start (SIL); false on a vehicle: it waits for an arm command from the ground station"}
vehicle_length: {type: float, unit: m, min: 0.3, max: 50.0, doc: "L, for the waypoint radii (Section 3.5: r0 = 2 L)"}
fins:
  fore: {type: ints, unit: "-", min: 0, max: 5, min_length: 1, doc: "Bus fin indices of the bow planes (DBC fin0..fin5)"}
  aft_1: {type: ints, unit: "-", min: 0, max: 5, min_length: 1, doc: "Fins of the first X diagonal (alpha_a1 = pitch + heading, Eq. 3.3)"}
  aft_2: {type: ints, unit: "-", min: 0, max: 5, min_length: 1, doc: "Fins of the second X diagonal (alpha_a2 = pitch - heading, Eq. 3.4)"}
  limit_deg: {type: float, unit: deg, min: 1.0, max: 60.0, doc: "Commanded deflection limit (Section 3.2: 20 deg)"}
  yaw_reserve_deg: {type: float, unit: deg, min: 0.0, max: 30.0, default: 3.0, doc: "pitch_first: the heading share keeps up to this of each X diagonal whatever pitch asks (a vehicle with its stern planes pinned in pitch at low speed still steers)"}
  mix: {type: str, choices: [pitch_first, thesis], default: pitch_first, doc: "X stern mixing at the limit: thesis clips each diagonal alone (Eqs. 3.3-3.4: a saturated turn takes the pitch share with it); pitch_first keeps the pitch share and gives heading what is left (docs/guidance.md)"}
thrust:
  kp: {type: float, unit: N/(m/s), min: 0.0, max: 100000.0, doc: "Surge PI proportional gain (Section 3.1: 1000)"}
  ki: {type: float, unit: N/m, min: 0.0, max: 100000.0, doc: "Surge PI integral gain (Section 3.1: 200)"}
  min: {type: float, unit: N, min: -5000.0, max: 0.0, doc: "Lowest thrust command; below 0 the thruster brakes (the thesis: 0)"}
  brake_margin_mps: {type: float, unit: m/s, min: 0.0, max: 1.0, doc: "Reverse thrust only once this much over the set speed, until back under it"}
  max: {type: float, unit: N, min: 1.0, max: 20000.0, doc: "Highest thrust command (Section 3.1: 400 N)"}
depth:
  kp_deg_per_m: {type: float, unit: deg/m, min: 0.0, max: 1000.0, doc: "Bow-plane depth PID (Section 3.2: 4)"}
  ki_deg_per_m_s: {type: float, unit: deg/(m s), min: 0.0, max: 1000.0, doc: "Integral gain (Section 3.2: 0.05)"}
  kd_deg_s_per_m: {type: float, unit: deg s/m, min: 0.0, max: 1000.0, doc: "Derivative gain on the vertical speed (Section 3.2: 4)"}
pitch:
  kp: {type: float, unit: rad/rad, min: 0.0, max: 1000.0, doc: "Stern-plane pitch PID (Section 3.3: 1.5)"}
  ki: {type: float, unit: 1/s, min: 0.0, max: 1000.0, doc: "Integral gain (Section 3.3: 0.05)"}
  kd: {type: float, unit: s, min: 0.0, max: 1000.0, doc: "Derivative gain on the pitch rate (Section 3.3: 4)"}
heading:
  kp: {type: float, unit: rad/rad, min: 0.0, max: 1000.0, doc: "Stern-plane heading PID (Section 3.3: 3)"}
  ki: {type: float, unit: 1/s, min: 0.0, max: 1000.0, doc: "Integral gain (Section 3.3: 0.1)"}
  kd: {type: float, unit: s, min: 0.0, max: 1000.0, doc: "Derivative gain on the yaw rate (Section 3.3: 3)"}
gain_schedule:
  enabled: {type: bool, doc: "Scale the plane loops' gains by (reference/u)^2 and the VBS coupling's by (u/reference)^2"}
  reference_speed_mps: {type: float, unit: m/s, min: 0.1, max: 5.0, doc: "Speed at which the configured gains hold unscaled"}
  min_scale: {type: float, unit: "-", min: 0.05, max: 1.0, doc: "Lowest scale of the plane gains (fast)"}
  max_scale: {type: float, unit: "-", min: 1.0, max: 20.0, doc: "Highest scale of the plane gains (slow)"}
  depth_max_scale: {type: float, unit: "-", min: 0.1, max: 100.0, default: 2.0, doc: "The bow planes' depth loop is scaled at most this much (max_scale for pitch): raised further, its planes' 1 deg/s rate limit sets it hunting"}
  heading_kp_exponent: {type: float, unit: "-", min: 0.0, max: 6.0, default: 0.0, doc: "Below the reference speed the heading's proportional and integral gains go with (u_ref/u)^this, at most max_scale (2: as the depth and pitch gains); the fins' rate limit does not scale"}
  heading_kd_exponent: {type: float, unit: "-", min: 0.0, max: 6.0, default: 2.0, doc: "... and its derivative gain with (u_ref/u)^this, at most heading_kd_max_scale"}
  heading_kd_max_scale: {type: float, unit: "-", min: 1.0, max: 100.0, default: 8.0, doc: "... at most this times the base derivative gain"}
  speed_tau_s: {type: float, unit: s, min: 0.1, max: 100.0, doc: "Time constant of the low-pass on the measured speed"}
large_depth_change:
  threshold_m: {type: float, unit: m, min: 1.0, max: 10000.0, doc: "Depth error beyond which the vehicle points at the depth (Section 3.4: 50 m)"}
  hysteresis_m: {type: float, unit: m, min: 0.0, max: 100.0, doc: "The strategy ends when the error is below threshold - hysteresis"}
  pitch_deg: {type: float, unit: deg, min: 1.0, max: 80.0, doc: "Pitch held meanwhile, bow planes neutral (Section 3.4: 45 deg)"}
speed_assist:
  enabled: {type: bool, doc: "Depth and altitude keeping: where the planes cannot move the vehicle at its set speed (their force goes with u^2), it speeds up; the thesis scenarios turn it off"}
  descend_speed_mps: {type: float, unit: m/s, min: 0.1, max: 5.0, doc: "Too shallow by more than error_m and not descending at vbs.manoeuvre_gate.closing_rate_mps for after_s: the speed it goes up to (a set speed below it only)"}
  error_m: {type: float, unit: m, min: 0.1, max: 1000.0, doc: "The depth error of the descent assist; both assists end within half of it"}
  after_s: {type: float, unit: s, min: 0.0, max: 600.0, doc: "How long the descent assist waits, and how long the climb assist's release must hold"}
  climb_speed_mps: {type: float, unit: m/s, min: 0.1, max: 5.0, doc: "Too deep with the bow planes lifting at climb_planes or more for climb_after_s, the VBS unable to lift (off, planes_only, tanks at their lightest): the speed it goes up to"}
  climb_planes: {type: float, min: 0.1, max: 1.0, doc: "The bow planes' share of their limit, lifting, that starts the climb assist"}
  climb_after_s: {type: float, unit: s, min: 0.0, max: 600.0, doc: "... held this long"}
  release_planes: {type: float, min: 0.05, max: 1.0, doc: "The climb assist ends once the bow planes would be at most this share of their limit at the set speed (the angle x (u/u_set)^2) for after_s"}
waypoints:
  hit_radius_lengths: {type: float, unit: L, min: 0.1, max: 100.0, doc: "r0 in vehicle lengths (Section 3.5: 2)"}
  close_radius_lengths: {type: float, unit: L, min: 0.1, max: 1000.0, doc: "r1, the close-enough radius with the moving-away test, in vehicle lengths"}
  guidance: {type: str, choices: [ilos, aim], doc: "ilos: integral line of sight along the leg from the previous waypoint (holds the line in a current); aim: the thesis' line of sight to the waypoint (Eq. 3.15)"}
  lookahead_lengths: {type: float, unit: L, min: 0.5, max: 100.0, doc: "ILOS look-ahead distance Delta, in vehicle lengths"}
  ilos_gain: {type: float, unit: "-", min: 0.0, max: 10.0, doc: "ILOS integral weight sigma (0: proportional LOS only)"}
  sequencing: {type: str, choices: [along_track, radius], default: along_track, doc: "along_track: a leg also ends when its end is passed, whatever the cross-track (the waypoint missed: a note, the next leg taken); radius: only the hit and close-enough radii (the thesis' Section 3.5)"}
  turn_radius_lengths: {type: float, unit: L, min: 0.0, max: 1000.0, default: 12.0, doc: "Turn anticipation (along_track only): the turn onto the next leg starts R tan(dchi/2) before the corner (at most 2 R), R this many vehicle lengths; the waypoint is reached by the turn (fly-by). 0: none, each waypoint flown to"}
mission_end:
  action: {type: str, choices: [surface, loiter, depth_hold], default: surface, doc: "After a mission's last item: surface (a surfacing, not an emergency); loiter (circle the last item at its depth or altitude, the terrain guidance on); depth_hold (hold the depth and heading it ends at and drive on: the thesis' figures). A MAVLink mission ending in NAV_LOITER_UNLIM loiters whatever this says"}
  loiter_radius_lengths: {type: float, unit: L, min: 1.0, max: 1000.0, default: 50.0, doc: "loiter: the circle's radius in vehicle lengths"}
navigation:
  start_north_m: {type: float, unit: m, min: -1.0e7, max: 1.0e7, doc: "Launch point north of the origin: where the estimate starts"}
  start_east_m: {type: float, unit: m, min: -1.0e7, max: 1.0e7, doc: "Launch point east of the origin"}
  start_sigma_m: {type: float, unit: m, min: 0.0, max: 10000.0, doc: "1-sigma per axis of the launch point"}
  magnetic_variation_deg: {type: float, unit: deg, min: -180.0, max: 180.0, doc: "Added to the AHRS heading for the true heading the estimate turns the DVL's velocity by"}
  dvl_sigma_mps: {type: float, unit: m/s, min: 0.0001, max: 1.0, doc: "Bottom-track velocity error per axis the filter assumes (1-sigma)"}
  water_sigma_mps: {type: float, unit: m/s, min: 0.0001, max: 1.0, doc: "Water-track velocity error per axis the filter assumes (1-sigma)"}
  current_walk: {type: float, unit: m/s/sqrt(s), min: 0.0, max: 1.0, doc: "Random walk of the water current"}
  current_sigma_mps: {type: float, unit: m/s, min: 0.0, max: 5.0, doc: "1-sigma of the current before anything is known of it"}
  fix_gate: {type: float, unit: "-", min: 0.0, max: 1000.0, doc: "Normalised innovation (chi-square, 2 dof) beyond which a GPS or USBL fix is refused; 0: none refused"}
  no_lock_sigma_mps: {type: float, unit: m/s, min: 0.0, max: 10.0, doc: "With no DVL lock of any kind (near the surface) the vehicle is taken to drift with the current; each axis' sigma grows this much a second"}
  thrust_drag_n_per_mps2: {type: float, unit: N s^2/m^2, min: 0.0, max: 100000.0, default: 31.4, doc: "With no DVL lock (near the surface): the speed through the water from the measured thrust, T = k u^2, along the heading (0: the vehicle drifts with the current estimate)"}
  surface_speed_sigma_mps: {type: float, unit: m/s, min: 0.0, max: 10.0, default: 0.3, doc: "... each axis' sigma growing this much a second while on it"}
  heading_bias_deg: {type: float, unit: deg, min: 0.0, max: 45.0, default: 0.0, doc: "A heading bias beyond drift_fraction's sensors (an uncalibrated compass): sin(bias)/sqrt(2) of the distance per axis in the filter's drift, in quadrature"}
  launch_fix_wait_s: {type: float, unit: s, min: 0.0, max: 3600.0, default: 120.0, doc: "A mission begun at the surface with no fix yet waits there up to this long for a GPS fix before it dives (0: no wait; the wait's end without one is a declared decision)"}
  drift_fraction: {type: float, unit: "-", min: 0.0, max: 0.2, doc: "The sensors' systematic error (heading bias, DVL scale and misalignment) per axis as a fraction of the distance run: each axis' sigma grows by this much a metre"}
altitude:
  floor_m: {type: float, unit: m, min: 0.0, max: 1000.0, doc: "Never go closer to the seabed than this: below it the vehicle climbs"}
  floor_pitch_deg: {type: float, unit: deg, min: 0.0, max: 60.0, doc: "Pitch-up held while below the floor"}
  dropout_timeout_s: {type: float, unit: s, min: 0.0, max: 600.0, doc: "Altimeter invalid this long: the dropout action is taken"}
  dropout_action: {type: str, choices: [hold_depth, surface], doc: "hold_depth: keep the last depth set point until the altimeter returns; surface: go up"}
  max_step_m: {type: float, unit: m, min: 0.01, max: 100.0, doc: "Largest change of the derived depth set point per second (rejects altimeter spikes)"}
  seabed_rate_tau_s: {type: float, unit: s, min: 0.01, max: 100.0, doc: "Time constant of the low-pass on the seabed's rate under the vehicle, fed forward to the depth D term"}
terrain:
  guidance: {type: bool, doc: "Altitude keeping follows the seabed's slope and the terrain ahead (off: the thesis' altitude keeping)"}
  depth_guard_m: {type: float, unit: m, min: 0.0, max: 1000.0, default: 5.0, doc: "With guidance: depth hold, a mission's depth legs and the hold after a mission never closer to the seabed under or ahead than this (a climb along the steepest line of sight over the seabed ahead, at most the steepest at the speed; a raised depth is a declared decision). 0: off"}
  dvl_beam_angle_deg: {type: float, unit: deg, min: 5.0, max: 60.0, doc: "Angle of the DVL's Janus beams from the hull's z axis"}
  slope_tau_s: {type: float, unit: s, min: 0.01, max: 100.0, doc: "Time constant of the low-pass on the fitted seabed slope"}
  memory_m: {type: float, unit: m, min: 1.0, max: 2000.0, doc: "Forward-sounder points are remembered this far ahead"}
  wall_beam_deg: {type: float, unit: deg, min: 0.0, max: 30.0, doc: "A forward-sonar return from a beam within this angle of level is a wall whose top is not seen"}
  wall_margin_m: {type: float, unit: m, min: 0.0, max: 200.0, doc: "Such a return is remembered this much higher than where the beam met the wall"}
  clear_fraction: {type: float, unit: "-", min: 0.1, max: 1.0, doc: "The planned path over the terrain ahead keeps this fraction of the wanted altitude over each point (never less than the floor + 1 m)"}
  climb_fraction: {type: float, unit: "-", min: 0.1, max: 1.0, doc: "Planned climb angle over terrain ahead, as a fraction of the steepest the vehicle can fly at its speed"}
  max_pitch_deg: {type: float, unit: deg, min: 1.0, max: 60.0, doc: "Steepest pitch the planes can hold at the reference speed (its sine scales with u^2)"}
  pitch_lag_s: {type: float, unit: s, min: 0.0, max: 120.0, doc: "The pitch loop answers after this (paths over terrain are planned with it)"}
  pitch_rate_deg_s: {type: float, unit: deg/s, min: 0.05, max: 30.0, doc: "Rate at which the pitch loop turns (paths over terrain are planned with it)"}
  max_dive_deg: {type: float, unit: deg, min: 1.0, max: 60.0, doc: "Steepest nose-down pitch the guidance orders, whatever the speed"}
  dive_fraction: {type: float, min: 0.1, max: 1.0, doc: "... and at most this fraction of the steepest pitch the planes hold at the speed (max_pitch_deg scaled with u^2): a pull-out at the foot of a slope needs authority to spare"}
  dive_floor_deg: {type: float, unit: deg, min: 0.0, max: 60.0, doc: "... but dives up to this whatever the speed, the planes permitting (the steepest pitch at the speed)"}
  gate_pitch_deg: {type: float, unit: deg, min: 0.1, max: 45.0, doc: "Pitch this far from the guidance's set point is a manoeuvre for the VBS's gate"}
  descent_lead: {type: float, min: 0.1, max: 10.0, doc: "Under guidance the depth loop sees a set point at most as far below the vehicle as makes its P term this fraction of the plane limit (a carrot; the loop then does not integrate): a vehicle far above its set point descends at the guidance's dive, not with its bow planes pinned down and its integrator winding"}
  depth_to_pitch_m: {type: float, unit: m, min: 1.0, max: 1000.0, doc: "A depth error e adds atan(e / this) to the pitch set point"}
  slow_speed_mps: {type: float, unit: m/s, min: 0.1, max: 5.0, doc: "Speed while the terrain ahead is steeper than the vehicle can follow"}
  fast_speed_mps: {type: float, unit: m/s, min: 0.0, max: 5.0, default: 1.5, doc: "Below this set speed, terrain ahead the vehicle cannot climb at its set speed but can at this one: it speeds up to climb it instead of stopping to climb, back after resume_after_s clear at the set speed (the planes' climb goes with u^2, a slope's need with u); 0: never"}
  avoid_clearance_m: {type: float, unit: m, min: 0.0, max: 100.0, doc: "Predicted clearance below this even at the steepest climb: stop and climb (emergency surface)"}
  stop_range_m: {type: float, unit: m, min: 0.0, max: 600.0, doc: "Avoiding terrain: stopped (braking, climbing on the VBS) while the forward sonar sees it this close"}
  brake_decel_mps2: {type: float, unit: m/s^2, min: 0.001, max: 5.0, doc: "Deceleration the vehicle can brake at: stopping distances before a wall"}
  resume_after_s: {type: float, unit: s, min: 0.0, max: 600.0, doc: "The terrain followable again this long: back to the set speed"}
  raise_step_m: {type: float, unit: m, min: 0.1, max: 100.0, default: 1.0, doc: "With guidance, an altitude the vehicle cannot hold over this seabed (terrain ahead it would stop and climb for with no wall seen, or a dip under the floor) is raised by this, one step each pitch_lag_s (a declared decision); back once the terrain has been followable for resume_after_s"}
  raise_max_m: {type: float, unit: m, min: 0.0, max: 1000.0, default: 10.0, doc: "... at most this much over the commanded altitude (0: never raised: it stops and climbs)"}
  rough_margin: {type: float, unit: "-", min: 0.0, max: 10.0, default: 0.5, doc: "With guidance, a commanded altitude below the floor + (0.5 + this) x the seabed's roughness under the vehicle (4 sigma about its straight line over the last 30 s of altimeter samples) is raised to that at once (a declared decision), at most raise_max_m over it"}
authority:
  plane_share: {type: float, unit: "-", min: 0.1, max: 1.0, default: 0.8, doc: "The planes are planned to give at most this of the vertical speed their steepest pitch gives at this speed (the rest is margin); beyond it the VBS carries"}
  tank_rate_kg_s: {type: float, unit: kg/s, min: 0.001, max: 10.0, default: 0.15, doc: "Both tanks' water rate together, for planning how long ballast takes to arrive"}
  bow_lift_n_per_deg_m2_s2: {type: float, unit: N/(deg m^2/s^2), min: 0.0, max: 10000.0, default: 16.0, doc: "The bow planes' lift per degree of deflection and (m/s)^2 of speed (measured on the plant: 205 N at +20 deg and 0.8 m/s; 925 N at 1.5): the VBS reads the neutral ballast from their steady angle"}
  heave:
    k_lift_n_s2_m2: {type: float, unit: N s^2/m^2, min: 0.0, max: 100000.0, default: 900.0, doc: "Net weight dW = k_lift u w + k_cross w|w| gives vertical speed w at speed u: the hull's and fins' lift with angle of attack (measured on the plant)"}
    k_cross_n_s2_m2: {type: float, unit: N s^2/m^2, min: 0.0, max: 100000.0, default: 120.0, doc: "... and their cross-flow drag"}
limits:
  max_depth_m: {type: float, unit: m, min: 1.0, max: 11000.0, doc: "Depth set points are clamped to this"}
  min_depth_m: {type: float, unit: m, min: 0.0, max: 100.0, doc: "Shallowest submerged set point"}
cruise_speed: {type: float, unit: m/s, min: 0.0, max: 5.0, doc: "Speed of depth/altitude hold and missions unless an item says otherwise"}
surface:
  pitch_deg: {type: float, unit: deg, min: 0.0, max: 60.0, doc: "Pitch-up held while surfacing"}
  speed: {type: float, unit: m/s, min: 0.0, max: 5.0, doc: "Speed while surfacing (0: thrust off)"}
  done_depth_m: {type: float, unit: m, min: 0.0, max: 10.0, doc: "Depth at which the vehicle counts as surfaced"}
vbs:
  strategy: {type: str, choices: ["off", mass, depth, pitch, depth_pitch, naive, coupled, guard], doc: "Where the tanks' mass set points come from (autopilot/vbs.py)"}
  air_mode: {type: str, choices: [static, expanded, assist, regen], doc: "Air-side mode (Section 5.2); regen needed least energy in the thesis"}
  regen_policy: {type: str, choices: [reserve, literal], doc: "literal: Fig. 5.8 as drawn (regen whenever P_a > P_c while pumping in); reserve: only while the charge tank can still hold P_a above the sea (docs/model.md)"}
  min_signal: {type: float, unit: "-", min: 0.0, max: 1.0, doc: "Below this |sig| the water side is No Flow (Fig. 5.4)"}
  free_flow_dp_kpa: {type: float, unit: kPa, min: 0.0, max: 10000.0, doc: "|dP| beyond which free flow beats the pump (Fig. 5.3: 275 kPa)"}
  sustain_kpa: {type: float, unit: kPa, min: 0.0, max: 10000.0, doc: "Air assist: P_a held this far above the sea while emptying (Section 5.2.1: 400 kPa)"}
  vent_above_kpa: {type: float, unit: kPa, min: 100.0, max: 100000.0, doc: "Air assist: vent while filling beyond this much above the sea (Section 5.2.1: 33 MPa)"}
  water_density: {type: float, unit: kg/m^3, min: 990.0, max: 1100.0, doc: "Density used to turn tank water volume into mass"}
  reference_water_l: {type: floats, length: 2, unit: L, min: 0.0, max: 1000.0, doc: "Fill of the fore and aft tanks that counts as zero VBS mass (the trim fill)"}
  mass_limit_kg: {type: float, unit: kg, min: 0.0, max: 1000.0, doc: "Largest mass set point either way from the reference fill (30 L of a 60 L tank: ~30 kg)"}
  mass_pd:
    kp_per_kg: {type: float, unit: 1/kg, min: 0.0, max: 100.0, doc: "Mass PD proportional gain, signal per kg (Section 5.3: 1)"}
    kd_s_per_kg: {type: float, unit: s/kg, min: 0.0, max: 100.0, doc: "Mass PD derivative gain (Section 5.3: 0.1)"}
  depth_pid:
    kp_kg_per_m: {type: float, unit: kg/m, min: 0.0, max: 1000.0, doc: "VBS-only depth (Section 5.4: 0.3)"}
    ki_kg_per_m_s: {type: float, unit: kg/(m s), min: 0.0, max: 1000.0, doc: "VBS-only depth integral (0)"}
    kd_kg_s_per_m: {type: float, unit: kg s/m, min: 0.0, max: 10000.0, doc: "VBS-only depth derivative (Section 5.4: 6)"}
  pitch_pid:
    kp_kg_per_deg: {type: float, unit: kg/deg, min: 0.0, max: 1000.0, doc: "VBS-only pitch (Section 5.5: 1)"}
    ki_kg_per_deg_s: {type: float, unit: kg/(deg s), min: 0.0, max: 1000.0, doc: "VBS-only pitch integral (Section 5.5: 0.01)"}
    kd_kg_s_per_deg: {type: float, unit: kg s/deg, min: 0.0, max: 10000.0, doc: "VBS-only pitch derivative (Section 5.5: 20)"}
  coupled:
    fore_kp_kg_per_deg: {type: float, unit: kg/deg, min: 0.0, max: 1000.0, doc: "Depth share from the bow-plane angle (Section 6.2: 6)"}
    fore_ki_kg_per_deg_s: {type: float, unit: kg/(deg s), min: 0.0, max: 1000.0, doc: "Its integral gain (Section 6.2: 0.01)"}
    aft_kp_kg_per_deg: {type: float, unit: kg/deg, min: 0.0, max: 1000.0, doc: "Pitch share from the stern planes' pitch share (Section 6.2: 2)"}
    filter: {type: str, choices: [none, bessel], doc: "Low-pass on the plane angles (Section 6.2: 2nd-order Bessel)"}
    filter_rad_s: {type: float, unit: rad/s, min: 0.0001, max: 10.0, doc: "Its cut-off (Section 6.2: 0.01 rad/s)"}
  manoeuvre_gate:
    enabled: {type: bool, doc: "coupled/guard hold the ballast while the planes fly a commanded manoeuvre"}
    depth_error_m: {type: float, unit: m, min: 0.1, max: 1000.0, doc: "A depth error beyond this that the planes are closing is a manoeuvre (a depth change under way), not a trim error"}
    closing_rate_mps: {type: float, unit: m/s, min: 0.0, max: 10.0, doc: "... and that the planes close at more than this (an error not closing is a trim error)"}
    settle_s: {type: float, unit: s, min: 0.0, max: 600.0, doc: "The ballast keeps holding this long after a manoeuvre ends"}
  trim:
    enabled: {type: bool, doc: "coupled/guard beyond the thesis: the mass set points slew-limited and kept near the tanks' mass, the pitch share held through commanded pitch, a lift assist (docs/guidance.md); the thesis scenarios turn it off"}
    mass_deadband_kg: {type: float, unit: kg, min: 0.0, max: 10.0, default: 0.5, doc: "Trim on: a tank's water moves once its mass is this far from its set point, until within a tenth of it (flow in bursts at the PD's rate, not a trickle: a valve's power does not depend on its opening)"}
    band_deg: {type: float, unit: deg, min: 0.0, max: 30.0, default: 0.0, doc: "Coupled with trim on: the law reads only the part of each filtered plane angle beyond this (the thesis' 7.2: move water only as much as keeps the planes' authority; within it the planes hold the trim at no cost)"}
    set_rate_kg_s: {type: float, unit: kg/s, min: 0.001, max: 100.0, doc: "The depth and pitch shares of the mass set point move at most this fast"}
    lead_kg: {type: float, unit: kg, min: 0.1, max: 100.0, doc: "... and at most this far from the tanks' own mass (the PI's integrator holds meanwhile): a slow tank does not let the set point run ahead into an overshoot"}
    lift_assist: {type: bool, doc: "Too deep with the bow planes full up and not rising: the depth share empties the tanks at their full rate, whatever the gate"}
    lift_error_m: {type: float, unit: m, min: 0.0, max: 100.0, default: 2.0, doc: "A lift (too deep, bow planes full up, not rising) only beyond this depth error"}
    lift_after_s: {type: float, unit: s, min: 0.0, max: 600.0, doc: "... once that has lasted this long without a break (a climb's transient saturation is not a lack of authority)"}
    unload_frac: {type: float, unit: "-", min: 0.0, max: 1.0, default: 0.5, doc: "coupled/guard with trim on: the bow planes beyond this fraction of their limit (a weight they hold, not a manoeuvre or a carry) for unload_after_s: the depth share takes their load at the tanks' full rate (0: never)"}
    unload_release_frac: {type: float, unit: "-", min: 0.0, max: 1.0, default: 0.1, doc: "... until the weight the lift carries (bow planes and hull, the heave model) is within this fraction of what the bow planes lift at their limit at the set speed (0.25 released a vehicle sped up to 2 m/s while 2 kg a tank heavy: it sped up again); the trim PI resumes from there"}
    unload_rate_mps: {type: float, unit: m/s, min: 0.0, max: 1.0, default: 0.02, doc: "... with the vehicle not moving the way the planes push faster than this (a weight they hold, not a transient they are winning)"}
    unload_after_s: {type: float, unit: s, min: 0.0, max: 600.0, default: 5.0, doc: "... once beyond unload_frac this long without a break"}
  speed_hold:
    enabled: {type: bool, doc: "coupled/guard: while the thrust is at its floor and the vehicle over its set speed, the depth share may not add to the net buoyancy's push along the flight path (no lighter climbing, no heavier descending); a lift is never held. The thesis scenarios turn it off"}
    path_deg: {type: float, unit: deg, min: 0.0, max: 45.0, doc: "... on a flight path (from the depth rate and the speed) at least this far from level"}
    after_s: {type: float, unit: s, min: 0.0, max: 600.0, doc: "Coasting so this long, the depth share moves the other way (heavier climbing, lighter descending) at trim.set_rate_kg_s, within trim.lead_kg of the tanks, until the thrust comes back"}
  carry:
    enabled: {type: bool, default: true, doc: "coupled/guard: where the path needs a vertical speed the planes cannot give at this speed, the VBS carries that share (heavy to descend, light to climb), on top of the trim; back to trim after"}
    max_kg: {type: float, unit: kg, min: 0.0, max: 100.0, default: 20.0, doc: "The carry share at most this (each tank holds mass_limit_kg about its reference)"}
    tau_s: {type: float, unit: s, min: 1.0, max: 1000.0, default: 20.0, doc: "A depth error asks for error / tau_s of vertical speed ..."}
    max_rate_mps: {type: float, unit: m/s, min: 0.0, max: 3.0, default: 0.5, doc: "... up to this"}
    preview_min_m: {type: float, unit: m, min: 0.0, max: 1000.0, default: 40.0, doc: "Over terrain the carry share is at most what the tanks take back (authority.tank_rate_kg_s) while flying to the farthest point seen ahead, or this far if that is nearer"}
    brake_share: {type: float, unit: "-", min: 0.05, max: 1.0, default: 0.5, doc: "Depth hold: the carry share at most this fraction of what the tanks can take back while the vehicle closes its depth error at its vertical speed (the tanks lag their set point)"}
    lead_s: {type: float, unit: s, min: 0.0, max: 600.0, default: 20.0, doc: "Over terrain, the carry plans on the seabed's mean rate this long ahead beyond the time the tanks take to move its share: the water goes back before the foot of a slope"}
    from_neutral: {type: bool, default: true, doc: "The carry's weight is counted from the neutral ballast the bow planes' steady angle says (the trim share may leave the vehicle light or heavy within its band), and its cap too"}
    kp: {type: float, unit: "-", min: 0.0, max: 10.0, default: 1.0, doc: "The carry share adds the weight the heave model says would correct the vertical speed's error now, times this"}
    ki_kg_per_m: {type: float, unit: kg/m, min: 0.0, max: 100.0, default: 0.5, doc: "The vertical speed not made, integrated into the carry share (kg per m of it)"}
  guard:
    band_deg: {type: float, unit: deg, min: 0.0, max: 60.0, doc: "Saturation guard: filtered plane angles inside +-band are left to the planes"}
    filter_rad_s: {type: float, unit: rad/s, min: 0.0001, max: 10.0, doc: "Cut-off of the guard's own Bessel low-pass on the plane angles"}
    fore_kp_kg_per_deg: {type: float, unit: kg/deg, min: 0.0, max: 1000.0, doc: "Guard, bow planes: proportional gain on the angle outside the band"}
    fore_ki_kg_per_deg_s: {type: float, unit: kg/(deg s), min: 0.0, max: 1000.0, doc: "Guard, bow planes: integral gain"}
    aft_kp_kg_per_deg: {type: float, unit: kg/deg, min: 0.0, max: 1000.0, doc: "Guard, stern planes: proportional gain"}
    aft_ki_kg_per_deg_s: {type: float, unit: kg/(deg s), min: 0.0, max: 1000.0, doc: "Guard, stern planes: integral gain"}
failsafe:
  plant_timeout_s: {type: float, unit: s, min: 0.05, max: 60.0, doc: "No frame from the plant this long: the plant failsafe"}
  plant_action: {type: str, choices: [warn, hold_depth, surface], doc: "What the plant failsafe does"}
  sensor_timeout_s: {type: float, unit: s, min: 0.05, max: 60.0, doc: "Depth, attitude or velocity silent or invalid this long: the sensor failsafe"}
  depth_gate_m: {type: float, unit: m, min: 0.05, max: 1000.0, doc: "Depth plausibility: a sample further than this from the predicted depth (the last taken, moved on at the DVL's vertical speed), plus depth_gate_rate_mps a second since, is rejected and counted"}
  depth_gate_rate_mps: {type: float, unit: m/s, min: 0.0, max: 100.0, doc: "Depth plausibility: how fast the gate widens while samples are rejected (the vertical speed's error)"}
  altitude_gate_m: {type: float, unit: m, min: 0.1, max: 1000.0, doc: "Altitude plausibility (one-sided): a range longer than the last taken by more than this, plus altitude_gate_rate_mps a second and the vehicle's climb, is rejected and counted; a shorter one is always taken"}
  altitude_gate_rate_mps: {type: float, unit: m/s, min: 0.0, max: 100.0, doc: "Altitude plausibility: how fast the seabed may fall away (the vehicle's speed times the steepest fall followed)"}
  sensor_action: {type: str, choices: [warn, hold_depth, surface], doc: "What the sensor failsafe does"}
  altimeter_timeout_s: {type: float, unit: s, min: 0.1, max: 3600.0, doc: "Altimeter invalid this long while keeping altitude"}
  altimeter_action: {type: str, choices: [warn, hold_depth, surface], doc: "What the altimeter failsafe does"}
  gcs_timeout_s: {type: float, unit: s, min: 1.0, max: 86400.0, doc: "No ground-station heartbeat this long (after one was heard)"}
  gcs_action: {type: str, choices: [warn, hold_depth, surface], doc: "What losing the ground link does"}
  max_depth_m: {type: float, unit: m, min: 1.0, max: 11000.0, doc: "Deeper than this: surface"}
  min_altitude_m: {type: float, unit: m, min: 0.0, max: 1000.0, doc: "Closer to the seabed than this: surface"}
  min_altitude_lead_s: {type: float, unit: s, min: 0.0, max: 120.0, doc: "Also surface when the altitude would be below min_altitude_m within this time at its closing rate, when not keeping altitude (0: threshold only)"}
  altitude_rate_tau_s: {type: float, unit: s, min: 0.1, max: 30.0, doc: "Time constant of the altitude closing-rate filter"}
  leak_action: {type: str, choices: [warn, hold_depth, surface], doc: "What a wet leak sensor does"}
  low_energy_pct: {type: float, unit: "%", min: 0.0, max: 100.0, doc: "Battery below this: the low-energy failsafe"}
  low_energy_action: {type: str, choices: [warn, hold_depth, surface], doc: "What low energy does"}
  vbs_no_flow_s: {type: float, unit: s, min: 0.5, max: 3600.0, doc: "A VBS pump runs and no water flows this long"}
  vbs_min_flow_l_min: {type: float, unit: L/min, min: 0.0, max: 100.0, doc: "Less than this counts as no flow"}
  tank_pressure_min_kpa: {type: float, unit: kPa, min: 0.0, max: 100000.0, doc: "VBS tank air below this: out of range"}
  tank_pressure_max_kpa: {type: float, unit: kPa, min: 1.0, max: 200000.0, doc: "VBS tank air above this: out of range"}
  charge_min_kpa: {type: float, unit: kPa, min: 0.0, max: 100000.0, doc: "Charge tank below this: its air is spent or leaked"}
  charge_exhausted_s: {type: float, unit: s, min: 0.1, max: 3600.0, doc: "Below that margin this long: charge air exhausted"}
  vbs_pump_degraded_s: {type: float, unit: s, min: 1.0, max: 3600.0, doc: "A VBS pump commanded this long in all (across free-flow intervals) without moving water: degraded"}
  vbs_action: {type: str, choices: [warn, hold_depth, surface, planes_only], doc: "What a VBS fault does (no flow, degraded pump, pressure, charge air); planes_only: the VBS holds its water, the planes fly on"}
  depth_loss:
    error_m: {type: float, unit: m, min: 0.5, max: 1000.0, doc: "Too deep by more than this, the bow planes full up and the vehicle not rising: depth is being lost"}
    time_s: {type: float, unit: s, min: 1.0, max: 600.0, doc: "How long that must hold"}
    rising: {type: bool, default: false, doc: "Also a vehicle too shallow by error_m and rising with the bow planes, stern planes or pitch at their limit nose down (off: the thesis' coupled 15 deg incline rises 7-12 m over its crests with the planes full down)"}
    action: {type: str, choices: [warn, hold_depth, surface], doc: "What depth loss does"}
  vbs_runaway:
    kg: {type: float, unit: kg, min: 0.5, max: 100.0, default: 10.0, doc: "The tanks beyond this (kg a tank) from the neutral ballast the way that drives the vehicle off its depth set point"}
    error_m: {type: float, unit: m, min: 0.5, max: 1000.0, default: 10.0, doc: "... with the vehicle beyond this from the set point and moving away"}
    time_s: {type: float, unit: s, min: 1.0, max: 3600.0, default: 30.0, doc: "How long that must hold before the VBS runaway failsafe latches"}
    action: {type: str, choices: [warn, hold_depth, surface, planes_only, vbs_neutral], default: vbs_neutral, doc: "What a VBS runaway does; vbs_neutral: the VBS law stops, both tanks go to the neutral ballast and hold there, the planes fly on"}
  overruns: {type: int, min: 1, max: 100000, doc: "Control-task overruns within the window that count as sustained"}
  overrun_window_s: {type: float, unit: s, min: 0.1, max: 3600.0, doc: "The window for sustained overruns"}
  overrun_action: {type: str, choices: [warn, hold_depth, surface], doc: "What sustained overruns do"}
  bus_action: {type: str, choices: [warn, hold_depth, surface], doc: "What a bus integrity fault does: frames of the autopilot's own ids from another node, the plant reporting the same of its ids or a second AP_SYNC for a step, or protected frames failing their checks (configs/wire/e2e.py)"}
  bus_e2e_errors: {type: int, min: 1, max: 1000000, doc: "Protected frames dropped by their CRC or counter check before the bus failsafe latches"}
  debounce_s: {type: float, unit: s, min: 0.0, max: 60.0, doc: "How long a depth, altitude, battery or pressure limit must be exceeded"}
  nav:
    sigma_max_m: {type: float, unit: m, min: 0.0, max: 100000.0, doc: "The navigation's horizontal uncertainty (sigma_h) beyond which, in a mission, the navigation failsafe latches; 0: never"}
    action: {type: str, choices: [warn, hold_depth, surface, surface_fix], doc: "What the navigation failsafe does; surface_fix: surface, wait for fixes, then resume or end the mission"}
    resume: {type: bool, doc: "surface_fix: after the fix, resume the mission at the item it left (false: stay surfaced, mission ended)"}
    fix_sigma_m: {type: float, unit: m, min: 0.1, max: 10000.0, doc: "surface_fix: sigma_h below this is a good fix"}
    fix_timeout_s: {type: float, unit: s, min: 1.0, max: 86400.0, doc: "surface_fix: at the surface this long without a good fix: stay there, mission ended"}
  drop_weight:
    enabled: {type: bool, doc: "The vehicle carries a drop weight the failsafe may release"}
    no_ascent_s: {type: float, unit: s, min: 1.0, max: 3600.0, doc: "Surfacing in a failsafe and not rising for this long: release"}
    min_ascent_m: {type: float, unit: m, min: 0.0, max: 100.0, doc: "Rising less than this counts as not rising"}
log:
  max_file_mb: {type: int, unit: MiB, min: 1, max: 65536, doc: "The flight log starts a new file beyond this size (and at each arming), with --log-dir"}
  max_files: {type: int, min: 1, max: 100000, doc: "The oldest flight logs are removed beyond this many, with --log-dir"}
  ring_kb: {type: int, unit: KiB, min: 16, max: 1048576, doc: "The buffer between the tick and the log's writer thread; a full one drops records (counted)"}
mavlink:
  endpoint: {type: str, doc: "pymavlink connection string (udpout:HOST:PORT, udpin:HOST:PORT, tcp:HOST:PORT, /dev/ttyX,BAUD) or none"}
  system_id: {type: int, min: 1, max: 255, doc: "MAVLink system id of the vehicle"}
  component_id: {type: int, min: 1, max: 255, doc: "MAVLink component id of the autopilot (1: MAV_COMP_ID_AUTOPILOT1)"}
  gcs_system_ids: {type: ints, min: 1, max: 255, min_length: 1, doc: "Ground-station system ids allowed to command"}
  origin_lat_deg: {type: float, unit: deg, min: -90.0, max: 90.0, doc: "Latitude of the NED origin"}
  origin_lon_deg: {type: float, unit: deg, min: -180.0, max: 180.0, doc: "Longitude of the NED origin"}
  max_sends_per_tick: {type: int, min: 1, max: 64, doc: "Most telemetry messages sent in one telemetry task run"}
  max_msgs_per_s: {type: float, unit: 1/s, min: 0.0, max: 1.0e6, doc: "The link's bandwidth in messages per wall-clock second (0: no limit): beyond it replies and events wait and stream samples are skipped, so a ground station is never sent more than it reads (a lockstep run at 20x would otherwise send its streams 20 times faster)"}
  max_receives_per_tick: {type: int, min: 1, max: 256, doc: "Most incoming messages handled in one telemetry task run"}
  mission_timeout_s: {type: float, unit: s, min: 0.1, max: 600.0, doc: "An upload abandons after this long without its next item"}
  max_param_sets_per_s: {type: float, unit: 1/s, min: 0.0, max: 10000.0, doc: "PARAM_SETs taken per wall-clock second (0: no limit); beyond it they are counted and not answered, and a STATUSTEXT says so once a second"}
  param_save_period_s: {type: float, unit: s, min: 0.0, max: 60.0, doc: "The parameter file is written at most this often while sets arrive, and at exit"}
  signing_key_file: {type: str, doc: "MAVLink 2 signing key file ('' for none); refused when others can read it"}
  signing_state_file: {type: str, doc: "File keeping the signing timestamps across restarts, so a captured signed packet is never accepted again ('' for signing-state.json beside the --params file; none without one)"}
  signing_save_period_s: {type: float, unit: s, min: 0.1, max: 60.0, doc: "The signing state is written at most this often while it changes, and at exit; on loading, its timestamps are raised by this much (a packet accepted unsaved before a crash)"}
  rates_hz:
    heartbeat: {type: float, unit: Hz, min: 0.0, max: 50.0, doc: "Rate of the heartbeat stream (0: off)"}
    sys_status: {type: float, unit: Hz, min: 0.0, max: 50.0, doc: "Rate of the sys_status stream (0: off)"}
    attitude: {type: float, unit: Hz, min: 0.0, max: 50.0, doc: "Rate of the attitude stream (0: off)"}
    local_position_ned: {type: float, unit: Hz, min: 0.0, max: 50.0, doc: "Rate of the local_position_ned stream (0: off)"}
    global_position_int: {type: float, unit: Hz, min: 0.0, max: 50.0, doc: "Rate of the global_position_int stream (0: off)"}
    vfr_hud: {type: float, unit: Hz, min: 0.0, max: 50.0, doc: "Rate of the vfr_hud stream (0: off)"}
    scaled_pressure: {type: float, unit: Hz, min: 0.0, max: 50.0, doc: "Rate of the scaled_pressure stream (0: off)"}
    distance_sensor: {type: float, unit: Hz, min: 0.0, max: 50.0, doc: "Rate of the distance_sensor stream (0: off)"}
    battery_status: {type: float, unit: Hz, min: 0.0, max: 50.0, doc: "Rate of the battery_status stream (0: off)"}
    servo_output_raw: {type: float, unit: Hz, min: 0.0, max: 50.0, doc: "Rate of the servo_output_raw stream (0: off)"}
    vbs: {type: float, unit: Hz, min: 0.0, max: 50.0, doc: "Rate of the vbs stream (0: off)"}
    mission_current: {type: float, unit: Hz, min: 0.0, max: 50.0, doc: "Rate of the mission_current stream (0: off)"}
    estimator_status: {type: float, unit: Hz, min: 0.0, max: 50.0, doc: "Rate of the estimator_status stream (0: off)"}
