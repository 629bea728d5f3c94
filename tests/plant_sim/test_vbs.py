"""The VBS does what the hardware would, including nothing when the pressures allow no flow."""

import pytest

import configs
from plant_sim.vbs import VbsParams, VbsTank

RHO = 1025.0
DT = 0.02


@pytest.fixture
def par():
    return VbsParams(configs.load("vbs", configs.path("vbs.yaml")))


def tank(par, water_l=30.0, p_a=101325.0, p_c=30e6):
    return VbsTank("t", par, (0.0, 0.0, 0.0), water_l, p_a, p_c, RHO)


def run(t, p_sw, seconds):
    for _ in range(round(seconds / DT)):
        t.step(DT, p_sw, RHO)
    return t


def test_free_flow_needs_a_pressure_difference(par):
    t = tank(par, p_a=2e6)
    t.cmd.ff_open = 1.0
    run(t, 2e6, 10.0)
    assert t.v_w == pytest.approx(0.030, abs=1e-12) and t.power_valves == 25.0


def test_free_flow_stops_at_equal_pressure_without_overshoot(par):
    t = tank(par, p_a=1e6)
    t.cmd.ff_open = 1.0
    p_sw = 1.5e6
    history = []
    for _ in range(round(400.0 / DT)):
        t.step(DT, p_sw, RHO)
        history.append(t.p_a)
    assert t.p_a == pytest.approx(p_sw, rel=1e-9)
    assert max(history) <= p_sw * (1 + 1e-12)           # never past equilibrium
    assert all(b >= a - 1e-6 for a, b in zip(history, history[1:]))   # monotonic


def test_charge_and_regen_follow_pressure_and_conserve_air(par):
    t = tank(par, p_a=1e6, p_c=5e6)
    m0 = t.m_a + t.m_c
    t.cmd.regen = True          # P_a < P_c: regen cannot flow
    run(t, 1e6, 5.0)
    assert t.p_c == pytest.approx(5e6) and t.mdot_regen == 0.0
    t.cmd.regen, t.cmd.charge = False, True
    run(t, 1e6, 120.0)
    assert t.p_a == pytest.approx(t.p_c, rel=1e-9)
    assert t.m_a + t.m_c == pytest.approx(m0, rel=1e-12)
    # now pump water in: P_a rises above P_c, and regen returns air to the charge tank
    t.cmd.charge = False
    t.cmd.pump_dir, t.cmd.pump_level, t.cmd.regen = 1, 1.0, True
    pc0 = t.p_c
    run(t, 1e6, 60.0)
    assert t.p_c > pc0 and t.m_a + t.m_c == pytest.approx(m0, rel=1e-12)


def test_vent_only_while_tank_above_sea(par):
    t = tank(par, p_a=1e6)
    t.cmd.vent = True
    run(t, 2e6, 10.0)
    assert t.mdot_vent == 0.0 and t.p_a == pytest.approx(1e6)
    run(t, 0.5e6, 300.0)
    assert t.p_a == pytest.approx(0.5e6, rel=1e-9)


def test_pump_efficiency_and_stall(par):
    # Eq. 4.6: 80 % at no load, -10 % per 5 MPa; at 40 MPa load nothing flows (static mode fails)
    t = tank(par, p_a=101325.0)
    t.cmd.pump_dir, t.cmd.pump_level = 1, 1.0
    t.step(DT, 101325.0 + 10e6, RHO)
    assert t.q_pump == pytest.approx(0.8 * 5e-3 / 60, rel=1e-9)
    t = tank(par, p_a=20e6)
    t.cmd.pump_dir, t.cmd.pump_level = 1, 0.5
    t.step(DT, 10e6, RHO)
    load = t.p_a - 10e6
    assert t.q_pump == pytest.approx((0.8 - 0.02 * 10.0) * 0.5 * 5e-3 / 60, rel=1e-3)
    assert t.power_pump == pytest.approx(5e-3 / 60 * 0.5 * load / 0.6, rel=1e-3)   # Eq. 4.24
    t = tank(par, p_a=41e6)
    t.cmd.pump_dir, t.cmd.pump_level = 1, 1.0
    t.step(DT, 1e6, RHO)
    assert t.q_pump == 0.0 and t.pump_stalled
    # stalled, the pump still displaces Q_p100 n against the load (Eq. 4.24): the work is lost
    assert t.power_pump == pytest.approx(5e-3 / 60 * (41e6 - 1e6) / 0.6, rel=1e-9)
    assert t.power_valves == 25.0                               # directional valve 4
    t = tank(par, p_a=1e6)
    t.cmd.pump_dir, t.cmd.pump_level = -1, 1.0
    t.step(DT, 0.5e6, RHO)                                      # assisted: no load
    assert t.power_pump == 25.0                                 # Section 4.3 minimum


def test_tank_limits(par):
    t = tank(par, water_l=58.0, p_a=101325.0)
    t.cmd.pump_dir, t.cmd.pump_level = 1, 1.0
    run(t, 1e7, 120.0)
    assert t.v_w == pytest.approx(par.v_tank - par.v_air_min, abs=1e-12)
    t = tank(par, water_l=1.0, p_a=5e6)
    t.cmd.ff_open = 1.0
    run(t, 1e6, 120.0)
    assert t.v_w == 0.0 and t.m_w == 0.0


def test_charge_tank_relief(par):
    t = tank(par, water_l=50.0, p_a=40e6, p_c=32e6)
    t.cmd.regen = True
    run(t, 1e6, 60.0)
    assert t.p_c <= par.p_charge_max * (1 + 1e-12)


def test_water_mass_uses_source_density(par):
    t = tank(par, water_l=30.0, p_a=101325.0)
    t.cmd.pump_dir, t.cmd.pump_level = 1, 1.0
    for _ in range(round(60 / DT)):
        t.step(DT, 1e6, 1030.0)
    assert t.m_w == pytest.approx(0.030 * RHO + (t.v_w - 0.030) * 1030.0, rel=1e-12)
