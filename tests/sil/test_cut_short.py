"""A run cut short never passes (issue 35).

A `sil run` whose plant or autopilot ended before the scenario's duration, for whatever reason, is
a failed run: exit status 1, ``passed: false`` in summary.json with the reason and how far it was
simulated, and the report's first line saying so. Before, a plant stopped by SIGINT (a background
job's process group given Ctrl-C) wrote its summary and exited 0, and `sil run` reported
``passed (10/10 checks)`` for 188 of 900 s; an autopilot stopped by a signal left the run with no
summary at all. A node started with SIGINT ignored (a background job of a script, ``nohup``) keeps
ignoring it, so a Ctrl-C meant for the foreground no longer stops one node of a run alone.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from tests.procs import children, commands, mentioning, reaped, state
from tests.sil.test_kill import progressing


def _scenario(tmp_path: Path, duration_s: float) -> Path:
    sc = {"name": "long", "description": "stopped mid-run", "duration_s": duration_s,
          "plant": {"plant": {"initial": {"position_ned": [0.0, 0.0, 20.0], "body_velocity": [1.5, 0.0, 0.0],
                                          "thrust": 70.0}}},
          "command": {"mode": "depth", "depth": 20.0}, "events": [],
          "checks": [{"metric": "depth_rms_m", "kind": "max", "limit": 5.0}]}
    path = tmp_path / "long.yaml"
    path.write_text(yaml.safe_dump(sc))
    return path


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
@pytest.mark.parametrize("victim", ["plant_sim", "sil.apnode"])
def test_a_run_whose_node_is_stopped_early_fails_and_says_how_far_it_flew(tmp_path, victim, sig):
    path = _scenario(tmp_path, 3000.0)
    out = tmp_path / "o"
    with reaped(subprocess.Popen([sys.executable, "-m", "sil", "run", str(path), "--out", str(out)],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)) as p:
        progressing(out / ".long.progress", 30.0)
        pid = next((q for q, args in commands().items() if victim in args and str(path) in args), None)
        assert pid is not None, commands()
        os.kill(pid, sig)
        stdout, err = p.communicate(timeout=120)
    assert p.returncode == 1, (stdout, err)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["passed"] is False
    cut = summary["cut_short"]["long"]
    assert 30.0 <= cut["sim_s"] < 3000.0 and cut["duration_s"] == 3000.0, cut
    who = "the plant" if victim == "plant_sim" else "the autopilot"
    assert who in cut["reason"] and f"stopped by {sig.name}" in cut["reason"], cut["reason"]
    first = (out / "report.md").read_text().splitlines()[0]
    assert first.startswith("# SIL report: long: long FAILED, cut short at ") and "of 3000 s simulated" in first, first
    assert "long: FAILED (1/1 checks); cut short at" in stdout, stdout     # the part flown passed its check
    assert not mentioning(str(path)), "processes of the run left behind"


@pytest.mark.slow
def test_a_background_run_flies_on_through_its_process_groups_ctrl_c(tmp_path):
    """A shell runs a background job with SIGINT ignored; a Ctrl-C to its process group used to stop
    the plant alone (it installed its own handler) and the run passed. Now every node keeps the
    ignored SIGINT: the run is flown to its end, and passes on its whole duration."""
    path = _scenario(tmp_path, 300.0)
    out = tmp_path / "o"

    def background() -> None:                 # what `sil run ... &` in a script gets from its shell
        signal.signal(signal.SIGINT, signal.SIG_IGN)

    p = subprocess.Popen([sys.executable, "-m", "sil", "run", str(path), "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=background,
                         start_new_session=True)
    try:
        progressing(out / ".long.progress", 20.0)
        os.killpg(p.pid, signal.SIGINT)
        stdout, err = p.communicate(timeout=300)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait(10)
    assert p.returncode == 0, (stdout, err)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["passed"] is True and summary["cut_short"] == {}
    assert summary["metrics"]["duration_s"] == pytest.approx(300.0, abs=0.05)
    # what a run keeps by default: no plant CAN log (--can-log), its frames are in the flight log
    assert not (out / "long.asc").exists() and (out / "long.autopilot.bin").exists()


def _descendants(pid: int) -> list[int]:
    found, todo = [], [pid]
    while todo:
        kids = list(children(todo.pop()))
        found += kids
        todo += kids
    return found


def _comm(pid: int) -> str:
    # a node the regression's fork server started keeps the server's command line; its name is the
    # node's (sil/forkserver.py: PR_SET_NAME)
    try:
        return Path(f"/proc/{pid}/comm").read_text().strip()
    except OSError:
        return ""


@pytest.mark.slow
def test_a_regression_scenario_cut_short_fails_the_regression(tmp_path):
    out = tmp_path / "r"
    with reaped(subprocess.Popen([sys.executable, "-m", "sil", "regress", "--only", "s6.3.1_vbs", "--workers", "0",
                                  "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)) as p:
        progressing(out / ".s6.3.1_vbs.progress", 50.0)
        pid = next((q for q in _descendants(p.pid) if _comm(q) == "plant_sim"), None)
        assert pid is not None, {q: _comm(q) for q in _descendants(p.pid)}
        os.kill(pid, signal.SIGTERM)
        stdout, err = p.communicate(timeout=120)
    assert p.returncode == 1, (stdout, err)
    doc = json.loads((out / "regress.json").read_text())
    assert doc["passed"] is False
    run = doc["runs"][0]
    assert run["passed"] is False and 50.0 <= run["cut_short"]["sim_s"] < 900.0, run
    assert "stopped by SIGTERM" in run["cut_short"]["reason"]
    assert "s6.3.1_vbs" in stdout and "FAIL" in stdout and "cut short at" in stdout, stdout


@pytest.mark.slow
def test_an_interrupted_run_leaves_no_earlier_pass_behind(tmp_path):
    """summary.json of an earlier run that passed must not stand for one stopped before it wrote its
    own: `sil run` marks it not passed as it starts, and writes why when it is stopped."""
    path = _scenario(tmp_path, 3000.0)
    out = tmp_path / "o"
    out.mkdir()
    (out / "summary.json").write_text(json.dumps({"passed": True}))
    with reaped(subprocess.Popen([sys.executable, "-m", "sil", "run", str(path), "--out", str(out)],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)) as p:
        progressing(out / ".long.progress", 10.0)
        flying = json.loads((out / "summary.json").read_text())      # the earlier pass is gone already
        assert flying["passed"] is False and flying["stopped"].startswith("under way"), flying
        assert (out / "report.md").read_text().startswith("# SIL report: under way")
        p.send_signal(signal.SIGTERM)
        _, err = p.communicate(timeout=120)
    assert p.returncode == 1, err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["passed"] is False and "interrupted" in summary["stopped"], summary
    assert (out / "report.md").read_text().startswith("# SIL report: FAILED: interrupted")
    assert not mentioning(str(path)), "processes of the run left behind"


@pytest.mark.slow
def test_ctrl_c_of_a_regression_at_the_terminal_stops_it_cleanly(tmp_path):
    """Ctrl-C at a terminal reaches the whole process group: the harness, the Dask cluster's
    worker processes and the runs' nodes. The workers ignore it (sil/dask_worker.py) and so do the
    nodes they start (the fork server keeps what its worker gave it): the harness alone cancels the
    campaign, says so, marks regress.json not passed, and nothing prints a traceback (each worker
    printed the nanny's KeyboardInterrupt before) or is left running."""
    out = tmp_path / "r"
    p = subprocess.Popen([sys.executable, "-m", "sil", "regress", "--quick", "--workers", "2", "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        end = time.monotonic() + 120
        while not any(f.name.endswith(".progress") and f.read_text().strip() for f in out.glob(".*.progress")):
            assert p.poll() is None and time.monotonic() < end, p.communicate()
            time.sleep(0.05)
        everyone = _descendants(p.pid)         # the workers, their fork servers, the runs' nodes
        assert any(_comm(q) == "plant_sim" for q in everyone), {q: _comm(q) for q in everyone}
        os.killpg(p.pid, signal.SIGINT)
        stdout, err = p.communicate(timeout=120)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait(10)
    assert p.returncode == 1, (stdout, err)
    end = time.monotonic() + 30
    while any(state(q) not in ("", "Z") for q in everyone) and time.monotonic() < end:
        time.sleep(0.05)
    assert all(state(q) in ("", "Z") for q in everyone), {q: _comm(q) for q in everyone if state(q) not in ("", "Z")}
    assert "sil regress: interrupted" in err and "Traceback" not in err, err
    assert "cut short" not in err, err          # no node stopped on its own: the harness stopped them
    doc = json.loads((out / "regress.json").read_text())
    assert doc["passed"] is False and doc["stopped"].startswith("interrupted"), doc
