"""Shared fixtures: the software bus (started once per session unless CI already runs one),
and a check that no test leaves a child process behind."""

import os

# The tests run the Python sources (configs/native.py), however pytest is started: `make test` sets
# this too, and a bare `pytest -m "not slow"` after `make run` would otherwise import the native
# build, whose compiled classes refuse what some tests do (replace a method, as
# tests/sil/test_lockstep_stall.py does). Set before anything imports configs; the children the tests
# start inherit it. tests/sil/test_native.py takes it out of its own children's environment to fly
# the native build beside the sources.
os.environ.setdefault("AUV_PURE_PYTHON", "1")

# The tests send SIGINT to the nodes they start as a terminal's Ctrl-C would reach a foreground
# job. A test runner started in the background (`make test &` in a script, some CI shells) has
# SIGINT ignored, which its children would inherit and the nodes keep (a node started ignoring
# SIGINT stays so: configs/wire/spec.py catch_stop_signals), and those tests then waited out their
# timeouts (3 of them in one such run). The runner's processes take Python's default instead, as a
# foreground shell gives them; a test of the ignored case sets it in its own child
# (tests/sil/test_cut_short.py).
import signal  # noqa: E402

if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

import socket  # noqa: E402

import pytest  # noqa: E402

from tests.procs import children


def _reachable(spec: str) -> bool:
    from configs.wire import parse

    kw = parse(spec)
    try:
        if "path" in kw:
            s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            s.settimeout(1.0)
            s.connect(kw["path"])
        else:
            s = socket.create_connection((kw["host"], kw["port"]), timeout=1.0)
        s.close()
        return True
    except OSError:
        return False


def _own_channel(spec: str) -> str:
    """``spec`` on a channel of this pytest-xdist worker's own (gw0, gw1, ...): the workers share CI's
    broker, and two runs on one channel would see each other's frames."""
    worker = os.environ.get("PYTEST_XDIST_WORKER")
    if not worker:
        return spec
    iface, rest = spec.split(":", 1)
    if iface == "auvbus" and rest.startswith("/"):
        return f"{spec.split('#', 1)[0]}#{worker}"
    host_port = rest.split("/", 1)[0]
    return f"{iface}:{host_port}/{worker}"


@pytest.fixture(scope="session")
def software_bus():
    """{'auvbus': spec, 'socketcand': spec}: CI's bus ($AUV_BUS, $AUV_BUS_SOCKETCAND) or our own."""
    env_bin, env_scd = os.environ.get("AUV_BUS"), os.environ.get("AUV_BUS_SOCKETCAND")
    env_unix = os.environ.get("AUV_BUS_UNIX")
    if env_bin and env_scd and _reachable(env_bin) and _reachable(env_scd):
        out = {"auvbus": _own_channel(env_bin), "socketcand": _own_channel(env_scd), "started": False}
        if env_unix and _reachable(env_unix):
            out["unix"] = _own_channel(env_unix)
        yield out
        return
    from sil.procs import ProcessGroup

    group = ProcessGroup()
    try:
        _, ports = group.start_bus()
        yield {"auvbus": f"auvbus:127.0.0.1:{ports['auvbus']}", "unix": f"auvbus:{ports['unix']}",
               "socketcand": f"socketcand:127.0.0.1:{ports['socketcand']}", "started": True}
    finally:
        group.close()


def _children() -> set[int]:
    return set(children(os.getpid()))


@pytest.fixture(autouse=True)
def no_leaked_children(request):
    """A test may not leave a child process running (the session bus is allowed)."""
    before = _children()
    yield
    leaked = _children() - before
    assert not leaked, f"{request.node.nodeid} left child processes running: {sorted(leaked)}"


# the ground link's in-process sessions (tests/gcs, tests/security)
@pytest.fixture
def session():
    from tests.station import Session

    made = []

    def make(**kw):
        s = Session(**kw)
        made.append(s)
        return s

    yield make
    for s in made:
        s.close()


@pytest.fixture
def group(tmp_path):
    """(ProcessGroup, its software bus' spec, tmp_path): processes started on a bus of their own,
    all stopped at the end (tests/sil/test_kill.py, tests/security)."""
    from sil.procs import ProcessGroup

    with ProcessGroup(tmp_path / "logs") as g:
        _, ports = g.start_bus()
        yield g, f"auvbus:{ports['unix']}", tmp_path
