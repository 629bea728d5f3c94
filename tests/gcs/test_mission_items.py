"""MISSION_ITEM_INT -> waypoints (autopilot/gcs/mission.py): a last NAV_LOITER_UNLIM ends the
mission circling it (issue 37); anywhere else it is refused."""

import pytest
from pymavlink.dialects.v20 import common as mav

from autopilot.gcs import mission as MI
from configs.wire.geo import Origin

ORIGIN = Origin(50.0, -4.0)
REL = mav.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT


def raw(seq, command, north, depth):
    lat, lon = ORIGIN.to_latlon(north, 0.0)
    return MI.RawItem(seq, REL, command, 0, 1, 0.0, 0.0, 0.0, 0.0, int(round(lat * 1e7)), int(round(lon * 1e7)),
                      -depth)


def test_a_last_loiter_unlim_is_a_waypoint_the_mission_ends_circling():
    items, seqs, end = MI.convert([raw(0, MI.MAV_CMD_NAV_WAYPOINT, 100.0, 20.0),
                                   raw(1, MI.MAV_CMD_NAV_LOITER_UNLIM, 300.0, 25.0)], ORIGIN, 100.0, 0.0, 3.0)
    assert end == "loiter" and seqs == [0, 1]
    assert items[1].north == pytest.approx(300.0, abs=0.5) and items[1].value == pytest.approx(25.0)


def test_no_loiter_item_leaves_the_end_to_the_config():
    _, _, end = MI.convert([raw(0, MI.MAV_CMD_NAV_WAYPOINT, 100.0, 20.0)], ORIGIN, 100.0, 0.0, 3.0)
    assert end == ""


def test_a_loiter_unlim_before_the_last_item_is_refused():
    with pytest.raises(MI.MissionError) as e:
        MI.convert([raw(0, MI.MAV_CMD_NAV_LOITER_UNLIM, 100.0, 20.0), raw(1, MI.MAV_CMD_NAV_WAYPOINT, 300.0, 20.0)],
                   ORIGIN, 100.0, 0.0, 3.0)
    assert e.value.result == MI.UNSUPPORTED and e.value.seq == 0 and "only as the last item" in e.value.text
