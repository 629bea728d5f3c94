#!/usr/bin/env python3
"""Build the target computer's wheel: the autopilot and its configs, nothing of the simulator.

    python scripts/build_target_wheel.py [--out dist]

The wheel (``auv_autopilot_target-VERSION-py3-none-any.whl``) carries ``autopilot/`` and the
parts of ``configs/`` the autopilot reads (its config, the parameter table, the schemas, the DBC)
and depends on the project's runtime set only (``[project] dependencies`` of pyproject.toml: no
numpy, scipy, gsw or matplotlib). Copy it to the target with a wheelhouse made on a machine with
an index (``pip download -d wheelhouse WHEEL``) and install it there (docs/deploy.md).
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CONFIG_FILES = ["__init__.py", "schema.py", "native.py", "autopilot.yaml", "params.yaml"]
CONFIG_DIRS = ["schema", "can", "wire"]


def stage(dst: Path) -> str:
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    shutil.copytree(ROOT / "autopilot", dst / "autopilot", ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    (dst / "configs").mkdir()
    for f in CONFIG_FILES:
        shutil.copy2(ROOT / "configs" / f, dst / "configs" / f)
    for d in CONFIG_DIRS:
        shutil.copytree(ROOT / "configs" / d, dst / "configs" / d, ignore=shutil.ignore_patterns("__pycache__"))
    deps = ",\n    ".join(f'"{d}"' for d in meta["dependencies"])
    (dst / "pyproject.toml").write_text(f'''[build-system]
requires = ["setuptools>=77", "wheel"]
build-backend = "setuptools.build_meta"

[project]
name = "auv-autopilot-target"
version = "{meta["version"]}"
description = "The AUV autopilot alone, for a target computer (built from {meta["name"]})"
requires-python = "{meta["requires-python"]}"
license = "{meta["license"]}"
dependencies = [
    {deps},
]

[project.scripts]
auv-autopilot = "autopilot.__main__:console"

[tool.setuptools]
packages = {{ find = {{ include = ["autopilot*", "configs*"] }} }}

[tool.setuptools.package-data]
configs = ["*.yaml", "schema/*.yaml", "can/*.dbc", "can/*.dbc.json"]
''')
    return meta["version"]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="dist", help="where the wheel goes (default dist/)")
    args = ap.parse_args(argv)
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="auv-target-") as tmp:
        version = stage(Path(tmp))
        r = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps",
                            "-w", str(out), tmp], capture_output=True, text=True)
        if r.returncode != 0:
            print(r.stdout + r.stderr, file=sys.stderr)
            return 1
    wheel = next(out.glob(f"auv_autopilot_target-{version}-*.whl"))
    print(wheel)
    return 0


if __name__ == "__main__":
    sys.exit(main())
