"""The navigation filter (autopilot/navigation.py): dead reckoning on the DVL, the water current from
bottom and water track, delayed fixes, the gate."""

import math

import pytest

from autopilot.core import load_config
from autopilot.navigation import BOTTOM, WATER, Navigator
from autopilot.state import Sensors
from configs.wire import Contract
from configs.wire.geo import Origin

ORIGIN = Origin(17.0, -162.0)
DT = 0.02


def _nav(**over) -> Navigator:
    return Navigator(load_config(overrides={"navigation": over} if over else None), ORIGIN, DT)


def _moving(s: Sensors, heading: float, u: float, current: tuple[float, float], lock: int) -> None:
    """A level vehicle at speed u through the water, heading ``heading``, in ``current`` (NED)."""
    s.yaw, s.roll, s.pitch = heading, 0.0, 0.0
    ch, sh = math.cos(heading), math.sin(heading)
    # over ground = through the water + current, in body axes
    cu = ch * current[0] + sh * current[1]
    cv = -sh * current[0] + ch * current[1]
    s.u, s.v, s.w = u + cu, cv, 0.0
    s.u_water, s.v_water, s.w_water = u, 0.0, 0.0
    s.dvl_lock, s.t_dvl = lock, 0


def test_the_dvl_lock_names_are_the_dbcs():
    ch = Contract().choices("NAV_DVL", "lock")
    assert (ch["BOTTOM"], ch["WATER"]) == (BOTTOM, WATER)


def test_dead_reckoning_on_bottom_track_integrates_the_velocity():
    nav, s = _nav(drift_fraction=0.0), Sensors()
    _moving(s, math.radians(45.0), 1.5, (0.0, 0.0), BOTTOM)
    for k in range(5000):                       # 100 s
        nav.update(s, k * 20_000)
    d = 1.5 * 100.0 / math.sqrt(2.0)
    assert (nav.north, nav.east) == pytest.approx((d, d), abs=1e-6)
    # its uncertainty grows as the assumed velocity error integrates: sqrt(2 N) s_dvl dt on top of the start
    assert nav.sigma_h == pytest.approx(math.sqrt(2.0 * (1.0 + 5000 * (0.01 * DT) ** 2)), rel=1e-6)


def test_the_sensors_systematic_error_grows_the_uncertainty_with_the_distance_run():
    k = 0.0025
    nav, s = _nav(drift_fraction=k), Sensors()
    _moving(s, math.radians(30.0), 1.5, (0.0, 0.0), BOTTOM)
    for i in range(5000):                       # 100 s, 150 m
        nav.update(s, i * 20_000)
    # each axis' sigma: 1 m at the start + k of the 150 m run (the white part, 0.014 m^2, aside)
    per_axis = 1.0 + k * 150.0
    assert nav.sigma_h == pytest.approx(math.sqrt(2.0) * per_axis, rel=2e-3)
    # linear in the distance, not in its square root: another 150 m adds the same again
    for i in range(5000, 10000):
        nav.update(s, i * 20_000)
    assert nav.sigma_h == pytest.approx(math.sqrt(2.0) * (per_axis + k * 150.0), rel=2e-3)


def test_the_current_is_learnt_in_bottom_lock_and_carries_the_position_in_water_track():
    nav, s = _nav(), Sensors()
    cur = (0.3, -0.1)
    _moving(s, math.radians(90.0), 1.5, cur, BOTTOM)
    t = 0
    for _ in range(3000):                       # 60 s in bottom lock
        nav.update(s, t)
        t += 20_000
    assert nav.current == pytest.approx(cur, abs=1e-3)
    n0, e0 = nav.north, nav.east
    _moving(s, math.radians(90.0), 1.5, cur, WATER)
    for _ in range(30000):                      # 600 s on water track alone
        nav.update(s, t)
        t += 20_000
    assert nav.mode == WATER
    # the true track: (1.5 east + current) for 600 s
    assert (nav.north - n0, nav.east - e0) == pytest.approx((0.3 * 600.0, (1.5 - 0.1) * 600.0), abs=0.6)
    assert nav.sigma_h > 2.0                    # and it says it is less sure


def test_a_delayed_fix_corrects_against_the_estimate_of_its_time():
    nav, s = _nav(start_sigma_m=20.0), Sensors()
    nav.reset(10.0, 0.0, 20.0)                  # launched 10 m north of where it truly was
    _moving(s, 0.0, 1.5, (0.0, 0.0), BOTTOM)
    t = 0
    for _ in range(500):                        # 10 s: truly at 15 m north, estimated 25
        nav.update(s, t)
        t += 20_000
    # a USBL fix of the position 2 s ago (12 m north), arriving now, 0.5 m 1-sigma
    s.fix_lat, s.fix_lon = ORIGIN.to_latlon(12.0, 0.0)
    s.fix_age_us, s.fix_sigma, s.fix_source = 2_000_000, 0.5, 2
    s.fixes += 1
    sig0 = nav.sigma_h
    nav.update(s, t)
    assert nav.fixes_taken == 1 and nav.last_innovation_m == pytest.approx(10.0, abs=0.05)
    assert nav.north == pytest.approx(15.0 + 1.5 * DT, abs=0.05)     # the offset gone, not 2 s of travel
    assert nav.sigma_h < 1.0 < sig0


def test_a_fix_far_outside_the_gate_is_refused():
    nav, s = _nav(), Sensors()
    _moving(s, 0.0, 1.5, (0.0, 0.0), BOTTOM)
    nav.update(s, 0)
    s.fix_lat, s.fix_lon = ORIGIN.to_latlon(500.0, 0.0)
    s.fix_age_us, s.fix_sigma, s.fix_source = 0, 1.0, 1
    s.fixes += 1
    nav.update(s, 20_000)
    assert (nav.fixes_taken, nav.fixes_refused) == (0, 1)
    assert nav.north == pytest.approx(1.5 * 2 * DT, abs=1e-9)


def test_without_any_lock_the_vehicle_drifts_with_the_current_and_its_sigma_grows_linearly():
    nav, s = _nav(drift_fraction=0.0, no_lock_sigma_mps=0.5), Sensors()
    cur = (0.1, 0.2)
    _moving(s, 0.0, 1.5, cur, BOTTOM)
    t = 0
    for _ in range(3000):                       # the current learnt in bottom lock
        nav.update(s, t)
        t += 20_000
    n0, e0, sig0 = nav.north, nav.east, nav.sigma_h
    _moving(s, 0.0, 0.0, cur, 0)                # at the surface: no lock, thrust off, drifting
    for _ in range(500):                        # 10 s
        nav.update(s, t)
        t += 20_000
    # it moved with the current only (not on at its last 1.5 m/s): 1 m north, 2 m east
    assert (nav.north - n0, nav.east - e0) == pytest.approx((1.0, 2.0), abs=0.05)
    # each axis' sigma grew by 0.5 m/s x 10 s (and the current's, a little)
    per_axis0 = sig0 / math.sqrt(2.0)
    assert nav.sigma_h / math.sqrt(2.0) == pytest.approx(per_axis0 + 5.0, abs=0.2)


def test_losing_bottom_lock_is_told_once_it_has_held():
    from autopilot.core import Autopilot
    from sil.bench import _NullPort
    ap = Autopilot(load_config(), _NullPort(), lockstep=True)
    s = ap.sensors
    s.mark_valid()
    _moving(s, 0.0, 1.5, (0.0, 0.0), BOTTOM)
    now = 0
    for _ in range(100):                          # 2 s of ticks (50 Hz) in bottom lock
        now += 20_000
        ap.tick(now)
    s.dvl_lock = 0                                # a flicker of 1 s: not told
    for _ in range(50):
        now += 20_000
        ap.tick(now)
    s.dvl_lock = BOTTOM
    for _ in range(50):
        now += 20_000
        ap.tick(now)
    assert not [n for _, n in ap.notes if n.startswith("navigation:")]
    s.dvl_lock = WATER                            # held: told once, 2 s after
    for _ in range(200):
        now += 20_000
        ap.tick(now)
    told = [(t, n) for t, n in ap.notes if n.startswith("navigation:")]
    assert len(told) == 1 and told[0][1].startswith("navigation: bottom lock lost: water track")


def test_a_heading_bias_it_is_told_of_grows_its_sigma_with_the_distance():
    """issue 37: a 2.5 deg compass bias put 122 m of error on a 15 m sigma. Told of it
    (heading_bias_deg), each axis' sigma grows by sin(2.5 deg)/sqrt(2) = 3.1 % of the distance."""
    nav, s = _nav(drift_fraction=0.0, heading_bias_deg=2.5), Sensors()
    _moving(s, 0.0, 1.5, (0.0, 0.0), BOTTOM)
    for i in range(5000):                       # 100 s, 150 m
        nav.update(s, i * 20_000)
    k = math.sin(math.radians(2.5)) / math.sqrt(2.0)
    assert nav.sigma_h == pytest.approx(math.sqrt(2.0) * (1.0 + k * 150.0), rel=3e-3)


def test_without_lock_it_dead_reckons_on_the_speed_its_thrust_holds():
    """issue 37: within 2 m of the surface the estimate stood still while the vehicle moved ~15 m;
    now it runs on sqrt(T / k) along the heading, plus the current, sigma growing at
    surface_speed_sigma_mps."""
    nav, s = _nav(drift_fraction=0.0, thrust_drag_n_per_mps2=31.4, surface_speed_sigma_mps=0.3), Sensors()
    _moving(s, math.radians(90.0), 1.5, (0.0, 0.0), BOTTOM)
    t = 0
    for _ in range(3000):                       # the current (none) learnt in bottom lock
        nav.update(s, t)
        t += 20_000
    n0, e0, sig0 = nav.north, nav.east, nav.sigma_h
    _moving(s, math.radians(90.0), 1.5, (0.0, 0.0), 0)     # heading east, no lock of any kind
    s.thrust = 31.4 * 1.5 * 1.5
    for _ in range(500):                        # 10 s
        nav.update(s, t)
        t += 20_000
    assert (nav.north - n0, nav.east - e0) == pytest.approx((0.0, 15.0), abs=0.05)
    # each axis' sigma grew by 0.3 m/s x 10 s (and the current's, a little)
    assert nav.sigma_h / math.sqrt(2.0) == pytest.approx(sig0 / math.sqrt(2.0) + 3.0, abs=0.2)
    # with the model off (k 0) it drifts with the current estimate only (here none)
    nav, s = _nav(drift_fraction=0.0, thrust_drag_n_per_mps2=0.0), Sensors()
    _moving(s, math.radians(90.0), 1.5, (0.0, 0.0), 0)
    s.thrust = 70.0
    for i in range(500):
        nav.update(s, i * 20_000)
    assert (nav.north, nav.east) == pytest.approx((0.0, 0.0), abs=1e-9)
