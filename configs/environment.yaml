# Seawater, gravity, hull compression, current and seabed. Schema: configs/schema/environment.yaml.
gravity: 9.81                   # m/s^2
origin_lat_deg: 17.0            # where the NED origin is on the globe: GPS and USBL fixes (NAV_FIX) are
origin_lon_deg: -162.0          #   latitude and longitude about it (the autopilot's mavlink.origin_*)
density:
  model: teos10
  constant: 1022.7              # kg/m^3, used only with model: constant
  latitude_deg: 17.0            # Fig. 2.6 was measured at 17 N 162 W
  longitude_deg: -162.0
  max_depth: 6000.0             # m
  # A representative (climatological, approximate) tropical North Pacific profile near 17N 162W:
  # warm mixed layer, main thermocline 100-800 m, cold deep water. Not a measured cast.
  profile:
    #  depth m, T degC, practical salinity
    - [0.0,    26.0, 34.90]
    - [50.0,   25.6, 34.95]
    - [100.0,  23.0, 35.05]
    - [150.0,  19.5, 34.90]
    - [200.0,  15.5, 34.60]
    - [300.0,  10.8, 34.30]
    - [400.0,   8.5, 34.15]
    - [500.0,   7.1, 34.10]
    - [600.0,   6.1, 34.20]
    - [800.0,   4.9, 34.40]
    - [1000.0,  4.2, 34.50]
    - [1500.0,  2.8, 34.60]
    - [2000.0,  2.1, 34.65]
    - [3000.0,  1.6, 34.68]
    - [4000.0,  1.5, 34.69]
    - [5000.0,  1.5, 34.69]
    - [6000.0,  1.6, 34.69]
# Real seawater compresses 4.3-5.7e-6 /m, so with the STAR II hull (2.63e-6 /m) net buoyancy rises
# monotonically with depth. With the profile above, 6.7e-6 /m gives the thesis' Fig. 2.7 shape (peak near
# 400-500 m, negative below ~2070 m; RESULTS.md found 5.5e-6 with another profile). Its Chapter 6
# scenarios (negatively buoyant at 4000 m) depend on that shape; see docs/model.md, "Buoyancy and depth".
hull_compressibility: 6.7e-6    # 1/m
current_ned: [0.0, 0.0, 0.0]    # m/s
seabed:
  contact:                      # the bottom pushes back where the hull touches it (nose, middle, tail)
    enabled: true
    stiffness: 5.0e4            # N/m per point
    damping: 1.0e4              # N s/m per point: ~0.47 of critical in heave with the added mass
    friction: 0.5               # Coulomb, sand or mud
    slip_speed: 0.05            # m/s
  azimuth_deg: 0.0              # profile varies to the north (along x)
  components:
    - {type: flat, depth: 100.0}
