"""The DVL's four Janus beams and the forward echo sounder: ray casts against analytic geometry."""

import math

import pytest

from plant_sim.plant import euler_to_quat
from plant_sim.seabed import Seabed


def _env(components: list[dict]) -> dict:
    return {"environment": {"seabed": {"azimuth_deg": 0.0, "components": components}}}


def test_flat_seabed_beams_and_sounder(make_plant):
    p = make_plant(**_env([{"type": "flat", "depth": 100.0}]), plant={"initial": {"position_ned": [0.0, 0.0, 90.0]}})
    out, fwd = [0.0] * 4, [0.0] * 3
    p.beams_true(out, fwd)
    b = math.radians(30.0)
    assert out == pytest.approx([10.0 / math.cos(b)] * 4, abs=2e-3)
    deps = p.sensors.fwd_depressions
    assert deps[0] == 0.0 and fwd[0] == -1.0            # level over a flat seabed: no return
    for d, r in zip(deps[1:], fwd[1:]):
        assert r == pytest.approx(10.0 / math.sin(d), abs=2e-3)


def test_pitched_hull_over_a_slope_matches_the_analytic_hit(make_plant):
    # 20 deg rise starting 40 m ahead; hull pitched 5 deg nose down, 10 m over the flat part
    p = make_plant(**_env([{"type": "flat", "depth": 100.0},
                           {"type": "incline", "slope_deg": 20.0, "start": 40.0, "end": 1e6}]),
                   plant={"initial": {"position_ned": [0.0, 0.0, 90.0], "euler_deg": [0.0, -5.0, 0.0]}})
    fwd = [0.0] * 3
    p.beams_true([0.0] * 4, fwd)
    a = p.sensors.fwd_depressions[1] + math.radians(5.0)    # the 8 deg beam below the horizontal
    # the ray (r cos a, 90 + r sin a) meets depth 100 - tan20 (x - 40) beyond x = 40
    t = math.tan(math.radians(20.0))
    r = (10.0 + t * 40.0) / (math.sin(a) + t * math.cos(a))
    assert r * math.cos(a) > 40.0
    assert fwd[1] == pytest.approx(r, abs=2e-3)


def test_no_return_beyond_range_or_pointing_up():
    sb = Seabed({"azimuth_deg": 0.0, "components": [{"type": "flat", "depth": 100.0}]})
    assert sb.ray(0.0, 0.0, 10.0, 0.0, 0.0, 1.0, 50.0) == -1.0          # 90 m down, 50 m range
    assert sb.ray(0.0, 0.0, 10.0, 1.0, 0.0, 0.0, 500.0) == -1.0         # level over flat ground
    assert sb.ray(0.0, 0.0, 10.0, 0.6, 0.0, -0.8, 500.0) == -1.0        # pointing up
    assert sb.ray(0.0, 0.0, 100.5, 0.0, 0.0, 1.0, 50.0) == -1.0         # already in the seabed


def test_a_cliff_is_seen_by_the_sounder():
    # a 30 m wall 60 m ahead (piecewise: 100 m deep to 70 m over 1 m)
    sb = Seabed({"azimuth_deg": 0.0, "components": [
        {"type": "piecewise", "points": [[0.0, 100.0], [60.0, 100.0], [61.0, 70.0], [500.0, 70.0]]}]})
    d = math.radians(5.0)
    r = sb.ray(0.0, 0.0, 80.0, math.cos(d), 0.0, math.sin(d), 200.0)
    x = r * math.cos(d)
    assert 60.0 <= x <= 61.0
    # the crossing to within the bisection's 1 mm along the ray: above the wall before, in it after
    for dr, above in ((-2e-3, True), (2e-3, False)):
        rr = r + dr
        assert (sb.depth(rr * math.cos(d), 0.0) > 80.0 + rr * math.sin(d)) == above


def test_beams_on_the_bus_and_in_the_sensor_frame(make_plant):
    p = make_plant(**_env([{"type": "flat", "depth": 50.0}]),
                   plant={"initial": {"position_ned": [0.0, 0.0, 40.0], "euler_deg": [0.0, 0.0, 0.0]}})
    f = p.sample_sensors()
    assert min(f.beams) > 0 and min(f.forward[1:3]) > 0 and f.forward[0] == -1.0
    q = euler_to_quat(0.0, 0.0, 0.0)
    assert q[0] == pytest.approx(1.0)
