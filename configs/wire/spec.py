"""One bus spec string chooses the bus everywhere (CLI, configs, environment).

    socketcan:vcan0                 kernel SocketCAN (vcan or a real interface)
    socketcand:HOST:PORT[/CHANNEL]  the socketcand protocol (the project's software bus, or the real daemon)
    auvbus:HOST:PORT[/CHANNEL]      the software bus' fast binary protocol (python-can plugin of this project)
    auvbus:/PATH[#CHANNEL]          the same over a Unix socket (lowest latency on one machine)
    auvpair:/PATH                   two nodes and no broker: the first listens on PATH, the second joins
    virtual:NAME                    python-can's in-process virtual bus
    slcan:/dev/ttyACM0@500000       any other python-can interface: IFACE:CHANNEL[@BITRATE]
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import argparse
    from collections.abc import Callable

FORMS = ("socketcan:IFACE", "socketcand:HOST:PORT[/CHANNEL]", "auvbus:HOST:PORT[/CHANNEL]", "auvbus:/PATH",
         "auvpair:/PATH", "virtual:NAME",
         "IFACE:CHANNEL[@BITRATE]")
ENV_VAR = "AUV_BUS"


class BusSpecError(ValueError):
    """A bus spec string is malformed, or names a bus that cannot be opened."""


def _host_port(spec: str, rest: str) -> tuple[str, int, str]:
    channel = "vcan0"
    if "/" in rest:
        rest, channel = rest.split("/", 1)
    host, sep, port = rest.rpartition(":")
    if not sep or not host:
        raise BusSpecError(f"bus spec {spec!r}: expected HOST:PORT after the interface; allowed: {', '.join(FORMS)}")
    host = host.strip("[]")
    try:
        p = int(port)
    except ValueError:
        raise BusSpecError(f"bus spec {spec!r}: port {port!r} is not a number") from None
    if not 0 < p < 65536:
        raise BusSpecError(f"bus spec {spec!r}: port {p} out of range 1..65535")
    return host, p, channel


def parse(spec: str) -> dict:
    """The python-can keyword arguments for ``spec`` (``interface``, ``channel``, ...)."""
    if not isinstance(spec, str) or ":" not in spec:
        raise BusSpecError(f"bus spec {spec!r}: expected INTERFACE:..., one of {', '.join(FORMS)}")
    iface, rest = spec.split(":", 1)
    if not iface or not rest:
        raise BusSpecError(f"bus spec {spec!r}: empty interface or channel; allowed: {', '.join(FORMS)}")
    if iface == "auvbus" and rest.startswith("/"):
        path, _, channel = rest.partition("#")
        return {"interface": "auvbus", "path": path, "channel": channel or "vcan0"}
    if iface == "auvpair":
        if not rest.startswith("/"):
            raise BusSpecError(f"bus spec {spec!r}: auvpair takes an absolute socket path (auvpair:/PATH)")
        return {"interface": "auvpair", "path": rest}
    if iface in ("socketcand", "auvbus"):
        host, port, channel = _host_port(spec, rest)
        net: dict = {"interface": iface, "host": host, "port": port, "channel": channel}
        if iface == "socketcand":
            net["tcp_tune"] = True
        return net
    if iface == "virtual":
        return {"interface": "virtual", "channel": rest}
    if iface == "socketcan":
        return {"interface": "socketcan", "channel": rest}
    kw: dict = {"interface": iface}
    if "@" in rest:
        rest, rate = rest.rsplit("@", 1)
        try:
            kw["bitrate"] = int(rate)
        except ValueError:
            raise BusSpecError(f"bus spec {spec!r}: bitrate {rate!r} is not a number") from None
    kw["channel"] = rest
    return kw


# A SocketCAN socket's receive buffer. Linux's default (net.core.rmem_default, 212992 bytes) holds
# about 250 CAN frames (each costs a ~850-byte skb): a lockstep step's burst of a few hundred frames,
# or a reader a few milliseconds late, loses frames (half of a 500-frame burst over vcan0). 1 MiB
# (the kernel doubles it) holds ~2400. python-can leaves the default, so open_bus sets it.
SOCKETCAN_RCVBUF = 1 << 20


def _grow_rcvbuf(sock, want: int) -> int:  # noqa: ANN001 - a socket.socket
    """Ask for ``want`` bytes of receive buffer: SO_RCVBUFFORCE (CAP_NET_ADMIN) past net.core.rmem_max,
    else SO_RCVBUF (capped at rmem_max). Returns what the kernel granted (its doubled figure)."""
    import socket

    force = getattr(socket, "SO_RCVBUFFORCE", 33)
    try:
        sock.setsockopt(socket.SOL_SOCKET, force, want)
    except OSError:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, want)
    return int(sock.getsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF))


def open_bus(spec: str, **extra: object):  # noqa: ANN201 - returns can.BusABC
    """Open the python-can bus that ``spec`` names (a SocketCAN socket with SOCKETCAN_RCVBUF of
    receive buffer, where the kernel grants it; ``bus.rcvbuf`` says what it granted)."""
    import can

    kw = parse(spec)
    kw.update(extra)
    try:
        bus = can.Bus(**kw)
    except (can.CanError, OSError) as exc:
        # a well-formed spec of a bus nobody serves (a broker not started, no such interface)
        raise BusSpecError(f"bus {spec!r} cannot be opened: {exc}") from None
    sock = getattr(bus, "socket", None) if kw["interface"] == "socketcan" else None
    if sock is not None:
        bus.rcvbuf = _grow_rcvbuf(sock, SOCKETCAN_RCVBUF)  # type: ignore[attr-defined]
    return bus


def default_spec() -> str:
    """The bus from $AUV_BUS, else the software bus on its default loopback port."""
    return os.environ.get(ENV_VAR, "auvbus:127.0.0.1:29537")


def add_spin_argument(parser: argparse.ArgumentParser) -> None:
    """``--spin-us``, the same on the plant node and the autopilot."""
    parser.add_argument("--spin-us", type=int, default=None, metavar="US",
                        help="lockstep: poll this long for the other node's answer before sleeping (default: "
                             "LOCKSTEP_SPIN_S of configs/wire/ports.py; 0 where every core is busy, as in sil "
                             "regress: the poll then takes a core another run needs)")


def check_lockstep_arguments(args: argparse.Namespace) -> None:
    """``--timeout``, ``--start-timeout`` and ``--spin-us`` of a lockstep node, or ConfigError (exit 2)."""
    import math

    from configs import ConfigError

    for flag, value in (("--timeout", args.timeout), ("--start-timeout", args.start_timeout)):
        if not (value > 0 and math.isfinite(value)):
            raise ConfigError("command line", flag, f"{value} s: allowed a finite number of seconds above 0")
    spin = args.spin_us
    if spin is not None and not 0 <= spin <= 100_000:
        raise ConfigError("command line", "--spin-us", f"{spin} us: allowed 0 (sleep at once) to 100000 us")


def catch_stop_signals(handler: Callable[[int, object], None]) -> None:
    """SIGTERM and SIGINT to ``handler`` (a node's clean stop: its files written, its bus told). A
    SIGINT this process was started ignoring stays ignored, as Python's own Ctrl-C handler leaves
    it: a background job of a shell script and ``nohup`` ignore SIGINT, and a node of such a job
    must not stop alone on a Ctrl-C meant for the foreground while its harness flies on."""
    import signal

    signal.signal(signal.SIGTERM, handler)
    if signal.getsignal(signal.SIGINT) is not signal.SIG_IGN:
        signal.signal(signal.SIGINT, handler)
