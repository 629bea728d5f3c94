"""Processes seen through /proc (no procps needed), and one the tests start reaped."""

import contextlib
import os
import subprocess
from collections.abc import Iterator


def _ppid_and_state(pid: str) -> tuple[int, str]:
    with open(f"/proc/{pid}/stat", encoding="ascii", errors="replace") as fh:
        fields = fh.read().rsplit(")", 1)[1].split()
    return int(fields[1]), fields[0]


def commands(parent: int | None = None) -> dict[int, list[str]]:
    """Live (not zombie) processes, or only the children of ``parent``: pid -> arguments."""
    out = {}
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            ppid, state = _ppid_and_state(pid)
            if state == "Z" or (parent is not None and ppid != parent):
                continue
            with open(f"/proc/{pid}/cmdline", "rb") as fh:
                out[int(pid)] = fh.read().decode("utf-8", "replace").split("\0")
        except (OSError, IndexError, ValueError):
            pass
    return out


def state(pid: int) -> str:
    """The one-letter scheduler state of ``pid`` (R running, S sleeping, T stopped, ...); "" if gone."""
    try:
        return _ppid_and_state(str(pid))[1]
    except (OSError, IndexError, ValueError):
        return ""


def children(parent: int) -> dict[int, list[str]]:
    """The live children of ``parent``: pid -> arguments."""
    return commands(parent)


def mentioning(text: str) -> list[int]:
    """Live processes with ``text`` in one of their arguments (a run's files, say)."""
    return [pid for pid, args in commands().items() if any(text in a for a in args)]


@contextlib.contextmanager
def reaped(p: subprocess.Popen) -> Iterator[subprocess.Popen]:
    """``p``, killed and reaped on the way out if it is still running (a failed assertion)."""
    try:
        yield p
    finally:
        if p.poll() is None:
            p.kill()
            p.communicate()
