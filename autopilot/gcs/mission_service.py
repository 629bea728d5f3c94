"""The MAVLink mission protocol: upload (count, items, ack; re-requests and a timeout on the wall
clock), download, clear, the current item, MISSION_ITEM_REACHED, and the mission commands
(MISSION_START, DO_SET_MISSION_CURRENT). Items are checked and converted in autopilot/gcs/mission.py.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import partial

from pymavlink.dialects.v20 import common as mav

from autopilot.gcs import mission as MI
from autopilot.gcs.transport import SEVERITY_INFO, SEVERITY_WARNING, MavMsg, Transport
from autopilot.interfaces import GroundHost


class MissionService:
    """The mission the ground station sees: its raw items, their nav sequence numbers, the current."""

    def __init__(self, ap: GroundHost, tr: Transport, ml: dict) -> None:
        self.ap = ap
        self.tr = tr
        self.stats = tr.stats
        self.origin = MI.Origin(ml["origin_lat_deg"], ml["origin_lon_deg"])
        self.mission_timeout_ns = int(ml["mission_timeout_s"] * 1e9)
        self.raw: list[MI.RawItem] = []
        self.nav_seq: list[int] = []
        self.current_seq = 0
        self._up: list[MI.RawItem | None] | None = None
        self._up_from = (0, 0)
        self._up_next = 0
        self._up_last_ns = 0             # when the last item came (or the upload began)
        self._up_asked_ns = 0            # when the next item was last requested
        self._reached_seen = ap.items_reached_total

    def messages(self) -> dict[str, Callable[[MavMsg], None]]:
        return {"MISSION_COUNT": self.count, "MISSION_ITEM_INT": self.item, "MISSION_ITEM": self.item,
                "MISSION_REQUEST_LIST": self.request_list, "MISSION_REQUEST_INT": self.request,
                "MISSION_REQUEST": self.request, "MISSION_CLEAR_ALL": self.clear_all,
                "MISSION_SET_CURRENT": self.set_current_msg}

    def commands(self) -> dict[int, Callable[[MavMsg], int]]:
        return {mav.MAV_CMD_MISSION_START: self.cmd_mission_start,
                mav.MAV_CMD_DO_SET_MISSION_CURRENT: self.cmd_set_current}

    # -- upload
    def _ack(self, m: MavMsg, result: int) -> None:
        sys_, comp = m.get_srcSystem(), m.get_srcComponent()
        mt = getattr(m, "mission_type", 0)
        self.tr.reply(lambda: self.tr.mav.mission_ack_send(sys_, comp, result, mt))

    def count(self, m: MavMsg) -> None:
        if getattr(m, "mission_type", 0) != mav.MAV_MISSION_TYPE_MISSION:
            self._ack(m, mav.MAV_MISSION_UNSUPPORTED)
            return
        if not self.tr.authorised(m):
            self.stats["missions_refused"] += 1
            self._ack(m, mav.MAV_MISSION_DENIED)
            return
        if m.count == 0:
            self._clear("mission cleared (empty upload)")
            self._ack(m, mav.MAV_MISSION_ACCEPTED)
            return
        if m.count > MI.MAX_ITEMS:
            self.stats["missions_refused"] += 1
            self._ack(m, mav.MAV_MISSION_NO_SPACE)
            return
        self._up = [None] * m.count
        self._up_from = (m.get_srcSystem(), m.get_srcComponent())
        self._up_next = 0
        self._up_asked_ns = self._up_last_ns = self.tr.wall_ns()
        self._request_next()

    def _request_next(self) -> None:
        sys_, comp = self._up_from
        seq = self._up_next
        self.tr.reply(lambda: self.tr.mav.mission_request_int_send(sys_, comp, seq, mav.MAV_MISSION_TYPE_MISSION))

    def check_upload_timeout(self) -> None:
        if self._up is None:
            return
        now = self.tr.wall_ns()
        if now - self._up_last_ns > self.mission_timeout_ns:
            sys_, comp = self._up_from
            self._up = None
            self.stats["missions_refused"] += 1
            self.tr.text(SEVERITY_WARNING, "mission upload timed out")
            self.tr.reply(lambda: self.tr.mav.mission_ack_send(sys_, comp, mav.MAV_MISSION_OPERATION_CANCELLED, 0))
        elif now - self._up_asked_ns > 1_000_000_000:
            self._up_asked_ns = now            # re-request once a second until the timeout
            self._request_next()

    def item(self, m: MavMsg) -> None:
        up = self._up
        if up is None or getattr(m, "mission_type", 0) != 0 or \
                (m.get_srcSystem(), m.get_srcComponent()) != self._up_from:
            return
        if m.seq != self._up_next:
            self._request_next()
            return
        up[m.seq] = MI.RawItem.from_msg(m)
        self._up_next += 1
        self._up_last_ns = self._up_asked_ns = self.tr.wall_ns()
        if self._up_next < len(up):
            self._request_next()
            return
        raw = [it for it in up if it is not None]       # every one came, in order
        self._up = None
        ap = self.ap
        lim = ap.cfg["limits"]
        try:
            items, seqs, end = MI.convert(raw, self.origin, lim["max_depth_m"], lim["min_depth_m"],
                                          ap.cfg["altitude"]["floor_m"])
        except MI.MissionError as exc:
            self.stats["missions_refused"] += 1
            self.tr.text(SEVERITY_WARNING, f"mission refused: {exc}")
            self._ack(m, exc.result)
            return
        self.raw, self.nav_seq = raw, seqs
        self.current_seq = seqs[0]
        running = ap.mode is ap.mission_mode
        ap.mission_items = items
        ap.mission_end = end
        if running:
            ap.start_mission(items, reason="new mission uploaded", end=end)
        self.stats["missions_accepted"] += 1
        self.tr.text(SEVERITY_INFO, f"mission of {len(raw)} items accepted")
        self._ack(m, mav.MAV_MISSION_ACCEPTED)

    # -- download, clear, current
    def request_list(self, m: MavMsg) -> None:
        sys_, comp = m.get_srcSystem(), m.get_srcComponent()
        mt = getattr(m, "mission_type", 0)
        n = len(self.raw) if mt == mav.MAV_MISSION_TYPE_MISSION else 0
        self.tr.reply(lambda: self.tr.mav.mission_count_send(sys_, comp, n, mt))

    def request(self, m: MavMsg) -> None:
        if getattr(m, "mission_type", 0) != 0 or not 0 <= m.seq < len(self.raw):
            self._ack(m, mav.MAV_MISSION_INVALID_SEQUENCE)
            return
        it = self.raw[m.seq]
        sys_, comp = m.get_srcSystem(), m.get_srcComponent()
        cur = 1 if it.seq == self.current_seq else 0
        self.tr.reply(lambda: self.tr.mav.mission_item_int_send(
            sys_, comp, it.seq, it.frame, it.command, cur, it.autocontinue, it.param1, it.param2, it.param3,
            it.param4, it.x, it.y, it.z, 0))

    def clear_all(self, m: MavMsg) -> None:
        if getattr(m, "mission_type", 0) != 0:
            self._ack(m, mav.MAV_MISSION_UNSUPPORTED)
            return
        if not self.tr.authorised(m):
            self._ack(m, mav.MAV_MISSION_DENIED)
            return
        self._clear("mission cleared")
        self._ack(m, mav.MAV_MISSION_ACCEPTED)

    def _clear(self, reason: str) -> None:
        ap = self.ap
        self.raw, self.nav_seq = [], []
        self.current_seq = 0
        ap.mission_items = []
        ap.mission_end = ""
        if ap.mode is ap.mission_mode:
            ap.hold_depth(ap.sensors.depth, reason=reason)

    def set_current(self, seq: int) -> bool:
        if seq not in self.nav_seq:
            return False
        self.current_seq = seq
        ap = self.ap
        if ap.mode is ap.mission_mode:
            ap.set_mission_index(self.nav_seq.index(seq))
        self.tr.reply(lambda: self.send_current(self.ap.now_us))
        return True

    def set_current_msg(self, m: MavMsg) -> None:
        if self.tr.authorised(m):
            self.set_current(m.seq)

    def start(self, seq: int) -> int:
        """Start the loaded mission at nav item ``seq`` (its first where there is none such)."""
        ap = self.ap
        if not ap.mission_items:
            self.tr.text(SEVERITY_WARNING, "no mission to start")
            return mav.MAV_RESULT_DENIED
        if seq not in self.nav_seq:
            seq = self.nav_seq[0]
        ok = ap.start_mission(ap.mission_items, reason="ground station", end=ap.mission_end)
        if ok:
            self.current_seq = seq
            ap.set_mission_index(self.nav_seq.index(seq))
        return mav.MAV_RESULT_ACCEPTED if ok else mav.MAV_RESULT_DENIED

    def cmd_mission_start(self, m: MavMsg) -> int:
        first = int(m.param1) if math.isfinite(m.param1) else 0
        return self.start(self.nav_seq[0] if first <= 0 and self.nav_seq else first)

    def cmd_set_current(self, m: MavMsg) -> int:
        return mav.MAV_RESULT_ACCEPTED if self.set_current(int(m.param1)) else mav.MAV_RESULT_DENIED

    # -- reports
    def report_reached(self) -> None:
        """MISSION_ITEM_REACHED for the items reached since the last run; the current item moves on."""
        ap = self.ap
        n = ap.items_reached_total
        if n == self._reached_seen:
            return
        new = min(n - self._reached_seen, len(ap.items_reached))
        for k in range(new, 0, -1):
            _, index = ap.items_reached[-k]
            seq = self.nav_seq[index] if index < len(self.nav_seq) else index
            self.tr.reply(partial(self.tr.mav.mission_item_reached_send, seq))
            nxt = index + 1
            if nxt < len(self.nav_seq):
                self.current_seq = self.nav_seq[nxt]
        self._reached_seen = n

    def send_current(self, now_us: int) -> None:
        """MISSION_CURRENT (a stream, and the answer to a set current)."""
        ap = self.ap
        n = len(self.raw)
        if ap.mode is ap.mission_mode:
            state = mav.MISSION_STATE_ACTIVE
        elif n == 0:
            state = mav.MISSION_STATE_NO_MISSION
        elif ap.waypoints.done and ap.mission_items:
            state = mav.MISSION_STATE_COMPLETE
        else:
            state = mav.MISSION_STATE_NOT_STARTED
        self.tr.mav.mission_current_send(self.current_seq, n, state, 0)
