"""`sil bench --peer DIR`: ours beside PythonVehicleSimulator. The figures are a benchmark's (printed,
not judged here); this checks that a wrong folder is refused clearly, and, where a PVS checkout is
named by AUV_PEER_PVS, that one short round gives every figure."""

import json
import os
import subprocess
import sys

import pytest


def test_a_folder_without_the_peer_exits_2(tmp_path):
    r = subprocess.run([sys.executable, "-m", "sil", "bench", "--peer", str(tmp_path)], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 2 and "no python_vehicle_simulator package" in r.stderr, r.stderr


@pytest.mark.slow
@pytest.mark.skipif(not os.environ.get("AUV_PEER_PVS"), reason="AUV_PEER_PVS names no PythonVehicleSimulator checkout")
def test_one_round_beside_the_peer():
    r = subprocess.run([sys.executable, "-m", "sil", "bench", "--peer", os.environ["AUV_PEER_PVS"], "--rounds", "1",
                        "--sim-s", "20", "--json"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    res = json.loads(r.stdout)
    assert res["plant_step_us"]["ours"] > 0 and res["plant_step_us"]["peer"] > 0
    assert set(res["ratios"]) == {"plant_cost_per_sim_s", "loop_inprocess_rt", "loop_two_process_rt"}
