"""A fork server for the harness' node processes: ``python -m MODULE ARGS`` without paying for an
interpreter's start and its imports each time.

A regression starts two Python processes a scenario (the plant and the autopilot), 128 of them, and
each spent ~0.3-0.45 s of CPU importing python-can, numpy, gsw, PyYAML and our packages before its
first step: ~45 s of a regression's ~11 CPU-minutes. The server is one process that has imported
them once (``PRELOAD``); each node is then a ``fork`` of it that runs its module as ``python -m``
would (``runpy``, ``__main__``, ``sys.argv``), with its own working folder and standard streams, and
ends as a Python process ends for what it can see (its ``SystemExit``, its exception's traceback,
its threads joined, ``atexit``, its streams flushed: ``_exit``), without the ~70 ms of tearing down
what it inherited. It is the multiprocessing ``forkserver`` idea, for command lines.

What it keeps the same as ``subprocess.Popen``: exit status (``-N`` for a signal), ``poll``,
``wait(timeout)`` (``subprocess.TimeoutExpired``), ``send_signal``/``terminate``/``kill`` by pid, and
dying with the harness: the server exits when its control socket closes (the harness ended, even by
``kill -9``), and each of its children is asked by the kernel for SIGTERM when the server goes
(``PR_SET_PDEATHSIG``). What it cannot keep the same is whatever a module did at import: so a
child is forked only with the server's environment (but for ``UNREAD``: ``ForkServer.serves``),
else the caller starts it with ``Popen``. Linux only (``sil.procs.fork_server`` says None
elsewhere). The random module reseeds itself in a forked child (CPython registers it ``at_fork``);
the server starts no thread (OpenBLAS: ``OPENBLAS_NUM_THREADS=1`` for its import only, the tiny
matrices of the plant's set-up run on one thread anyway).
"""

from __future__ import annotations

import json
import os
import select
import signal
import socket
import struct
import subprocess
import sys
import threading
from collections.abc import Sequence

# what the plant node and the autopilot node import (python -X importtime of each); never the
# modules run as __main__ (MODULES' __main__, sil.apnode): runpy warns of one imported already
PRELOAD = ("can", "numpy", "gsw", "yaml", "configs", "configs.wire", "sil.bus.client", "sil.driver",
           "autopilot.cli", "autopilot.core", "autopilot.flightlog", "plant_sim.cli", "plant_sim.node",
           "plant_sim.record", "plant_sim.plant")
MODULES = ("sil.apnode", "plant_sim", "autopilot")      # what it runs: the nodes' ``python -m`` modules

# variables that may differ between the server and a child it forks: none of our modules, nor
# those they import, reads them at import (pytest sets this one for each test's phase)
UNREAD = ("PYTEST_CURRENT_TEST",)


def _comparable(env: dict[str, str]) -> dict[str, str]:
    return {k: v for k, v in env.items() if k not in UNREAD}


_PID = struct.Struct("<i")
_STATUS = struct.Struct("<i")
MAX_REQUEST = 1 << 20
READY_TIMEOUT_S = 60.0


class ForkServer:
    """The harness' side: ``start(argv, cwd, stdout, stderr, env)`` -> a :class:`ForkedProcess`."""

    def __init__(self) -> None:
        self.env = dict(os.environ)
        self._env_key = _comparable(self.env)       # what serves() compares a child's environment with
        self._lock = threading.Lock()
        parent, child = socket.socketpair(socket.AF_UNIX, socket.SOCK_STREAM)
        self._ctl = parent
        env = dict(self.env)
        env["OPENBLAS_NUM_THREADS"] = "1"     # no BLAS threads in the server; undone before a child runs
        env["_AUV_FORKSERVER_ENV"] = json.dumps(self.env)
        try:
            self._proc = subprocess.Popen([sys.executable, "-m", "sil.forkserver", str(child.fileno())],
                                          pass_fds=(child.fileno(),), stdin=subprocess.DEVNULL,
                                          stdout=subprocess.DEVNULL, env=env)
        finally:
            child.close()
        self._ctl.settimeout(READY_TIMEOUT_S)         # its imports, on a loaded machine
        try:
            ready = _read_exact(self._ctl, 1)
        except OSError:                                # socket.timeout included
            ready = b""
        if ready != b"R":
            self.close()
            raise OSError(f"the fork server did not start within {READY_TIMEOUT_S:.0f} s")
        self._ctl.settimeout(None)

    def serves(self, argv: Sequence[str], env: dict[str, str]) -> bool:
        """Whether ``argv`` with ``env`` may be forked: a node's ``python -m``, in the environment the
        server imported its modules in (but for variables no module reads at import, ``UNREAD``)."""
        return (len(argv) > 2 and argv[0] == sys.executable and argv[1] == "-m" and argv[2] in MODULES
                and _comparable(env) == self._env_key and self._proc.poll() is None)

    def start(self, argv: Sequence[str], cwd: str, stdout: int, stderr: int,
              env: dict[str, str] | None = None) -> ForkedProcess:
        """Fork a child running ``argv`` (``[python, -m, MODULE, ...]``) in ``cwd`` with ``env``
        (default the server's), its standard output and error on the descriptors given, its input
        /dev/null."""
        r, w = os.pipe()
        try:
            req = json.dumps({"argv": list(argv[2:]), "cwd": cwd, "env": env or self.env}).encode()
            with self._lock:
                socket.send_fds(self._ctl, [struct.pack("<I", len(req)) + req], [stdout, stderr, w])
                pid = _PID.unpack(_read_exact(self._ctl, _PID.size))[0]
        except BaseException:
            os.close(r)
            raise
        finally:
            os.close(w)
        if pid <= 0:
            os.close(r)
            raise OSError(-pid, f"the fork server could not start {' '.join(argv[2:3])}: {os.strerror(-pid)}")
        return ForkedProcess(pid, r, list(argv))

    def close(self) -> None:
        try:
            self._ctl.close()             # the server's end of file: it exits
        finally:
            try:
                self._proc.wait(5.0)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait()


class ForkedProcess:
    """The subset of ``subprocess.Popen`` the harness uses, for a child of the fork server."""

    def __init__(self, pid: int, status_fd: int, args: list[str]) -> None:
        self.pid = pid
        self.args = args
        self.returncode: int | None = None
        self._fd = status_fd

    def _take(self, timeout: float | None) -> int | None:
        if self.returncode is not None:
            return self.returncode
        r, _, _ = select.select([self._fd], [], [], timeout)
        if not r:
            return None
        data = b""
        while len(data) < _STATUS.size:
            chunk = os.read(self._fd, _STATUS.size - len(data))
            if not chunk:
                break
            data += chunk
        os.close(self._fd)
        # no status: the server went before its child did, and the kernel sent the child SIGTERM
        self.returncode = _STATUS.unpack(data)[0] if len(data) == _STATUS.size else -signal.SIGTERM
        return self.returncode

    def poll(self) -> int | None:
        return self._take(0.0)

    def wait(self, timeout: float | None = None) -> int:
        rc = self._take(timeout)
        if rc is None:
            raise subprocess.TimeoutExpired(self.args, timeout or 0.0)
        return rc

    def send_signal(self, sig: int) -> None:
        if self.poll() is None:       # not yet reaped by the server: the pid is still this child's
            os.kill(self.pid, sig)

    def terminate(self) -> None:
        self.send_signal(signal.SIGTERM)

    def kill(self) -> None:
        self.send_signal(signal.SIGKILL)

    def __del__(self) -> None:
        if self.returncode is None:
            try:
                os.close(self._fd)
            except OSError:
                pass


def _read_exact(sock: socket.socket, n: int) -> bytes:
    data = b""
    while len(data) < n:
        chunk = sock.recv(n - len(data))
        if not chunk:
            break
        data += chunk
    return data


# ---------------------------------------------------------------------------------- the server
class _Run(BaseException):
    """Raised in a forked child to leave the server's loop for the module to run (not an Exception:
    nothing on the way catches it)."""

    def __init__(self, argv: list[str], cwd: str, env: dict[str, str]) -> None:
        super().__init__()
        self.argv, self.cwd, self.env = argv, cwd, env


_SIGINT_INHERITED: object = None     # the server's SIGINT disposition as it started (_serve)


def _serve(ctl: socket.socket) -> None:
    wake_r, wake_w = os.pipe()
    os.set_blocking(wake_w, False)
    signal.signal(signal.SIGCHLD, lambda *_: None)
    signal.set_wakeup_fd(wake_w)
    # Ctrl-C reaches the harness and the children (one process group) as before; the harness
    # decides, and the server ends when the harness does. A SIGINT the server was started ignoring
    # (a Dask worker's, a background job's) its children are started ignoring too, as a Popen of
    # the harness' would be
    global _SIGINT_INHERITED
    _SIGINT_INHERITED = signal.getsignal(signal.SIGINT)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    status: dict[int, int] = {}           # child pid -> its status pipe's write end
    ctl.sendall(b"R")
    try:
        while True:
            r, _, _ = select.select([ctl, wake_r], [], [])
            if wake_r in r:
                os.read(wake_r, 4096)
            _reap(status)
            if ctl not in r:
                continue
            try:
                msg, fds, _, _ = socket.recv_fds(ctl, MAX_REQUEST + 4, 3)
            except OSError:
                return
            if not msg:
                return                    # the harness went: so do we (and our children, by SIGTERM)
            n = struct.unpack("<I", msg[:4])[0]
            while len(msg) < 4 + n:
                more = ctl.recv(4 + n - len(msg))
                if not more:
                    return
                msg += more
            req = json.loads(msg[4:4 + n])
            out, err, st = fds
            try:
                pid = os.fork()
            except OSError as exc:
                for fd in fds:
                    os.close(fd)
                ctl.sendall(_PID.pack(-(exc.errno or 1)))
                continue
            if pid == 0:
                ctl.close()
                _child(out, err, [wake_r, wake_w, st, *status.values()], req["argv"][0].rpartition(".")[2])
                raise _Run(req["argv"], req["cwd"], req["env"])
            os.close(out)
            os.close(err)
            status[pid] = st
            ctl.sendall(_PID.pack(pid))
    finally:
        if os.getpid() == _SERVER_PID:
            for pid in status:
                try:
                    os.kill(pid, signal.SIGTERM)
                except OSError:
                    pass


def _reap(status: dict[int, int]) -> None:
    while status:
        try:
            pid, code = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            return
        if pid == 0:
            return
        st = status.pop(pid, None)
        if st is not None:
            rc = -os.WTERMSIG(code) if os.WIFSIGNALED(code) else os.WEXITSTATUS(code)
            try:
                os.write(st, _STATUS.pack(rc))
            finally:
                os.close(st)


def _child(out: int, err: int, close: list[int], name: str) -> None:
    """In the forked child: the signals, descriptors and parent watch of a fresh process."""
    signal.set_wakeup_fd(-1)
    signal.signal(signal.SIGCHLD, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN if _SIGINT_INHERITED == signal.SIG_IGN else signal.default_int_handler)
    if sys.platform == "linux":
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGTERM)                                     # PR_SET_PDEATHSIG
        if os.getppid() != _SERVER_PID:
            os._exit(1)
        # its name in top and ps -o comm (its command line stays the server's: /proc/PID/cmdline)
        libc.prctl(15, ctypes.c_char_p(name.encode()[:15]))              # PR_SET_NAME
    null = os.open(os.devnull, os.O_RDONLY)
    os.dup2(null, 0)
    os.dup2(out, 1)
    os.dup2(err, 2)
    for fd in (null, out, err, *close):
        if fd > 2:
            try:
                os.close(fd)
            except OSError:
                pass


_SERVER_PID = 0


def main() -> None:
    global _SERVER_PID
    _SERVER_PID = os.getpid()
    ctl = socket.socket(fileno=int(sys.argv[1]))
    env = json.loads(os.environ.pop("_AUV_FORKSERVER_ENV"))
    import importlib

    for name in PRELOAD:
        importlib.import_module(name)
    os.environ.clear()
    os.environ.update(env)                # the harness' environment again, for the children
    # what the server imported is never garbage: the children's collector leaves it alone instead
    # of walking it (and copying each of its pages on write, for the collector's marks)
    import gc

    gc.collect()
    gc.freeze()
    sys.stdout.flush()
    sys.stderr.flush()
    run = None
    try:
        _serve(ctl)
    except _Run as exc:                   # a forked child
        run = (exc.argv, exc.cwd, exc.env)
    if run is None:
        return
    # become ``python -m MODULE ARGS``, outside the except block (its exceptions' tracebacks are then
    # the module's own, as in a fresh interpreter), in a __main__ of its own
    import runpy
    import types

    argv, cwd, env = run
    del run, ctl
    os.environ.clear()
    os.environ.update(env)
    os.chdir(cwd)
    sys.argv = ["-m", *argv[1:]]
    sys.path[0] = cwd
    sys.modules["__main__"] = types.ModuleType("__main__")
    code = 0
    try:
        runpy._run_module_as_main(argv[0])    # what ``python -m`` calls: sys.argv[0], __main__
    except SystemExit as exc:             # as the interpreter takes sys.exit(code)
        if exc.code is None or isinstance(exc.code, int):
            code = exc.code or 0
        else:
            print(exc.code, file=sys.stderr)
            code = 1
    except KeyboardInterrupt:             # as the interpreter: the traceback, then death by SIGINT
        sys.excepthook(*sys.exc_info())
        code = -signal.SIGINT
    except BaseException:                 # noqa: BLE001 - as the interpreter: the traceback, status 1
        sys.excepthook(*sys.exc_info())
        code = 1
    _exit(code)


def _exit(code: int) -> None:
    """End a forked child as a Python process ends, for what a node can see of it: its non-daemon
    threads joined, its atexit functions run, its standard streams flushed; but without tearing
    down the modules and objects it inherited from the server (``os._exit``): that finalisation
    cost ~70 ms of CPU a node (every object of numpy, python-can, ... freed, each page copied on
    write for it). A file a node left open would lose what it had not flushed: none does, each is
    closed where it is written (tests/sil/test_forkserver.py compares a forked run's files)."""
    import atexit
    import threading

    try:
        threading._shutdown()             # type: ignore[attr-defined]
    except BaseException:                 # noqa: BLE001, S110 - as at the interpreter's exit
        pass
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError, AttributeError):
            pass
    if code < 0:
        signal.signal(-code, signal.SIG_DFL)
        os.kill(os.getpid(), -code)
    os._exit(code & 0xFF)


if __name__ == "__main__":
    main()
