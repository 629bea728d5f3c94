import math

import pytest

from autopilot.guidance import ALTITUDE, DEPTH, MissionItem, WaypointFollower, lawnmower


def test_hit_radius_acquires():
    f = WaypointFollower(14.8, 29.6)
    f.load([MissionItem(100, 0, DEPTH, 20), MissionItem(100, 100, DEPTH, 20)])
    assert f.update(0, 0) == pytest.approx(0.0)
    f.update(90, 0)                      # 10 m away: inside r0
    assert f.index == 1 and f.events()[0][1] == 0
    assert f.update(90, 0) == pytest.approx(math.atan2(100, 10))


def test_close_enough_when_moving_away():
    f = WaypointFollower(5.0, 20.0)
    f.load([MissionItem(100, 0, DEPTH, 20)])
    for n in range(0, 101, 5):          # passes 12 m abeam: never within r0
        f.update(n, 12.0)
    assert f.index == 0
    f.update(105, 12.0)                  # now moving away, inside r1
    assert f.done and f.events()[0][1] == 1 and f.events()[0][2] == pytest.approx(12.0)


def test_no_close_enough_outside_r1():
    f = WaypointFollower(5.0, 10.0)
    f.load([MissionItem(100, 0, DEPTH, 20)])
    for n in range(0, 200, 5):
        f.update(n, 30.0)
    assert f.index == 0


def test_lawnmower_geometry():
    items = lawnmower(0, 0, 90.0, 300.0, 50.0, 3, ALTITUDE, 8.0)
    pts = [(round(i.north, 6), round(i.east, 6)) for i in items]
    # legs run east; the next leg is to starboard of the first, i.e. south
    assert pts == [(0, 0), (0, 300), (-50, 300), (-50, 0), (-100, 0), (-100, 300)]
    assert all(i.kind == ALTITUDE and i.value == 8.0 for i in items)


def test_bad_items():
    with pytest.raises(ValueError):
        MissionItem(float("nan"), 0, DEPTH, 1)
    with pytest.raises(ValueError):
        WaypointFollower(10, 5)
