# Fig 5.10: the water of one VBS cycled 30 -> 45 -> 15 -> 30 L three times in each air mode, at
# sea pressures 2.5-40 MPa; energy of pump and valves. A tank bench run, as the thesis ran it.
# Schema: configs/schema/scenario.yaml. Budgets: measured values plus the margin noted.
name: fig5.10_air_modes
description: VBS cycling energy of the four air modes at seven sea pressures (thesis Fig 5.10)
duration_s: 30000.0
sensors: perfect               # the thesis assumes perfect sensors
kind: tank_bench
bench: {test: cycle, modes: [static, expanded, assist, regen], pressures_mpa: [2.5, 5, 10, 15, 20, 30, 40]}
command: {mode: idle}
events: []
checks:
  - {metric: regen_minus_assist_max_kj, kind: max, limit: 0.0}   # regen <= assist at every pressure
  - {metric: regen_incomplete_runs, kind: max, limit: 0.0}       # regen completes every cycle
  - {metric: completed_static_40mpa, kind: max, limit: 0.0}      # static fails at 40 MPa (eta_v = 0)
  - {metric: energy_regen_30mpa_kj, kind: max, limit: 4135.0}    # measured 3595 kJ, +15 %
