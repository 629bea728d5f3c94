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


def test_a_leg_ends_where_its_end_is_passed_outside_r1():
    """issue 37: 86 m off a waypoint, outside r1, the radius test never took it and the vehicle
    followed the leg's extension for 5 km; along-track, the leg ends where its end is passed."""
    f = WaypointFollower(5.0, 10.0, pass_end=True)
    f.load([MissionItem(100, 0, DEPTH, 20), MissionItem(100, 300, DEPTH, 20)])
    f.update(0.0, 0.0)                   # the first leg starts where the mission begins
    n = 5
    while n < 100:                       # 30 m abeam of the leg (0,0) -> (100,0)
        f.update(n, 30.0)
        assert f.index == 0
        n += 5
    f.update(100.0, 30.0)                # its end passed: missed, the next leg taken
    assert f.index == 1 and f.missed == 1 and f.reached == 0
    assert f.events()[-1][:2] == (0, 2) and f.events()[-1][2] == pytest.approx(30.0)
    assert f.last_reason.startswith("missed")
    # the next leg starts at the missed waypoint: steered toward (100, 300) from (100, 30)
    assert f.update(100.0, 30.0) == pytest.approx(math.pi / 2, abs=0.3)


def test_a_passed_end_inside_r1_is_close_enough_not_missed():
    f = WaypointFollower(5.0, 20.0, pass_end=True)
    f.load([MissionItem(100, 0, DEPTH, 20)])
    for n in range(0, 101, 5):
        f.update(n, 12.0)
    f.update(105, 12.0)                  # moving away inside r1 at the same time as past the end
    assert f.done and f.reached == 1 and f.missed == 0


def test_a_passed_end_abeam_within_r1_is_reached():
    f = WaypointFollower(5.0, 20.0, pass_end=True)
    f.load([MissionItem(100, 0, DEPTH, 20)])
    f.update(0.0, 0.0)
    for n in range(5, 101, 5):          # 16 m abeam, still closing when the end is passed
        f.update(n, 16.0)
    assert f.done and f.reached == 1 and f.missed == 0 and f.events()[-1][1] == 1


def test_turn_anticipation_starts_the_turn_r_tan_half_the_course_change_before_the_corner():
    """issue 37: a turn begun at the corner overshoots the next leg by the turning circle; with R
    the turn onto a leg 90 deg off starts R before the corner, the waypoint reached by it."""
    f = WaypointFollower(5.0, 10.0, pass_end=True, turn_radius=50.0)
    f.load([MissionItem(1000, 0, DEPTH, 20), MissionItem(1000, 1000, DEPTH, 20),
            MissionItem(1000 + 1000 * math.cos(math.radians(30)), 1000 + 1000 * math.sin(math.radians(30)),
                        DEPTH, 20)])
    f.update(0.0, 0.0)
    assert f.turn_d == pytest.approx(50.0)
    f.update(949.0, 0.0)
    assert f.index == 0
    f.update(951.0, 0.0)
    assert f.index == 1 and f.events()[-1][:2] == (0, 3) and f.turned == 1 and f.reached == 1
    # the next: 60 deg of course change, R tan(30 deg) = 28.9 m before the corner
    assert f.turn_d == pytest.approx(50.0 * math.tan(math.radians(30.0)))
    f.update(1000.0, 1000.0 - 30.0)
    assert f.index == 1
    f.update(1000.0, 1000.0 - 28.0)
    assert f.index == 2 and f.turned == 2
    assert f.turn_d == 0.0                 # the last item is flown to, not turned


def test_turn_anticipation_far_off_the_leg_is_missed_and_a_reversal_is_capped():
    f = WaypointFollower(5.0, 10.0, pass_end=True, turn_radius=50.0)
    f.load([MissionItem(1000, 0, DEPTH, 20), MissionItem(0, 0, DEPTH, 20), MissionItem(0, 500, DEPTH, 20)])
    f.update(0.0, 0.0)
    assert f.turn_d == pytest.approx(100.0)   # a reversal: at most 2 R
    f.update(901.0, 120.0)                 # 120 m off the leg, beyond R: its turn begun, but missed
    assert f.index == 1 and f.missed == 1 and f.turned == 0


def test_no_turn_anticipation_without_a_radius_or_along_track():
    for kw in ({"pass_end": True, "turn_radius": 0.0}, {"pass_end": False, "turn_radius": 50.0}):
        f = WaypointFollower(5.0, 10.0, **kw)
        f.load([MissionItem(1000, 0, DEPTH, 20), MissionItem(1000, 1000, DEPTH, 20)])
        f.update(0.0, 0.0)
        f.update(960.0, 0.0)
        assert f.index == 0 and f.turn_d == 0.0


def test_the_radius_sequencing_follows_the_leg_on():
    f = WaypointFollower(5.0, 10.0)      # pass_end off: the thesis' r0 / r1 only
    f.load([MissionItem(100, 0, DEPTH, 20), MissionItem(100, 300, DEPTH, 20)])
    for n in range(0, 400, 5):
        f.update(n, 30.0)
    assert f.index == 0 and f.missed == 0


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


def _fly_leg(follower, current_east: float, steps: int = 12000, dt: float = 0.1):
    """A kinematic vehicle at 1.5 m/s through the water, steering exactly the commanded heading,
    in a current to the east; the leg runs north from (0, 0) to (0 + 2 km, 0)."""
    from autopilot.guidance import DEPTH, MissionItem

    follower.load([MissionItem(2000.0, 0.0, DEPTH, 20.0)])
    n = e = 0.0
    worst_late = 0.0
    for _ in range(steps):
        h = follower.update(n, e, dt)
        if follower.done:
            break
        n += 1.5 * math.cos(h) * dt
        e += (1.5 * math.sin(h) + current_east) * dt
        if n > 1000.0:                                 # the second half of the leg: settled
            worst_late = max(worst_late, abs(e))
    return worst_late


def test_ilos_holds_the_line_in_a_cross_current_where_aiming_does_not():
    """0.3 m/s across a 2 km leg at 1.5 m/s (a crab of 11.5 deg): aiming at the waypoint drifts off
    the line and curves back; line of sight without the integral settles beside it; integral line
    of sight settles on it."""
    from autopilot.guidance import WaypointFollower

    aim = _fly_leg(WaypointFollower(14.8, 29.6), 0.3)
    los = _fly_leg(WaypointFollower(14.8, 29.6, ilos=True, lookahead=30.0, sigma=0.0), 0.3)
    ilos = _fly_leg(WaypointFollower(14.8, 29.6, ilos=True, lookahead=30.0, sigma=0.2), 0.3)
    assert aim > 20.0                       # well off the line half-way down it
    assert 4.0 < los < 8.0                  # Delta tan(crab) = 30 tan(11.5 deg) = 6.1 m beside it
    assert ilos < 0.5                       # the integral took the crab up
    assert _fly_leg(WaypointFollower(14.8, 29.6, ilos=True), 0.0) < 1e-6     # no current: on the line
