"""Killing a process mid-run: the other side notices, says so, and nothing is left behind.

* the plant killed (lockstep): the autopilot latches its plant failsafe within 0.5 s of the last
  frame, writes it to its status, and exits 3 once its lockstep timeout has passed;
* the autopilot killed (lockstep): the plant stops, saying no AP_SYNC came (exit 3);
* the autopilot killed (real time): the plant goes on holding the last commands;
* `sil run` reports which process died and what the autopilot did.
"""

import json
import os
import signal
import sys
import time

import numpy as np
import pytest

from tests.procs import commands, mentioning


def progressing(path, sim_s=0.0, timeout=60.0):
    """Wait until the plant's progress file says it has simulated at least ``sim_s``."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        text = path.read_text().split() if path.exists() else []
        if text and float(text[0]) >= sim_s:
            return
        time.sleep(0.05)
    raise AssertionError(f"the run did not reach {sim_s} s")


@pytest.mark.slow
def test_plant_killed_autopilot_failsafe_within_half_a_second(group):
    g, bus, tmp = group
    status = tmp / "ap.json"
    ap = g.start("ap", [sys.executable, "-m", "autopilot", "run", "--bus", bus, "--mode", "depth", "--depth", "30",
                        "--gcs", "none", "--timeout", "2", "--status-json", str(status)])
    prog = tmp / "prog"
    plant = g.start("plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--duration", "3000",
                              "--progress", str(prog)])
    progressing(prog, 10.0)                    # well under way: the autopilot has had the plant's frames
    plant.proc.send_signal(signal.SIGKILL)
    assert ap.wait(20) == 3                                    # lockstep: gives up after --timeout
    st = json.loads(status.read_text())
    assert [f["name"] for f in st["failsafes"]] == ["plant"]
    assert st["plant_lost_wall_s"] <= 0.5
    assert st["mode"] == "surface" and "FAILSAFE plant" in " ".join(n for _, n in st["notes"])
    print(f"\nplant killed: the autopilot's failsafe after {st['plant_lost_wall_s']:.3f} s")


@pytest.mark.slow
def test_autopilot_killed_plant_stops_in_lockstep(group):
    g, bus, tmp = group
    ap = g.start("ap", [sys.executable, "-m", "autopilot", "run", "--bus", bus, "--mode", "depth", "--depth", "30",
                        "--gcs", "none"])
    prog = tmp / "prog"
    plant = g.start("plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--duration", "3000",
                              "--progress", str(prog), "--timeout", "1"])
    progressing(prog)
    ap.proc.send_signal(signal.SIGKILL)
    assert plant.wait(20) == 3
    assert "no AP_SYNC" in plant.tail()


@pytest.mark.slow
def test_autopilot_killed_plant_holds_last_commands_in_real_time(group):
    g, bus, tmp = group
    ap = g.start("ap", [sys.executable, "-m", "autopilot", "run", "--bus", bus, "--realtime", "--mode", "manual",
                        "--speed", "1.0", "--pitch-deg", "0", "--gcs", "none"])
    rec = tmp / "rec.csv"
    prog = tmp / "prog"
    plant = g.start("plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--realtime", "--duration", "6",
                              "--record", str(rec), "--progress", str(prog)])
    progressing(prog, 2.0)                     # the autopilot has been commanding for a while
    t_kill = time.monotonic()
    ap.proc.send_signal(signal.SIGKILL)
    ap.wait(10)
    assert plant.wait(20) == 0                       # real time: it does not wait for anyone
    assert time.monotonic() - t_kill > 2.0
    from plant_sim.record import COLUMNS

    data = np.loadtxt(rec, delimiter=",", skiprows=1)
    thrust = data[:, COLUMNS.index("thrust")]
    tail = thrust[-50:]                               # the last second: after the kill
    assert tail.max() > 0 and np.allclose(tail, tail[0], atol=1e-6), "the last thrust command is not held"


@pytest.mark.slow
# sil.apnode: the autopilot as the harness runs it
@pytest.mark.parametrize("victim", ["plant_sim", "sil.apnode", "bus"])
def test_sil_run_reports_a_killed_process(tmp_path, victim):
    import subprocess

    import yaml

    sc = {"name": "long", "description": "killed mid-run", "duration_s": 3000.0,
          "plant": {"plant": {"initial": {"position_ned": [0.0, 0.0, 20.0], "body_velocity": [1.5, 0.0, 0.0],
                                          "thrust": 70.0}}},
          "command": {"mode": "depth", "depth": 20.0}, "events": [], "checks": []}
    path = tmp_path / "long.yaml"
    path.write_text(yaml.safe_dump(sc))
    out = tmp_path / "o"
    # the bus victim: sil run with a software bus of its own (--bus broker); else on its default pair
    bus = ["--bus", "broker"] if victim == "bus" else []
    p = subprocess.Popen([sys.executable, "-m", "sil", "run", str(path), "--out", str(out), *bus],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    progressing(out / ".long.progress", 10.0)
    if victim == "bus":      # the software bus: its ready file is under the run's output folder
        pid = next((q for q, args in commands().items()
                    if args[1:4] == ["-m", "sil", "bus"] and any(str(out) in a for a in args)), None)
    else:
        pid = next((p for p, args in commands().items() if victim in args and str(path) in args), None)
    assert pid is not None
    os.kill(pid, signal.SIGKILL)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 1
    if victim == "plant_sim":      # and the autopilot's account: its failsafe (a run cut short, issue 35)
        assert "the plant exited with status -9" in err and "failsafe plant" in err, err
    elif victim == "bus":    # named as what died, not whichever node exits first (issue 16)
        assert "the software bus (bus) exited with status -9: both nodes lost their bus" in err, err
    else:
        assert "the autopilot exited with status -9" in err, err
    if victim != "bus":            # what was flown, in the summary (the bus: no account of the nodes')
        summary = json.loads((out / "summary.json").read_text())
        assert summary["passed"] is False and 0 < summary["cut_short"]["long"]["sim_s"] < 3000.0, summary
    else:
        assert json.loads((out / "summary.json").read_text())["passed"] is False

    assert not mentioning(str(path)), "processes of the run left behind"


@pytest.mark.slow
@pytest.mark.parametrize("bus", ["pair", "broker"])
def test_sil_run_killed_with_9_leaves_nothing_running(tmp_path, bus):
    """``kill -9`` of `sil run` runs no handler of its: its bus, plant and autopilot used to run on
    (the bus forever, with its socket). Each child asks the kernel for SIGTERM when its parent dies
    (PR_SET_PDEATHSIG) and ends. On its default pair there is no broker; with --bus broker, one."""
    import subprocess

    import yaml

    import configs

    sc = yaml.safe_load(configs.path("scenarios/fig3.16_dive.yaml").read_text())
    sc["name"] = "long_dive"
    p = tmp_path / "long_dive.yaml"
    p.write_text(yaml.safe_dump(sc))
    out = tmp_path / "o"
    run = subprocess.Popen([sys.executable, "-m", "sil", "run", str(p), "--out", str(out),
                            *(["--bus", "broker"] if bus == "broker" else [])],
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        progressing(out / ".long_dive.progress", 5.0)
        kids = [pid for pid in mentioning(str(tmp_path)) if pid != run.pid]
        assert len(kids) >= (3 if bus == "broker" else 2), commands()   # the plant, the autopilot (the bus)
        os.kill(run.pid, signal.SIGKILL)
        run.wait(10)
        end = time.monotonic() + 30.0
        while mentioning(str(tmp_path)) and time.monotonic() < end:
            time.sleep(0.05)
        assert not mentioning(str(tmp_path)), {pid: commands().get(pid) for pid in mentioning(str(tmp_path))}
    finally:
        if run.poll() is None:
            run.kill()
            run.wait(10)


@pytest.mark.slow
def test_a_plant_waits_out_a_slow_autopilot_start_but_not_a_silent_one(group):
    """The first AP_SYNC has the start-up's allowance (--start-timeout), not the step's (--timeout):
    on a loaded 2-core CI machine an autopilot took over 5 s to start and the plant gave up on it
    (failsafe_min_altitude, CI of 2cd6054). Here the autopilot starts only once the plant has sent
    its step 0 again and again for longer than its --timeout; then the run is flown. A plant nobody
    answers still stops, at its --start-timeout, saying so."""
    from configs.wire import Contract, open_bus

    g, bus, tmp = group
    listener = open_bus(bus)
    try:
        plant = g.start("plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--duration", "20",
                                  "--timeout", "0.5", "--start-timeout", "120"])
        time_id = Contract()["PLANT_TIME"].frame_id
        sent = 0
        while sent < 5:                   # the first and four resends, 0.5 s apart: over 2 s unanswered
            m = listener.recv(60.0)
            assert m is not None, "the plant sent no PLANT_TIME"
            sent += m.arbitration_id == time_id
    finally:
        listener.shutdown()
    assert plant.poll() is None           # still waiting, well past its 0.5 s --timeout
    ap = g.start("ap", [sys.executable, "-m", "autopilot", "run", "--bus", bus, "--mode", "depth", "--depth", "10",
                        "--gcs", "none", "--end-with-plant"])
    assert plant.wait(120) == 0
    assert ap.wait(30) == 0
    alone = g.start("alone", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--duration", "20",
                              "--start-timeout", "1"])
    assert alone.wait(60) == 3
    assert "no AP_SYNC for step 0 within 1.0 s (the autopilot never answered)" in alone.tail()


@pytest.mark.parametrize("module", ["autopilot run", "plant_sim node"])
@pytest.mark.parametrize("flag, value", [("--timeout", "0"), ("--start-timeout", "-1"), ("--start-timeout", "nan")])
def test_a_timeout_that_is_not_a_positive_number_is_refused(module, flag, value):
    import subprocess

    r = subprocess.run([sys.executable, "-m", *module.split(), "--bus", "virtual:unused", flag, value],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    assert flag in r.stderr and "allowed a finite number of seconds above 0" in r.stderr


@pytest.mark.parametrize("module", ["autopilot run", "plant_sim node"])
@pytest.mark.parametrize("value", ["-1", "100001"])
def test_a_lockstep_poll_out_of_its_range_is_refused(module, value):
    import subprocess

    r = subprocess.run([sys.executable, "-m", *module.split(), "--bus", "virtual:unused", "--spin-us", value],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    assert f"--spin-us: {value} us: allowed 0 (sleep at once) to 100000 us" in r.stderr


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_plant_waiting_for_its_autopilot_stops_when_asked(group, sig):
    """SIGTERM or Ctrl-C to a plant whose autopilot never came: it stops within its wait's half
    second, not at its start timeout (60 s), and still writes its record and summary. Stopped
    before its duration, it exits with the signal's conventional status (128 + its number), so that
    no caller takes the run for a whole one (issue 35)."""
    g, bus, tmp = group
    rec, prog = tmp / "plant.npz", tmp / "prog"
    plant = g.start("plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--duration", "100",
                              "--record", str(rec), "--progress", str(prog)])
    end = time.monotonic() + 60.0
    while not prog.exists():          # made after its signal handlers, just before the first wait
        assert plant.poll() is None and time.monotonic() < end, plant.tail()
        time.sleep(0.05)
    t0 = time.monotonic()
    plant.proc.send_signal(sig)
    assert plant.wait(30.0) == 128 + sig, plant.tail()
    assert time.monotonic() - t0 < 30.0      # the start timeout is 60 s
    summary = plant.stdout_json()
    assert summary["steps"] == 0 and rec.exists()
    assert summary["ended"] == f"stopped by {sig.name}" and summary["duration_s"] == 100.0
