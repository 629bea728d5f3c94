"""The MAVLink command protocol: COMMAND_LONG / COMMAND_INT answered with COMMAND_ACK, and SET_MODE.

Each command is handled by the part of the link it belongs to: arming, modes and set points here,
the mission's commands by the mission service, the stream commands by the telemetry streams. One
table maps a command id to its handler, which returns the MAV_RESULT.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from pymavlink.dialects.v20 import common as mav

from autopilot import modes as M
from autopilot.gcs import mission as MI
from autopilot.gcs.mission_service import MissionService
from autopilot.gcs.streams import MODE_OF_CUSTOM
from autopilot.gcs.transport import SEVERITY_WARNING, MavMsg, Transport
from autopilot.interfaces import GroundHost

FORCE_ARM = 21196


def _heading_of(ap: GroundHost) -> float | None:
    m = ap.mode
    return getattr(m, "heading", None) if m.number in (M.DEPTH_HOLD, M.ALTITUDE_HOLD) else None


class CommandService:
    """Commands and mode changes from an authorised ground station."""

    def __init__(self, ap: GroundHost, tr: Transport, mission: MissionService,
                 others: dict[int, Callable[[MavMsg], int]]) -> None:
        self.ap = ap
        self.tr = tr
        self.mission = mission
        self.stats = tr.stats
        self.table: dict[int, Callable[[MavMsg], int]] = {
            mav.MAV_CMD_COMPONENT_ARM_DISARM: self.cmd_arm,
            mav.MAV_CMD_DO_SET_MODE: self.cmd_do_set_mode,
            mav.MAV_CMD_DO_CHANGE_ALTITUDE: self.cmd_change_altitude,
            mav.MAV_CMD_DO_CHANGE_SPEED: self.cmd_change_speed,
            **others}

    def messages(self) -> dict[str, Callable[[MavMsg], None]]:
        return {"COMMAND_LONG": self.command, "COMMAND_INT": self.command, "SET_MODE": self.set_mode_msg}

    def command(self, m: MavMsg) -> None:
        self.stats["commands"] += 1
        cmd = m.command
        sys_, comp = m.get_srcSystem(), m.get_srcComponent()
        if not self.tr.authorised(m):
            result = mav.MAV_RESULT_DENIED
        else:
            fn = self.table.get(cmd)
            result = mav.MAV_RESULT_UNSUPPORTED if fn is None else fn(m)
        self.tr.reply(lambda: self.tr.mav.command_ack_send(cmd, result, 0, 0, sys_, comp))

    def set_mode_msg(self, m: MavMsg) -> None:
        if m.target_system != self.tr.sysid:
            return
        if not self.tr.authorised(m):
            return
        if m.base_mode & mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
            self.set_mode(m.custom_mode)

    def set_mode(self, custom: int) -> int:
        number = MODE_OF_CUSTOM.get(int(custom))
        if number is None:
            self.tr.text(SEVERITY_WARNING, f"no mode {int(custom)}")
            return mav.MAV_RESULT_DENIED
        ap = self.ap
        s = ap.sensors
        if number == ap.mode.number:
            return mav.MAV_RESULT_ACCEPTED
        if number == M.DEPTH_HOLD:
            ok = ap.hold_depth(max(s.depth, ap.cfg["limits"]["min_depth_m"]), reason="ground station")
        elif number == M.ALTITUDE_HOLD:
            if not s.altitude_valid:
                self.tr.text(SEVERITY_WARNING, "altitude hold: no valid altitude")
                return mav.MAV_RESULT_DENIED
            ok = ap.hold_altitude(max(s.altitude, ap.cfg["altitude"]["floor_m"]), reason="ground station")
        elif number == M.MISSION:
            return self.mission.start(self.mission.current_seq)
        elif number == M.MANUAL:
            ok = ap.manual(0.0, reason="ground station")
        else:
            ok = ap.set_mode(number, "ground station")
        return mav.MAV_RESULT_ACCEPTED if ok else mav.MAV_RESULT_DENIED

    def cmd_arm(self, m: MavMsg) -> int:
        ap = self.ap
        if m.param1 >= 0.5:
            if ap.faults & 1 and int(m.param2) != FORCE_ARM:
                self.tr.text(SEVERITY_WARNING, "arm refused: no plant data")
                return mav.MAV_RESULT_DENIED
            ap.arm(True, "ground station")
        else:
            ap.arm(False, "ground station")
        return mav.MAV_RESULT_ACCEPTED

    def cmd_do_set_mode(self, m: MavMsg) -> int:
        if not int(m.param1) & mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
            return mav.MAV_RESULT_DENIED
        return self.set_mode(int(m.param2))

    def cmd_change_altitude(self, m: MavMsg) -> int:
        ap = self.ap
        frame = int(m.param2)
        value = float(m.param1)
        if not math.isfinite(value):
            return mav.MAV_RESULT_DENIED
        if frame in MI.ALTITUDE_FRAMES:
            floor = ap.cfg["altitude"]["floor_m"]
            if value < floor:
                self.tr.text(SEVERITY_WARNING, f"altitude {value:g} m below the floor {floor:g} m")
                return mav.MAV_RESULT_DENIED
            ok = ap.hold_altitude(value, heading=_heading_of(ap), reason="ground station set point")
        elif frame in MI.DEPTH_FRAMES:
            depth = -value
            lim = ap.cfg["limits"]
            if not lim["min_depth_m"] <= depth <= lim["max_depth_m"]:
                self.tr.text(SEVERITY_WARNING, f"depth {depth:g} m outside [{lim['min_depth_m']:g}, "
                                               f"{lim['max_depth_m']:g}]")
                return mav.MAV_RESULT_DENIED
            ok = ap.hold_depth(depth, heading=_heading_of(ap), reason="ground station set point")
        else:
            return mav.MAV_RESULT_DENIED
        return mav.MAV_RESULT_ACCEPTED if ok else mav.MAV_RESULT_FAILED

    def cmd_change_speed(self, m: MavMsg) -> int:
        v = float(m.param2)
        if not (math.isfinite(v) and 0.0 <= v <= 5.0):
            return mav.MAV_RESULT_DENIED
        return mav.MAV_RESULT_ACCEPTED if self.ap.set_speed(v) else mav.MAV_RESULT_DENIED
