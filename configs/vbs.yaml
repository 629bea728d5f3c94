# Two seawater VBS with a charge-air tank each (Chapter 4, Table 4.1, Sections 4.1-4.3, 5.2).
# Schema with ranges: configs/schema/vbs.yaml.
gas:
  gas_constant: 286.9           # J/(kg K)
  temperature: 293.0            # K: the value that reproduces Appendix B (4.1.3 says 278 K)
  atmosphere: 101325.0          # Pa
tank_volume_l: 60.0
min_air_volume_l: 0.5
charge_volume_l: 30.0
charge_max_pressure_kpa: 33000.0
pump:
  max_flow_l_min: 5.0
  eta_v0: 0.8
  eta_v_drop_per_mpa: 0.02      # 10 % per 5 MPa (Eq. 4.6)
  efficiency: 0.6               # the thesis' eta_t of Eq. 2.52, reused in Eq. 4.24
  min_power: 25.0               # W
valve_power: 25.0               # W per energised valve
orifice:
  discharge_coefficient: 0.6
  # The thesis computed orifice flows with dP in kPa (RESULTS.md, quirk 1). We keep the SI
  # orifice equation and calibrate the effective areas: A_eff = A_thesis / sqrt(1000).
  water_area: 4.743416e-6       # m^2 (1.5e-4 / sqrt(1000))
  air_area: 9.486833e-7         # m^2 (3.0e-5 / sqrt(1000))
  air_expansion_factor: 3.5
tanks:
  # Equal arms (Eq. 5.22). The thesis gives no value; 2.5 m keeps both inside the 7.4 m hull.
  - {name: fore, position: [2.5, 0.0, 0.0], water_l: 30.0, air_pressure_kpa: 101.325, charge_pressure_kpa: 30000.0}
  - {name: aft, position: [-2.5, 0.0, 0.0], water_l: 30.0, air_pressure_kpa: 101.325, charge_pressure_kpa: 30000.0}
