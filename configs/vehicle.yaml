# The thesis vehicle (Tables 2.2-2.4), inspired by the ISE Arctic Explorer.
# Units: SI unless the key says otherwise. Schema with ranges: configs/schema/vehicle.yaml.
mass: 2200.0                    # kg
hull:
  length: 7.4                   # m
  radius: 0.37                  # m
  cog: [0.0, 0.0, 0.0925]       # m, 0.0925 m below the CoB (thesis y-up [0, -0.0925, 0])
  cob: [0.0, 0.0, 0.0]          # m
  surge_added_mass_fraction: 0.1
  cd_x: 0.003
  cd_y: 0.025
  cd_z: 0.025
  surface_damping: 12000.0      # N s/m: ~0.3 of critical for the heave of the floating hull
trim:
  depth: 0.0                    # m: ballasted neutral at the surface ...
  tank_water_l: [30.0, 30.0]    # ... with both VBS tanks half full (Section 5.2.3 start state)
  net_buoyancy: 0.0             # N
planes:
  # NACA 0025 (thesis) has no published 0-180 deg table; NACA 0021 at Re 700k is the closest
  # (../shared/reference/RESULTS.md). Re of a 0.37 m chord at 2 m/s in 5 degC water is ~5.5e5.
  section_table: sections/naca0021_re700k.csv
  span: 0.37                    # m
  chord: 0.37                   # m
  force_radius: 0.592           # m
  plate_cd: 0.0                 # the 0-180 deg table already holds the plate-like normal force
  groups:
    - {name: fore, x: 0.5, fins_deg: [0.0, 180.0]}       # bow planes, horizontal
    - {name: aft_1, x: -3.2, fins_deg: [45.0, 225.0]}    # X stern, first diagonal (alpha_a1)
    - {name: aft_2, x: -3.2, fins_deg: [135.0, 315.0]}   # X stern, second diagonal (alpha_a2)
  max_angle_deg: 20.0
  rate_limit_deg_s: 1.0
  lag_rad_s: 2.0
  hold_power: 5.0               # W
  actuation_arm: 0.1            # m
thruster:
  min_thrust: -150.0            # N: the propeller reverses to brake (the thesis' Section 3.1 has 0 N:
                                #   a buoyant vehicle climbing an incline could then not be slowed)
  max_thrust: 400.0             # N
  lag_rad_s: 10.0
  efficiency: 0.6
  reverse_efficiency: 0.3       # reversed propellers are about half as efficient (power |T||u|/eta_r)
payload:
  # Section 6.3.3: 80 kg of cable paid out at 0.09 kg/s. Carried at the origin so it does not trim.
  - {name: cable, mass: 0.0, volume_l: 0.0, position: [0.0, 0.0, 0.0]}
power:
  hotel_load: 0.0               # W
  battery_capacity_kj: 36000.0  # kJ (10 kWh)
model:
  added_mass: true
  coriolis: true
  added_mass_coriolis: false    # the thesis' model; true is the complete potential-flow model (docs/model.md)
  planes: true
  hydrostatics: true
