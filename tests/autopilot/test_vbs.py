"""VBS control units: Table 5.1, the air-mode state machines, the tank controller, the strategies."""

import math

import pytest

from autopilot.authority import Authority
from autopilot.core import load_config
from autopilot.state import Sensors
from autopilot.vbs import (
    CA,
    CHARGE,
    FF,
    NA,
    NF,
    PIN,
    POUT,
    RA,
    REGEN,
    VA,
    VENT,
    AirSide,
    TankControl,
    VbsControl,
    select_water,
)

KPA = 1e3
CFG = load_config()["vbs"]


@pytest.mark.parametrize("sig,dp_kpa,action", [
    (+0.5, +400, FF), (+0.5, +100, PIN), (+0.5, -100, PIN), (+0.5, -400, PIN),     # Table 5.1, sig+
    (-0.5, +400, POUT), (-0.5, +100, POUT), (-0.5, -100, POUT), (-0.5, -400, FF),  # Table 5.1, sig-
    (0.01, 400, NF), (-0.01, -400, NF), (math.nan, 400, NF),                       # below the minimum signal
])
def test_water_selection_table_5_1(sig, dp_kpa, action):
    assert select_water(sig, dp_kpa * KPA, 0.02, 275 * KPA) == action


def test_static_and_expanded_air():
    s = AirSide("static", 400 * KPA, 33000 * KPA)
    assert s.step(POUT, False, True, 1e6, 5e6, 30e6) == 0 and s.state == NA
    e = AirSide("expanded", 400 * KPA, 33000 * KPA)
    assert e.step(PIN, True, False, 1e6, 5e6, 30e6) == CHARGE | REGEN


def test_assist_charges_while_emptying_and_vents_when_overpressured():
    a = AirSide("assist", 400 * KPA, 33000 * KPA)
    assert a.step(FF, False, True, 5.2e6, 5.0e6, 30e6) == CHARGE and a.state == CA    # dP > -400 kPa
    assert a.step(FF, False, True, 5.6e6, 5.0e6, 30e6) == 0 and a.state == NA         # margin held
    assert a.step(FF, False, True, 5.2e6, 5.0e6, 5.1e6) == 0                          # P_c below P_a: nothing
    assert a.step(PIN, True, False, 39e6, 5.0e6, 30e6) == VENT and a.state == VA      # > 33 MPa above the sea
    assert a.step(PIN, True, False, 30e6, 5.0e6, 10e6) == 0                           # assist never regenerates


def test_regen_returns_air_while_pumping_in():
    reserve = AirSide("regen", 400 * KPA, 33000 * KPA)
    literal = AirSide("regen", 400 * KPA, 33000 * KPA, "literal")
    # P_a above P_c while pumping in, and the charge tank still above the sea: both regenerate
    assert reserve.step(PIN, True, False, 25e6, 10e6, 20e6) == REGEN and reserve.state == RA
    assert literal.step(PIN, True, False, 25e6, 10e6, 20e6) == REGEN
    # charge tank already below the sea (30 MPa): only the literal Fig. 5.8 logic regenerates
    assert reserve.step(PIN, True, False, 31e6, 30e6, 12e6) == 0
    assert literal.step(PIN, True, False, 31e6, 30e6, 12e6) == REGEN
    # never while free filling
    assert reserve.step(FF, True, False, 25e6, 30e6, 20e6) == 0


def test_tank_control_maps_signal_to_hardware():
    t = TankControl(CFG, 30.0)
    # 10 kg short at 100 m (P_sw 1.1 MPa, P_a 0.1 MPa): free fill, fully open
    t.step(10.0, 0.030, 0.0, 101e3, 30e6, 1.1e6, 0.1)
    assert t.water == FF and t.ff_open == pytest.approx(1.0) and t.pump_dir == 0
    # 0.5 kg too heavy with P_a = P_sw: pump out at half load (PD: P = 1 per kg)
    t = TankControl(CFG, 30.0)
    t.step(-0.5, 0.030, 0.0, 1.1e6, 30e6, 1.1e6, 0.1)
    assert t.water == POUT and t.pump_dir == -1 and t.pump_level == pytest.approx(0.5)
    assert t.mass == pytest.approx(0.0)
    t.idle()
    assert (t.pump_level, t.pump_dir, t.ff_open, t.valves) == (0.0, 0, 0.0, 0)


def _sensors(depth=50.0, pitch=0.0):
    s = Sensors()
    s.depth, s.pitch, s.pressure = depth, pitch, 101e3 + 1025 * 9.81 * depth
    for i in range(2):
        s.tank_water[i], s.tank_p_air[i], s.tank_p_charge[i] = 0.030, 101e3, 30e6
    return s


THESIS = {"trim": {"enabled": False}, "speed_hold": {"enabled": False}}   # the thesis' coupled law, without
#                                                                           today's trim limits and speed hold


def test_coupled_signs():
    cfg = load_config(overrides={"vbs": {"strategy": "coupled", "coupled": {"filter": "none"}, **THESIS}})["vbs"]
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    s = _sensors()
    # bow planes lifting 10 deg: the vehicle is heavy, both tanks lose mass
    v.step(s, 50.0, 0.0, True, math.radians(10.0), 0.0, 0.1)
    assert v.m_y == -28.0            # PI 6/0.01 kg per deg on 10 deg, limited to the 28 kg mass limit
    assert v.mass_set == [-28.0, -28.0]
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    v.step(s, 50.0, 0.0, True, math.radians(2.0), 0.0, 0.1)
    assert v.m_y == pytest.approx(-(6.0 * 2.0 + 0.01 * 2.0 * 0.1), rel=1e-9)
    # stern planes pushing the nose down 5 deg: the tail is heavy, water moves forward
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    v.step(s, 50.0, 0.0, True, 0.0, math.radians(5.0), 0.1)
    assert v.m_psi == pytest.approx(-10.0) and v.mass_set[0] == pytest.approx(10.0)
    assert v.mass_set[1] == pytest.approx(-10.0)


def test_vbs_only_depth_and_pitch_signs():
    cfg = load_config(overrides={"vbs": {"strategy": "depth_pitch"}})["vbs"]
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    v.step(_sensors(depth=50.0, pitch=0.0), 60.0, math.radians(5.0), True, 0.0, 0.0, 0.1)
    assert v.m_y == pytest.approx(0.3 * 10.0)             # 10 m too shallow: heavier (Eqs. 5.24-5.25)
    assert v.m_psi > 0                                   # nose up wanted: aft heavier (Eqs. 5.30-5.31)
    assert v.mass_set[1] - v.mass_set[0] == pytest.approx(2 * v.m_psi)


def test_guard_leaves_the_band_alone():
    cfg = load_config(overrides={"vbs": {"strategy": "guard", **THESIS}})["vbs"]
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    for _ in range(2000):
        v.step(_sensors(), 50.0, 0.0, True, math.radians(6.0), math.radians(-4.0), 0.1)
    assert v.mass_set == [0.0, 0.0]                      # 6 and 4 deg are inside the 8 deg band
    for _ in range(600):
        v.step(_sensors(), 50.0, 0.0, True, math.radians(14.0), 0.0, 0.1)
    assert v.mass_set[0] < -10.0 and v.mass_set[1] < -10.0


def test_manoeuvre_holds_the_coupled_ballast_and_its_filters():
    cfg = load_config(overrides={"vbs": {"strategy": "coupled", **THESIS}})["vbs"]
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    s = _sensors()
    for _ in range(300):                             # a sustained 3 deg trim error: ballast moves
        v.step(s, 50.0, 0.0, True, math.radians(3.0), 0.0, 0.1)
    held, filt = list(v.mass_set), v.alpha_f_filt
    assert held[0] < -1.0
    for _ in range(300):                             # 30 s of a depth change: planes pinned at 20 deg
        v.step(s, 50.0, 0.0, True, math.radians(20.0), 0.0, 0.1, manoeuvre=True)
    assert v.mass_set == held and v.alpha_f_filt == filt and v.gated
    for _ in range(150):                             # settle_s (20 s) after it: still held
        v.step(s, 50.0, 0.0, True, math.radians(3.0), 0.0, 0.1)
    assert v.mass_set == held
    for _ in range(100):                             # then the trim loop carries on from where it was
        v.step(s, 50.0, 0.0, True, math.radians(3.0), 0.0, 0.1)
    assert not v.gated and v.mass_set[0] < held[0]
    assert v.gated_s == pytest.approx(30.0 + 20.0, abs=0.15)


def test_coupling_reads_plane_angles_as_force_at_the_reference_speed():
    cfg = load_config(overrides={"vbs": {"strategy": "coupled", "coupled": {"filter": "none"}, **THESIS}})["vbs"]
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    v.force_scale = (1.0 / 1.5) ** 2                 # at 1.0 m/s a degree of plane is 0.44 of one at 1.5
    v.step(_sensors(), 50.0, 0.0, True, math.radians(2.0), 0.0, 0.1)
    assert v.m_y == pytest.approx(-(6.0 * 2.0 + 0.01 * 2.0 * 0.1) * v.force_scale, rel=1e-9)


def test_hold_shuts_the_tanks():
    cfg = load_config(overrides={"vbs": {"strategy": "coupled"}})["vbs"]
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    v.hold = True
    v.step(_sensors(), 50.0, 0.0, True, math.radians(15.0), 0.0, 0.1)
    assert all(t.pump_dir == 0 and t.ff_open == 0.0 and t.valves == 0 for t in v.tanks)


def _tank_mass(s, fore, aft):
    """Sensors with the tanks at these masses (kg from the 30 l reference fill)."""
    s.tank_water[0] = 0.030 + fore / 1025.0
    s.tank_water[1] = 0.030 + aft / 1025.0
    return s


def test_trim_limits_bound_the_coupled_set_point_to_the_tanks():
    """trim: the set point moves at most set_rate_kg_s and stays within lead_kg of the tanks'
    mass, and a limited step does not wind the PI's integrator up."""
    cfg = load_config(overrides={"vbs": {"strategy": "coupled", "coupled": {"filter": "none"}}})["vbs"]
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    s = _sensors()
    v.step(s, 50.0, 0.0, True, math.radians(10.0), 0.0, 0.1)
    assert v.m_y == pytest.approx(-0.2 * 0.1)          # not the law's -28 kg: 0.2 kg/s
    for _ in range(600):                               # 60 s with the tanks stuck at the reference
        v.step(s, 50.0, 0.0, True, math.radians(10.0), 0.0, 0.1)
    assert v.m_y == pytest.approx(-3.0)                 # a lead of 3 kg below the tanks' mass
    assert v.fore_pi.i == pytest.approx(0.0, abs=1e-9)  # held: the law's P alone asks for more
    _tank_mass(s, -2.0, -2.0)                           # the tanks follow: so does the set point
    v.step(s, 50.0, 0.0, True, math.radians(10.0), 0.0, 0.1)
    assert v.m_y == pytest.approx(-3.0 - 0.02)


def test_trim_holds_the_pitch_share_through_a_commanded_pitch_and_resumes_bumpless():
    cfg = load_config(overrides={"vbs": {"strategy": "coupled"}})["vbs"]
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    s = _sensors()
    for _ in range(200):                               # a commanded climb: stern planes at 8 deg
        v.step(s, 50.0, 0.0, True, 0.0, math.radians(8.0), 0.1, pitch_manoeuvre=True)
    assert v.m_psi == 0.0 and v.mass_set == [0.0, 0.0]
    # the climb ends with the filters remembering it: on release they are re-primed on the present
    # angle (0 here), so nothing of the climb's deflection moves water
    for _ in range(50):
        v.step(s, 50.0, 0.0, True, 0.0, 0.0, 0.1)
    assert v.m_psi == pytest.approx(0.0, abs=1e-9) and v.alpha_psi_filt == pytest.approx(0.0, abs=1e-9)


def test_lift_assist_empties_at_the_tanks_rate_whatever_the_gate():
    cfg = load_config(overrides={"vbs": {"strategy": "coupled"}})["vbs"]
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    s = _tank_mass(_sensors(), 2.0, 2.0)
    for _ in range(10):                                # a manoeuvre starts the settling countdown
        v.step(s, 50.0, 0.0, True, math.radians(20.0), 0.0, 0.1, manoeuvre=True)
    assert v.gated
    # too deep, bow planes full up, not rising: never held by the settling; after lift_after_s
    # (10 s) of it, a lead below the tanks' mass: they empty at their full rate
    v.step(s, 50.0, 0.0, True, math.radians(20.0), 0.0, 0.1, lift=True)
    assert not v.gated and v.m_y > 2.0 - 3.0
    for _ in range(100):
        v.step(s, 50.0, 0.0, True, math.radians(20.0), 0.0, 0.1, lift=True)
    assert not v.gated and v.m_y == pytest.approx(2.0 - 3.0)
    assert v.tanks[0].pump_dir == -1 or v.tanks[0].ff_open > 0.0
    # and the PI carries on from there (bumpless): the next plain step does not jump back
    v.step(s, 50.0, 0.0, True, math.radians(20.0), 0.0, 0.1)
    assert abs(v.m_y - (2.0 - 3.0)) <= 0.2 * 0.1 + 1e-9


def test_lift_assist_gives_its_water_back_after_the_lift():
    """The guard reads small deflections as nothing (its band), so water a lift assist took off
    stayed off: over the crest of a slow climb the vehicle flew on light and rose off the seabed
    (+10 deg at 0.8 m/s: altitude RMS 5.0 m). Once the lift has been over for lift_after_s, the
    share goes back, at the set point's slew, to where it was before the assist."""
    cfg = load_config(overrides={"vbs": {"strategy": "guard"}})["vbs"]
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    s = _tank_mass(_sensors(), 0.0, 0.0)
    for _ in range(50):                                # level, planes inside the band: nothing
        v.step(s, 50.0, 0.0, True, math.radians(2.0), 0.0, 0.1)
    before = v.m_y
    for _ in range(150):                               # 15 s of lift: the assist takes water off
        v.step(s, 50.0, 0.0, True, math.radians(20.0), 0.0, 0.1, lift=True)
    assert v.m_y == pytest.approx(0.0 - 3.0)
    s = _tank_mass(_sensors(), -3.0, -3.0)             # the tanks followed
    for _ in range(99):                                # the lift over, not yet lift_after_s: held
        v.step(s, 50.0, 0.0, True, math.radians(2.0), 0.0, 0.1)
    assert v.m_y == pytest.approx(-3.0)
    v.step(s, 50.0, 0.0, True, math.radians(2.0), 0.0, 0.1)
    v.step(s, 50.0, 0.0, True, math.radians(2.0), 0.0, 0.1)
    assert v.m_y == pytest.approx(-3.0 + 0.2 * 0.1)    # back at the slew, 0.2 kg/s
    for _ in range(300):
        v.step(s, 50.0, 0.0, True, math.radians(2.0), 0.0, 0.1)
    assert v.m_y == pytest.approx(before)              # and no further than before the assist
    # not while the planes lift again (heavy): the give-back stops there
    v2 = VbsControl(cfg, 0.1, (30.0, 30.0))
    for _ in range(150):
        v2.step(_tank_mass(_sensors(), 0.0, 0.0), 50.0, 0.0, True, math.radians(20.0), 0.0, 0.1, lift=True)
    for _ in range(300):
        v2.step(s, 50.0, 0.0, True, math.radians(19.0), 0.0, 0.1)
    assert v2.m_y <= -3.0 + 1e-9


def test_no_heavier_holds_the_depth_share_rather_than_dropping_it():
    """Over a falling seabed the depth share may not grow; it holds what it had (it had lost its
    proportional part, making the vehicle lighter on the way down)."""
    cfg = load_config(overrides={"vbs": {"strategy": "coupled", "coupled": {"filter": "none"}}})["vbs"]
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    s = _tank_mass(_sensors(), 3.0, 3.0)
    for _ in range(100):
        v.step(s, 50.0, 0.0, True, math.radians(-1.0), 0.0, 0.1)
    before = v.m_y
    assert before > 0.5
    for _ in range(100):                               # bow planes push down: it would add mass
        v.step(s, 50.0, 0.0, True, math.radians(-5.0), 0.0, 0.1, no_heavier=True)
    assert v.m_y == before


def test_speed_hold_keeps_the_ballast_from_pushing_a_coasting_vehicle_along_its_path():
    """speed_hold: with the thrust at its floor and the vehicle over its set speed (coasting), on a
    climb the depth share may not go lighter (the net buoyancy's share along the path is what pushes
    it); coasting for after_s, it goes heavier at the set point's slew until the thrust is back. A
    lift (too deep, planes full up) is never held."""
    cfg = load_config(overrides={"vbs": {"strategy": "coupled", "coupled": {"filter": "none"}}})["vbs"]
    assert cfg["speed_hold"]["enabled"] and cfg["speed_hold"]["after_s"] == 5.0
    s = _sensors()
    s.u, s.z_rate = 1.2, -0.3                      # climbing at 14 deg
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    for _ in range(20):                            # bow planes up: the law wants lighter ...
        v.step(s, 50.0, 0.0, True, math.radians(5.0), 0.0, 0.1, coasting=True)
    assert v.coast == 1 and v.m_y == 0.0           # ... held while coasting
    assert v.fore_pi.i == pytest.approx(0.0, abs=1e-12)   # and the PI did not integrate
    for _ in range(40):                            # 6 s of coasting: now heavier, at 0.2 kg/s
        v.step(s, 50.0, 0.0, True, math.radians(5.0), 0.0, 0.1, coasting=True)
    # 5 s reached at the 50th or 51st step (0.1 summed in floating point): 10 or 11 steps moved it
    assert 0.2 * 0.1 * 10 - 1e-9 <= v.m_y <= 0.2 * 0.1 * 11 + 1e-9
    held = v.m_y
    v.step(s, 50.0, 0.0, True, math.radians(5.0), 0.0, 0.1)   # the thrust is back: the law again,
    assert abs(v.m_y - held) <= 0.2 * 0.1 + 1e-9                # from where it was (bumpless)
    # a lift is never held
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    v.step(s, 50.0, 0.0, True, math.radians(5.0), 0.0, 0.1, coasting=True, lift=True)
    assert v.coast == 0 and v.m_y < 0.0
    # descending, coasting: not heavier; level flight: nothing to hold
    s.z_rate = 0.3
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    v.step(s, 50.0, 0.0, True, math.radians(-5.0), 0.0, 0.1, coasting=True)
    assert v.coast == -1 and v.m_y == 0.0
    s.z_rate = 0.0
    v.step(s, 50.0, 0.0, True, math.radians(-5.0), 0.0, 0.1, coasting=True)
    assert v.coast == 0 and v.m_y > 0.0
    # off (the thesis' law): the law alone
    cfg = load_config(overrides={"vbs": {"strategy": "coupled", "coupled": {"filter": "none"}, **THESIS}})["vbs"]
    v = VbsControl(cfg, 0.1, (30.0, 30.0))
    s.z_rate = -0.3
    v.step(s, 50.0, 0.0, True, math.radians(5.0), 0.0, 0.1, coasting=True)
    assert v.coast == 0 and v.m_y < 0.0


def _unloader(strategy="coupled", trim=True):
    """A coupled VBS with the authority model, at 0.8 m/s set and flown, the tanks at 2 kg."""
    full = load_config(overrides={"vbs": {"strategy": strategy, "trim": {"enabled": trim}}})
    v = VbsControl(full["vbs"], 0.1, (30.0, 30.0))
    v.auth = Authority(full)
    v.u_set = 0.8
    s = _tank_mass(_sensors(), 2.0, 2.0)
    s.u = 0.8
    return v, s


def test_unload_takes_a_weight_off_the_bow_planes_at_the_tanks_full_rate():
    """A payload taken on at 0.3 kg/s saturated the bow planes in 40 s while the thesis' 100 s
    filter moved 4 kg: beyond unload_frac (0.5) of their limit for unload_after_s (5 s), the
    depth share goes a lead past the tanks (their full rate) until the weight the lift carries is
    within unload_release_frac of the planes' lift at the set speed; then the PI resumes from the
    tanks' mass, bumpless."""
    v, s = _unloader()
    for _ in range(45):                                # 4.5 s at 15 deg: not yet
        v.step(s, 50.0, 0.0, True, math.radians(15.0), 0.0, 0.1)
    assert v.unloading == 0 and v.m_y > -1.0
    for _ in range(10):
        v.step(s, 50.0, 0.0, True, math.radians(15.0), 0.0, 0.1)
    assert v.unloading == 1 and v.m_y == pytest.approx(2.0 - 3.0)
    assert v.mass_set[0] == pytest.approx(-1.0, abs=0.01) and v.tanks[0].pump_dir == -1
    # the planes unload as the water comes off; the lift's weight (tau 5 s) falls below 10 % of
    # the bow planes' 205 N at 0.8 m/s (1.0 kg a tank): released at the tanks' mass
    _tank_mass(s, -1.0, -1.0)
    n = 0
    while v.unloading and n < 400:
        v.step(s, 50.0, 0.0, True, math.radians(1.0), 0.0, 0.1)
        n += 1
    assert v.unloading == 0 and 50 < n < 400
    assert v.load <= 0.1 * 0.5 * v.auth.bow_lift(math.radians(20.0), 0.8) / 9.81
    assert v.m_y == pytest.approx(-1.0, abs=0.05)
    m = v.m_y
    v.step(s, 50.0, 0.0, True, math.radians(1.0), 0.0, 0.1)
    assert abs(v.m_y - m) <= 0.2 * 0.1 + 1e-9         # bumpless: at most the set point's slew
    assert v.unload_total_s > 5.0


def test_unload_sees_the_hull_carry_the_weight_at_speed():
    """Sped up to 2 m/s a heavy vehicle flies nose up, its hull carrying the weight with the bow
    planes near 0: the unload goes on (the heave model's lift at the body's heave speed), where
    the planes' angle alone would have released it."""
    v, s = _unloader()
    for _ in range(60):
        v.step(s, 50.0, 0.0, True, math.radians(18.0), 0.0, 0.1)
    assert v.unloading == 1
    s.u, s.w = 2.0, 2.0 * math.sin(math.radians(5.0))   # 5 deg angle of attack
    for _ in range(300):
        v.step(s, 50.0, 0.0, True, math.radians(0.5), 0.0, 0.1)
    assert v.unloading == 1 and v.load > 10.0


def test_unload_is_not_the_thesis_law_nor_a_carry():
    """The thesis' coupled law (trim off) has no unload; nor does a carry's deflection count."""
    v, s = _unloader(trim=False)
    for _ in range(100):
        v.step(s, 50.0, 0.0, True, math.radians(18.0), 0.0, 0.1)
    assert v.unloading == 0 and v.unload_total_s == 0.0
    v, s = _unloader()
    for _ in range(100):                               # the path needs 0.5 m/s down at 0.8 m/s: a carry
        v.step(s, 50.0, 0.0, True, math.radians(-18.0), 0.0, 0.1, w_need=0.5)
    assert v.carrying() and v.unloading == 0


def test_unload_reads_the_weight_from_the_lift_when_sped_up():
    """Sped up (1.5 m/s against 0.8 set), level and holding depth, a heavy vehicle's bow planes sit
    near 0: after 10 s so (the load's reading settled) the weight beyond what the planes hold at
    unload_frac at the set speed starts an unload, through the gate of the speed-up too."""
    v, s = _unloader()
    s.u, s.w = 1.5, 1.5 * math.sin(math.radians(4.0))  # 4 deg angle of attack: ~7 kg a tank
    for _ in range(140):                               # 14 s: settled at 10 s, not yet 5 s beyond
        v.step(s, 50.0, 0.0, True, math.radians(1.0), 0.0, 0.1, manoeuvre=True)
    assert v.unloading == 0 and v.load > v.holds_kg()
    for _ in range(20):
        v.step(s, 50.0, 0.0, True, math.radians(1.0), 0.0, 0.1, manoeuvre=True)
    assert v.unloading == 1 and v.m_y == pytest.approx(2.0 - 3.0)
    # climbing at 20 deg the load reads high: not level, no unload from it
    v, s = _unloader()
    s.u, s.w, s.pitch = 1.5, 1.5 * math.sin(math.radians(4.0)), math.radians(20.0)
    for _ in range(300):
        v.step(s, 50.0, 0.0, True, math.radians(1.0), 0.0, 0.1, manoeuvre=True)
    assert v.unloading == 0
