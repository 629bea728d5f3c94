"""The ground link: MAVLink 2 (pymavlink) between the autopilot and a ground station.

It runs as the ``telemetry`` task, the last of the table, after the outputs have gone to the
bus: whatever the link costs, the control tasks of the tick have already run. Each run handles
at most ``max_receives_per_tick`` incoming messages and sends at most ``max_sends_per_tick``
messages (replies first, then the streams that are due, oldest first), so a burst from the ground
station or a parameter list never makes one tick long.

One room per MAVLink microservice, as PX4's mavlink module has them; this hub joins them, owns
the budgeted run and dispatches every message by its type to the one handler that takes it:

    transport.py        the connection, signing, datagrams, bandwidth, the reply queue
    param_service.py    the parameter protocol
    mission_service.py  the mission protocol and the mission's commands
    command_service.py  COMMAND_LONG/INT (arming, modes, set points) and SET_MODE
    nav_service.py      the estimator's health (ESTIMATOR_STATUS) and external fixes (GPS_INPUT)
    log_service.py      the flight logs: list, download, erase (LOG_*)
    streams.py          the telemetry streams, requested messages, events as STATUSTEXT

The autopilot is seen through ``autopilot.interfaces.GroundHost`` only. What it shows, how modes
map to ``custom_mode``, the VBS values and the protocols are described in docs/ground-link.md.
Time in messages is the autopilot's own (simulated time in lockstep); protocol timeouts (mission
upload) run on the wall clock, as the ground station does.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from autopilot.gcs.command_service import CommandService
from autopilot.gcs.log_service import LogService
from autopilot.gcs.mission_service import MissionService
from autopilot.gcs.nav_service import NavService
from autopilot.gcs.param_service import ParameterService
from autopilot.gcs.params import ParamTable
from autopilot.gcs.streams import CUSTOM_MODE, MODE_LABEL, MODE_OF_CUSTOM, VBS_NAMES, TelemetryStreams
from autopilot.gcs.transport import SEVERITY_WARNING, MavMsg, Transport, mav, read_signing_key
from autopilot.interfaces import GroundHost

__all__ = ["CUSTOM_MODE", "MODE_LABEL", "MODE_OF_CUSTOM", "VBS_NAMES", "GroundLink", "read_signing_key"]


class GroundLink:
    """MAVLink endpoint of the autopilot ``ap``."""

    def __init__(self, ap: GroundHost, endpoint: str, params: ParamTable | None = None,
                 param_file: str | None = None, signing_key: bytes | None = None,
                 wall_ns: Callable[[], int] = time.monotonic_ns, signing_state: str | None = None) -> None:
        self.ap = ap
        ml = ap.cfg["mavlink"]
        self.endpoint = endpoint
        self.stats = {"rx": 0, "tx": 0, "bad": 0, "rejected_signature": 0, "denied_sysid": 0, "commands": 0,
                      "param_sets": 0, "param_refused": 0, "missions_accepted": 0, "missions_refused": 0,
                      "unsigned_heartbeats": 0, "param_sets_too_fast": 0, "param_saves": 0, "replies_dropped": 0}
        self.transport = tr = Transport(ml, endpoint, signing_key, signing_state, self.stats, wall_ns)
        self.guard = tr.guard
        self.gcs_last_ns = 0             # the last heartbeat of an authorised station (the gcs failsafe)
        self.gcs_sysid = 0
        self.params = ParameterService(ap, tr, ml, params, param_file)
        self.mission = MissionService(ap, tr, ml)
        self.nav = NavService(ap, tr, self.stats)
        self.logs = LogService(ap, tr, self.stats)
        self.telemetry = TelemetryStreams(ap, tr, self.mission, ml["rates_hz"], self.nav)
        self.commands = CommandService(ap, tr, self.mission, {**self.mission.commands(),
                                                              **self.telemetry.commands()})
        # one dispatch: a message's type -> the handler of the service it belongs to
        self.handlers: dict[str, Callable[[MavMsg], None]] = {
            **self.params.messages(), **self.mission.messages(), **self.commands.messages(), **self.nav.messages(),
            **self.logs.messages(),
            "FILE_TRANSFER_PROTOCOL": self._ftp}

    @property
    def wall_ns(self) -> Callable[[], int]:
        """The wall clock of the link's protocol timeouts and bandwidth (tests replace it)."""
        return self.transport.wall_ns

    @wall_ns.setter
    def wall_ns(self, fn: Callable[[], int]) -> None:
        self.transport.wall_ns = fn

    @property
    def streams(self) -> list:
        return self.telemetry.streams

    # ------------------------------------------------------------------ the task
    def close(self) -> None:
        self.transport.close()

    def shutdown(self, reason: str) -> None:
        """Before the process ends: what is still queued goes out (an item reached or a mode changed
        in the last ticks, whose MISSION_ITEM_REACHED or STATUSTEXT the per-tick cap had not sent
        yet), then a last STATUSTEXT saying the autopilot stops and why, then the link closes. A
        ground station that has seen that text has seen everything before it (one UDP stream)."""
        self.after_tick(force=True)                  # parameters set since the last write
        tr = self.transport
        try:
            self._events()
            tr.text(SEVERITY_WARNING, f"autopilot stopped: {reason}")
            while tr.replies:
                tr.replies.popleft()()
        except (OSError, mav.MAVError):
            self.stats["bad"] += 1
        self.close()

    def configure(self, cfg: dict) -> None:
        self.telemetry.configure(cfg)

    def run(self, now_us: int) -> None:
        """One telemetry task run: read, answer, stream, each bounded."""
        tr = self.transport
        for _ in range(tr.max_recv):
            try:
                m = tr.recv()
            except (OSError, mav.MAVError):
                self.stats["bad"] += 1
                continue
            if m is None:
                break
            self.stats["rx"] += 1
            self._dispatch(m)
        self.mission.check_upload_timeout()
        self._events()
        budget = allowed = tr.budget()
        hb = self.telemetry.streams[0]
        if budget > 0 and hb.due(now_us):
            # the heartbeat first, whatever is queued: a station that loses it thinks the link is
            # lost (a flood of PARAM_SETs' replies had starved it for 15 s)
            hb.fire(now_us)
            budget -= 1
        replies = tr.replies
        while budget > 0 and replies:
            replies.popleft()()
            budget -= 1
        if budget > 0 and self.logs.active:
            # a log download under way gets half of what is left first, the streams the rest:
            # on a link the streams fill (a radio's 100 messages/s) it would otherwise never move
            share = (budget + 1) // 2
            budget -= share - self.logs.send(share)
        budget = self.params.send_list(budget)
        budget = self.telemetry.send(now_us, budget)
        budget = self.logs.send(budget)             # and what the streams left
        tr.spent(allowed - budget)

    def apply_pending(self) -> None:
        """Called by the autopilot before a tick's tasks: parameter sets take effect between ticks."""
        self.params.apply_pending()

    def after_tick(self, force: bool = False) -> None:
        """Outside the tick (after the actuator frames went out): persist changed parameters (at
        most every ``param_save_period_s`` unless ``force``) and the signing timestamps."""
        if self.guard is not None:
            self.guard.maybe_save()
        self.params.save(force)

    # ------------------------------------------------------------------ incoming
    def _events(self) -> None:
        self.mission.report_reached()
        self.telemetry.report_events()

    def _dispatch(self, m: MavMsg) -> None:
        t = m.get_type()
        if t == "BAD_DATA":
            reason = getattr(m, "reason", "")
            if "signature" in str(reason):
                self.stats["rejected_signature"] += 1
            else:
                self.stats["bad"] += 1
            return
        if t == "HEARTBEAT":
            if self.transport.signing and not m.get_signed():
                # taken unsigned (a station may say hello before it signs), but only a verified
                # signature proves the station is there: anyone can send an unsigned heartbeat
                self.stats["unsigned_heartbeats"] += 1
                return
            if m.get_srcSystem() in self.transport.gcs_ids and m.type == mav.MAV_TYPE_GCS:
                self.gcs_last_ns = self.transport.wall_ns()
                self.gcs_sysid = m.get_srcSystem()
            return
        h = self.handlers.get(t)
        if h is not None and self.transport.for_us(m):
            h(m)

    def _ftp(self, m: MavMsg) -> None:
        # MAVLink FTP is not served: answer NAK (FileNotFound) at once, so that a ground station
        # falls back to the parameter protocol instead of waiting for its FTP timeout
        p = bytearray(m.payload)
        seq = p[0] | (p[1] << 8)
        nak = bytearray(251)
        nak[0:2] = ((seq + 1) & 0xFFFF).to_bytes(2, "little")
        nak[2] = p[2]                     # session
        nak[3] = 129                      # NAK
        nak[4] = 1                        # data size
        nak[5] = p[3]                     # the opcode answered
        nak[12] = 10                      # FileNotFound
        sys_, comp = m.get_srcSystem(), m.get_srcComponent()
        data = bytes(nak)
        tr = self.transport
        tr.reply(lambda: tr.mav.file_transfer_protocol_send(0, sys_, comp, data))
