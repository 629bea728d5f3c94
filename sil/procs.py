"""Child processes of the harness: the software bus, the plant node, the autopilot.

Everything started here is torn down by ``ProcessGroup.close()`` (terminate, wait, kill), also
when the caller fails; each child's output goes to a file so its last lines can be reported.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from sil.forkserver import ForkedProcess, ForkServer


class ChildFailed(RuntimeError):
    """A child process failed; ``status`` is its exit status where it exited (2: it refused its
    configuration, which the harness passes on as its own exit status 2); ``sim_s``: how far the
    scenario had been simulated, where known."""

    def __init__(self, message: str, status: int | None = None, sim_s: float | None = None) -> None:
        super().__init__(message)
        self.status = status
        self.sim_s = sim_s


# Run first in each Python child: ask the kernel for SIGTERM when the harness dies (even by kill -9,
# which no handler of ours sees), then become the real command. prctl(PR_SET_PDEATHSIG) survives
# the exec; a parent already gone before the request is caught by the getppid check.
_DIE_WITH_PARENT = (
    "import ctypes, os, signal, sys\n"
    "if ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM) == 0 and os.getppid() != PARENT:\n"
    "    sys.exit(1)\n"
    "os.execv(sys.executable, [sys.executable] + sys.argv[1:])\n")


def _with_parent_watch(argv: list[str]) -> list[str]:
    if sys.platform != "linux" or not argv or argv[0] != sys.executable:
        return argv
    # -S: the watch itself needs only the standard library, not site-packages (~15 ms of a start)
    return [sys.executable, "-S", "-c", _DIE_WITH_PARENT.replace("PARENT", str(os.getpid())), *argv[1:]]


_fork_server: object = None          # sil.forkserver.ForkServer once started; False if it could not start


def fork_server() -> ForkServer | None:
    """This process' fork server (sil/forkserver.py), started at the first call; None where it
    cannot run (not Linux, or it failed to start: said once on stderr, and children are started
    by ``Popen`` as without it)."""
    global _fork_server
    if _fork_server is None:
        if sys.platform != "linux":
            _fork_server = False
        else:
            import atexit

            from sil.forkserver import ForkServer

            try:
                _fork_server = ForkServer()
                atexit.register(_fork_server.close)
            except OSError as exc:
                print(f"sil: no fork server ({exc}): each node starts its own interpreter", file=sys.stderr)
                _fork_server = False
    return _fork_server or None


def close_fork_server() -> None:
    """Stop this process' fork server if it runs (its children get SIGTERM); the next
    ``fork_server()`` starts another."""
    global _fork_server
    fs, _fork_server = _fork_server, None
    if fs:
        import atexit

        atexit.unregister(fs.close)
        fs.close()


class Child:
    def __init__(self, name: str, argv: list[str], log_dir: Path, env: dict | None = None,
                 fork: ForkServer | None = None) -> None:
        self.name = name
        self.argv = argv
        self.out_path = log_dir / f"{name}.out"
        self.err_path = log_dir / f"{name}.err"
        self._out = open(self.out_path, "w", encoding="utf-8")  # noqa: SIM115 - closed in close()
        self._err = open(self.err_path, "w", encoding="utf-8")  # noqa: SIM115
        e = dict(os.environ)
        e.update(env or {})
        self.proc: subprocess.Popen | ForkedProcess
        if fork is not None and fork.serves(argv, e):
            self.proc = fork.start(argv, os.getcwd(), self._out.fileno(), self._err.fileno(), e)
        else:
            self.proc = subprocess.Popen(_with_parent_watch(argv), stdout=self._out, stderr=self._err,
                                         stdin=subprocess.DEVNULL, env=e)

    def poll(self) -> int | None:
        return self.proc.poll()

    def wait(self, timeout: float | None = None) -> int:
        return self.proc.wait(timeout)

    def tail(self, n: int = 20) -> str:
        self._out.flush()
        self._err.flush()
        lines = []
        for p in (self.out_path, self.err_path):
            try:
                lines += p.read_text(encoding="utf-8", errors="replace").splitlines()[-n:]
            except OSError:
                pass
        return "\n".join(lines[-n:])

    def stdout_text(self) -> str:
        try:
            return self.out_path.read_text(encoding="utf-8", errors="replace")
        except OSError:
            return ""

    def stdout_json(self) -> dict | None:
        """The last line of stdout parsed as JSON (the plant's summary)."""
        try:
            lines = self.out_path.read_text(encoding="utf-8").strip().splitlines()
            return json.loads(lines[-1]) if lines else None
        except (OSError, ValueError):
            return None

    def close(self, grace_s: float = 3.0) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(grace_s)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._out.close()
        self._err.close()


def out_dir(arg: str, prog: str, option: str = "--out") -> Path | None:
    """Create the folder ``arg`` given as ``option``; None (and the reason on stderr) when it cannot be made."""
    out = Path(arg)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        why = "a file of that name is in the way" if out.exists() and not out.is_dir() else exc.strerror
        print(f"{prog}: {option} {arg}: cannot make the folder: {why}", file=sys.stderr)
        return None
    return out


# --bus broker (sil run, sil regress): a software bus of the run's own, which other clients may join
BROKER = "broker"


def bus_reachable(spec: str | None, prog: str, option: str = "--bus") -> bool:
    """Open and close the bus ``spec`` once, before any child starts; False (and why, on stderr)
    when it cannot be opened (a broker nobody started, no such interface). None or BROKER: ours
    to start."""
    if spec is None or spec == BROKER:
        return True
    from configs.wire import BusSpecError, open_bus, parse

    # the software bus' client retries its connect for 10 s (a node started before its broker);
    # here the broker is the user's and should be up already: 2 s
    extra = {"connect_timeout": 2.0} if parse(spec)["interface"] == "auvbus" else {}
    try:
        open_bus(spec, **extra).shutdown()
    except BusSpecError as exc:
        print(f"{prog}: {option} {spec}: {exc}", file=sys.stderr)
        return False
    return True


def channel_of(spec: str, channel: str) -> str:
    """The same software bus, another channel of it (``auvbus:/PATH#CH``, ``auvbus:HOST:PORT/CH``,
    ``socketcand:HOST:PORT/CH``): the broker keeps one bus per channel name."""
    iface, rest = spec.split(":", 1)
    if iface == "auvbus" and rest.startswith("/"):
        return f"auvbus:{rest.partition('#')[0]}#{channel}"
    return f"{iface}:{rest.partition('/')[0]}/{channel}"


def sigterm_as_interrupt() -> None:
    """Make SIGTERM unwind like Ctrl-C, so that a harness stopped by its parent (CI, a test, a
    supervisor) still reaps its children in its ``finally`` / ``with ProcessGroup``."""
    import signal

    def _raise(signum: int, frame: object) -> None:
        raise KeyboardInterrupt(f"signal {signum}")

    signal.signal(signal.SIGTERM, _raise)


PROFILE_ENV = "AUV_PROFILE_DIR"


class ProcessGroup:
    """Starts children and guarantees they are all reaped."""

    def __init__(self, log_dir: str | Path | None = None, fork: bool = False) -> None:
        """``fork``: start the nodes (``python -m`` of sil.apnode, plant_sim, autopilot) from this
        process' fork server (sil/forkserver.py) instead of a fresh interpreter each: ~0.3-0.45 s
        of CPU less a node (sil regress)."""
        self._fork = fork
        self._tmp = None
        if log_dir is None:
            self._tmp = tempfile.TemporaryDirectory(prefix="auv-sil-")
            log_dir = self._tmp.name
        self.log_dir = Path(log_dir).resolve()
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.children: list[Child] = []
        self._sock_dir: tempfile.TemporaryDirectory | None = None

    def start(self, name: str, argv: list[str], env: dict | None = None) -> Child:
        """Start ``argv`` as the child ``name``. With ``$AUV_PROFILE_DIR`` set, a Python child
        (``python -m MODULE``) runs under cProfile and writes ``DIR/NAME.prof`` when it exits (how
        docs/performance.md's two-process profiles are taken)."""
        prof = os.environ.get(PROFILE_ENV)
        if prof and len(argv) > 2 and argv[0] == sys.executable and argv[1] == "-m":
            Path(prof).mkdir(parents=True, exist_ok=True)
            argv = [argv[0], "-m", "cProfile", "-o", str(Path(prof) / f"{name}.prof"), *argv[1:]]
        c = Child(name, argv, self.log_dir, env, fork_server() if self._fork else None)
        self.children.append(c)
        return c

    def pair_spec(self, name: str = "pair") -> str:
        """A two-node bus with no broker (``auvpair:``, sil/bus/client.AuvPair) for a plant and an
        autopilot of this group: a socket path in the group's short temporary folder, one per
        ``name``. A third node (a HIL bridge, a sniffer) needs ``start_bus``."""
        if self._sock_dir is None:
            self._sock_dir = tempfile.TemporaryDirectory(prefix="auvbus-")
        return f"auvpair:{Path(self._sock_dir.name) / (name + '.pair')}"

    def start_bus(self, host: str = "127.0.0.1", name: str = "bus") -> tuple[Child, dict]:
        """Start the software bus on free loopback ports and a Unix socket in a short temporary
        folder; returns it and {'socketcand': port, 'auvbus': port, 'unix': path}. ``name`` tells
        two buses of one group apart (the HIL bridge joins two)."""
        ready = self.log_dir / f"{name}.ready"
        if ready.exists():
            ready.unlink()
        # Unix socket paths are limited to ~107 bytes: keep the socket in a short temporary folder
        if self._sock_dir is None:
            self._sock_dir = tempfile.TemporaryDirectory(prefix="auvbus-")
        sock = str(Path(self._sock_dir.name) / f"{name}.sock")
        c = self.start(name, [sys.executable, "-m", "sil", "bus", "--host", host, "--socketcand-port", "0",
                               "--auvbus-port", "0", "--auvbus-unix", sock, "--ready-file", str(ready)])
        deadline = time.monotonic() + 15.0
        while not ready.exists() or not ready.read_text().strip():
            if c.poll() is not None:
                raise ChildFailed(f"software bus exited with status {c.poll()}:\n{c.tail()}")
            if time.monotonic() > deadline:
                raise ChildFailed(f"software bus did not start within 15 s:\n{c.tail()}")
            time.sleep(0.02)
        ports = dict(kv.split("=", 1) for kv in ready.read_text().split())
        return c, {k: (v if k == "unix" else int(v)) for k, v in ports.items()}

    def close(self) -> None:
        for c in reversed(self.children):
            c.close()
        self.children.clear()
        if self._sock_dir is not None:
            self._sock_dir.cleanup()
            self._sock_dir = None
        if self._tmp is not None:
            self._tmp.cleanup()
            self._tmp = None

    def __enter__(self) -> ProcessGroup:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def run_two_process(duration_s: float, bus: str | None = None, plant_overrides: dict | None = None,
                    autopilot_args: list[str] | None = None, record: str | None = None, log: str | None = None,
                    log_dir: str | Path | None = None, timeout_s: float | None = None) -> dict:
    """Plant and autopilot as separate processes in lockstep over ``bus``: by default a pair of
    their own (``auvpair:``, no broker), ``"broker"`` a fresh software bus, or any bus spec.
    Returns the plant's summary (steps, wall time, real-time factor) and statuses."""
    import yaml

    with ProcessGroup(log_dir) as group:
        if bus is None:
            bus = group.pair_spec()
        elif bus == BROKER:
            _, ports = group.start_bus()
            bus = f"auvbus:{ports['unix']}"
        plant_argv = [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--duration", str(duration_s)]
        if plant_overrides:
            ov = group.log_dir / "plant_overrides.yaml"
            ov.write_text(yaml.safe_dump(plant_overrides))
            plant_argv += ["--overrides", str(ov)]
        if record:
            plant_argv += ["--record", record]
        if log:
            plant_argv += ["--log", log]
        extra = list(autopilot_args or [])
        if "--gcs" not in extra:
            extra += ["--gcs", "none"]          # no ground link unless asked for
        ap_argv = [sys.executable, "-m", "autopilot", "run", "--bus", bus, "--end-with-plant", *extra]
        ap = group.start("autopilot", ap_argv)
        plant = group.start("plant", plant_argv)
        limit = timeout_s if timeout_s is not None else 60.0 + duration_s
        deadline = time.monotonic() + limit
        while plant.poll() is None:
            if ap.poll() is not None and ap.poll() != 0:
                raise ChildFailed(f"autopilot exited with status {ap.poll()}:\n{ap.tail()}")
            if time.monotonic() > deadline:
                raise ChildFailed(f"plant did not finish within {limit:.0f} s:\n{plant.tail()}")
            time.sleep(0.05)
        try:
            ap_status = ap.wait(10.0)
        except subprocess.TimeoutExpired:
            ap_status = None
        summary = plant.stdout_json() or {}
        summary["plant_status"] = plant.poll()
        summary["autopilot_status"] = ap_status
        if plant.poll() != 0:
            raise ChildFailed(f"plant exited with status {plant.poll()}:\n{plant.tail()}")
        return summary
