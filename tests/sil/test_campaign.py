"""Campaigns on Dask (sil/campaign.py through `sil sweep`): the same results to the bit in this
process, on a local cluster and on a scheduler and workers started as separate processes on
loopback; a worker killed mid-campaign has its runs run again elsewhere; Ctrl-C leaves no process.

Every wait is on a condition (a file, the scheduler's state, a process's end), never on the clock.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import configs
from sil.metrics import flight_metrics
from tests.procs import reaped

pytestmark = pytest.mark.slow          # Dask clusters and closed-loop runs
distributed = pytest.importorskip("distributed")

SCENARIO = str(configs.path("scenarios/fig3.8_depth.yaml"))
GRID = ["--grid", "autopilot.depth.kp_deg_per_m=3,4,5,6"]


def sweep(tmp_path: Path, name: str, *extra: str, timeout: float = 900) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "sil", "sweep", SCENARIO, *GRID, "--out", str(tmp_path / name),
                           *extra], capture_output=True, text=True, timeout=timeout, cwd=tmp_path)


def flight(tmp_path: Path, name: str) -> list[dict]:
    """Each run's values and its metrics but the host's timing (CPU time, wall time)."""
    runs = json.loads((tmp_path / name / "sweep.json").read_text())
    return [{"params": r["params"], **flight_metrics(r["metrics"])} for r in runs]


@pytest.fixture(scope="module")
def reference_dir(tmp_path_factory):
    """The campaign run one variant after another in this process (--workers 0, no Dask)."""
    tmp = tmp_path_factory.mktemp("ref")
    r = sweep(tmp, "ref", "--workers", "0")
    assert r.returncode == 0, r.stderr
    return tmp


@pytest.fixture(scope="module")
def reference(reference_dir):
    return flight(reference_dir, "ref")


def test_local_cluster_gives_the_in_process_results_to_the_bit(tmp_path, reference):
    r = sweep(tmp_path, "local", "--workers", "2")
    assert r.returncode == 0, r.stderr
    assert "local Dask cluster of 2 worker processes" in r.stdout
    assert flight(tmp_path, "local") == reference
    summary = json.loads((tmp_path / "local" / "summary.json").read_text())
    assert summary["runs"] == 4 and summary["rescheduled"] == {}
    assert summary["failure_rates"]["all checks"]["ci95_high"] > 0.0        # Wilson: not 0 at 0 of 4
    assert "sweep.parquet" in summary["files"]
    pq = pytest.importorskip("pyarrow.parquet")
    t = pq.read_table(tmp_path / "local" / "sweep.parquet").to_pydict()
    assert t["depth_rms_m"] == [x["depth_rms_m"] for x in reference]


class Cluster:
    """A scheduler and workers as separate processes on 127.0.0.1 (`dask scheduler`, `dask worker`)."""

    def __init__(self, tmp: Path) -> None:
        self.tmp = tmp
        self.file = tmp / "scheduler.json"
        self.procs: list[subprocess.Popen] = []
        self.sched = self._start(["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                  "--scheduler-file", str(self.file)], "scheduler")
        while not (self.file.exists() and self.file.stat().st_size):
            assert self.sched.poll() is None, (tmp / "scheduler.log").read_text()
            time.sleep(0.05)
        self.address = json.loads(self.file.read_text())["address"]

    def _start(self, args: list[str], log: str) -> subprocess.Popen:
        p = subprocess.Popen([sys.executable, "-m", "dask", *args], stdout=open(self.tmp / f"{log}.log", "w"),
                             stderr=subprocess.STDOUT, start_new_session=True)
        self.procs.append(p)
        return p

    def worker(self, name: str) -> subprocess.Popen:
        # no nanny: the worker is this one process, so killing it loses the worker for good
        return self._start(["worker", self.address, "--nthreads", "1", "--no-nanny", "--no-dashboard",
                            "--name", name], name)

    def client(self):
        return distributed.Client(self.address, timeout="30s")

    def close(self) -> None:
        for p in reversed(self.procs):
            if p.poll() is None:
                p.terminate()
        for p in self.procs:
            try:
                p.wait(30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


@pytest.fixture
def cluster(tmp_path):
    c = Cluster(tmp_path)
    try:
        yield c
    finally:
        c.close()


def test_separate_scheduler_and_workers_give_the_local_results(tmp_path, reference, cluster):
    cluster.worker("w1")
    cluster.worker("w2")
    with cluster.client() as c:
        c.wait_for_workers(2)
    r = sweep(tmp_path, "remote", "--cluster", cluster.address)
    assert r.returncode == 0, r.stderr
    assert f"the Dask scheduler at {cluster.address} (2 workers)" in r.stdout
    assert flight(tmp_path, "remote") == reference


def test_a_killed_worker_has_its_runs_run_again_elsewhere(tmp_path, reference, cluster):
    victim = cluster.worker("victim")
    with cluster.client() as c:
        c.wait_for_workers(1)
    env = dict(os.environ, AUV_DASK_SCHEDULER=cluster.address)          # the scheduler by the environment
    with reaped(subprocess.Popen([sys.executable, "-m", "sil", "sweep", SCENARIO, *GRID, "--out",
                                  str(tmp_path / "kill")], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                 cwd=tmp_path, env=env)) as p:
        with cluster.client() as c:
            # the victim is flying a run: then it dies, and a second worker joins to take its runs
            while not any(c.processing().values()):
                assert p.poll() is None, p.communicate()
                time.sleep(0.05)
            victim.kill()
            victim.wait()
            cluster.worker("rescuer")
        out, err = p.communicate(timeout=900)
    assert p.returncode == 0, err
    summary = json.loads((tmp_path / "kill" / "summary.json").read_text())
    assert summary["rescheduled"], (out, summary)            # at least the run under way was run again
    assert "a worker was lost" in out
    assert flight(tmp_path, "kill") == reference              # and nothing of it shows in the results


def test_ctrl_c_cancels_the_campaign_and_leaves_no_process(tmp_path):
    psutil = pytest.importorskip("psutil")
    # runs long enough (1500 s simulated, about a minute each) that the interrupt finds them flying
    p = subprocess.Popen([sys.executable, "-m", "sil", "sweep", SCENARIO, "--grid", "duration_s=1500,1501,1502",
                          "--out", str(tmp_path / "int")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path)
    me = psutil.Process(p.pid)
    # the campaign under way: its cluster is up (the sweep says where its runs go once it is)
    line = p.stdout.readline()
    assert "runs on a local Dask cluster" in line, (line, p.communicate())
    everyone = me.children(recursive=True)
    assert len(everyone) >= 2, "no worker processes seen"
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 1, (out, err)
    assert "interrupted" in err
    _, alive = psutil.wait_procs(everyone, timeout=30)
    assert not alive, [k.cmdline() for k in alive]


def test_a_stopped_campaign_keeps_the_runs_it_finished(tmp_path):
    """Each run's result goes to runs.jsonl as it comes in; Ctrl-C then writes the outcome of the
    finished runs, saying it stopped (a 1000-run Monte Carlo stopped at run 800 wrote nothing)."""
    out = tmp_path / "part"
    # one short run (20 s simulated) and two long ones (1500 s) that the interrupt finds flying
    with reaped(subprocess.Popen([sys.executable, "-m", "sil", "sweep", SCENARIO, "--grid", "duration_s=20,1500,1501",
                                  "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                 cwd=tmp_path)) as p:
        line = p.stdout.readline()
        assert "runs.jsonl" in line, (line, p.communicate())
        runs = out / "runs.jsonl"
        while not runs.exists() or not runs.read_text().endswith("\n"):
            assert p.poll() is None, p.communicate()
            time.sleep(0.05)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=120)
    assert p.returncode == 1, err
    assert "the 1 of 3 runs that finished are in" in err, err
    first = json.loads(runs.read_text().splitlines()[0])
    assert first["run"] == 0 and first["params"] == {"duration_s": 20} and first["metrics"], first
    summary = json.loads((out / "summary.json").read_text())
    assert summary["stopped"] == {"runs_done": 1, "runs_planned": 3}
    assert summary["runs"] == 1
    table = (out / "sweep.csv").read_text().splitlines()
    assert len(table) == 2 and table[1].startswith("0,20,"), table


def test_a_resumed_campaign_flies_only_the_rest_and_gives_the_whole_result(tmp_path, reference_dir, reference):
    """--resume keeps the runs runs.jsonl holds for the campaign's variants (a line cut short by a
    kill, a run of another variant are left out, and said), flies the rest; --verify flies kept
    ones again and compares: the outcome is the campaign's as if it had never stopped."""
    lines = (reference_dir / "ref" / "runs.jsonl").read_text().splitlines()
    by_run = {json.loads(x)["run"]: x for x in lines}
    other = json.loads(by_run[3])
    other["params"] = {"autopilot.depth.kp_deg_per_m": 7}          # not a variant of this campaign
    out = tmp_path / "res"
    out.mkdir()
    (out / "runs.jsonl").write_text(by_run[0] + "\n" + by_run[2] + "\n" + json.dumps(other) + "\n"
                                    + by_run[1][: len(by_run[1]) // 2])   # killed while writing run 1
    r = sweep(tmp_path, "res", "--workers", "0", "--resume", "--verify", "1")
    assert r.returncode == 0, r.stderr
    assert "2 of 4 runs kept" in r.stdout and "1 unreadable, 1 other variant" in r.stdout, r.stdout
    assert "2 runs (and 1 kept ones again, --verify)" in r.stdout, r.stdout
    assert "--verify: 1 kept runs flown again, every metric but the wall clock's the same" in r.stdout, r.stdout
    assert flight(tmp_path, "res") == reference
    summary = json.loads((out / "summary.json").read_text())
    assert summary["runs"] == 4 and "stopped" not in summary and summary["verified"]["same"]
    assert sum(summary["flown_by"].values()) == 4
    assert sorted(json.loads(x)["run"] for x in (out / "runs.jsonl").read_text().splitlines()) == [0, 1, 2, 3]
    # a kept run that this code would not fly so: --verify refuses the campaign
    forged = json.loads(by_run[2])
    forged["metrics"]["depth_final_m"] += 1.0
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "runs.jsonl").write_text(json.dumps(forged) + "\n")
    r = sweep(tmp_path, "bad", "--workers", "0", "--resume", "--verify", "1")
    assert r.returncode == 1, (r.stdout, r.stderr)
    assert "run 2 (kept" in r.stderr and "depth_final_m" in r.stderr, r.stderr


@pytest.mark.parametrize("cmd", ["sweep", "regress"])
def test_a_scheduler_that_does_not_answer_is_a_clear_error(tmp_path, cmd):
    """--cluster at a loopback port nobody serves: exit 2, the address and how to start one (after
    Dask's connect timeout, 30 s), and no run flown."""
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]           # closed again: nobody listens there
    args = [SCENARIO, *GRID] if cmd == "sweep" else ["--quick"]
    r = subprocess.run([sys.executable, "-m", "sil", cmd, *args, "--cluster", f"tcp://127.0.0.1:{port}",
                        "--out", str(tmp_path / "out")], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert f"sil {cmd}: --cluster tcp://127.0.0.1:{port}: no Dask scheduler answered" in r.stderr
    assert "start one with `dask scheduler`" in r.stderr
    assert not list((tmp_path / "out").glob("*.metrics.json"))
