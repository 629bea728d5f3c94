"""The import graph's layers: autopilot/ and plant_sim/ never import each other and the autopilot needs
no simulator packages; inside them, each room sees only what it is meant to (the wire code, the
configuration data, the autopilot's parts through autopilot/interfaces.py, the plant's subsystems,
the SIL's metrics and orchestration)."""

import ast
import sys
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


def module_imports(path: Path, type_only: bool = False) -> set[str]:
    """The full module names ``path`` imports at run time (``type_only``: also those under ``if
    TYPE_CHECKING:``), relative imports resolved."""
    tree = ast.parse(path.read_text())
    skip: set[int] = set()
    if not type_only:
        for node in ast.walk(tree):
            if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING":
                skip |= {id(n) for b in node.body for n in ast.walk(b)}
    pkg = ".".join(path.relative_to(ROOT).with_suffix("").parts[:-1])
    out = set()
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(pkg.split(".")[: len(pkg.split(".")) - node.level + 1] + ([base] if base else []))
            out.add(base)
            out |= {f"{base}.{a.name}" for a in node.names}
    return out


def _files(*globs: str) -> list[Path]:
    return sorted(f for g in globs for f in ROOT.glob(g))


def _offenders(files: list[Path], banned: tuple[str, ...], type_only: bool = False) -> dict[str, set[str]]:
    out = {}
    for f in files:
        bad = {m for m in module_imports(f, type_only) if any(m == b or m.startswith(b + ".") for b in banned)}
        if bad:
            out[str(f.relative_to(ROOT))] = bad
    return out


def test_configuration_data_does_not_import_the_wire_code():
    """configs/ (the data and its schema validation) and configs/wire/ (the code that carries the
    contract's frames) are separate rooms: validation needs no codec, the codec no YAML loader."""
    assert (ROOT / "configs" / "wire" / "__init__.py").exists()
    # native.py: which build of the code runs (configs/native.py), asked by every package before its
    # modules load; the standard library alone, so that it adds nothing to any of them
    assert {f.name for f in (ROOT / "configs").glob("*.py")} == {"__init__.py", "schema.py", "native.py"}
    assert {m.split(".")[0] for m in module_imports(ROOT / "configs" / "native.py")} <= set(sys.stdlib_module_names)
    assert not _offenders(_files("configs/*.py"), ("configs.wire",), type_only=True)
    assert not _offenders(_files("configs/wire/*.py"), ("configs.schema", "yaml"), type_only=True)


def test_the_autopilots_parts_see_it_through_its_interfaces():
    """Modes, failsafes and the ground link never import the Autopilot (autopilot.core), not even
    for their annotations: they see autopilot.interfaces' Protocols."""
    parts = _files("autopilot/modes.py", "autopilot/failsafe.py", "autopilot/gcs/*.py")
    assert len(parts) >= 10
    assert not _offenders(parts, ("autopilot.core", "autopilot.cli"), type_only=True)


def test_the_ground_links_services_do_not_import_one_another_through_the_hub():
    """Each MAVLink service is a room of its own: none imports the hub (link.py) or the command
    service, and the transport imports no service."""
    services = _files("autopilot/gcs/*_service.py", "autopilot/gcs/streams.py", "autopilot/gcs/transport.py")
    assert not _offenders(services, ("autopilot.gcs.link",), type_only=True)
    assert not _offenders(_files("autopilot/gcs/transport.py"),
                          ("autopilot.gcs.param_service", "autopilot.gcs.mission_service",
                           "autopilot.gcs.command_service", "autopilot.gcs.streams"), type_only=True)


def test_the_plants_subsystems_do_not_import_the_plant():
    """mass, actuators, contact, power, sensors and kinematics take their own config slice; the plant
    (plant.py) assembles them and the node (node.py) puts it on the bus: no subsystem imports either
    at run time (sensors.py names Plant in its annotations only)."""
    subs = _files(*(f"plant_sim/{n}.py" for n in ("mass", "actuators", "contact", "power", "sensors",
                                                  "kinematics", "vbs", "hull", "foil", "seabed", "seawater")))
    assert len(subs) == 11
    assert not _offenders(subs, ("plant_sim.plant", "plant_sim.node", "plant_sim.cli"))


def test_metrics_and_report_do_not_import_the_orchestration():
    """sil/metrics.py (reused by the sweep) and sil/report.py know nothing of processes and buses."""
    assert not _offenders(_files("sil/metrics.py", "sil/report.py"),
                          ("sil.run", "sil.procs", "sil.lockstep", "sil.apnode", "sil.bus"), type_only=True)
