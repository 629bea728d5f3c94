"""The fork server (sil/forkserver.py): a node forked from it behaves as ``python -m`` started
afresh (status, output, signals, its end with the server), and a scenario flies the same."""

import os
import signal
import subprocess
import sys
import time

import pytest

from sil.forkserver import ForkServer

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(sys.platform != "linux", reason="the fork server is Linux's (PR_SET_PDEATHSIG)")]


@pytest.fixture(scope="module")
def server():
    fs = ForkServer()
    yield fs
    fs.close()


def _both(server, tmp_path, args):
    """``python -m ARGS`` forked and started afresh: (status, stdout, stderr) of each."""
    out = []
    for how in ("fork", "popen"):
        o, e = tmp_path / f"{how}.out", tmp_path / f"{how}.err"
        with open(o, "w") as fo, open(e, "w") as fe:
            argv = [sys.executable, "-m", *args]
            if how == "fork":
                assert server.serves(argv, dict(os.environ))
                rc = server.start(argv, str(tmp_path), fo.fileno(), fe.fileno(), dict(os.environ)).wait(120)
            else:
                rc = subprocess.run(argv, cwd=tmp_path, stdout=fo, stderr=fe, stdin=subprocess.DEVNULL).returncode
        out.append((rc, o.read_text(), e.read_text()))
    return out


def test_a_forked_node_says_and_exits_as_a_fresh_one(server, tmp_path):
    forked, fresh = _both(server, tmp_path, ["plant_sim", "--help"])
    assert forked == fresh and forked[0] == 0 and "usage" in forked[1]
    # a refused argument: exit 2 and argparse's message on stderr, the same words
    forked, fresh = _both(server, tmp_path, ["plant_sim", "node", "--no-such-option"])
    assert forked == fresh and forked[0] == 2 and "error:" in forked[2]
    # a configuration refused inside the node (a file that is not there), said on stderr
    forked, fresh = _both(server, tmp_path, ["sil.apnode", "--bus", f"auvpair:{tmp_path}/p", "--scenario",
                                            str(tmp_path / "none.yaml")])
    assert forked[0] == fresh[0] != 0 and forked[2] == fresh[2]


def test_only_its_own_environment_and_the_nodes_are_forked(server):
    py = [sys.executable, "-m", "plant_sim"]
    assert server.serves(py, dict(os.environ))
    assert not server.serves(py, {**os.environ, "AUV_SOMETHING": "1"})      # a module may read it at import
    assert server.serves(py, {**os.environ, "PYTEST_CURRENT_TEST": "another"})   # no module does
    assert not server.serves([sys.executable, "-m", "sil", "bus"], dict(os.environ))
    assert not server.serves(["/bin/true"], dict(os.environ))


def _gone(pid: int) -> bool:
    """Ended: no such process, or a zombie its new parent has not reaped yet."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] == "Z"
    except FileNotFoundError:
        return True


def test_wait_signals_and_the_servers_end(tmp_path):
    fs = ForkServer()
    try:
        # autopilots waiting for a plant that never comes
        argv = [sys.executable, "-m", "autopilot", "run", "--gcs", "none", "--bus"]
        with open(tmp_path / "a.out", "w") as o, open(tmp_path / "a.err", "w") as e:
            p = fs.start(argv + [f"auvpair:{tmp_path}/p"], str(tmp_path), o.fileno(), e.fileno())
            q = fs.start(argv + [f"auvpair:{tmp_path}/q"], str(tmp_path), o.fileno(), e.fileno())
        assert p.poll() is None
        with pytest.raises(subprocess.TimeoutExpired):
            p.wait(0.2)
        p.kill()
        assert p.wait(30) == -signal.SIGKILL
        p.kill()                                  # reaped already: no signal to a pid reused since
        assert q.poll() is None and not _gone(q.pid)
    finally:
        fs.close()                                # its end: its children are sent SIGTERM
    end = time.monotonic() + 60.0
    while not _gone(q.pid):
        assert time.monotonic() < end, "a child of the fork server outlived it"
        time.sleep(0.05)
    assert q.wait(5) is not None


def test_a_scenario_flies_the_same_forked(tmp_path):
    """sil regress' nodes come from the fork server: the metrics of a forked run are those of a
    run of fresh interpreters, but for the wall clock's."""
    import configs
    from plant_sim.record import load as load_record
    from sil.metrics import flight_metrics
    from sil.procs import ProcessGroup, close_fork_server
    from sil.run import run_one

    sc = str(configs.path("scenarios") / "fig3.4_speed.yaml")
    got = []
    try:
        for fork in (True, False):
            out = tmp_path / ("fork" if fork else "popen")
            out.mkdir()
            with ProcessGroup(out / "logs", fork=fork) as g:
                r = run_one(sc, out, g.pair_spec("p"), g, progress=None, record=".npz", can_log=False, spin_us=0)
                assert r["passed"], r["checks"]
                assert all(type(c.proc).__name__ == ("ForkedProcess" if fork else "Popen") for c in g.children)
            # all but the wall clock's figures; the record to the bit, the flight log's records
            # all there (the same bytes but for the tasks' times: the same length)
            got.append((flight_metrics(r["metrics"]), load_record(out / "fig3.4_speed.npz").tobytes(),
                        (out / "fig3.4_speed.autopilot.bin").stat().st_size))
    finally:
        close_fork_server()                               # this process' (conftest: no child left)
    assert len(got[0][0]) > 40 and got[0][2] > 100_000 and got[0] == got[1]
