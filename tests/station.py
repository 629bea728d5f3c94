"""A pymavlink ground station on loopback that listens while a command runs (the SIL streaming to it)."""

import os
import subprocess
import time

os.environ.setdefault("MAVLINK20", "1")
from pymavlink import mavutil  # noqa: E402


def listen_while(argv_for_port, cwd, timeout=90.0):
    """Start ``argv_for_port(port)`` with a station listening on 127.0.0.1:port; collect what it
    hears until the command exits. Returns (exit status, its output, [(monotonic time, message)])."""
    gcs = mavutil.mavlink_connection("udpin:127.0.0.1:0", source_system=255, dialect="common")
    port = gcs.port.getsockname()[1]
    p = subprocess.Popen(argv_for_port(port), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=cwd)
    got = []
    try:
        end = time.monotonic() + timeout
        while p.poll() is None and time.monotonic() < end:
            m = gcs.recv_match(blocking=True, timeout=0.5)
            if m is not None:
                got.append((time.monotonic(), m))
        out = p.communicate(timeout=30)[0]
    finally:
        if p.poll() is None:
            p.kill()
            p.wait(10)
        gcs.close()
    return p.returncode, out, got
