# Schema of configs/vbs.yaml: the two seawater variable ballast systems (Chapter 4).
gas:
  gas_constant: {type: float, unit: J/(kg K), min: 100.0, max: 1000.0, doc: "Specific gas constant of air R (Eq. 4.7: 286.9)"}
  temperature: {type: float, unit: K, min: 200.0, max: 400.0, doc: "Air temperature, isothermal (the Appendix B results need 293 K, not the 278 K of 4.1.3)"}
  atmosphere: {type: float, unit: Pa, min: 0.0, max: 200000.0, doc: "Atmospheric pressure added to the hydrostatic pressure"}
tank_volume_l: {type: float, unit: L, min: 1.0, max: 10000.0, doc: "V_t of each VBS tank (Eq. 4.1: 60 L)"}
min_air_volume_l: {type: float, unit: L, min: 0.001, max: 100.0, doc: "Air volume below which water flow into the tank stops (a float switch)"}
charge_volume_l: {type: float, unit: L, min: 0.1, max: 10000.0, doc: "V_c of each charge tank (Eq. 4.2: 30 L)"}
charge_max_pressure_kpa: {type: float, unit: kPa, min: 100.0, max: 200000.0, doc: "Charge tank rating (Section 5.2.1: 30 MPa + 10 %)"}
pump:
  max_flow_l_min: {type: float, unit: L/min, min: 0.01, max: 1000.0, doc: "Q_p100 at 100 % load and efficiency (Section 4.1.2: 5 L/min)"}
  eta_v0: {type: float, unit: "-", min: 0.0, max: 1.0, doc: "Volumetric efficiency with no pressure load (Eq. 4.6: 0.8)"}
  eta_v_drop_per_mpa: {type: float, unit: 1/MPa, min: 0.0, max: 1.0, doc: "Loss of volumetric efficiency per MPa of load (Eq. 4.6: 0.1 per 5 MPa = 0.02)"}
  efficiency: {type: float, unit: "-", min: 0.05, max: 1.0, doc: "Total efficiency eta_t in the pump power (Eq. 4.24)"}
  min_power: {type: float, unit: W, min: 0.0, max: 10000.0, doc: "Least power while the pump runs (Section 4.3: 25 W)"}
valve_power: {type: float, unit: W, min: 0.0, max: 1000.0, doc: "Power of each valve while energised (Section 4.3: 25 W)"}
orifice:
  discharge_coefficient: {type: float, unit: "-", min: 0.05, max: 1.0, doc: "C of Table 4.1 (0.6)"}
  water_area: {type: float, unit: m^2, min: 1.0e-9, max: 0.1, doc: "Effective free-flow orifice area; the thesis' 1.5e-4 m2 was used with dP in kPa, so the SI equivalent is 1.5e-4/sqrt(1000)"}
  air_area: {type: float, unit: m^2, min: 1.0e-10, max: 0.01, doc: "Effective charge/vent orifice area; thesis 3e-5 m2 with dP in kPa, SI equivalent 3e-5/sqrt(1000)"}
  air_expansion_factor: {type: float, unit: "-", min: 0.1, max: 10.0, doc: "Y of Eq. 4.12 for air (3.5, as in the thesis)"}
tanks:
  type: list
  min_length: 1
  max_length: 4
  doc: "One VBS per entry (fore first)"
  items:
    name: {type: str, doc: "fore or aft"}
    position: {type: vec3, unit: m, min: -50.0, max: 50.0, doc: "Position of the tank's water (point mass) in the body frame; the thesis puts both at equal arms"}
    water_l: {type: float, unit: L, min: 0.0, max: 10000.0, doc: "Initial water volume"}
    air_pressure_kpa: {type: float, unit: kPa, min: 0.0, max: 200000.0, doc: "Initial tank air pressure P_a (absolute)"}
    charge_pressure_kpa: {type: float, unit: kPa, min: 0.0, max: 200000.0, doc: "Initial charge tank pressure P_c (absolute)"}
