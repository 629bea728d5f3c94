"""The software CAN bus for machines without kernel CAN: a loopback broker.

Two listeners share one bus per channel name:

* the **socketcand** protocol (rawmode), so python-can's own ``socketcand`` interface and any
  socketcand client can join (``socketcand:127.0.0.1:29536``);
* the **auvbus** binary protocol of :mod:`sil.bus.client` (``auvbus:127.0.0.1:29537``): fixed
  16-byte records, forwarded without parsing, for the lockstep speed the SIL needs.

A frame from one client goes to every other client on its channel, in order, never back to its
sender. Output is bounded per client and in total: a client that does not read loses frames
(counted) instead of growing the broker's memory. A client that has gone away is still read to its end
of file: what it sent before closing (a simulator's last "stopped" heartbeat) is forwarded even
when a send to it failed first. Binds to loopback only unless told otherwise.
"""

from __future__ import annotations

import argparse
import selectors
import signal
import socket
import struct
import sys
import time

ACCEPT_PAUSE_S = 0.2          # a listener rests this long after a failed accept (no descriptors left)
RECORD = struct.Struct("<IBB2x8s")   # id (bit 31: extended), flags, dlc, pad, data
REC_LEN = RECORD.size
HELLO = b"AUVB"
FLAG_EXT, FLAG_RTR, FLAG_ERR = 1, 2, 4
MAX_PENDING = 1024 * 1024            # bytes queued for one client that does not read (65 536 binary records)
BEHIND = 16 * 1024                   # a client with this much queued is behind: the total cap drops for it
                                      #   (so the total is at most MAX_TOTAL_PENDING + clients x BEHIND)
MAX_TOTAL_PENDING = 32 * 1024 * 1024  # ... and for all of them together: 300 idle clients grew the broker to
                                      #   1.2 GB at 4 MB each, and slowed lockstep from 46x to 5x


class _Client:
    __slots__ = ("sock", "kind", "channel", "inbuf", "out", "state", "name", "dropped", "frames_in", "frames_out",
                 "want_write")

    def __init__(self, sock: socket.socket, kind: str, name: str) -> None:
        self.sock = sock
        self.kind = kind          # "bin" or "scd"
        self.channel: str | None = None
        self.inbuf = bytearray()
        self.out = bytearray()
        self.state = "hello"
        self.name = name
        self.dropped = 0
        self.frames_in = 0
        self.frames_out = 0
        self.want_write = False


def _scd_frame(rec: bytes) -> bytes:
    fid, flags, dlc, data = RECORD.unpack(rec)
    ext = flags & FLAG_EXT
    t = time.time()
    ids = f"{fid & 0x1FFFFFFF:08X}" if ext else f"{fid & 0x7FF:03X}"
    return f"< frame {ids} {int(t)}.{int((t % 1) * 1e6):06d} {data[:dlc].hex().upper()} >".encode()


class Broker:
    """Select-loop broker; ``serve_forever`` runs until ``stop()`` or a signal."""

    def __init__(self, host: str = "127.0.0.1", scd_port: int = 29536, bin_port: int = 29537,
                 unix_path: str | None = None, max_pending: int = MAX_PENDING,
                 max_total_pending: int = MAX_TOTAL_PENDING) -> None:
        self.sel = selectors.DefaultSelector()
        self.max_pending = max_pending
        self.max_total = max_total_pending
        self.pending = 0                 # bytes queued for all clients
        self.listeners = []
        self.unix_path = unix_path
        if unix_path:
            import os

            if os.path.exists(unix_path):
                os.unlink(unix_path)
            us = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            us.bind(unix_path)
            us.listen(64)
            us.setblocking(False)
            self.sel.register(us, selectors.EVENT_READ, ("listen", "bin"))
            self.listeners.append(us)
        for port, kind in ((scd_port, "scd"), (bin_port, "bin")):
            if port is None or port < 0:
                continue
            fam = socket.AF_INET6 if ":" in host else socket.AF_INET
            ls = socket.socket(fam, socket.SOCK_STREAM)
            ls.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            ls.bind((host, port))
            ls.listen(64)
            ls.setblocking(False)
            self.sel.register(ls, selectors.EVENT_READ, ("listen", kind))
            self.listeners.append(ls)
        self.ports = {("unix" if ls.family == socket.AF_UNIX else self.sel.get_key(ls).data[1]):
                      (ls.getsockname() if ls.family == socket.AF_UNIX else ls.getsockname()[1])
                      for ls in self.listeners}
        self.channels: dict[str, list[_Client]] = {}
        self.running = False
        self.forwarded = 0
        self.dropped = 0
        self.bad_input = 0
        self.accept_errors = 0
        self._paused: list = []          # listeners resting after a failed accept: (sock, kind, until)
        self._rbuf = bytearray(262144)
        self._rview = memoryview(self._rbuf)

    # -------------------------------------------------------------- plumbing
    def _accept(self, ls: socket.socket, kind: str) -> None:
        try:
            sock, addr = ls.accept()
        except (BlockingIOError, InterruptedError):
            return
        except OSError:
            # out of descriptors (EMFILE, ENFILE) or memory: refuse this one, counted, and stop
            # listening for a moment (the pending connection would wake the loop at once again)
            self.accept_errors += 1
            self._paused.append((ls, kind, time.monotonic() + ACCEPT_PAUSE_S))
            try:
                self.sel.unregister(ls)
            except (KeyError, ValueError):
                pass
            return
        sock.setblocking(False)
        if sock.family in (socket.AF_INET, socket.AF_INET6):
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        c = _Client(sock, kind, f"{kind}:{addr}")
        self.sel.register(sock, selectors.EVENT_READ, ("client", c))
        if kind == "scd":
            self._queue(c, b"< hi >")

    def _queue(self, c: _Client, data: bytes) -> None:
        n = len(data)
        q = len(c.out)
        # the total cap drops only for clients that are behind (a reader keeps its queue near
        # empty), so idle clients cannot starve the ones that read
        if q + n > self.max_pending or (self.pending + n > self.max_total and q >= BEHIND):
            c.dropped += 1
            self.dropped += 1
            return
        was_empty = not c.out
        c.out += data
        self.pending += n
        if was_empty:
            self._flush(c)

    def _flush(self, c: _Client) -> None:
        try:
            n = c.sock.send(c.out)
            del c.out[:n]
            self.pending -= n
        except (BlockingIOError, InterruptedError):
            pass
        except OSError:
            # the peer is gone (EPIPE, ECONNRESET): send it nothing more, but read what it sent
            # before it went, to its end of file; closing now would drop those frames unread
            self.pending -= len(c.out)
            c.out.clear()
            if c.state != "open":
                self._close(c)
                return
            c.state = "closing"
        want = bool(c.out)
        if want != c.want_write:      # touch the selector only when write interest changes
            c.want_write = want
            events = selectors.EVENT_READ | (selectors.EVENT_WRITE if want else 0)
            try:
                self.sel.modify(c.sock, events, ("client", c))
            except (KeyError, ValueError):
                pass

    def _close(self, c: _Client) -> None:
        self.pending -= len(c.out)
        c.out.clear()
        try:
            self.sel.unregister(c.sock)
        except (KeyError, ValueError):
            pass
        c.sock.close()
        if c.channel is not None and c in self.channels.get(c.channel, []):
            self.channels[c.channel].remove(c)

    def _join(self, c: _Client, channel: str) -> None:
        c.channel = channel
        self.channels.setdefault(channel, []).append(c)

    def _broadcast(self, src: _Client, records: bytes) -> None:
        n = len(records) // REC_LEN
        src.frames_in += n
        scd_text = None
        for c in self.channels.get(src.channel, ()):
            if c is src or c.state != "open":
                continue
            if c.kind == "bin":
                self._queue(c, records)
            else:
                if scd_text is None:
                    scd_text = b"".join(_scd_frame(records[i:i + REC_LEN]) for i in range(0, len(records), REC_LEN))
                self._queue(c, scd_text)
            c.frames_out += n
            self.forwarded += n

    # -------------------------------------------------------------- protocols
    def _on_bin(self, c: _Client) -> None:
        buf = c.inbuf
        if c.state == "hello":
            if len(buf) < 6:
                return
            if bytes(buf[:4]) != HELLO:
                self.bad_input += 1
                self._close(c)
                return
            n = buf[5]
            if len(buf) < 6 + n:
                return
            self._join(c, buf[6:6 + n].decode("ascii", "replace") or "vcan0")
            del buf[:6 + n]
            c.state = "open"
            self._queue(c, HELLO + b"\x01")
        whole = (len(buf) // REC_LEN) * REC_LEN
        if whole:
            self._broadcast(c, bytes(buf[:whole]))
            del buf[:whole]

    def _on_scd(self, c: _Client) -> None:
        buf = c.inbuf
        while True:
            start = buf.find(b"<")
            if start < 0:
                buf.clear()
                return
            end = buf.find(b">", start)
            if end < 0:
                if len(buf) - start > 512:
                    self.bad_input += 1
                    buf.clear()
                else:
                    del buf[:start]
                return
            cmd = bytes(buf[start + 1:end]).decode("ascii", "replace").split()
            del buf[:end + 1]
            self._scd_command(c, cmd)

    def _scd_command(self, c: _Client, cmd: list[str]) -> None:
        if not cmd:
            self.bad_input += 1
            return
        op = cmd[0]
        if op == "open" and len(cmd) == 2 and c.channel is None:
            self._join(c, cmd[1])
            self._queue(c, b"< ok >")
        elif op == "rawmode" and c.channel is not None:
            c.state = "open"
            self._queue(c, b"< ok >")
        elif op == "send" and c.state in ("open", "closing") and len(cmd) >= 3:
            try:
                ids, dlc = cmd[1], int(cmd[2], 16)
                fid = int(ids, 16)
                ext = len(ids) > 3
                data = bytes(int(b, 16) for b in cmd[3:3 + dlc])
                # a CAN id is 11 bits (3 hex digits) or 29 (extended); a sign, a longer id or a byte
                # over 0xFF is not a frame (a struct.error here used to take the whole bus down)
                if not (0 <= dlc <= 8 and len(data) == dlc and 0 <= fid <= (0x1FFFFFFF if ext else 0x7FF)
                        and ids.isalnum() and all(b.isalnum() for b in cmd[3:3 + dlc])):
                    raise ValueError
            except ValueError:
                self.bad_input += 1
                return
            self._broadcast(c, RECORD.pack(fid, FLAG_EXT if ext else 0, dlc, data))
        elif op in ("echo",):
            self._queue(c, b"< echo >")
        else:
            self.bad_input += 1
            self._queue(c, b"< error >")

    # -------------------------------------------------------------- loop
    def serve_forever(self, poll_s: float = 0.2) -> None:
        self.running = True
        while self.running:
            self.poll_once(poll_s)
        self.close()

    def poll_once(self, timeout_s: float) -> int:
        """One pass of the loop: accept, write and read what is ready; returns the events handled."""
        if self._paused:
            now = time.monotonic()
            for item in [p for p in self._paused if p[2] <= now]:
                self._paused.remove(item)
                self.sel.register(item[0], selectors.EVENT_READ, ("listen", item[1]))
            if self._paused:
                timeout_s = min(timeout_s, max(0.0, min(p[2] for p in self._paused) - now))
        events_seen = self.sel.select(timeout_s)
        for key, events in events_seen:
            tag, obj = key.data
            if tag == "listen":
                self._accept(key.fileobj, obj)
                continue
            c = obj
            if events & selectors.EVENT_WRITE and c.out:
                self._flush(c)
            if events & selectors.EVENT_READ:
                self.on_readable(c)
        return len(events_seen)

    def on_readable(self, c: _Client) -> None:
        """Read what ``c`` sent and forward it; end of file (or a reset) closes it."""
        rbuf, rview = self._rbuf, self._rview
        try:
            n = c.sock.recv_into(rbuf)
        except (BlockingIOError, InterruptedError):
            return
        except OSError:
            n = 0
        if not n:
            self._close(c)
            return
        c.inbuf += rview[:n]
        if c.kind == "bin":
            self._on_bin(c)
        else:
            self._on_scd(c)

    def stop(self) -> None:
        self.running = False

    def close(self) -> None:
        for clients in list(self.channels.values()):
            for c in list(clients):
                self._close(c)
        for ls in self.listeners:
            try:
                self.sel.unregister(ls)
            except (KeyError, ValueError):
                pass
            ls.close()
        self.listeners = []
        if self.unix_path:
            import os

            try:
                os.unlink(self.unix_path)
            except OSError:
                pass


def main(argv: list[str] | None = None) -> int:
    from configs import command_name

    ap = argparse.ArgumentParser(prog=command_name("python -m sil bus"),
                                 description="software CAN bus (loopback broker)")
    ap.add_argument("--host", default="127.0.0.1", help="address to bind (loopback by default)")
    ap.add_argument("--socketcand-port", type=int, default=29536, help="socketcand protocol port (-1: off)")
    ap.add_argument("--auvbus-port", type=int, default=29537, help="binary protocol port (-1: off)")
    ap.add_argument("--auvbus-unix", default=None, help="also serve the binary protocol on this Unix socket path")
    ap.add_argument("--ready-file", default=None, help="write the bound ports here once listening")
    args = ap.parse_args(argv)
    try:
        broker = Broker(args.host, args.socketcand_port, args.auvbus_port, args.auvbus_unix)
    except OSError as exc:
        print(f"software bus: cannot listen on {args.host}: {exc}", file=sys.stderr)
        return 2

    def _stop(*_: object) -> None:
        broker.stop()

    signal.signal(signal.SIGTERM, _stop)
    signal.signal(signal.SIGINT, _stop)
    names = {"scd": "socketcand", "bin": "auvbus", "unix": "unix"}
    msg = f"software bus on {args.host}: " + ", ".join(f"{names[k]} {p}" for k, p in broker.ports.items())
    print(msg, flush=True)
    if args.ready_file:
        with open(args.ready_file, "w", encoding="ascii") as fh:
            fh.write(" ".join(f"{names[k]}={p}" for k, p in broker.ports.items()) + "\n")
    broker.serve_forever()
    print(f"software bus stopped: {broker.forwarded} frames forwarded, {broker.dropped} dropped, "
          f"{broker.bad_input} bad inputs", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
