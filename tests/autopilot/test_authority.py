"""The authority model (autopilot/authority.py, issue 36): what the planes and the VBS can do at a
speed, shared by the terrain guidance and the VBS's carry share."""

import math

import pytest

from autopilot.authority import Authority, G
from autopilot.core import load_config


def test_plane_pitch_goes_with_speed_squared():
    a = Authority(load_config())
    # terrain.max_pitch_deg 45 at the reference speed 1.5 m/s, sin of it x (u / u_ref)^2
    assert math.degrees(a.max_pitch(1.5)) == pytest.approx(45.0)
    assert math.degrees(a.max_pitch(0.8)) == pytest.approx(math.degrees(math.asin(math.sin(math.radians(45)) *
                                                                                 (0.8 / 1.5) ** 2)))
    assert 11.0 < math.degrees(a.max_pitch(0.8)) < 12.0
    assert a.max_pitch(3.0) == pytest.approx(math.radians(45.0))     # never beyond a large depth change's
    assert a.plane_rate(0.8, a.max_pitch(0.8)) == pytest.approx(0.8 * 0.8 * math.sin(a.max_pitch(0.8)))


def test_heave_model_inverts_and_matches_the_plant_measurements():
    a = Authority(load_config())
    for u in (0.0, 0.3, 0.8, 1.5):
        for w in (-0.6, -0.1, 0.0, 0.05, 0.4):
            assert a.heave_rate(a.heave_weight(w, u), u) == pytest.approx(w, abs=1e-9)
    # docs/guidance.md: 100 N heavy sank 0.37 m/s at 0.3 m/s, 0.13 at 0.8, 0.09 at 1.2 on the plant
    # (pitch held level by a stern-plane loop); the fit is within 25 % of each
    for u, w in ((0.3, 0.374), (0.8, 0.129), (1.2, 0.094)):
        assert a.heave_rate(100.0, u) == pytest.approx(w, rel=0.25)
    # at low speed the same weight moves the vehicle faster: the VBS is the actuator left
    assert a.heave_rate(100.0, 0.3) > a.heave_rate(100.0, 0.8) > a.heave_rate(100.0, 1.5) > 0.0


def test_carry_rate_and_tank_time():
    cfg = load_config()
    a = Authority(cfg)
    kg = cfg["vbs"]["carry"]["max_kg"]
    assert a.carry_rate(0.8) == pytest.approx(a.heave_rate(2 * kg * G, 0.8))
    assert a.arrive_s(-3.0) == pytest.approx(3.0 / cfg["authority"]["tank_rate_kg_s"])
    assert a.carry_decel(0.8) == pytest.approx(cfg["authority"]["tank_rate_kg_s"] * G / (900.0 * 0.8))
