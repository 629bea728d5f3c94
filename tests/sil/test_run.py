"""`python -m sil run`: separate processes over the bus, summary.json, CSV, CAN log, plots, report,
exit codes 0 / 1 / 2, and nothing left running."""

import json
import re
import subprocess
import sys

import numpy as np
import pytest
import yaml

import configs
from tests.procs import mentioning

SCENARIO = {
    "name": "short_depth",
    "description": "Depth hold at 20 m for 30 s, then 25 m",
    "duration_s": 40.0,
    "plant": {"plant": {"initial": {"position_ned": [0.0, 0.0, 20.0], "body_velocity": [1.5, 0.0, 0.0],
                                    "thrust": 70.0}},
              "vehicle": {"payload": [{"name": "cable", "mass": 10.0, "volume_l": 0.0, "position": [0, 0, 0]}]}},
    "autopilot": {"vbs": {"strategy": "coupled"}},
    "command": {"mode": "depth", "depth": 20.0, "speed": 1.5},
    "events": [{"type": "command", "t": 20.0, "mode": "depth", "depth": 25.0},
               {"type": "payload_rate", "t": 5.0, "name": "cable", "rate": -0.09},
               {"type": "current", "t": 10.0, "ned": [0.1, 0.0, 0.0]}],
    "checks": [{"metric": "energy_total_kj", "kind": "max", "limit": 1.0e6},
               {"metric": "depth_final_m", "kind": "min", "limit": 22.0}],
}


def write(tmp_path, sc):
    p = tmp_path / f"{sc['name']}.yaml"
    p.write_text(yaml.safe_dump(sc))
    return p


def run(args, tmp_path):
    return subprocess.run([sys.executable, "-m", "sil", "run", *args], capture_output=True, text=True, timeout=300,
                          cwd=tmp_path)


@pytest.mark.slow
def test_run_writes_everything_and_passes(tmp_path, software_bus):
    p = write(tmp_path, SCENARIO)
    out = tmp_path / "out"
    r = run([str(p), "--out", str(out), "--bus", software_bus.get("unix", software_bus["auvbus"]), "--can-log"],
            tmp_path)
    assert r.returncode == 0, r.stderr + r.stdout
    summary = json.loads((out / "summary.json").read_text())
    assert summary["passed"] is True
    assert {c["name"] for c in summary["checks"]} == {"energy_total_kj <= 1e+06", "depth_final_m >= 22"}
    m = summary["metrics"]
    assert m["duration_s"] == 40.0 and m["depth_final_m"] > 22.0 and m["energy_total_kj"] > 0
    assert "overruns" in m and "task_attitude_p99_us" in m and m["final_mode"] == "depth"
    # what was tried and refused (CAN ids off the allow-lists, MAVLink refusals) is in the summary
    assert set(m["refused"]) == {"can_ids_at_autopilot", "can_ids_at_plant", "mavlink"}
    assert m["refused_frames"] == sum(m["refused"]["can_ids_at_autopilot"].values()) + \
        sum(m["refused"]["can_ids_at_plant"].values())
    assert m["failsafes"] == 0 and m["failsafe_bits"] == 0
    for f in ("short_depth.csv", "short_depth.asc", "report.md", "trajectory.png", "energy_by_consumer.png"):
        assert (out / f).exists(), f
    report = (out / "report.md").read_text()
    assert "- **short_depth** (PASSED)" in report and "## The runs side by side" in report
    assert "| depth RMS error (m) |" in report and "| refused.can_ids_at_autopilot |" in report
    assert "{" not in report.split("## short_depth")[1]           # no Python reprs of dicts
    # not on a terminal: progress as whole lines (the first as soon as the plant is under way)
    assert re.search(r"^short_depth: \d+ of 40 s simulated, \d+x real time$", r.stdout, re.M), r.stdout


@pytest.mark.slow
def test_failed_check_exits_1(tmp_path, software_bus):
    sc = dict(SCENARIO, name="fails", duration_s=5.0,
              checks=[{"metric": "energy_total_kj", "kind": "max", "limit": 0.0}])
    r = run([str(write(tmp_path, sc)), "--out", str(tmp_path / "o"), "--bus",
             software_bus.get("unix", software_bus["auvbus"])], tmp_path)
    assert r.returncode == 1 and "fails: FAILED" in r.stdout


@pytest.mark.slow
def test_bad_scenario_exits_2(tmp_path):
    sc = dict(SCENARIO, duraton_s=5.0)
    r = run([str(write(tmp_path, sc)), "--out", str(tmp_path / "o")], tmp_path)
    assert r.returncode == 2 and "duraton_s" in r.stderr and "did you mean 'duration_s'" in r.stderr
    sc = dict(SCENARIO, events=[{"type": "payload_rate", "t": 1.0, "name": "anchor", "rate": -1.0}])
    r = run([str(write(tmp_path, sc)), "--out", str(tmp_path / "o2")], tmp_path)
    assert r.returncode == 2 and "events[0].name" in r.stderr and "anchor" in r.stderr
    sc = dict(SCENARIO, autopilot={"vbs": {"strategy": "magic"}})
    r = run([str(write(tmp_path, sc)), "--out", str(tmp_path / "o3")], tmp_path)
    assert r.returncode == 2 and "vbs.strategy" in r.stderr


@pytest.mark.slow
def test_plant_refusing_its_start_exits_2(tmp_path, software_bus):
    """A scenario that starts the hull inside the seabed passes the schema but not the plant: the
    plant exits 2 naming the key, and so does the harness, with the plant's message."""
    sc = dict(SCENARIO, name="in_the_bottom", plant={"plant": {"initial": {"position_ned": [0.0, 0.0, 150.0]}}})
    r = run([str(write(tmp_path, sc)), "--out", str(tmp_path / "o"), "--bus",
             software_bus.get("unix", software_bus["auvbus"])], tmp_path)
    assert r.returncode == 2, r.stderr
    assert "plant.initial.position_ned" in r.stderr and "50.37 m into the seabed" in r.stderr


@pytest.mark.parametrize("cmd", ["run", "regress", "sweep"])
def test_out_that_is_a_file_exits_2(tmp_path, cmd):
    in_the_way = tmp_path / "taken"
    in_the_way.write_text("not a folder")
    sc = str(write(tmp_path, SCENARIO))
    args = {"run": [sc], "regress": ["--only", "fig3.4_speed"], "sweep": [sc, "--monte-carlo", "1"]}[cmd]
    r = subprocess.run([sys.executable, "-m", "sil", cmd, *args, "--out", str(in_the_way)], capture_output=True,
                       text=True, timeout=120, cwd=tmp_path)
    assert r.returncode == 2 and "--out" in r.stderr and "a file of that name is in the way" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr and in_the_way.read_text() == "not a folder"


def test_baselines_that_is_a_file_exits_2(tmp_path):
    """``--update --baselines F`` with a file F in the way: exit 2 before anything runs."""
    in_the_way = tmp_path / "taken"
    in_the_way.write_text("not a folder")
    r = subprocess.run([sys.executable, "-m", "sil", "regress", "--only", "fig3.4_speed", "--update", "--baselines",
                        str(in_the_way), "--out", str(tmp_path / "o")], capture_output=True, text=True, timeout=120,
                       cwd=tmp_path)
    assert r.returncode == 2 and "--baselines" in r.stderr and "a file of that name is in the way" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr and in_the_way.read_text() == "not a folder"
    assert not (tmp_path / "o" / "fig3.4_speed.metrics.json").exists()


def test_shipped_scenarios_are_valid():
    import configs

    for p in sorted(configs.path("scenarios").glob("*.yaml")):
        sc = configs.load("scenario", p)
        assert sc["checks"], p


@pytest.mark.slow
def test_unreachable_bus_is_one_line_and_exit_2(tmp_path):
    """A well-formed bus spec that nobody serves is refused before any child starts: one line, exit 2,
    nothing left running (the no_leaked_children fixture). The nodes say the same on their own."""
    sc = dict(SCENARIO, name="orphan", duration_s=5.0)
    for bus in (f"auvbus:{tmp_path / 'nobody.sock'}", "auvbus:127.0.0.1:1"):
        r = run([str(write(tmp_path, sc)), "--out", str(tmp_path / "o"), "--bus", bus], tmp_path)
        assert r.returncode == 2, r.stderr
        assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
        assert f"--bus {bus}" in r.stderr and "cannot be opened" in r.stderr
    for cmd in (["autopilot", "run", "--mode", "depth"], ["plant_sim", "node", "--duration", "1"]):
        r = subprocess.run([sys.executable, "-m", *cmd, "--bus", "auvbus:127.0.0.1:1"], capture_output=True,
                           text=True, timeout=60)
        assert r.returncode == 2 and "Traceback" not in r.stderr and "cannot be opened" in r.stderr, r.stderr


def test_binary_scenario_is_refused(tmp_path):
    p = tmp_path / "binary.yaml"
    p.write_bytes(bytes(range(256)) * 4)
    r = run([str(p), "--out", str(tmp_path / "o")], tmp_path)
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert str(p) in r.stderr and "not a UTF-8 text file" in r.stderr


def test_closed_pipe_is_not_an_error():
    """``autopilot params | head -1``: the reader leaves early; exit 0, no BrokenPipeError."""
    p = subprocess.Popen([sys.executable, "-m", "autopilot", "params"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE)
    assert p.stdout.readline()
    p.stdout.close()
    err = p.stderr.read().decode()
    assert p.wait(timeout=60) == 0 and "Error" not in err, err


def test_unknown_metric_is_refused_before_the_run(tmp_path):
    sc = dict(SCENARIO, name="typo", checks=[{"metric": "seabed_contact", "kind": "max", "limit": 0.0}])
    r = run([str(write(tmp_path, sc)), "--out", str(tmp_path / "o")], tmp_path)
    assert r.returncode == 2 and "checks[0].metric" in r.stderr and "did you mean seabed_contact_s" in r.stderr
    assert not (tmp_path / "o" / "typo.csv").exists()


BRIEF_CONTACT = {
    "name": "brief_contact",
    "description": "Depth hold commanded 0.2 m above the bottom (the hull's lowest point 0.17 m in), then 95 m",
    "duration_s": 60.0,
    "plant": {"plant": {"initial": {"position_ned": [0.0, 0.0, 98.0], "body_velocity": [1.5, 0.0, 0.0],
                                    "thrust": 70.0}}},
    # no failsafe lifts it, nor the terrain guard of depth holds (it would keep 5 m off the bottom)
    "autopilot": {"failsafe": {"min_altitude_m": 0.0, "min_altitude_lead_s": 0.0}, "terrain": {"depth_guard_m": 0.0}},
    "command": {"mode": "depth", "depth": 99.8, "speed": 1.5},
    "events": [{"type": "command", "t": 20.0, "mode": "depth", "depth": 95.0, "speed": 1.5}],
    "checks": [{"metric": "final_mode", "kind": "equals", "value": "depth"},
               {"metric": "failsafe_first", "kind": "in", "values": ["none"]},
               {"metric": "seabed_contact_s", "kind": "max", "limit": 0.0},       # fails: it touched
               {"metric": "speed_rms_err_mps", "kind": "max", "limit": 0.5}],
}


@pytest.mark.slow
def test_text_checks_and_a_brief_contact_in_the_summary(tmp_path, software_bus):
    out = tmp_path / "out"
    r = run([str(write(tmp_path, BRIEF_CONTACT)), "--out", str(out), "--bus",
             software_bus.get("unix", software_bus["auvbus"])], tmp_path)
    assert r.returncode == 1, r.stderr + r.stdout                  # the contact check fails, as it must
    summary = json.loads((out / "summary.json").read_text())
    m = summary["metrics"]
    print(json.dumps({k: m[k] for k in ("final_mode", "failsafe_first", "seabed_contact_s", "seabed_clearance_min_m",
                                        "seabed_force_max_kn", "speed_rms_err_mps", "thrust_zero_s")}))
    assert [c["passed"] for c in summary["checks"]] == [True, True, False, True]
    assert summary["checks"][0]["name"] == "final_mode == depth"
    assert m["seabed_contact_s"] > 0.0 and m["seabed_force_max_kn"] > 0.0 and m["seabed_clearance_min_m"] < 0.0
    assert "seabed contact:" in r.stdout and "the bottom pushing back" in r.stdout
    assert "Seabed contact" in (out / "report.md").read_text()


@pytest.mark.slow
@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_ctrl_c_tears_everything_down(tmp_path, sig):
    """SIGINT (Ctrl-C) or SIGTERM (a supervisor, CI) to `sil run` mid-run: exit 1, 'interrupted',
    and no process of the run is left (the bus was the one left over before SIGTERM was handled)."""
    import signal
    import time

    sc = dict(SCENARIO, name="long", duration_s=3000.0, checks=[])
    out = tmp_path / "o"
    # SIGINT at its default in the child: a shell starts a background job with SIGINT ignored, and
    # Python then installs no KeyboardInterrupt handler; the test is about Ctrl-C at a terminal
    p = subprocess.Popen([sys.executable, "-m", "sil", "run", str(write(tmp_path, sc)), "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 60
    while not (out / ".long.progress").exists():     # the plant has stepped: the run is under way
        assert time.monotonic() < deadline and p.poll() is None, "the run did not start"
        time.sleep(0.05)
    p.send_signal(getattr(signal, sig))
    _, err = p.communicate(timeout=60)
    assert p.returncode == 1 and "interrupted" in err

    left = mentioning(str(tmp_path))
    assert not left, f"processes of the interrupted run still alive: {left}"


@pytest.mark.slow
def test_regress_says_how_far_a_metric_drifted(tmp_path):
    """A drift is reported with its figures (baseline, value, allowed), so a CI log tells how far."""
    base = json.loads(configs.path("baselines/fig3.4_speed.json").read_text())
    folder = tmp_path / "baselines"
    folder.mkdir()
    moved = dict(base, energy_total_kj=base["energy_total_kj"] + 10.0)
    (folder / "fig3.4_speed.json").write_text(json.dumps(moved))
    r = subprocess.run([sys.executable, "-m", "sil", "regress", "--only", "fig3.4_speed", "--baselines", str(folder),
                        "--out", str(tmp_path / "o")], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert r.returncode == 1, r.stdout + r.stderr
    line = next(ln for ln in r.stdout.splitlines() if ln.strip().startswith("energy_total_kj:"))
    assert f"baseline {moved['energy_total_kj']:.6g}" in line and "allowed +-0.5" in line and "(-10" in line, line
    assert "drift: ['energy_total_kj']" in r.stdout     # nothing else moved: the run itself is the same
    # what the regression keeps of a run: its record as .npz, the flight log with the bus' frames,
    # no plant CAN log unless asked; a run that failed (here: drifted) gets its CSV as well
    from autopilot.dflog import read
    from plant_sim.record import load

    o = tmp_path / "o"
    assert not (o / "fig3.4_speed.asc").exists()
    npz, csv = load(o / "fig3.4_speed.npz"), load(o / "fig3.4_speed.csv")
    assert np.array_equal(npz, csv, equal_nan=True) and len(npz) == 4001
    kinds = {n for n, _ in read(o / "fig3.4_speed.autopilot.bin", ["CANR", "CANT"])}
    assert kinds == {"CANR", "CANT"}
    r = subprocess.run([sys.executable, "-m", "sil", "regress", "--only", "fig3.4_speed", "--can-log", "--out",
                        str(tmp_path / "o3")], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    assert (tmp_path / "o3" / "fig3.4_speed.asc").stat().st_size > 1_000_000
    assert not (tmp_path / "o3" / "fig3.4_speed.csv").exists()      # passed: the .npz only
    r = subprocess.run([sys.executable, "-m", "sil", "regress", "--only", "fig3.4_speed", "--baselines",
                        str(tmp_path / "none"), "--out", str(tmp_path / "o2")], capture_output=True, text=True,
                       timeout=60, cwd=tmp_path)
    assert r.returncode == 2 and "no such folder" in r.stderr


def test_seabed_contact_is_called_out():
    from sil.report import contact_warning

    assert contact_warning({"seabed_clearance_min_m": 3.2, "seabed_contact_s": 0.0}) is None
    assert contact_warning({"duration_s": 10.0}) is None                 # a run without a plant
    w = contact_warning({"seabed_clearance_min_m": -2.316, "seabed_contact_s": 21.2, "seabed_first_contact_s": 72.32})
    assert "21.20 s from 72.32 s" in w and "2.316 m" in w and "no contact force" in w
    w = contact_warning({"seabed_clearance_min_m": -0.083, "seabed_contact_s": 40.5, "seabed_first_contact_s": 72.3,
                         "seabed_force_max_kn": 14.04})
    assert "on the seabed for 40.50 s from 72.30 s" in w and "0.083 m" in w and "14.04 kN" in w


def test_a_child_runs_under_cprofile_with_auv_profile_dir(tmp_path, monkeypatch):
    """AUV_PROFILE_DIR (sil.procs.PROFILE_ENV): a `python -m` child writes DIR/NAME.prof at its exit."""
    import pstats

    from sil.procs import PROFILE_ENV, ProcessGroup

    monkeypatch.setenv(PROFILE_ENV, str(tmp_path / "prof"))
    with ProcessGroup(tmp_path / "logs") as g:
        c = g.start("probe", [sys.executable, "-m", "platform"])
        assert c.wait(timeout=60) == 0, c.tail()
    st = pstats.Stats(str(tmp_path / "prof" / "probe.prof"))
    assert any("platform" in f for f, _, _ in st.stats)
