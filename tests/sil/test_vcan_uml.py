"""Real SocketCAN where this kernel has none: the bus conformance tests and a lockstep SIL scenario
over `socketcan:vcan0` inside a user-mode Linux guest (scripts/uml-run.sh), the scenario's
trajectory compared with the same scenario over the software bus on the host. Where the host
kernel has vcan the conformance tests run natively (tests/sil/test_bus.py) and so does the
scenario here; where the guest cannot run, the tests skip with the reason (VCAN_REQUIRED=1: fail)."""

import json
import os
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
UML = ROOT / "scripts" / "uml-run.sh"
SCENARIO = ROOT / "configs" / "scenarios" / "fig3.4_speed.yaml"


def native_vcan() -> bool:
    try:
        s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
        s.bind(("vcan0",))
        s.close()
        return True
    except (OSError, AttributeError):
        return False


@pytest.fixture(scope="module")
def where():
    if native_vcan():
        return "native"
    r = subprocess.run([str(UML), "--check"], capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        why = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else f"uml-run exited {r.returncode}"
        if os.environ.get("VCAN_REQUIRED") == "1":
            pytest.fail(f"VCAN_REQUIRED=1 but {why}")
        pytest.skip(why[:400])
    return "uml"


def in_guest(args, share, timeout=1800):
    # the guest's own limit (uml-run.sh --timeout, 300 s by default) well above what the scenario takes
    # in a guest on a loaded machine (UML 6.1: 100-250 s; 7.2 with seccomp: ~50 s)
    return subprocess.run([str(UML), "--share", str(share), "--timeout", str(timeout - 60), "--", *args],
                          capture_output=True, text=True, timeout=timeout, cwd=ROOT,
                          env=dict(os.environ, VCAN_REQUIRED="1"))


@pytest.mark.slow
def test_bus_conformance_over_vcan(where, tmp_path):
    if where == "native":
        pytest.skip("the host has vcan0: tests/sil/test_bus.py runs these natively")
    r = in_guest([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "tests/sil/test_bus.py", "-k",
                  "vcan"], tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "passed" in r.stdout and "skipped" not in r.stdout


def warn_on_overruns(scenario: Path, folder: Path) -> Path:
    """The scenario with its overrun failsafe out of reach: in a user-mode Linux guest the
    autopilot's CPU-time clock advances in 10 ms steps, so the lockstep scheduler cannot take the
    time the guest lost the CPU out of its tasks' wall times, and the guest runs several times slower
    than the host: the overrun failsafe latched there (273 'overruns' in 5 s, surfacing at 5.2 s:
    another flight). Set to warn it still latched beside a full test suite (386 overruns; as a
    failsafe it ends the window the flight metrics are taken over: speed_rms_err_mps and
    thrust_zero_s missing), so its count is set beyond what a window can hold (the failsafe keeps
    the last 1024 overrun times) as well. Both runs fly this same configuration, so the comparison
    below stays bit for bit; neither changes anything in the control."""
    s = yaml.safe_load(scenario.read_text())
    fs = s.setdefault("autopilot", {}).setdefault("failsafe", {})
    fs["overrun_action"] = "warn"
    fs["overruns"] = 100000
    out = folder / scenario.name
    out.write_text(yaml.safe_dump(s, sort_keys=False))
    return out


@pytest.mark.slow
def test_lockstep_scenario_over_vcan_matches_the_software_bus(where, tmp_path, software_bus):
    host_out, guest_out = tmp_path / "host", tmp_path / "guest"
    scenario = warn_on_overruns(SCENARIO, tmp_path)
    r = subprocess.run([sys.executable, "-m", "sil", "run", str(scenario), "--out", str(host_out), "--bus",
                        software_bus.get("unix", software_bus["auvbus"])], capture_output=True, text=True,
                       timeout=600, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    cmd = [sys.executable, "-m", "sil", "run", str(scenario), "--out", str(guest_out), "--bus", "socketcan:vcan0"]
    if where == "native":
        g = subprocess.run(cmd, capture_output=True, text=True, timeout=600, cwd=ROOT)
    else:
        g = in_guest(cmd, tmp_path)
    assert g.returncode == 0, g.stdout + g.stderr
    if where == "uml":
        # in a user-mode Linux guest the autopilot's thread CPU time advances in 10 ms steps: its
        # timing checks (overruns, task p99) are the guest's clock's, not a vehicle's (6-273 overruns
        # there against the check's 50), and sil run reports them without judging them
        # (sil/metrics.CLOCK_JUDGE_US); every other check is judged and passed. The flight itself is
        # compared bit for bit below.
        summary = json.loads((guest_out / "summary.json").read_text())
        assert summary["metrics"]["host_cpu_clock_step_us"] >= 1000.0, summary["metrics"]
        unjudged = [c["name"] for c in summary["checks"] if not c["judged"]]
        assert unjudged and all(n.startswith("overruns") or "_p99_us" in n for n in unjudged), unjudged
    a = np.loadtxt(host_out / "fig3.4_speed.csv", delimiter=",", skiprows=1)
    b = np.loadtxt(guest_out / "fig3.4_speed.csv", delimiter=",", skiprows=1)
    same = a.shape == b.shape and np.array_equal(a, b, equal_nan=True)      # nav: NaN before the first AP_NAV
    assert same, "the trajectory over vcan0 differs from the software bus'"
