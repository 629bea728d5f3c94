"""The ground link's transport: the MAVLink connection, signing, reading whole datagrams, the
link's bandwidth (a token bucket on the wall clock) and the queue of replies.

Every other part of the link (parameters, mission, commands, streams) sends through ``reply``
and ``text``, which queue a callable sending one message each; the link's run sends the queue
within the tick's budget.
"""

from __future__ import annotations

import hashlib
import os
import stat
import time
from array import array
from collections import deque
from collections.abc import Callable
from functools import partial
from typing import Any

os.environ.setdefault("MAVLINK20", "1")

from pymavlink import mavutil  # noqa: E402
from pymavlink.dialects.v20 import common as mav  # noqa: E402

from autopilot.gcs.signing import SigningGuard  # noqa: E402
from configs import ConfigError  # noqa: E402

# a pymavlink message: its classes are generated at run time and carry no type information
MavMsg = Any

# Messages that may arrive unsigned while signing is on: presence only, they cannot command.
UNSIGNED_OK = (mav.MAVLINK_MSG_ID_HEARTBEAT, mav.MAVLINK_MSG_ID_RADIO_STATUS)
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


def refill(tokens: array, stamp_ns: array, rate_per_ns: float, burst: float, now_ns: int) -> float:
    """A token bucket on the wall clock (one-element arrays: nothing allocated per run): the tokens
    after refilling up to ``now_ns``, at most ``burst``; the caller stores what it spends."""
    t = tokens[0] + (now_ns - stamp_ns[0]) * rate_per_ns
    stamp_ns[0] = now_ns
    return burst if t > burst else t


class Transport:
    """One MAVLink connection of the autopilot, with its reply queue and bandwidth."""

    def __init__(self, ml: dict, endpoint: str, signing_key: bytes | None, signing_state: str | None,
                 stats: dict[str, int], wall_ns: Callable[[], int] = time.monotonic_ns) -> None:
        self.endpoint = endpoint
        self.sysid, self.compid = ml["system_id"], ml["component_id"]
        self.gcs_ids = frozenset(ml["gcs_system_ids"])
        self.stats = stats
        self.wall_ns = wall_ns
        self.max_send = ml["max_sends_per_tick"]
        self.max_recv = ml["max_receives_per_tick"]
        # the link's bandwidth on the wall clock: a token bucket of a quarter second's messages
        self._rate_per_ns = ml["max_msgs_per_s"] * 1e-9
        self._burst = max(float(self.max_send), 0.25 * ml["max_msgs_per_s"])
        # kept in arrays: a float or an int attribute rebound every run would be a block left
        # allocated by the tick (tests/autopilot/test_alloc.py)
        self._tokens = array("d", [self._burst])
        self._tokens_ns = array("q", [wall_ns()])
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
        self.replies: deque[Callable[[], None]] = deque(maxlen=64)   # callables sending one message each
        self._text_id = 0

    def close(self) -> None:
        if self.guard is not None:
            self.guard.save()
        try:
            self.conn.close()
        except OSError:
            pass

    def recv(self) -> MavMsg | None:
        """One message, or None; a UDP link parses whole datagrams (``_recv_udp``)."""
        return self._recv_udp() if self._udp else self.conn.recv_msg()

    def _recv_udp(self) -> MavMsg | None:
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

    def budget(self) -> int:
        """Messages this run may send: the per-tick cap, within what the link carried since."""
        budget = self.max_send
        if self._rate_per_ns:
            # what the link can carry since the last run: replies first, then the parameter list,
            # then the streams (whose samples are skipped, not queued, when there is no room)
            tokens = refill(self._tokens, self._tokens_ns, self._rate_per_ns, self._burst, self.wall_ns())
            if tokens < budget:
                budget = int(tokens)
            self._tokens[0] = tokens
        return budget

    def spent(self, n: int) -> None:
        self.stats["tx"] += n
        if self._rate_per_ns:
            self._tokens[0] -= n

    def reply(self, fn: Callable[[], None]) -> None:
        if len(self.replies) == self.replies.maxlen:
            self.stats["replies_dropped"] += 1       # the oldest goes
        self.replies.append(fn)

    def text(self, severity: int, text: str) -> None:
        """STATUSTEXT; beyond 50 characters in MAVLink 2 chunks (one id, chunk_seq 0, 1, ...)."""
        t = text.encode("ascii", "replace")[:200]
        if len(t) <= 50:
            self.reply(lambda: self.mav.statustext_send(severity, t, 0, 0))
            return
        self._text_id = self._text_id % 65535 + 1
        tid = self._text_id
        for k in range(0, len(t) + 1, 50):          # a text of exactly 100 ends with an empty chunk
            part = t[k:k + 50]
            self.reply(partial(self.mav.statustext_send, severity, part, tid, k // 50))

    def authorised(self, m: MavMsg) -> bool:
        """The sender is one of the ground stations that may command (mavlink.gcs_system_ids)."""
        if m.get_srcSystem() in self.gcs_ids:
            return True
        self.stats["denied_sysid"] += 1
        return False

    def for_us(self, m: MavMsg) -> bool:
        ts = getattr(m, "target_system", 0)
        tc = getattr(m, "target_component", 0)
        return ts in (0, self.sysid) and tc in (0, self.compid, mav.MAV_COMP_ID_ALL)
