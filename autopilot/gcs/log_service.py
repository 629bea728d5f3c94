"""The flight logs over MAVLink: LOG_REQUEST_LIST / LOG_ENTRY, LOG_REQUEST_DATA / LOG_DATA,
LOG_ERASE, LOG_REQUEST_END, as ArduSub serves them (AP_Logger_MAVLinkLogTransfer).

The logs are the flight log's folder: ``NNNNNNNN.BIN`` files, id = N (``--log-dir``); a single
``--log FILE`` is log 1. The log being written is listed at its present size and may be fetched
while the vehicle flies: LOG_DATA goes out in what the link's budget leaves after the replies and
the heartbeat (``send``), 90 bytes a message, never more than the per-tick cap, so a download never
delays a tick's control tasks (the link runs last, after the outputs). Only an authorised station
may list, fetch or erase.
"""

from __future__ import annotations

import os
from functools import partial
from pathlib import Path

from autopilot.gcs.transport import MavMsg, Transport
from autopilot.interfaces import GroundHost

CHUNK = 90                        # LOG_DATA's payload


class LogService:
    """List, send and erase the flight logs."""

    def __init__(self, ap: GroundHost, tr: Transport, stats: dict[str, int]) -> None:
        self.ap = ap
        self.tr = tr
        self.stats = stats
        stats.update(log_lists=0, log_data_sent=0, log_erased=0)
        self._fd = -1
        self._id = 0
        self._ofs = 0
        self._end = 0                  # the byte after the last one requested
        self._buf = bytearray(CHUNK)

    def messages(self) -> dict:
        return {"LOG_REQUEST_LIST": self._list, "LOG_REQUEST_DATA": self._data, "LOG_ERASE": self._erase,
                "LOG_REQUEST_END": self._end_request}

    # ------------------------------------------------------------------ the logs
    def logs(self) -> dict[int, Path]:
        """id -> file of every log there is (none without a flight log)."""
        log = self.ap.flight_log
        if log is None:
            return {}
        p = log.path
        if not (p.stem.isdigit() and p.suffix == ".BIN"):
            return {1: p}
        out = {}
        for f in p.parent.glob("*.BIN"):
            if f.stem.isdigit():
                out[int(f.stem)] = f
        return out

    def _list(self, m: MavMsg) -> None:
        if not self.tr.authorised(m):
            return
        self.stats["log_lists"] += 1
        logs = self.logs()
        ids = sorted(logs)
        last = ids[-1] if ids else 0
        tr = self.tr
        if not ids:
            # ArduPilot's answer to a vehicle with no logs: one entry of id 0
            tr.reply(partial(tr.mav.log_entry_send, 0, 0, 0, 0, 0))
            return
        for i in ids:
            if m.start <= i <= max(m.end, m.start):
                st = logs[i].stat()
                tr.reply(partial(tr.mav.log_entry_send, i, len(ids), last, int(st.st_mtime), st.st_size))

    def _data(self, m: MavMsg) -> None:
        if not self.tr.authorised(m):
            return
        f = self.logs().get(m.id)
        self._close()
        if f is None:
            return
        try:
            self._fd = os.open(f, os.O_RDONLY)
        except OSError:
            return
        self._id, self._ofs = m.id, m.ofs
        size = os.fstat(self._fd).st_size
        self._end = min(size, m.ofs + m.count)      # MAVProxy asks for 0xFFFFFFFF: to the end

    def _erase(self, m: MavMsg) -> None:
        if not self.tr.authorised(m):
            return
        self._close()
        current = self.ap.flight_log.path if self.ap.flight_log is not None else None
        for f in self.logs().values():
            if f != current:                          # the log being written stays
                try:
                    f.unlink()
                    self.stats["log_erased"] += 1
                except OSError:
                    pass

    def _end_request(self, m: MavMsg) -> None:
        if self.tr.authorised(m):
            self._close()

    @property
    def active(self) -> bool:
        """A download is under way."""
        return self._fd >= 0

    def _close(self) -> None:
        if self._fd >= 0:
            os.close(self._fd)
        self._fd = -1

    # ------------------------------------------------------------------ the link's run
    def send(self, budget: int) -> int:
        """LOG_DATA for a download under way, within ``budget`` messages; returns what is left."""
        tr = self.tr
        while budget > 0 and self._fd >= 0:
            n = min(CHUNK, self._end - self._ofs)
            if n <= 0:
                # the end: an empty LOG_DATA at the end offset tells the station the log is whole
                tr.mav.log_data_send(self._id, self._ofs, 0, bytes(CHUNK))
                budget -= 1
                self._close()
                break
            data = os.pread(self._fd, n, self._ofs)
            if not data:
                self._end = self._ofs
                continue
            buf = self._buf
            buf[:len(data)] = data
            buf[len(data):] = bytes(CHUNK - len(data))
            tr.mav.log_data_send(self._id, self._ofs, len(data), bytes(buf))
            self.stats["log_data_sent"] += 1
            self._ofs += len(data)
            budget -= 1
        return budget
