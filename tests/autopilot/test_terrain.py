"""The seabed slope from the DVL beams and the profile ahead from the forward sounder."""

import math

import pytest

import configs
from autopilot.state import Sensors
from autopilot.terrain import Terrain


def _cfg() -> dict:
    return configs.load("autopilot", configs.path("autopilot.yaml"))


def _beams_over(slope_deg: float, alt: float, pitch_deg: float, beam_deg: float = 30.0) -> list[float]:
    """Beam ranges fore, aft, port, starboard over a seabed rising at slope_deg ahead
    (depth D(a) = alt - tan(slope) a below the vehicle), hull pitched pitch_deg."""
    t = math.tan(math.radians(slope_deg))
    b = math.radians(beam_deg)
    out = []
    for bx, _by, bz in ((math.sin(b), 0, math.cos(b)), (-math.sin(b), 0, math.cos(b)),
                       (0, -math.sin(b), math.cos(b)), (0, math.sin(b), math.cos(b))):
        th = math.radians(pitch_deg)
        vx = math.cos(th) * bx + math.sin(th) * bz
        vz = -math.sin(th) * bx + math.cos(th) * bz
        out.append(alt / (vz + t * vx))     # r vz = alt - t r vx
    return out


@pytest.mark.parametrize("slope,pitch", [(0.0, 0.0), (15.0, 0.0), (25.0, 10.0), (-20.0, -5.0)])
def test_slope_from_the_beams(slope, pitch):
    s = Sensors()
    s.depth, s.pitch = 50.0, math.radians(pitch)
    s.beams[:] = _beams_over(slope, 10.0, pitch)
    ter = Terrain(_cfg())
    ter.update(s, 0.1, 0)
    assert ter.slope_valid and ter.seabed_valid
    assert ter.raw_slope == pytest.approx(-math.tan(math.radians(slope)), abs=1e-9)
    assert ter.seabed_depth == pytest.approx(60.0, abs=1e-9)
    assert ter.cross_slope == pytest.approx(0.0, abs=1e-9)


def test_one_beam_left_is_no_slope():
    s = Sensors()
    s.depth = 50.0
    s.beams[:] = [11.5, -1.0, -1.0, -1.0]
    ter = Terrain(_cfg())
    ter.update(s, 0.1, 0)
    assert not ter.slope_valid and not ter.seabed_valid


def test_profile_ahead_moves_with_the_distance_flown():
    s = Sensors()
    s.depth, s.u = 50.0, 2.0
    s.forward_depression[1] = math.radians(10.0)
    s.forward_range[1] = 20.0 / math.sin(math.radians(10.0))   # beam 1: the seabed 20 m below, ahead
    s.t_forward[1] = 1
    ter = Terrain(_cfg())
    ter.update(s, 0.1, 0)
    x0 = 20.0 / math.tan(math.radians(10.0))
    assert ter.n_ahead == 1
    assert ter.ahead_s[0] == pytest.approx(x0, abs=1e-9)
    assert ter.ahead_d[0] == pytest.approx(70.0, abs=1e-9)
    for _ in range(10):                                          # 2 m further, no new ping
        ter.update(s, 0.1, 0)
    assert ter.n_ahead == 1 and ter.ahead_s[0] == pytest.approx(x0 - 2.0, abs=1e-9)
