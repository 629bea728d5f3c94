"""MAVLink 2 signing as the specification asks (mavlink.io, "Message signing"), where pymavlink
falls short.

* **The signature first.** pymavlink's ``check_signature`` stores a packet's timestamp for its
  stream *before* it checks the signature: one forged packet with a wrong signature and a
  timestamp near 2^48 on the station's link id locked that station out until a restart. Here the
  timestamp is read, the signature verified, and only then the timestamp compared and stored.
* **Timestamps move forward across restarts.** The specification has the timestamp stored
  persistently and only ever advanced. Without it a captured signed command was accepted by an
  autopilot restarted 8.7 s later (its streams' timestamps were empty again, and a new stream is
  accepted up to a minute behind). The state file holds the vehicle's own timestamp and the last
  timestamp of each stream (link id, system, component) that sent a verified packet; it is
  written atomically, at most once per ``save_period_s`` while it changed, and at close. A
  packet accepted after the last save and before a crash could carry a timestamp up to that
  period beyond the stored one, so on loading every stored value is raised by that period: a
  station whose clock runs with the wall clock is refused for at most that long after a restart
  shorter than it, and a captured packet is refused for good.

The state file is JSON: ``{"version": 1, "timestamp": T, "streams": [[link, sys, comp, T], ...]}``
(T in the specification's 10 us units since 2015-01-01).
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
import time
from collections.abc import Callable
from typing import Any

from autopilot.fileio import write_atomically
from configs import ConfigError

UNITS_PER_S = 100_000                  # the timestamp's unit is 10 us
NEW_STREAM_BEHIND = 60 * UNITS_PER_S   # a new stream may be at most a minute behind (the spec's rule)
MAX_STREAMS = 64                       # streams kept in the state file (the newest ones)


def check_state_file(path: str) -> bool:
    """True if the state file ``path`` exists and is a regular file; False if it does not exist
    (a first start); a ConfigError for anything else (a FIFO would hang the start)."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return False
    except OSError as exc:
        raise ConfigError(path, "--signing-state", f"cannot read: {exc.strerror}") from None
    if not stat.S_ISREG(st.st_mode):
        raise ConfigError(path, "--signing-state", "not a regular file (the autopilot writes it; allowed: a "
                                                   "regular file, or none yet)")
    return True


class SigningGuard:
    """Replaces the ``check_signature`` of the pymavlink ``MAVLink`` object ``mav`` (whose
    ``signing.secret_key`` is set) and keeps its timestamps in ``state_path`` (None: not kept,
    as pymavlink does)."""

    def __init__(self, mav: Any, state_path: str | None, save_period_s: float = 1.0,
                 wall: Callable[[], float] = time.monotonic) -> None:
        self.mav = mav
        self.signing = mav.signing
        self.path = state_path
        self.period = save_period_s
        self.wall = wall
        self.stats = {"verified": 0, "forged": 0, "replayed": 0, "stale_new_stream": 0, "saves": 0,
                      "save_errors": 0}
        self._dirty = False
        self._saved_at = wall()
        if state_path:
            self._load(state_path)
        mav.check_signature = self.check

    # ------------------------------------------------------------------ state file
    def _load(self, path: str) -> None:
        if not check_state_file(path):
            return                                  # first start: nothing to carry forward
        try:
            with open(path, encoding="utf-8") as fh:
                doc = json.load(fh)
            if doc.get("version") != 1:
                raise ValueError(f"version {doc.get('version')!r}, expected 1")
            own = int(doc["timestamp"])
            streams = [(int(a), int(b), int(c), int(t)) for a, b, c, t in doc["streams"]]
            if own < 0 or any(t < 0 or not (0 <= a <= 255 and 0 <= b <= 255 and 0 <= c <= 255)
                              for a, b, c, t in streams):
                raise ValueError("a negative timestamp or an id outside 0..255")
        except (OSError, UnicodeDecodeError, ValueError, KeyError, TypeError) as exc:
            raise ConfigError(path, "--signing-state",
                              f"not a signing state file ({exc}); it is written by the autopilot: "
                              f"restore it from a backup, or delete it knowing that signed packets "
                              f"captured before can then be replayed") from None
        margin = int(self.period * UNITS_PER_S) + 1
        sig = self.signing
        sig.timestamp = max(sig.timestamp, own + margin)
        for a, b, c, t in streams:
            sig.stream_timestamps[(a, b, c)] = t + margin

    def save(self) -> None:
        """Write the state now (atomically); a failure is counted, never raised: the link flies on."""
        if not self.path:
            return
        sig = self.signing
        streams = sorted(sig.stream_timestamps.items(), key=lambda kv: kv[1], reverse=True)[:MAX_STREAMS]
        doc = {"version": 1, "timestamp": int(sig.timestamp),
               "streams": [[a, b, c, int(t)] for (a, b, c), t in streams]}
        try:
            write_atomically(self.path, json.dumps(doc) + "\n")
            self.stats["saves"] += 1
            self._dirty = False
        except OSError:
            self.stats["save_errors"] += 1
        self._saved_at = self.wall()

    def maybe_save(self) -> None:
        """Outside the tick: save if something changed and the last save is a period old."""
        if self._dirty and self.wall() - self._saved_at >= self.period:
            self.save()

    # ------------------------------------------------------------------ the check
    def check(self, msgbuf: bytearray, src_system: int, src_component: int) -> bool:
        sig = self.signing
        tlow, thigh = self.mav.mav_sign_unpacker.unpack(msgbuf[-12:-6])
        timestamp = tlow + (thigh << 32)
        link_id = msgbuf[-13]
        h = hashlib.new("sha256")
        h.update(sig.secret_key)
        h.update(msgbuf[:-6])
        if h.digest()[:6] != msgbuf[-6:]:
            self.stats["forged"] += 1
            return False                             # nothing of a forged packet is kept
        key = (link_id, src_system, src_component)
        last = sig.stream_timestamps.get(key)
        if last is not None:
            if timestamp <= last:
                self.stats["replayed"] += 1
                return False
        elif timestamp + NEW_STREAM_BEHIND < sig.timestamp:
            self.stats["stale_new_stream"] += 1
            return False
        sig.stream_timestamps[key] = timestamp
        if timestamp > sig.timestamp:
            sig.timestamp = timestamp
        self.stats["verified"] += 1
        self._dirty = True
        return True
