"""The project's configuration: YAML data with declared schemas, and the loader both sides use.

``configs/`` holds the wire contract (``can/auv.dbc``) and every tunable number, and the code
that validates them (``schema.py``). The code that carries the contract's frames (codec, E2E
protection, bus spec and ports) is the subpackage ``configs.wire``: shared by the autopilot and
the plant, which never import each other, and kept out of the data's folder.
"""

import os
import sys
from pathlib import Path

from configs.schema import ConfigError, deep_merge, load, perfect_overrides, read_yaml, validate

CONFIG_DIR = Path(__file__).resolve().parent


def path(name: str) -> Path:
    """Absolute path of a file shipped in configs/ (``path('vehicle.yaml')``)."""
    return CONFIG_DIR / name


__all__ = ["CONFIG_DIR", "ConfigError", "deep_merge", "load", "path", "perfect_overrides", "read_yaml", "validate"]


# pyproject.toml's console scripts and the package each runs as ``python -m``
CONSOLE_SCRIPTS = {"auv-autopilot": "autopilot", "auv-plant": "plant_sim", "auv-sil": "sil",
                   "auv-hil-bridge": "hil_bridge"}


def command_name(form: str) -> str:
    """A command's name in its usage and errors, as it was started: ``form`` ("python -m sil run")
    unchanged under ``python -m``, "auv-sil run" from the console script auv-sil."""
    script = os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else ""
    pkg = CONSOLE_SCRIPTS.get(script)
    head = f"python -m {pkg}"
    if pkg and (form == head or form.startswith(head + " ")):
        return script + form[len(head):]
    return form
