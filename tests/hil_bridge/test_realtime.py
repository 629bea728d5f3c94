"""Real time end to end: the plant in real time on the simulation bus, the autopilot in real time on
the target's bus, the bridge between them (`sil run --hil`). The run is checked for what it does
(altitude kept as in lockstep, no frame dropped by the bridge, real-time options reported); its
timing figures (tick lateness p99, overruns) are printed: they are the wall clock's and belong to
the scenario's budget checks, which `sil run` reports."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_hil_real_time_end_to_end(tmp_path):
    out = tmp_path / "o"
    r = subprocess.run([sys.executable, "-m", "sil", "run", str(ROOT / "configs/scenarios/realtime/hil_altitude.yaml"),
                        "--hil", "--out", str(out), "--sched-fifo", "50", "--cpus", "1", "--gc-freeze"],
                       capture_output=True, text=True, timeout=180, cwd=ROOT)
    summary = json.loads((out / "summary.json").read_text())
    m = summary["metrics"]
    st = json.loads((out / "hil_altitude.autopilot.json").read_text())
    print(f"\nHIL real time: tick lateness p99 {m['tick_lateness_p99_us']} us, max {m['tick_lateness_max_us']} us, "
          f"overruns {m['overruns']}; bridge p99 {m['bridge_sim_to_target_latency_p99_us']} / "
          f"{m['bridge_target_to_sim_latency_p99_us']} us; options {st['realtime_options']}")
    assert r.returncode in (0, 1), r.stderr            # 1: a timing budget missed on a loaded machine
    assert m["altitude_rms_m"] < 2.0
    assert m["bridge_sim_to_target_frames"] > 9000 and m["bridge_target_to_sim_frames"] > 3000
    assert m["bridge_sim_to_target_dropped"] == 0 and m["bridge_target_to_sim_dropped"] == 0
    assert st["lateness"]["ticks"] >= 1450   # 50 Hz for 30 s, from the plant's first data to its stop
    assert set(st["realtime_options"]) == {"sched_fifo", "cpu_affinity", "gc"}
    failed = [c["name"] for c in summary["checks"] if not c["passed"]]
    assert all(n.startswith(("overruns", "tick_lateness")) for n in failed), failed


@pytest.mark.slow
def test_hil_ground_link_through_the_bridge(tmp_path):
    """`sil run --hil --gcs EP`: the target autopilot's MAVLink goes to the bridge, which routes it to
    the ground station; the station hears the vehicle at its configured rates."""
    import yaml

    from tests.station import listen_while

    sc = yaml.safe_load((ROOT / "configs/scenarios/realtime/hil_altitude.yaml").read_text())
    sc["duration_s"], sc["checks"] = 6.0, []
    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump(sc))
    code, out, got = listen_while(lambda port: [sys.executable, "-m", "sil", "run", str(path), "--hil", "--out",
                                                str(tmp_path / "o"), "--gcs", f"udpout:127.0.0.1:{port}"], ROOT)
    assert code == 0, out
    n: dict = {}
    for _, m in got:
        n[m.get_type()] = n.get(m.get_type(), 0) + 1
    assert n.get("HEARTBEAT", 0) >= 4 and n.get("ATTITUDE", 0) >= 40, n      # 1 Hz and 10 Hz for ~6 s
    bridge = json.loads((tmp_path / "o" / "hil_altitude.bridge.json").read_text())
    assert bridge["mavlink"]["to_stations"] >= sum(n.values())
