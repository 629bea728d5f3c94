# Fig 5.18: VBS mass step 0 -> 20 kg at 30 s and back at 160 s, at 1000 m (P_sw 10 MPa), P_c 30 MPa,
# mass PD 1/0.1, regen air. A tank bench run, as the thesis ran it.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: fig5.18_mass_step
description: VBS mass step response at 1000 m (thesis Fig 5.18)
duration_s: 600.0
sensors: perfect               # the thesis assumes perfect sensors
kind: tank_bench
bench: {test: mass_step, air_mode: regen, p_sw_mpa: 10.0, target_kg: 20.0, t_up: 30.0, t_down: 160.0}
command: {mode: idle}
events: []
checks:
  - {metric: rise_s, kind: max, limit: 90.0}      # thesis ~60 s (measured 47 s)
  - {metric: fall_s, kind: max, limit: 300.0}     # thesis ~200 s (measured 225 s)
  - {metric: fall_s, kind: min, limit: 100.0}
  - {metric: peak_kg, kind: min, limit: 19.0}
