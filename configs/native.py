"""The native build: the loop's modules compiled by mypyc, used only while they match their sources.

``scripts/build_native.py`` (``make native``, part of ``make run`` and ``make test``) compiles the
modules of ``MODULES`` (the plant's physics, the autopilot's tasks and controllers, the contract's
codec) with mypyc into ``<venv>/auv-native/`` and writes there a manifest of each source's SHA-256.
The same Python code, run as C: the same IEEE double operations in the same order, so a run is the
same to the last bit (``tests/sil/test_native.py``), about twice as fast (docs/performance.md).

Each package of those modules calls :func:`enable` first thing in its ``__init__``; it puts the
package's compiled folder ahead of its sources on the package's ``__path__`` when

* ``AUV_PURE_PYTHON`` is unset or empty (set it to run the Python sources, as ``make test`` does:
  the tests check the code a target without a compiler runs), and
* the build is there, for this Python, and every source of ``MODULES`` hashes as at the build.

A source edited since the build makes the whole build stale (its modules call one another natively):
the process then runs the Python sources and says so once on stderr. Nothing here needs more than
the standard library: a target computer runs the pure Python autopilot, or a build of its own.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from pathlib import Path

ENV_PURE = "AUV_PURE_PYTHON"
ROOT = Path(__file__).resolve().parents[1]          # the project's root, where MODULES' paths start
NATIVE_DIR = Path(sys.prefix) / "auv-native"         # in the virtual environment (make clean removes it)
MANIFEST = "manifest.json"
GROUP = "auv_native"                                 # the shared library: auv_native__mypyc*.so, at its root

# What the loop spends its time in (cProfile of sil bench's loops, docs/performance.md). No module
# here may define a subclass of RuntimeError (mypyc refuses it: plant_sim/errors.py), be
# monkeypatched or subclassed by code outside the build.
MODULES = (
    "plant_sim/actuators.py", "plant_sim/contact.py", "plant_sim/foil.py", "plant_sim/hull.py",
    "plant_sim/kinematics.py", "plant_sim/mass.py", "plant_sim/plant.py", "plant_sim/power.py",
    "plant_sim/seabed.py", "plant_sim/seawater.py", "plant_sim/sensors.py", "plant_sim/vbs.py", "plant_sim/node.py",
    "plant_sim/record.py",
    "autopilot/busio.py", "autopilot/controllers.py", "autopilot/core.py", "autopilot/failsafe.py",
    "autopilot/guidance.py", "autopilot/modes.py", "autopilot/navigation.py", "autopilot/scheduler.py",
    "autopilot/state.py", "autopilot/terrain.py", "autopilot/vbs.py", "autopilot/authority.py", "autopilot/dflog.py",
    "autopilot/flightlog.py",
    "autopilot/control/filters.py", "autopilot/control/pid.py", "autopilot/control/ratelimit.py",
    "configs/wire/contract.py", "configs/wire/e2e.py", "configs/wire/link.py", "configs/wire/logport.py",
    "configs/wire/ports.py", "autopilot/clock.py", "autopilot/timeutil.py",
)

_state: dict[str, object] = {}


def digest(rel: str) -> str:
    """SHA-256 of the source ``rel`` (a path of MODULES) as it is now."""
    return hashlib.sha256((ROOT / rel).read_bytes()).hexdigest()


def _check() -> tuple[bool, str]:
    """Whether the build may be used, and why not."""
    if os.environ.get(ENV_PURE):
        return False, f"{ENV_PURE} is set"
    man = NATIVE_DIR / MANIFEST
    if not man.is_file():
        return False, f"no native build in {NATIVE_DIR} (make native builds one)"
    try:
        m = json.loads(man.read_text())
        mods = m["modules"]
        py = m["python"]
    except (OSError, ValueError, KeyError, TypeError) as exc:
        return False, f"{man}: unreadable ({exc}); make native rebuilds it"
    if py != sys.version:
        return False, f"{NATIVE_DIR} was built for Python {py.split()[0]}, this is {sys.version.split()[0]}"
    if sorted(mods) != sorted(MODULES):
        return False, f"{NATIVE_DIR} holds another set of modules than configs/native.py names; make native"
    for rel in MODULES:
        try:
            now = digest(rel)
        except OSError as exc:
            return False, f"{rel}: {exc}"
        if now != mods[rel]:
            return False, f"{rel} changed since the native build (make native rebuilds it)"
    return True, ""


def active() -> bool:
    """True if this process runs the compiled modules (decided once, at the first package's import)."""
    if "ok" not in _state:
        ok, why = _check()
        _state["ok"], _state["why"] = ok, why
        if not ok and (NATIVE_DIR / MANIFEST).is_file() and not os.environ.get(ENV_PURE):
            print(f"auv-native: running the Python sources: {why}", file=sys.stderr)
    return bool(_state["ok"])


def why_not() -> str:
    """Why the build is not used ('' when it is)."""
    active()
    return str(_state["why"])


def describe() -> str:
    """One line for a benchmark's output: which build ran and, for the sources, why."""
    return "native (mypyc, make native)" if active() else f"Python sources ({why_not()})"


def _load_group() -> None:
    """Load the build's shared library (``auv_native__mypyc``, which every compiled module imports)
    from its file into ``sys.modules``. Not by putting the build's root on ``sys.path``: its package
    folders (``configs/``, ... without ``__init__.py``) would then be namespace packages to any
    process that imports ``configs`` after it, ahead of the editable install's finder (a Dask worker
    of sil regress, which inherits ``sys.path``, imported an empty ``configs``)."""
    name = f"{GROUP}__mypyc"
    if name in sys.modules:
        return
    import importlib.machinery
    import importlib.util

    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        f = NATIVE_DIR / f"{name}{suffix}"
        if f.is_file():
            spec = importlib.util.spec_from_file_location(name, f)
            assert spec is not None and spec.loader is not None
            mod = importlib.util.module_from_spec(spec)
            sys.modules[name] = mod
            spec.loader.exec_module(mod)
            return


def enable(package: str, path: list[str]) -> None:
    """Put ``package``'s compiled folder first on its ``__path__`` (the list passed) if the build is
    valid, and load the build's shared library."""
    if not active():
        return
    _load_group()
    d = str(NATIVE_DIR.joinpath(*package.split(".")))
    if d not in path and os.path.isdir(d):
        path.insert(0, d)
