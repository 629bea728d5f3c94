# Schema of configs/environment.yaml: seawater, gravity, hull compression, current, seabed.
origin_lat_deg: {type: float, unit: deg, min: -89.0, max: 89.0, doc: "Latitude of the NED origin (the position fixes NAV_FIX carry latitude and longitude about it)"}
origin_lon_deg: {type: float, unit: deg, min: -180.0, max: 180.0, doc: "Longitude of the NED origin"}
gravity: {type: float, unit: m/s^2, min: 9.7, max: 9.9, doc: "Acceleration due to gravity (Eq. 4.10: 9.81)"}
density:
  model: {type: str, choices: [teos10, constant], doc: "teos10: in-situ density from the T/S profile with gsw; constant: one density everywhere (Appendix A/B runs)"}
  constant: {type: float, unit: kg/m^3, min: 990.0, max: 1100.0, doc: "Density used by the constant model (Appendix A: 1022.7)"}
  latitude_deg: {type: float, unit: deg, min: -90.0, max: 90.0, doc: "Latitude of the profile (pressure from depth, absolute salinity)"}
  longitude_deg: {type: float, unit: deg, min: -180.0, max: 360.0, doc: "Longitude of the profile (absolute salinity anomaly)"}
  max_depth: {type: float, unit: m, min: 10.0, max: 11000.0, doc: "Deepest depth tabulated (the vehicle may not go deeper)"}
  profile:
    type: table
    min_rows: 2
    increasing: true
    doc: "Temperature and practical salinity against depth; interpolated linearly, held beyond its ends"
    columns:
      - {name: depth, unit: m, min: 0.0, max: 11000.0}
      - {name: temperature_c, unit: degC, min: -2.5, max: 40.0}
      - {name: practical_salinity, unit: psu, min: 0.0, max: 42.0}
hull_compressibility: {type: float, unit: 1/m, min: 0.0, max: 1.0e-4, doc: "Relative hull volume lost per metre of depth (STAR II: 2.63e-6; 6.7e-6, shipped, gives the shape of Fig. 2.7 with this T/S profile, where RESULTS.md found 5.5e-6 with another; see docs/model.md)"}
current_ned: {type: vec3, unit: m/s, min: -5.0, max: 5.0, doc: "Constant water current in the earth frame (north, east, down)"}
seabed:
  contact:
    enabled: {type: bool, doc: "The bottom pushes back: a spring-damper with friction at the hull's lowest points (nose, middle, tail). false: the hull passes through the bottom, which is then only reported"}
    stiffness: {type: float, unit: N/m, min: 1.0e3, max: 1.0e6, doc: "Normal stiffness per contact point (3 points: 5e4 each leaves a 2200 kg vehicle settling a few mm into the bottom; keep sqrt(3 k / (m + added mass)) * dt well below 1)"}
    damping: {type: float, unit: N s/m, min: 0.0, max: 1.0e6, doc: "Normal damping per contact point while in the bottom (1e4: about half critical in heave with the added mass); used at most at a quarter of a hull end's effective mass per step (10 264 N s/m for the default vehicle, 4 752 without added mass), which the explicit integrator can take"}
    friction: {type: float, min: 0.0, max: 2.0, doc: "Coulomb friction coefficient along the bottom (sand and mud about 0.3-0.6)"}
    slip_speed: {type: float, unit: m/s, min: 1.0e-3, max: 1.0, doc: "Sliding speed below which friction fades out linearly (regularises the stick-slip switch)"}
  azimuth_deg: {type: float, unit: deg, min: -360.0, max: 360.0, doc: "Direction (from north) along which the profile varies; the seabed is uniform across it"}
  components:
    type: list
    min_length: 1
    max_length: 16
    doc: "Seabed depth is the sum of these components, each a function of along-track distance s"
    items:
      type: union
      variants:
        flat:
          depth: {type: float, unit: m, min: -100.0, max: 11000.0, doc: "Constant depth"}
        incline:
          slope_deg: {type: float, unit: deg, min: -60.0, max: 60.0, doc: "Rise of the seabed (positive: shallower ahead)"}
          start: {type: float, unit: m, min: -1.0e7, max: 1.0e7, doc: "Along-track distance where the slope begins"}
          end: {type: float, unit: m, min: -1.0e7, max: 1.0e7, doc: "Along-track distance where it ends (level after)"}
        sinusoid:
          amplitude: {type: float, unit: m, min: 0.0, max: 1000.0, doc: "Amplitude (Section 6.2: 2 m)"}
          wavelength: {type: float, unit: m, min: 0.1, max: 1.0e6, doc: "Wavelength (Section 6.2: 75 m)"}
          phase_deg: {type: float, unit: deg, min: -360.0, max: 360.0, doc: "Phase at s = 0"}
        piecewise:
          points:
            type: table
            min_rows: 2
            increasing: true
            doc: "Along-track distance and depth, linear between, held beyond the ends"
            columns:
              - {name: distance, unit: m, min: -1.0e7, max: 1.0e7}
              - {name: depth, unit: m, min: -100.0, max: 11000.0}
        csv:
          file: {type: path, doc: "CSV with columns distance_m, depth_m (header line required), linear between points"}
