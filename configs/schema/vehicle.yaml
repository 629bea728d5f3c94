# Schema of configs/vehicle.yaml. Body frame: x forward, y starboard, z down (metres, from the
# hull's geometric centre O). Every leaf: type, unit, range, doc.
mass: {type: float, unit: kg, min: 1.0, max: 100000.0, doc: "Dry mass m_auv, VBS hardware included, VBS water and air and payload excluded (Table 2.4)"}
hull:
  length: {type: float, unit: m, min: 0.3, max: 50.0, doc: "L_auv, nose to propeller (Table 2.4)"}
  radius: {type: float, unit: m, min: 0.02, max: 5.0, doc: "r_auv, cylinder radius (Table 2.4)"}
  cog: {type: vec3, unit: m, min: -10.0, max: 10.0, doc: "Centre of gravity of the dry mass in the body frame (thesis [0,-0.0925,0] y-up is [0,0,0.0925] z-down)"}
  cob: {type: vec3, unit: m, min: -10.0, max: 10.0, doc: "Centre of buoyancy in the body frame (Table 2.4)"}
  surge_added_mass_fraction: {type: float, unit: "-", min: 0.0, max: 1.0, doc: "A_X as a fraction of m_auv (Section 2.2.1: 10 %)"}
  cd_x: {type: float, unit: "-", min: 0.0, max: 2.0, doc: "Streamlined-body drag coefficient on the wetted area S_x = 2 pi r (r + L) (Table 2.2)"}
  cd_y: {type: float, unit: "-", min: 0.0, max: 3.0, doc: "Cross-flow drag coefficient on S_y = 2 r L (Table 2.2)"}
  cd_z: {type: float, unit: "-", min: 0.0, max: 3.0, doc: "Cross-flow drag coefficient on S_z = 2 r L (Table 2.2)"}
  surface_damping: {type: float, unit: N s/m, min: 0.0, max: 1.0e6, doc: "Linear heave damping (wave radiation) while the hull pierces the surface; pitch gets it times L^2/12. Not in the thesis, which never surfaces"}
trim:
  depth: {type: float, unit: m, min: 0.0, max: 11000.0, doc: "Depth at which the vehicle was trimmed; the hull volume is sized so it is neutral there"}
  tank_water_l: {type: floats, length: 2, unit: L, min: 0.0, max: 1000.0, doc: "Water in the fore and aft VBS tanks at the trim point"}
  net_buoyancy: {type: float, unit: N, min: -10000.0, max: 10000.0, doc: "Net buoyancy left at the trim point (positive up): 0 is neutral"}
planes:
  section_table: {type: path, unit: "-", doc: "CSV of alpha_deg, cl, cd over 0..180 deg for the plane section (symmetric section assumed)"}
  span: {type: float, unit: m, min: 0.01, max: 5.0, doc: "Span s of one plane (Table 2.4)"}
  chord: {type: float, unit: m, min: 0.01, max: 5.0, doc: "Chord c of one plane (Table 2.4)"}
  force_radius: {type: float, unit: m, min: 0.0, max: 10.0, doc: "r_hf, distance from the x axis to the plane's centre of force (Table 2.4)"}
  plate_cd: {type: float, unit: "-", min: 0.0, max: 3.0, doc: "Flat-plate drag coefficient C_Dv normal to the chord (Eq. 2.46); 0 when the section table already covers 0-180 deg (see docs)"}
  groups:
    type: list
    min_length: 1
    max_length: 8
    doc: "Sets of planes on one station: name, x of the quarter chord, fin roll angles (0 = starboard, 90 = down)"
    items:
      name: {type: str, doc: "Group name (fore, aft_1, aft_2)"}
      x: {type: float, unit: m, min: -50.0, max: 50.0, doc: "x of the quarter chord (l_ff, l_af of Table 2.4)"}
      fins_deg: {type: floats, unit: deg, min: 0.0, max: 360.0, min_length: 1, doc: "Roll angle of each fin's span axis about x, from starboard toward down (Table 2.3)"}
  max_angle_deg: {type: float, unit: deg, min: 1.0, max: 60.0, doc: "Deflection limit (Section 3.2: 20 deg)"}
  rate_limit_deg_s: {type: float, unit: deg/s, min: 0.01, max: 500.0, doc: "Deflection rate limit (Section 3.2: 1 deg/s)"}
  lag_rad_s: {type: float, unit: rad/s, min: 0.01, max: 1000.0, doc: "First-order actuator lag a/(s+a) (Section 3.2: 2)"}
  hold_power: {type: float, unit: W, min: 0.0, max: 1000.0, doc: "Power to hold a plane at a non-zero angle (Section 2.6.2: 5 W)"}
  actuation_arm: {type: float, unit: m, min: 0.0, max: 2.0, doc: "l_hp, moment arm of the plane force about its shaft for Eq. 2.53 (0.1 m)"}
thruster:
  min_thrust: {type: float, unit: N, min: -5000.0, max: 0.0, doc: "Lowest thrust (Section 3.1: 0 N)"}
  max_thrust: {type: float, unit: N, min: 1.0, max: 20000.0, doc: "Highest thrust (Section 3.1: 400 N)"}
  lag_rad_s: {type: float, unit: rad/s, min: 0.01, max: 1000.0, doc: "First-order thrust lag a/(s+a) (Section 3.1: 10)"}
  efficiency: {type: float, unit: "-", min: 0.05, max: 1.0, doc: "Total propulsion efficiency eta_t (Eq. 2.52: 60 %)"}
  reverse_efficiency: {type: float, unit: "-", min: 0.05, max: 1.0, doc: "Efficiency with the thrust reversed (braking): power is |T| |u| / this, no regeneration"}
payload:
  type: list
  min_length: 0
  max_length: 16
  doc: "Point masses carried besides the dry mass (a cable to pay out, a drop weight)"
  items:
    name: {type: str, doc: "Payload name, used by scenario events"}
    mass: {type: float, unit: kg, min: 0.0, max: 10000.0, doc: "Initial mass"}
    volume_l: {type: float, unit: L, min: 0.0, max: 10000.0, doc: "Volume it displaces (buoyancy) while carried"}
    position: {type: vec3, unit: m, min: -50.0, max: 50.0, doc: "Position in the body frame"}
power:
  hotel_load: {type: float, unit: W, min: 0.0, max: 10000.0, doc: "Constant electronics (hotel) load; 0 in the thesis"}
  battery_capacity_kj: {type: float, unit: kJ, min: 1.0, max: 1.0e7, doc: "Usable battery energy"}
model:
  added_mass: {type: bool, doc: "Include strip-theory added mass (off only for the Appendix A 'body force' runs)"}
  coriolis: {type: bool, doc: "Include the rigid-body Coriolis and centripetal terms"}
  added_mass_coriolis: {type: bool, doc: "Include the added-mass Coriolis and centripetal terms (Munk moment); see docs/model.md: the thesis' model has none, and with them its small, 1 deg/s fins cannot hold the hull"}
  planes: {type: bool, doc: "Include hydroplane forces"}
  hydrostatics: {type: bool, doc: "Include weight and buoyancy (off: exactly neutral, no restoring moment)"}
