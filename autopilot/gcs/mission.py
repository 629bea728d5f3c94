"""Mission items over MAVLink: MISSION_ITEM_INT <-> the autopilot's waypoints, and their validation.

A mission is a list of MAV_CMD_NAV_WAYPOINT items, each a position with a depth or an altitude:

* frames ``MAV_FRAME_GLOBAL[_INT]`` and ``MAV_FRAME_GLOBAL_RELATIVE_ALT[_INT]``: ``z`` is the
  altitude relative to the sea surface, so ``depth = -z`` (a waypoint 20 m down has z = -20);
* frames ``MAV_FRAME_GLOBAL_TERRAIN_ALT[_INT]``: ``z`` is the altitude over the seabed, held from
  the altimeter (the thesis' altitude keeping).

``MAV_CMD_DO_CHANGE_SPEED`` items set the speed of the waypoints after them (param2, m/s). A last
item ``MAV_CMD_NAV_LOITER_UNLIM`` is a waypoint the mission ends circling (its end action
``loiter``, whatever ``mission_end.action`` says; ``MIS_LOIT_R_L`` the radius); anywhere else it
is refused.
Every item of the MAVLink list is a mission item: the ArduPilot habit of item 0 as home is not
followed (the MAVLink mission protocol does not have it). Positions are turned into north/east
metres from the configured origin on a local tangent plane (equirectangular about the origin's
latitude: under 0.1 % error within 100 km, further items are refused).
"""

from __future__ import annotations

import math
from typing import Any

from pymavlink.dialects.v20 import common as mav  # noqa: E402  (the message set only, no link)

from autopilot.guidance import ALTITUDE, DEPTH, MAX_ITEMS, MissionItem
from configs.wire.geo import Origin

MAV_CMD_NAV_WAYPOINT = mav.MAV_CMD_NAV_WAYPOINT
MAV_CMD_DO_CHANGE_SPEED = mav.MAV_CMD_DO_CHANGE_SPEED
MAV_CMD_NAV_LOITER_UNLIM = mav.MAV_CMD_NAV_LOITER_UNLIM
FRAME_GLOBAL, FRAME_GLOBAL_INT = mav.MAV_FRAME_GLOBAL, mav.MAV_FRAME_GLOBAL_INT
FRAME_REL, FRAME_REL_INT = mav.MAV_FRAME_GLOBAL_RELATIVE_ALT, mav.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT
FRAME_TERRAIN, FRAME_TERRAIN_INT = mav.MAV_FRAME_GLOBAL_TERRAIN_ALT, mav.MAV_FRAME_GLOBAL_TERRAIN_ALT_INT
DEPTH_FRAMES = (FRAME_GLOBAL, FRAME_GLOBAL_INT, FRAME_REL, FRAME_REL_INT)
ALTITUDE_FRAMES = (FRAME_TERRAIN, FRAME_TERRAIN_INT)
# MAV_MISSION_RESULT
ACCEPTED, ERROR, UNSUPPORTED_FRAME = mav.MAV_MISSION_ACCEPTED, mav.MAV_MISSION_ERROR, mav.MAV_MISSION_UNSUPPORTED_FRAME
UNSUPPORTED, NO_SPACE, INVALID = mav.MAV_MISSION_UNSUPPORTED, mav.MAV_MISSION_NO_SPACE, mav.MAV_MISSION_INVALID
INVALID_PARAM2, INVALID_PARAM7 = mav.MAV_MISSION_INVALID_PARAM2, mav.MAV_MISSION_INVALID_PARAM7
INVALID_PARAM5_X, INVALID_PARAM6_Y = mav.MAV_MISSION_INVALID_PARAM5_X, mav.MAV_MISSION_INVALID_PARAM6_Y
MAX_RANGE_M = 100_000.0


MavMsg = Any     # a pymavlink message (no type information)


class RawItem:
    """One MISSION_ITEM_INT as uploaded (kept for download)."""

    __slots__ = ("seq", "frame", "command", "current", "autocontinue", "param1", "param2", "param3", "param4",
                 "x", "y", "z")

    def __init__(self, seq: int, frame: int, command: int, current: int, autocontinue: int, param1: float,
                 param2: float, param3: float, param4: float, x: int, y: int, z: float) -> None:
        self.seq, self.frame, self.command, self.current, self.autocontinue = seq, frame, command, current, autocontinue
        self.param1, self.param2, self.param3, self.param4 = param1, param2, param3, param4
        self.x, self.y, self.z = x, y, z

    @classmethod
    def from_msg(cls, m: MavMsg) -> RawItem:
        if m.get_type() == "MISSION_ITEM":           # float lat/lon (deprecated): to degE7
            x, y = int(round(m.x * 1e7)), int(round(m.y * 1e7))
        else:
            x, y = int(m.x), int(m.y)
        return cls(m.seq, m.frame, m.command, m.current, m.autocontinue, m.param1, m.param2, m.param3, m.param4,
                   x, y, float(m.z))


class MissionError(ValueError):
    def __init__(self, result: int, seq: int, text: str) -> None:
        self.result, self.seq, self.text = result, seq, text
        super().__init__(f"item {seq}: {text}")


def convert(raw: list[RawItem], origin: Origin, max_depth: float, min_depth: float,
            altitude_floor: float) -> tuple[list[MissionItem], list[int], str]:
    """The waypoints of ``raw``, for each its MAVLink sequence number, and the mission's own end
    action ("loiter" for a last NAV_LOITER_UNLIM, else ""); MissionError says which item is wrong,
    how, and with which MAV_MISSION_RESULT."""
    if len(raw) > MAX_ITEMS:
        raise MissionError(NO_SPACE, len(raw) - 1, f"{len(raw)} items: at most {MAX_ITEMS}")
    items: list[MissionItem] = []
    seqs: list[int] = []
    speed = 0.0
    end = ""
    for k, it in enumerate(raw):
        vals = (it.param1, it.param2, it.param3, it.z)
        if it.command == MAV_CMD_DO_CHANGE_SPEED:
            if not math.isfinite(it.param2) or not 0.0 <= it.param2 <= 5.0:
                raise MissionError(INVALID_PARAM2, it.seq, f"speed {it.param2} m/s outside [0, 5]")
            speed = it.param2
            continue
        if it.command == MAV_CMD_NAV_LOITER_UNLIM and k == len(raw) - 1:
            end = "loiter"
        elif it.command == MAV_CMD_NAV_LOITER_UNLIM:
            raise MissionError(UNSUPPORTED, it.seq, "NAV_LOITER_UNLIM (17) only as the last item: the mission "
                                                    "ends circling it")
        elif it.command != MAV_CMD_NAV_WAYPOINT:
            raise MissionError(UNSUPPORTED, it.seq, f"command {it.command} unsupported: only NAV_WAYPOINT (16), "
                                                    "DO_CHANGE_SPEED (178) and a last NAV_LOITER_UNLIM (17)")
        if not all(math.isfinite(v) for v in vals):
            raise MissionError(INVALID, it.seq, "a parameter is not a finite number")
        lat, lon = it.x * 1e-7, it.y * 1e-7
        if not -90.0 <= lat <= 90.0:
            raise MissionError(INVALID_PARAM5_X, it.seq, f"latitude {lat:.7f} outside [-90, 90]")
        if not -180.0 <= lon <= 180.0:
            raise MissionError(INVALID_PARAM6_Y, it.seq, f"longitude {lon:.7f} outside [-180, 180]")
        n, e = origin.to_ne(lat, lon)
        if math.hypot(n, e) > MAX_RANGE_M:
            raise MissionError(INVALID_PARAM5_X, it.seq, f"{math.hypot(n, e) / 1000:.1f} km from the origin: "
                                                         f"at most {MAX_RANGE_M / 1000:.0f} km")
        if it.frame in DEPTH_FRAMES:
            depth = -it.z
            if depth > max_depth:
                raise MissionError(INVALID_PARAM7, it.seq, f"depth {depth:g} m beyond the limit {max_depth:g} m "
                                                           "(LIM_DEPTH_MAX)")
            if depth < min_depth:
                raise MissionError(INVALID_PARAM7, it.seq, f"depth {depth:g} m shallower than {min_depth:g} m "
                                                           "(LIM_DEPTH_MIN; z is -depth)")
            items.append(MissionItem(n, e, DEPTH, depth, speed))
        elif it.frame in ALTITUDE_FRAMES:
            if it.z < altitude_floor:
                raise MissionError(INVALID_PARAM7, it.seq, f"altitude {it.z:g} m below the floor {altitude_floor:g} m "
                                                           "(ALT_FLOOR_M)")
            items.append(MissionItem(n, e, ALTITUDE, it.z, speed))
        else:
            raise MissionError(UNSUPPORTED_FRAME, it.seq, f"frame {it.frame} unsupported: GLOBAL(_INT) or "
                                                          "GLOBAL_RELATIVE_ALT(_INT) for a depth (z = -depth), "
                                                          "GLOBAL_TERRAIN_ALT(_INT) for an altitude")
        seqs.append(it.seq)
    if not items:
        raise MissionError(INVALID, len(raw) - 1 if raw else 0, "no NAV_WAYPOINT item")
    return items, seqs, end
