"""The flight log replayed into a new autopilot (``python -m autopilot replay``): what it sends must
be the log's CANT to the bit; with a changed gain, the report says where the outputs diverge. And a
log cut off by a kill reads back to its last whole record."""

import json
import signal
import subprocess
import sys

import pytest
from pymavlink import DFReader
from pymavlink.dialects.v20 import common as mav

from autopilot.dflog import read
from autopilot.replay import replay
from tests.sil.test_kill import progressing


def _replay_cli(log, *extra):
    p = subprocess.run([sys.executable, "-m", "autopilot", "replay", str(log), "--json", str(log) + ".json", *extra],
                       capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout + p.stderr, json.loads((log.parent / (log.name + ".json")).read_text())


@pytest.mark.slow
def test_a_regression_scenarios_log_replays_bit_for_bit_and_a_changed_gain_diverges(tmp_path):
    # fig3.8_depth: the thesis' depth steps (command events at their times) in lockstep, sil run as CI runs it
    out = tmp_path / "out"
    p = subprocess.run([sys.executable, "-m", "sil", "run", "configs/scenarios/fig3.8_depth.yaml", "--out", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    log = out / "fig3.8_depth.autopilot.bin"
    rc, text, r = _replay_cli(log)
    print("\n" + text)
    assert rc == 0 and r["identical"], text
    assert r["ticks"] == r["log_ticks"] > 9000 and r["frames_replayed"] == r["frames_logged"] > 80_000
    assert r["inputs_left"] == 0
    rc, text, r = _replay_cli(log, "--param", "DEPTH_KP=6.0")
    print(text)
    assert rc == 0 and not r["identical"] and "outputs diverge from" in text
    first = r["first_difference"]
    # the depth loop's output is the bow planes' angle: it moves first, on the start's small depth
    # error (5.6 s in), well before the step at 30 s
    assert first["frame"] == "ACT_PLANES_1" and first["t_s"] < 30.0
    assert r["signals"]["ACT_PLANES_1.fin0"]["max_diff"] > 0.01      # rad
    assert r["frames_replayed"] == r["frames_logged"]                  # the same ticks, other values
    # the SIL's report from the log alone: the figures the run's own metrics (from the plant's truth) gave
    p = subprocess.run([sys.executable, "-m", "sil", "report", str(log), "--out", str(tmp_path / "fromlog")],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    sim = json.loads((out / "fig3.8_depth.metrics.json").read_text())
    got = json.loads((tmp_path / "fromlog" / "fig3.8_depth.autopilot.metrics.json").read_text())
    assert (tmp_path / "fromlog" / "report.md").exists() and (tmp_path / "fromlog" / "trajectory.png").exists()
    # measured (the log) against true (the plant): the thesis' scenarios have perfect sensors. The
    # speed's error is small and sampled differently (the log's u is the DVL's as the attitude task
    # had it, at its rate; the plant's every step): 10-20 % apart, hence its wider tolerance
    for k, tol in (("depth_rms_m", 0.01), ("depth_max_err_m", 0.01), ("pitch_max_deg", 0.01),
                   ("energy_total_kj", 0.01), ("speed_rms_err_mps", 0.2), ("saturation_fore_s", 0.05)):
        assert got[k] == pytest.approx(sim[k], rel=tol, abs=1e-3), (k, got[k], sim[k])
    assert got["final_mode"] == sim["final_mode"] and got["mode_changes"] == sim["mode_changes"]
    assert "nav_error_rms_m" not in got          # no truth in a log: not guessed


def _upload(s, items):
    from tests.gcs.test_link import latlon

    s.gcs.mav.mission_count_send(1, 1, len(items), 0)
    for _ in range(len(items)):
        req = s.wait_for("MISSION_REQUEST_INT")
        n, e, z = items[req.seq]
        lat, lon = latlon(n, e)
        s.gcs.mav.mission_item_int_send(1, 1, req.seq, mav.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
                                        mav.MAV_CMD_NAV_WAYPOINT, 0, 1, 0, 1.5, 0, 0, lat, lon, z, 0)
    return s.wait_for("MISSION_ACK")


@pytest.mark.slow
def test_a_ground_stations_commands_replay_bit_for_bit(session, tmp_path):
    """Parameter sets, set points, speed, arming, a mission uploaded, started and moved on, a mode:
    each journaled where the link gave it (in its task, or before the tick's tasks), given again
    there by the replay."""
    log = tmp_path / "gcs.bin"
    s = session(depth=20.0, flight_log=log,
                ap_overrides={"navigation": {"start_north_m": 0.0, "start_east_m": 0.0}})
    s.run(2.0)
    s.gcs.mav.param_set_send(1, 1, b"DEPTH_KP", 3.0, mav.MAV_PARAM_TYPE_REAL32)
    s.gcs.mav.param_set_send(1, 1, b"PITCH_KD", 3.5, mav.MAV_PARAM_TYPE_REAL32)    # two in one tick: both land
    s.wait_for("PARAM_VALUE", param_id="PITCH_KD")
    s.run(1.0)
    from autopilot.gcs.params import ParamTable

    table = ParamTable()
    assert table.get(s.ap.cfg, table.lookup("DEPTH_KP")) == 3.0 and table.get(s.ap.cfg, table.lookup("PITCH_KD")) == 3.5

    def command(c, *params):
        p = list(params) + [0.0] * (7 - len(params))
        s.gcs.mav.command_long_send(1, 1, c, 0, *p)
        return s.wait_for("COMMAND_ACK", command=c).result

    assert command(mav.MAV_CMD_DO_CHANGE_ALTITUDE, -25.0, mav.MAV_FRAME_GLOBAL_RELATIVE_ALT) == 0
    s.run(3.0)
    assert command(mav.MAV_CMD_DO_CHANGE_SPEED, 0, 1.8) == 0
    s.run(2.0)
    assert command(mav.MAV_CMD_COMPONENT_ARM_DISARM, 0) == 0
    s.run(1.0)
    assert command(mav.MAV_CMD_COMPONENT_ARM_DISARM, 1) == 0
    assert _upload(s, [(0.0, 0.0, -20.0), (300.0, 0.0, -20.0), (300.0, 300.0, -22.0)]).type == 0
    assert command(mav.MAV_CMD_MISSION_START, 0, 0) == 0
    s.run(5.0)
    s.gcs.mav.mission_set_current_send(1, 1, 1)
    s.run(5.0)
    assert command(mav.MAV_CMD_DO_SET_MODE, mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, 4) in (0, 2)
    s.run(2.0)
    s.flight_log.close()
    from autopilot.replay import CMD, Inputs

    cmds = {x[3][0] for x in Inputs(log).stream if x is not None and x[0] == CMD}
    assert {"param", "hold_depth", "set_speed", "arm", "start_mission", "set_mission_index"} <= set(cmds), cmds
    r = replay(log)
    assert r["identical"], r["first_difference"]
    assert r["ticks"] == r["log_ticks"] and r["inputs_left"] == 0 and r["frames_logged"] > 5000


@pytest.mark.slow
def test_a_real_time_log_replays_bit_for_bit(group):
    """Real time: ticks on the monotonic clock, frames taken between them at their own times, the
    task timing measured on the wall clock: the log has all of it."""
    g, bus, tmp = group
    log = tmp / "rt.bin"
    ap = g.start("ap", [sys.executable, "-m", "autopilot", "run", "--bus", bus, "--realtime", "--mode", "depth",
                        "--depth", "22", "--gcs", "none", "--log", str(log), "--duration", "6"])
    plant = g.start("plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--realtime",
                              "--duration", "8"])
    assert ap.wait(60) == 0
    plant.wait(60)
    r = replay(log)
    assert not r["lockstep"] and r["identical"], r["first_difference"]
    assert r["ticks"] >= 250 and r["frames_logged"] > 2000        # 6 s at 50 Hz


@pytest.mark.slow
def test_a_log_cut_off_by_a_kill_reads_to_its_last_whole_record(group):
    g, bus, tmp = group
    log = tmp / "killed.bin"
    prog = tmp / "prog"
    ap = g.start("ap", [sys.executable, "-m", "autopilot", "run", "--bus", bus, "--mode", "depth", "--depth", "30",
                        "--gcs", "none", "--log", str(log)])
    g.start("plant", [sys.executable, "-m", "plant_sim", "node", "--bus", bus, "--duration", "3000",
                      "--progress", str(prog), "--timeout", "1"])
    progressing(prog, 60.0)                    # a minute flown: the writer thread has written ~1.5 MB
    size_before = log.stat().st_size
    ap.proc.send_signal(signal.SIGKILL)        # mid-write: no close, no flush of the ring
    ap.wait(20)                                # dead: the file is as the kill left it
    size = log.stat().st_size
    assert size >= size_before > 100_000
    recs = read(log)
    ours = len(recs)
    tun = [v for n, v in recs if n == "CTUN"]
    assert tun and tun[-1][0] >= 50_000_000           # records up to within the last few seconds
    dfr = DFReader.DFReader_binary(str(log), zero_time_base=True)
    n = 0
    while dfr.recv_msg() is not None:
        n += 1
    # DFReader reads every whole record ours does (it counts FMT records among its messages too)
    assert n >= ours - 5 and n > 10_000
    print(f"\nkilled after {tun[-1][0] / 1e6:.1f} s: {size} bytes, {ours} records read back")
