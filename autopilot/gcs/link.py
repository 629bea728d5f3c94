"""The ground link: MAVLink 2 (pymavlink) between the autopilot and a ground station.

It runs as the ``telemetry`` task, the last of the table, after the outputs have gone to the
bus: whatever the link costs, the control tasks of the tick have already run. Each run handles
at most ``max_receives_per_tick`` incoming messages and sends at most ``max_sends_per_tick``
messages (replies first, then the streams that are due, oldest first), so a burst from the ground
station or a parameter list never makes one tick long.

What it shows, how modes map to ``custom_mode``, the VBS values and the protocols are described
in docs/ground-link.md. Time in messages is the autopilot's own (simulated time in lockstep);
protocol timeouts (mission upload) run on the wall clock, as the ground station does.
"""

from __future__ import annotations

import hashlib
import math
import os
import stat
import time
from array import array
from collections import deque

os.environ.setdefault("MAVLINK20", "1")

from pymavlink import mavutil  # noqa: E402
from pymavlink.dialects.v20 import common as mav  # noqa: E402

from autopilot import modes as M  # noqa: E402
from autopilot.gcs import mission as MI  # noqa: E402
from autopilot.gcs.params import ParamTable  # noqa: E402
from autopilot.gcs.signing import SigningGuard  # noqa: E402
from configs import ConfigError  # noqa: E402

# ------------------------------------------------------------------ mode mapping (custom_mode)
# ArduSub's numbers where the meaning is the same, so a ground station with ArduSub's table names
# them (MAVProxy: ALT_HOLD, AUTO, SURFACE, MANUAL); 21 is ArduSub 4.5's SURFTRAK (hold a distance
# over the seabed); idle has no ArduSub counterpart.
CUSTOM_MODE = {M.IDLE: 100, M.DEPTH_HOLD: 2, M.ALTITUDE_HOLD: 21, M.MISSION: 3, M.SURFACE: 9, M.MANUAL: 19}
MODE_OF_CUSTOM = {v: k for k, v in CUSTOM_MODE.items()}
MODE_LABEL = {100: "IDLE", 2: "ALT_HOLD (depth hold)", 21: "SURFTRAK (altitude hold)", 3: "AUTO (mission)",
              9: "SURFACE", 19: "MANUAL"}

# Messages that may arrive unsigned while signing is on: presence only, they cannot command.
UNSIGNED_OK = (mav.MAVLINK_MSG_ID_HEARTBEAT, mav.MAVLINK_MSG_ID_RADIO_STATUS)
FORCE_ARM = 21196
CAPABILITIES = (mav.MAV_PROTOCOL_CAPABILITY_MISSION_INT | mav.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
                | mav.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST | mav.MAV_PROTOCOL_CAPABILITY_MAVLINK2)
VBS_NAMES = ("VBS_F_KG", "VBS_A_KG", "VBS_F_SET", "VBS_A_SET", "VBS_F_L", "VBS_A_L", "VBS_F_PA", "VBS_A_PA",
             "VBS_F_PC", "VBS_A_PC", "VBS_F_WAT", "VBS_A_WAT", "VBS_F_AIR", "VBS_A_AIR")
SENSORS = (mav.MAV_SYS_STATUS_SENSOR_3D_GYRO | mav.MAV_SYS_STATUS_SENSOR_3D_ACCEL | mav.MAV_SYS_STATUS_SENSOR_3D_MAG
           | mav.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE | mav.MAV_SYS_STATUS_SENSOR_LASER_POSITION)
DEG = math.pi / 180.0
SEVERITY_INFO, SEVERITY_WARNING, SEVERITY_CRITICAL = (mav.MAV_SEVERITY_INFO, mav.MAV_SEVERITY_WARNING,
                                                      mav.MAV_SEVERITY_CRITICAL)


def read_signing_key(path: str) -> bytes:
    """The 32-byte signing key in ``path``: raw 32 bytes, 64 hex digits, or a passphrase (SHA-256 of
    it, as MAVProxy's ``signing setup PASSPHRASE``). Refused if others than the owner may read it."""
    try:
        st = os.stat(path)
    except OSError as exc:
        raise ConfigError(path, "mavlink.signing_key_file", f"cannot read the key file: {exc.strerror}") from None
    if not stat.S_ISREG(st.st_mode):
        # a FIFO would hang the start (and a device or a folder is no key): a regular file only
        raise ConfigError(path, "mavlink.signing_key_file",
                          "not a regular file; the key is a regular file of mode 0600")
    if st.st_mode & (stat.S_IRWXG | stat.S_IRWXO):
        raise ConfigError(path, "mavlink.signing_key_file",
                          f"mode {stat.S_IMODE(st.st_mode):04o} lets others read or change the key; "
                          f"only the owner may (chmod 600 {path})")
    try:
        with open(path, "rb") as fh:
            data = fh.read(4096)
    except OSError as exc:
        raise ConfigError(path, "mavlink.signing_key_file", f"cannot read the key file: {exc.strerror}") from None
    if len(data) == 32:
        return data
    text = data.strip()
    if not text:
        raise ConfigError(path, "mavlink.signing_key_file", "the key file is empty")
    try:
        if len(text) == 64:
            return bytes.fromhex(text.decode("ascii"))
    except (ValueError, UnicodeDecodeError):
        pass
    return hashlib.sha256(text).digest()


def _refill(tokens: array, stamp_ns: array, rate_per_ns: float, burst: float, now_ns: int) -> float:
    """A token bucket on the wall clock (one-element arrays: nothing allocated per run): the tokens
    after refilling up to ``now_ns``, at most ``burst``; the caller stores what it spends."""
    t = tokens[0] + (now_ns - stamp_ns[0]) * rate_per_ns
    stamp_ns[0] = now_ns
    return burst if t > burst else t


class Stream:
    __slots__ = ("name", "period_us", "next_us", "send")

    def __init__(self, name: str, rate_hz: float, send: object) -> None:
        self.name = name
        self.send = send
        self.next_us = 0
        self.set_rate(rate_hz)

    def set_rate(self, rate_hz: float) -> None:
        self.period_us = int(round(1e6 / rate_hz)) if rate_hz > 0.0 else 0

    def due(self, now_us: int) -> bool:
        return bool(self.period_us) and now_us >= self.next_us

    def fire(self, now_us: int) -> None:
        """Send the sample and schedule the next: a period on, or from now if it fell a period behind."""
        self.send(now_us)
        self.next_us = now_us + self.period_us if now_us - self.next_us >= self.period_us else \
            self.next_us + self.period_us


class GroundLink:
    """MAVLink endpoint of the autopilot ``ap``."""

    def __init__(self, ap: object, endpoint: str, params: ParamTable | None = None, param_file: str | None = None,
                 signing_key: bytes | None = None, wall_ns: object = time.monotonic_ns,
                 signing_state: str | None = None) -> None:
        self.ap = ap
        ml = ap.cfg["mavlink"]
        self.endpoint = endpoint
        self.sysid, self.compid = ml["system_id"], ml["component_id"]
        self.gcs_ids = frozenset(ml["gcs_system_ids"])
        self.origin = MI.Origin(ml["origin_lat_deg"], ml["origin_lon_deg"])
        self.max_send = ml["max_sends_per_tick"]
        # the link's bandwidth on the wall clock: a token bucket of a quarter second's messages
        self._rate_per_ns = ml["max_msgs_per_s"] * 1e-9
        self._burst = max(float(self.max_send), 0.25 * ml["max_msgs_per_s"])
        # kept in arrays: a float or an int attribute rebound every run would be a block left
        # allocated by the tick (tests/autopilot/test_alloc.py)
        self._tokens = array("d", [self._burst])
        self._tokens_ns = array("q", [wall_ns()])
        self.max_recv = ml["max_receives_per_tick"]
        self.mission_timeout_ns = int(ml["mission_timeout_s"] * 1e9)
        self.params = params or ParamTable()
        self.param_file = param_file
        self.wall_ns = wall_ns
        try:
            self.conn = mavutil.mavlink_connection(endpoint, source_system=self.sysid, source_component=self.compid,
                                                   dialect="common", autoreconnect=True)
        except (OSError, ValueError) as exc:
            raise ConfigError("--gcs", "mavlink.endpoint", f"cannot open {endpoint!r}: {exc}") from None
        self.mav = self.conn.mav
        self._udp = isinstance(self.conn, mavutil.mavudp)
        self.signing = signing_key is not None
        self.guard: SigningGuard | None = None
        if signing_key is not None:
            self.conn.setup_signing(signing_key, sign_outgoing=True,
                                    allow_unsigned_callback=lambda _m, msg_id: msg_id in UNSIGNED_OK)
            # the signature verified before a timestamp is kept, and the timestamps kept across
            # restarts (autopilot/gcs/signing.py)
            self.guard = SigningGuard(self.mav, signing_state, ml["signing_save_period_s"],
                                      wall=lambda: wall_ns() * 1e-9)
        self.replies: deque = deque(maxlen=64)          # callables sending one message each
        self.stats = {"rx": 0, "tx": 0, "bad": 0, "rejected_signature": 0, "denied_sysid": 0, "commands": 0,
                      "param_sets": 0, "param_refused": 0, "missions_accepted": 0, "missions_refused": 0,
                      "unsigned_heartbeats": 0, "param_sets_too_fast": 0, "param_saves": 0, "replies_dropped": 0}
        self.gcs_last_ns = 0
        self.gcs_sysid = 0
        self._text_id = 0
        # parameters: the list is streamed with the replies' leftover budget
        self._param_cursor = len(self.params)
        self._pending_params: deque = deque(maxlen=32)   # (param, new cfg) applied between ticks
        self._params_dirty = False
        # a flood of PARAM_SETs: at most max_param_sets_per_s taken (a token bucket on the wall
        # clock, a second's worth), the file written at most every param_save_period_s
        self._set_rate_per_ns = ml["max_param_sets_per_s"] * 1e-9
        self._set_burst = max(1.0, ml["max_param_sets_per_s"])
        self._set_tokens = array("d", [self._set_burst])
        self._set_tokens_ns = array("q", [wall_ns()])
        self._set_warned_ns = array("q", [0])
        self._save_period_ns = int(ml["param_save_period_s"] * 1e9)
        self._saved_ns = wall_ns() - self._save_period_ns
        # missions
        self.raw: list[MI.RawItem] = []
        self.nav_seq: list[int] = []
        self.current_seq = 0
        self._up: list[MI.RawItem | None] | None = None
        self._up_from = (0, 0)
        self._up_next = 0
        self._up_last_ns = 0             # when the last item came (or the upload began)
        self._up_asked_ns = 0            # when the next item was last requested
        self._reached_seen = ap.items_reached_total
        self._mode_seen = ap.mode_changes
        self._notes_seen = ap.notes_total
        self._vbs_cursor = len(VBS_NAMES)
        self._last_failsafe = 0
        r = ml["rates_hz"]
        self.streams = [Stream("heartbeat", r["heartbeat"], self._heartbeat),
                        Stream("sys_status", r["sys_status"], self._sys_status),
                        Stream("attitude", r["attitude"], self._attitude),
                        Stream("local_position_ned", r["local_position_ned"], self._local_position),
                        Stream("global_position_int", r["global_position_int"], self._global_position),
                        Stream("vfr_hud", r["vfr_hud"], self._vfr_hud),
                        Stream("scaled_pressure", r["scaled_pressure"], self._scaled_pressure),
                        Stream("distance_sensor", r["distance_sensor"], self._distance_sensor),
                        Stream("battery_status", r["battery_status"], self._battery_status),
                        Stream("servo_output_raw", r["servo_output_raw"], self._servo_output),
                        Stream("vbs", r["vbs"], self._vbs_start),
                        Stream("mission_current", r["mission_current"], self._mission_current)]
        self._stream_by_msg = {mav.MAVLINK_MSG_ID_HEARTBEAT: 0, mav.MAVLINK_MSG_ID_SYS_STATUS: 1,
                               mav.MAVLINK_MSG_ID_ATTITUDE: 2, mav.MAVLINK_MSG_ID_LOCAL_POSITION_NED: 3,
                               mav.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: 4, mav.MAVLINK_MSG_ID_VFR_HUD: 5,
                               mav.MAVLINK_MSG_ID_SCALED_PRESSURE: 6, mav.MAVLINK_MSG_ID_DISTANCE_SENSOR: 7,
                               mav.MAVLINK_MSG_ID_BATTERY_STATUS: 8, mav.MAVLINK_MSG_ID_SERVO_OUTPUT_RAW: 9,
                               mav.MAVLINK_MSG_ID_NAMED_VALUE_FLOAT: 10, mav.MAVLINK_MSG_ID_MISSION_CURRENT: 11}

    # ------------------------------------------------------------------ the task
    def close(self) -> None:
        if self.guard is not None:
            self.guard.save()
        try:
            self.conn.close()
        except OSError:
            pass

    def shutdown(self, reason: str) -> None:
        """Before the process ends: what is still queued goes out (an item reached or a mode changed
        in the last ticks, whose MISSION_ITEM_REACHED or STATUSTEXT the per-tick cap had not sent
        yet), then a last STATUSTEXT saying the autopilot stops and why, then the link closes. A
        ground station that has seen that text has seen everything before it (one UDP stream)."""
        self.after_tick(force=True)                  # parameters set since the last write
        try:
            self._events(self.ap.now_us)
            self._text(SEVERITY_WARNING, f"autopilot stopped: {reason}")
            while self.replies:
                self.replies.popleft()()
        except (OSError, mav.MAVError):
            self.stats["bad"] += 1
        self.close()

    def _recv_udp(self) -> object:
        """One message from a UDP link. A datagram holds whole messages: a frame left incomplete
        by one (garbage with a start byte, a truncated packet) is dropped before the next is
        parsed, instead of swallowing the next datagram's first bytes as pymavlink's stream
        parser would."""
        mv = self.mav
        conn = self.conn
        m = mv.parse_char(b"") if mv.buf_len() else None     # messages already in the buffer
        if m is not None:
            conn.post_message(m)
            return m
        data = conn.recv()
        if not data:
            return None
        if mv.buf_len():
            mv.buf = bytearray()
            mv.buf_index = 0
            mv.expected_length = 8        # HEADER_LEN_V1 + 2: waiting for a start byte again
            mv.have_prefix_error = False
            self.stats["bad"] += 1
        m = mv.parse_char(data)
        if m is not None:
            conn.post_message(m)
        return m

    def configure(self, cfg: dict) -> None:
        r = cfg["mavlink"]["rates_hz"]
        for s in self.streams:
            s.set_rate(r[s.name])

    def run(self, now_us: int) -> None:
        """One telemetry task run: read, answer, stream, each bounded."""
        conn = self.conn
        udp = self._udp
        for _ in range(self.max_recv):
            try:
                m = self._recv_udp() if udp else conn.recv_msg()
            except (OSError, mav.MAVError):
                self.stats["bad"] += 1
                continue
            if m is None:
                break
            self.stats["rx"] += 1
            self._dispatch(m, now_us)
        self._check_upload_timeout()
        self._events(now_us)
        budget = self.max_send
        if self._rate_per_ns:
            # what the link can carry since the last run: replies first, then the parameter list,
            # then the streams (whose samples are skipped, not queued, when there is no room)
            tokens = _refill(self._tokens, self._tokens_ns, self._rate_per_ns, self._burst, self.wall_ns())
            if tokens < budget:
                budget = int(tokens)
            self._tokens[0] = tokens
        allowed = budget
        hb = self.streams[0]
        if budget > 0 and hb.due(now_us):
            # the heartbeat first, whatever is queued: a station that loses it thinks the link is
            # lost (a flood of PARAM_SETs' replies had starved it for 15 s)
            hb.fire(now_us)
            budget -= 1
        replies = self.replies
        while budget > 0 and replies:
            replies.popleft()()
            budget -= 1
        while budget > 0 and self._param_cursor < len(self.params):
            self._send_param(self.params.params[self._param_cursor])
            self._param_cursor += 1
            budget -= 1
        while budget > 0 and self._vbs_cursor < len(VBS_NAMES):
            self._vbs_one(now_us, self._vbs_cursor)
            self._vbs_cursor += 1
            budget -= 1
        for s in self.streams:
            if budget <= 0:
                break
            if s.due(now_us):
                s.fire(now_us)
                budget -= 1
        self.stats["tx"] += allowed - budget
        if self._rate_per_ns:
            self._tokens[0] -= allowed - budget

    def apply_pending(self) -> None:
        """Called by the autopilot before a tick's tasks: parameter sets take effect between ticks."""
        ap = self.ap
        while self._pending_params:
            prm, new_cfg = self._pending_params.popleft()
            old = ap.cfg
            try:
                ap.configure(new_cfg)
            except ValueError as exc:            # cross-key rules of the controllers (r0 <= r1, min < max)
                ap.configure(old)
                self.stats["param_refused"] += 1
                self._text(SEVERITY_WARNING, f"{prm.name} refused: {exc}"[:50])
                self._reply(lambda p=prm: self._send_param(p))
                continue
            self.stats["param_sets"] += 1
            self._params_dirty = True
            self._reply(lambda p=prm: self._send_param(p))

    def after_tick(self, force: bool = False) -> None:
        """Outside the tick (after the actuator frames went out): persist changed parameters, at
        most every ``param_save_period_s`` (a flood of sets is one write a period, not one a tick)
        unless ``force`` (at exit), and the signing timestamps."""
        if self.guard is not None:
            self.guard.maybe_save()
        if self._params_dirty and self.param_file:
            now = self.wall_ns()
            if not force and now - self._saved_ns < self._save_period_ns:
                return
            self._params_dirty = False
            self._saved_ns = now
            try:
                self.params.save(self.param_file, self.ap.cfg)
                self.stats["param_saves"] += 1
            except OSError as exc:
                self._text(SEVERITY_CRITICAL, f"param file not written: {exc.strerror}"[:50])

    # ------------------------------------------------------------------ helpers
    def _reply(self, fn: object) -> None:
        if len(self.replies) == self.replies.maxlen:
            self.stats["replies_dropped"] += 1       # the oldest goes
        self.replies.append(fn)

    def _text(self, severity: int, text: str) -> None:
        """STATUSTEXT; beyond 50 characters in MAVLink 2 chunks (one id, chunk_seq 0, 1, ...)."""
        t = text.encode("ascii", "replace")[:200]
        if len(t) <= 50:
            self._reply(lambda: self.mav.statustext_send(severity, t, 0, 0))
            return
        self._text_id = self._text_id % 65535 + 1
        tid = self._text_id
        for k in range(0, len(t) + 1, 50):          # a text of exactly 100 ends with an empty chunk
            part = t[k:k + 50]
            self._reply(lambda p=part, q=k // 50: self.mav.statustext_send(severity, p, tid, q))

    def _authorised(self, m: object) -> bool:
        if m.get_srcSystem() in self.gcs_ids:
            return True
        self.stats["denied_sysid"] += 1
        return False

    def _for_us(self, m: object) -> bool:
        ts = getattr(m, "target_system", 0)
        tc = getattr(m, "target_component", 0)
        return ts in (0, self.sysid) and tc in (0, self.compid, mav.MAV_COMP_ID_ALL)

    def _boot_ms(self) -> int:
        return (self.ap.now_us // 1000) & 0xFFFFFFFF

    # ------------------------------------------------------------------ incoming
    def _dispatch(self, m: object, now_us: int) -> None:
        t = m.get_type()
        if t == "BAD_DATA":
            reason = getattr(m, "reason", "")
            if "signature" in str(reason):
                self.stats["rejected_signature"] += 1
            else:
                self.stats["bad"] += 1
            return
        if t == "HEARTBEAT":
            if self.signing and not m.get_signed():
                # taken unsigned (a station may say hello before it signs), but only a verified
                # signature proves the station is there: anyone can send an unsigned heartbeat
                self.stats["unsigned_heartbeats"] += 1
                return
            if m.get_srcSystem() in self.gcs_ids and m.type == mav.MAV_TYPE_GCS:
                self.gcs_last_ns = self.wall_ns()
                self.gcs_sysid = m.get_srcSystem()
            return
        h = self._handlers.get(t)
        if h is not None and self._for_us(m):
            h(self, m)

    # parameters
    def _send_param(self, prm: object) -> None:
        v = self.params.get(self.ap.cfg, prm)
        self.mav.param_value_send(prm.name.encode("ascii"), v, prm.mav_type, len(self.params), prm.number)

    def _param_request_list(self, m: object) -> None:
        self._param_cursor = 0

    def _param_request_read(self, m: object) -> None:
        if m.param_index >= 0:
            prm = self.params.params[m.param_index] if m.param_index < len(self.params) else None
        else:
            prm = self.params.lookup(_name(m.param_id))
        if prm is not None:
            self._reply(lambda: self._send_param(prm))

    def _param_set(self, m: object) -> None:
        name = _name(m.param_id)
        prm = self.params.lookup(name)
        if prm is None:
            self._text(SEVERITY_WARNING, f"no parameter {name}{self.params.suggest(name)}")
            return
        if not self._authorised(m):
            self.stats["param_refused"] += 1
            self._text(SEVERITY_WARNING, f"{name}: sysid {m.get_srcSystem()} may not set")
            self._reply(lambda: self._send_param(prm))
            return
        if self._set_rate_per_ns:
            w = self.wall_ns()
            tokens = _refill(self._set_tokens, self._set_tokens_ns, self._set_rate_per_ns, self._set_burst, w)
            if tokens < 1.0:
                # beyond the rate: not taken and no reply (the station retries a set it got no
                # PARAM_VALUE for); said once a second at most
                self._set_tokens[0] = tokens
                self.stats["param_sets_too_fast"] += 1
                if w - self._set_warned_ns[0] >= 1_000_000_000:
                    self._set_warned_ns[0] = w
                    self._text(SEVERITY_WARNING, "parameter sets too fast: some not taken")
                return
            self._set_tokens[0] = tokens - 1.0
        value = float(m.param_value)
        why = self.params.check(prm, value)
        new_cfg = None
        if why is None:
            try:
                new_cfg = self.params.with_value(self.ap.cfg, prm, value)
            except ConfigError as exc:
                why = f"{name}: {exc.problem}"
        if why is not None:
            self.stats["param_refused"] += 1
            self._text(SEVERITY_WARNING, why)
            self._reply(lambda: self._send_param(prm))       # the unchanged value: the set was refused
            return
        self._pending_params.append((prm, new_cfg))

    # missions
    def _mission_ack(self, m: object, result: int) -> None:
        sys_, comp = m.get_srcSystem(), m.get_srcComponent()
        mt = getattr(m, "mission_type", 0)
        self._reply(lambda: self.mav.mission_ack_send(sys_, comp, result, mt))

    def _mission_count(self, m: object) -> None:
        if getattr(m, "mission_type", 0) != mav.MAV_MISSION_TYPE_MISSION:
            self._mission_ack(m, mav.MAV_MISSION_UNSUPPORTED)
            return
        if not self._authorised(m):
            self.stats["missions_refused"] += 1
            self._mission_ack(m, mav.MAV_MISSION_DENIED)
            return
        if m.count == 0:
            self._clear("mission cleared (empty upload)")
            self._mission_ack(m, mav.MAV_MISSION_ACCEPTED)
            return
        if m.count > MI.MAX_ITEMS:
            self.stats["missions_refused"] += 1
            self._mission_ack(m, mav.MAV_MISSION_NO_SPACE)
            return
        self._up = [None] * m.count
        self._up_from = (m.get_srcSystem(), m.get_srcComponent())
        self._up_next = 0
        self._up_asked_ns = self._up_last_ns = self.wall_ns()
        self._request_next()

    def _request_next(self) -> None:
        sys_, comp = self._up_from
        seq = self._up_next
        self._reply(lambda: self.mav.mission_request_int_send(sys_, comp, seq, mav.MAV_MISSION_TYPE_MISSION))

    def _check_upload_timeout(self) -> None:
        if self._up is None:
            return
        now = self.wall_ns()
        if now - self._up_last_ns > self.mission_timeout_ns:
            sys_, comp = self._up_from
            self._up = None
            self.stats["missions_refused"] += 1
            self._text(SEVERITY_WARNING, "mission upload timed out")
            self._reply(lambda: self.mav.mission_ack_send(sys_, comp, mav.MAV_MISSION_OPERATION_CANCELLED, 0))
        elif now - self._up_asked_ns > 1_000_000_000:
            self._up_asked_ns = now            # re-request once a second until the timeout
            self._request_next()

    def _mission_item(self, m: object) -> None:
        if self._up is None or getattr(m, "mission_type", 0) != 0 or \
                (m.get_srcSystem(), m.get_srcComponent()) != self._up_from:
            return
        if m.seq != self._up_next:
            self._request_next()
            return
        self._up[m.seq] = MI.RawItem.from_msg(m)
        self._up_next += 1
        self._up_last_ns = self._up_asked_ns = self.wall_ns()
        if self._up_next < len(self._up):
            self._request_next()
            return
        raw = list(self._up)
        self._up = None
        ap = self.ap
        lim = ap.cfg["limits"]
        try:
            items, seqs = MI.convert(raw, self.origin, lim["max_depth_m"], lim["min_depth_m"],
                                     ap.cfg["altitude"]["floor_m"])
        except MI.MissionError as exc:
            self.stats["missions_refused"] += 1
            self._text(SEVERITY_WARNING, f"mission refused: {exc}")
            self._mission_ack(m, exc.result)
            return
        self.raw, self.nav_seq = raw, seqs
        self.current_seq = seqs[0]
        running = ap.mode is ap.mission_mode
        ap.mission_items = items
        if running:
            ap.start_mission(items, reason="new mission uploaded")
        self.stats["missions_accepted"] += 1
        self._text(SEVERITY_INFO, f"mission of {len(raw)} items accepted")
        self._mission_ack(m, mav.MAV_MISSION_ACCEPTED)

    def _mission_request_list(self, m: object) -> None:
        sys_, comp = m.get_srcSystem(), m.get_srcComponent()
        mt = getattr(m, "mission_type", 0)
        n = len(self.raw) if mt == mav.MAV_MISSION_TYPE_MISSION else 0
        self._reply(lambda: self.mav.mission_count_send(sys_, comp, n, mt))

    def _mission_request(self, m: object) -> None:
        if getattr(m, "mission_type", 0) != 0 or not 0 <= m.seq < len(self.raw):
            self._mission_ack(m, mav.MAV_MISSION_INVALID_SEQUENCE)
            return
        it = self.raw[m.seq]
        sys_, comp = m.get_srcSystem(), m.get_srcComponent()
        cur = 1 if it.seq == self.current_seq else 0
        self._reply(lambda: self.mav.mission_item_int_send(
            sys_, comp, it.seq, it.frame, it.command, cur, it.autocontinue, it.param1, it.param2, it.param3,
            it.param4, it.x, it.y, it.z, 0))

    def _mission_clear_all(self, m: object) -> None:
        if getattr(m, "mission_type", 0) != 0:
            self._mission_ack(m, mav.MAV_MISSION_UNSUPPORTED)
            return
        if not self._authorised(m):
            self._mission_ack(m, mav.MAV_MISSION_DENIED)
            return
        self._clear("mission cleared")
        self._mission_ack(m, mav.MAV_MISSION_ACCEPTED)

    def _clear(self, reason: str) -> None:
        ap = self.ap
        self.raw, self.nav_seq = [], []
        self.current_seq = 0
        ap.mission_items = []
        if ap.mode is ap.mission_mode:
            ap.hold_depth(ap.sensors.depth, reason=reason)

    def _set_current(self, seq: int) -> bool:
        if seq not in self.nav_seq:
            return False
        self.current_seq = seq
        ap = self.ap
        if ap.mode is ap.mission_mode:
            ap.waypoints.set_index(self.nav_seq.index(seq))
        self._reply(lambda: self._mission_current(self.ap.now_us))
        return True

    def _mission_set_current(self, m: object) -> None:
        if self._authorised(m):
            self._set_current(m.seq)

    # commands
    def _command(self, m: object) -> None:
        self.stats["commands"] += 1
        cmd = m.command
        sys_, comp = m.get_srcSystem(), m.get_srcComponent()
        if not self._authorised(m):
            result = mav.MAV_RESULT_DENIED
        else:
            fn = _COMMANDS.get(cmd)
            result = mav.MAV_RESULT_UNSUPPORTED if fn is None else fn(self, m)
        self._reply(lambda: self.mav.command_ack_send(cmd, result, 0, 0, sys_, comp))

    def _set_mode(self, custom: int) -> int:
        number = MODE_OF_CUSTOM.get(int(custom))
        if number is None:
            self._text(SEVERITY_WARNING, f"no mode {int(custom)}")
            return mav.MAV_RESULT_DENIED
        ap = self.ap
        s = ap.sensors
        if number == ap.mode.number:
            return mav.MAV_RESULT_ACCEPTED
        if number == M.DEPTH_HOLD:
            ok = ap.hold_depth(max(s.depth, ap.cfg["limits"]["min_depth_m"]), reason="ground station")
        elif number == M.ALTITUDE_HOLD:
            if not s.altitude_valid:
                self._text(SEVERITY_WARNING, "altitude hold: no valid altitude")
                return mav.MAV_RESULT_DENIED
            ok = ap.hold_altitude(max(s.altitude, ap.cfg["altitude"]["floor_m"]), reason="ground station")
        elif number == M.MISSION:
            return self._start_mission(self.current_seq)
        elif number == M.MANUAL:
            ok = ap.manual(0.0, reason="ground station")
        else:
            ok = ap.set_mode(number, "ground station")
        return mav.MAV_RESULT_ACCEPTED if ok else mav.MAV_RESULT_DENIED

    def _start_mission(self, seq: int) -> int:
        ap = self.ap
        if not ap.mission_items:
            self._text(SEVERITY_WARNING, "no mission to start")
            return mav.MAV_RESULT_DENIED
        if seq not in self.nav_seq:
            seq = self.nav_seq[0]
        ok = ap.start_mission(ap.mission_items, reason="ground station")
        if ok:
            self.current_seq = seq
            ap.waypoints.set_index(self.nav_seq.index(seq))
        return mav.MAV_RESULT_ACCEPTED if ok else mav.MAV_RESULT_DENIED

    def _cmd_arm(self, m: object) -> int:
        ap = self.ap
        if m.param1 >= 0.5:
            if ap.faults & 1 and int(m.param2) != FORCE_ARM:
                self._text(SEVERITY_WARNING, "arm refused: no plant data")
                return mav.MAV_RESULT_DENIED
            ap.arm(True, "ground station")
        else:
            ap.arm(False, "ground station")
        return mav.MAV_RESULT_ACCEPTED

    def _cmd_do_set_mode(self, m: object) -> int:
        if not int(m.param1) & mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
            return mav.MAV_RESULT_DENIED
        return self._set_mode(int(m.param2))

    def _cmd_change_altitude(self, m: object) -> int:
        ap = self.ap
        frame = int(m.param2)
        value = float(m.param1)
        if not math.isfinite(value):
            return mav.MAV_RESULT_DENIED
        if frame in MI.ALTITUDE_FRAMES:
            floor = ap.cfg["altitude"]["floor_m"]
            if value < floor:
                self._text(SEVERITY_WARNING, f"altitude {value:g} m below the floor {floor:g} m")
                return mav.MAV_RESULT_DENIED
            ok = ap.hold_altitude(value, heading=_heading_of(ap), reason="ground station set point")
        elif frame in MI.DEPTH_FRAMES:
            depth = -value
            lim = ap.cfg["limits"]
            if not lim["min_depth_m"] <= depth <= lim["max_depth_m"]:
                self._text(SEVERITY_WARNING, f"depth {depth:g} m outside [{lim['min_depth_m']:g}, "
                                             f"{lim['max_depth_m']:g}]")
                return mav.MAV_RESULT_DENIED
            ok = ap.hold_depth(depth, heading=_heading_of(ap), reason="ground station set point")
        else:
            return mav.MAV_RESULT_DENIED
        return mav.MAV_RESULT_ACCEPTED if ok else mav.MAV_RESULT_FAILED

    def _cmd_change_speed(self, m: object) -> int:
        v = float(m.param2)
        if not (math.isfinite(v) and 0.0 <= v <= 5.0):
            return mav.MAV_RESULT_DENIED
        mode = self.ap.mode
        if not hasattr(mode, "speed") or mode.number == M.SURFACE:
            return mav.MAV_RESULT_DENIED
        mode.speed = v
        return mav.MAV_RESULT_ACCEPTED

    def _cmd_mission_start(self, m: object) -> int:
        first = int(m.param1) if math.isfinite(m.param1) else 0
        return self._start_mission(self.nav_seq[0] if first <= 0 and self.nav_seq else first)

    def _cmd_set_current(self, m: object) -> int:
        return mav.MAV_RESULT_ACCEPTED if self._set_current(int(m.param1)) else mav.MAV_RESULT_DENIED

    def _cmd_set_interval(self, m: object) -> int:
        idx = self._stream_by_msg.get(int(m.param1))
        if idx is None:
            return mav.MAV_RESULT_DENIED
        us = float(m.param2)
        s = self.streams[idx]
        if us == -1:
            s.period_us = 0
        elif us == 0:
            s.set_rate(self.ap.cfg["mavlink"]["rates_hz"][s.name])
        elif us > 0:
            s.period_us = max(int(us), 20_000)
        else:
            return mav.MAV_RESULT_DENIED
        return mav.MAV_RESULT_ACCEPTED

    def _cmd_request_message(self, m: object) -> int:
        msg_id = int(m.param1)
        if msg_id == mav.MAVLINK_MSG_ID_AUTOPILOT_VERSION:
            self._reply(self._autopilot_version)
            return mav.MAV_RESULT_ACCEPTED
        idx = self._stream_by_msg.get(msg_id)
        if idx is None:
            return mav.MAV_RESULT_DENIED
        s = self.streams[idx]
        self._reply(lambda: s.send(self.ap.now_us))
        return mav.MAV_RESULT_ACCEPTED

    def _cmd_capabilities(self, m: object) -> int:
        self._reply(self._autopilot_version)
        return mav.MAV_RESULT_ACCEPTED

    def _set_mode_msg(self, m: object) -> None:
        if m.target_system != self.sysid:
            return
        if not self._authorised(m):
            return
        if m.base_mode & mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
            self._set_mode(m.custom_mode)

    def _autopilot_version(self) -> None:
        self.mav.autopilot_version_send(CAPABILITIES, 0x00010000, 0, 0, 0, b"\0" * 8, b"\0" * 8, b"\0" * 8, 0, 0,
                                        self.sysid)

    def _ftp(self, m: object) -> None:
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
        self._reply(lambda: self.mav.file_transfer_protocol_send(0, sys_, comp, data))

    _handlers = {"PARAM_REQUEST_LIST": _param_request_list, "PARAM_REQUEST_READ": _param_request_read,
                 "PARAM_SET": _param_set, "MISSION_COUNT": _mission_count, "MISSION_ITEM_INT": _mission_item,
                 "MISSION_ITEM": _mission_item, "MISSION_REQUEST_LIST": _mission_request_list,
                 "MISSION_REQUEST_INT": _mission_request, "MISSION_REQUEST": _mission_request,
                 "MISSION_CLEAR_ALL": _mission_clear_all, "MISSION_SET_CURRENT": _mission_set_current,
                 "COMMAND_LONG": _command, "COMMAND_INT": _command, "SET_MODE": _set_mode_msg,
                 "FILE_TRANSFER_PROTOCOL": _ftp}

    # ------------------------------------------------------------------ events -> STATUSTEXT, ITEM_REACHED
    def _events(self, now_us: int) -> None:
        ap = self.ap
        n = ap.items_reached_total
        if n != self._reached_seen:
            new = min(n - self._reached_seen, len(ap.items_reached))
            for k in range(new, 0, -1):
                _, index = ap.items_reached[-k]
                seq = self.nav_seq[index] if index < len(self.nav_seq) else index
                self._reply(lambda s=seq: self.mav.mission_item_reached_send(s))
                nxt = index + 1
                if nxt < len(self.nav_seq):
                    self.current_seq = self.nav_seq[nxt]
            self._reached_seen = n
        n = ap.mode_changes
        if n != self._mode_seen:
            new = min(n - self._mode_seen, len(ap.mode_log))
            for k in range(new, 0, -1):
                _, old, to, reason = ap.mode_log[-k]
                self._text(SEVERITY_INFO, f"mode {to} ({reason})")
            self._mode_seen = n
        n = ap.notes_total
        if n != self._notes_seen:
            new = min(n - self._notes_seen, len(ap.notes))
            for k in range(new, 0, -1):
                self._text(SEVERITY_WARNING, ap.notes[-k][1])
            self._notes_seen = n
        if ap.failsafe != self._last_failsafe:
            if ap.failsafe:
                self._text(SEVERITY_CRITICAL, f"FAILSAFE {ap.failsafe}")
            else:
                self._text(SEVERITY_INFO, "failsafe cleared")
            self._last_failsafe = ap.failsafe

    # ------------------------------------------------------------------ streams
    def _heartbeat(self, now_us: int) -> None:
        ap = self.ap
        base = mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | mav.MAV_MODE_FLAG_STABILIZE_ENABLED
        if ap.armed:
            base |= mav.MAV_MODE_FLAG_SAFETY_ARMED
        if ap.mode.number == M.MISSION:
            base |= mav.MAV_MODE_FLAG_AUTO_ENABLED
        if ap.mode.number in (M.DEPTH_HOLD, M.ALTITUDE_HOLD):
            base |= mav.MAV_MODE_FLAG_GUIDED_ENABLED
        if ap.failsafe or ap.faults:
            state = mav.MAV_STATE_CRITICAL
        elif ap.sensors.t_depth < 0:
            state = mav.MAV_STATE_BOOT
        elif ap.armed:
            state = mav.MAV_STATE_ACTIVE
        else:
            state = mav.MAV_STATE_STANDBY
        self.mav.heartbeat_send(mav.MAV_TYPE_SUBMARINE, mav.MAV_AUTOPILOT_GENERIC, base,
                                CUSTOM_MODE[ap.mode.number], state)

    def _sys_status(self, now_us: int) -> None:
        ap = self.ap
        s = ap.sensors
        health = SENSORS
        if ap.faults & 1:
            health &= ~(mav.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE | mav.MAV_SYS_STATUS_SENSOR_3D_GYRO)
        if not s.altitude_valid:
            health &= ~mav.MAV_SYS_STATUS_SENSOR_LASER_POSITION
        load = min(int(ap.scheduler.load * 1000), 1000)
        errors = min(s.bad_frames, 0xFFFF)
        self.mav.sys_status_send(SENSORS, SENSORS, health, load, 0xFFFF, -1, int(max(0, min(100, s.battery))),
                                 0, errors, 0, 0, 0, 0)

    def _attitude(self, now_us: int) -> None:
        s = self.ap.sensors
        self.mav.attitude_send(self._boot_ms(), s.roll, s.pitch, s.yaw, s.p, s.q, s.r)

    def _ned_velocity(self) -> tuple[float, float, float]:
        s = self.ap.sensors
        cr, sr = math.cos(s.roll), math.sin(s.roll)
        cp, sp = math.cos(s.pitch), math.sin(s.pitch)
        cy, sy = math.cos(s.yaw), math.sin(s.yaw)
        u, v, w = s.u, s.v, s.w
        vn = cy * cp * u + (cy * sp * sr - sy * cr) * v + (cy * sp * cr + sy * sr) * w
        ve = sy * cp * u + (sy * sp * sr + cy * cr) * v + (sy * sp * cr - cy * sr) * w
        vd = -sp * u + cp * sr * v + cp * cr * w
        return vn, ve, vd

    def _local_position(self, now_us: int) -> None:
        s = self.ap.sensors
        vn, ve, vd = self._ned_velocity()
        self.mav.local_position_ned_send(self._boot_ms(), s.north, s.east, s.depth, vn, ve, vd)

    def _global_position(self, now_us: int) -> None:
        s = self.ap.sensors
        lat, lon = self.origin.to_latlon(s.north, s.east)
        vn, ve, vd = self._ned_velocity()
        alt_mm = int(-s.depth * 1000)
        hdg = int(round(math.degrees(s.yaw) % 360.0 * 100)) % 36000
        self.mav.global_position_int_send(self._boot_ms(), int(round(lat * 1e7)), int(round(lon * 1e7)), alt_mm,
                                          alt_mm, _i16(vn * 100), _i16(ve * 100), _i16(vd * 100), hdg)

    def _vfr_hud(self, now_us: int) -> None:
        ap = self.ap
        s = ap.sensors
        tmax = ap.cfg["thrust"]["max"]
        throttle = int(max(0.0, min(100.0, 100.0 * ap.act.thrust / tmax))) if tmax > 0 else 0
        heading = int(math.degrees(s.yaw) % 360.0)
        self.mav.vfr_hud_send(s.u, math.hypot(s.u, s.v), heading, throttle, -s.depth, -s.z_rate)

    def _scaled_pressure(self, now_us: int) -> None:
        s = self.ap.sensors
        self.mav.scaled_pressure_send(self._boot_ms(), s.pressure / 100.0, 0.0, 0, 0)

    def _distance_sensor(self, now_us: int) -> None:
        s = self.ap.sensors
        max_cm = 20000
        d = int(round(s.altitude_range * 100)) if s.altitude_valid else max_cm + 1
        self.mav.distance_sensor_send(self._boot_ms(), 50, max_cm, min(max(d, 0), 0xFFFF),
                                      mav.MAV_DISTANCE_SENSOR_ULTRASOUND, 0, mav.MAV_SENSOR_ROTATION_PITCH_270, 0)

    def _battery_status(self, now_us: int) -> None:
        s = self.ap.sensors
        volts = [0xFFFF] * 10
        hj = int(min(s.energy_used / 100.0, 2**31 - 1))
        self.mav.battery_status_send(0, mav.MAV_BATTERY_FUNCTION_ALL, mav.MAV_BATTERY_TYPE_LION, 0x7FFF, volts, -1,
                                     -1, hj, int(max(0, min(100, s.battery))))

    def _servo_output(self, now_us: int) -> None:
        ap = self.ap
        lim = ap.ctl.fin_limit
        f = ap.act.fin
        pwm = [_pwm(f[i] / lim) for i in range(6)]
        tmax = ap.cfg["thrust"]["max"]
        pwm.append(_pwm(ap.act.thrust / tmax if tmax > 0 else 0.0))
        self.mav.servo_output_raw_send(now_us & 0xFFFFFFFF, 0, *pwm, 0)

    def _vbs_start(self, now_us: int) -> None:
        self._vbs_one(now_us, 0)
        self._vbs_cursor = 1

    def _vbs_one(self, now_us: int, k: int) -> None:
        ap = self.ap
        s = ap.sensors
        i = k & 1
        tank = ap.vbs.tanks[i]
        q = k >> 1
        if q == 0:
            v = tank.mass
        elif q == 1:
            v = tank.mass_set
        elif q == 2:
            v = s.tank_water[i] * 1000.0
        elif q == 3:
            v = s.tank_p_air[i] / 1000.0
        elif q == 4:
            v = s.tank_p_charge[i] / 1000.0
        elif q == 5:
            v = float(tank.water)
        else:
            v = float(tank.air.state)
        self.mav.named_value_float_send(self._boot_ms(), VBS_NAMES[k].encode("ascii"), v)

    def _mission_current(self, now_us: int) -> None:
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
        self.mav.mission_current_send(self.current_seq, n, state, 0)


def _name(param_id: object) -> str:
    if isinstance(param_id, bytes):
        param_id = param_id.decode("ascii", "replace")
    return str(param_id).rstrip("\0")


def _i16(x: float) -> int:
    return int(max(-32767, min(32767, round(x))))


def _pwm(x: float) -> int:
    """-1..1 -> 1000..2000 us (1500 neutral): planes as a fraction of their limit, thrust of its maximum."""
    return int(round(1500 + 500 * max(-1.0, min(1.0, x))))


def _heading_of(ap: object) -> float | None:
    m = ap.mode
    return getattr(m, "heading", None) if m.number in (M.DEPTH_HOLD, M.ALTITUDE_HOLD) else None


_COMMANDS = {mav.MAV_CMD_COMPONENT_ARM_DISARM: GroundLink._cmd_arm,
             mav.MAV_CMD_DO_SET_MODE: GroundLink._cmd_do_set_mode,
             mav.MAV_CMD_DO_CHANGE_ALTITUDE: GroundLink._cmd_change_altitude,
             mav.MAV_CMD_DO_CHANGE_SPEED: GroundLink._cmd_change_speed,
             mav.MAV_CMD_MISSION_START: GroundLink._cmd_mission_start,
             mav.MAV_CMD_DO_SET_MISSION_CURRENT: GroundLink._cmd_set_current,
             mav.MAV_CMD_SET_MESSAGE_INTERVAL: GroundLink._cmd_set_interval,
             mav.MAV_CMD_REQUEST_MESSAGE: GroundLink._cmd_request_message,
             mav.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES: GroundLink._cmd_capabilities}
