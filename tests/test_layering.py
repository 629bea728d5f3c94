"""autopilot/ and plant_sim/ never import each other; the autopilot needs no simulator packages."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SIM_ONLY = {"scipy", "gsw", "matplotlib", "plant_sim", "sil", "hil_bridge"}


def imports(pkg: str) -> dict[str, set[str]]:
    out = {}
    for f in (ROOT / pkg).rglob("*.py"):
        names = set()
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.Import):
                names |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names.add(node.module.split(".")[0])
        out[str(f.relative_to(ROOT))] = names
    return out


def test_autopilot_imports_nothing_of_the_simulator():
    bad = {f: n & SIM_ONLY for f, n in imports("autopilot").items() if n & SIM_ONLY}
    assert not bad, bad


def test_plant_does_not_import_the_autopilot():
    bad = {f: n for f, n in imports("plant_sim").items() if "autopilot" in n}
    assert not bad, bad


def test_configs_imports_neither():
    bad = {f: n & {"autopilot", "plant_sim", "sil", "hil_bridge"} for f, n in imports("configs").items()
           if n & {"autopilot", "plant_sim", "sil", "hil_bridge"}}
    assert not bad, bad


def test_flight_code_carries_no_harness_code():
    """Scenarios and fault injection are the SIL's (sil/driver.py, sil/apnode.py): `autopilot run`
    takes no --scenario and the Autopilot has no fault-injection hook, so a target has neither."""
    import subprocess
    import sys

    from autopilot.core import Autopilot

    assert not hasattr(Autopilot, "inject_busy")
    r = subprocess.run([sys.executable, "-m", "autopilot", "run", "--bus", "virtual:x", "--scenario", "s.yaml"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and "unrecognized arguments: --scenario" in r.stderr
    code = "\n".join(f.read_text() for f in (ROOT / "autopilot").rglob("*.py"))
    assert "configs.load(\"scenario\"" not in code and "'scenario'" not in code
