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
