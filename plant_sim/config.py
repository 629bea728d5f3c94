"""The plant's configuration, loaded and validated: its own module, without the physics, so that a
process that needs only the numbers (the SIL's autopilot node, for the launch point) does not import
the plant and numpy (about 0.1 s of its start-up)."""

from __future__ import annotations

from pathlib import Path

import configs


def load_plant_config(path: str | Path | None = None, overrides: dict | None = None,
                      overrides_source: str | None = None) -> dict:
    """Load configs/plant.yaml (or ``path``) and every file it names, validated.

    ``overrides`` may hold keys ``plant``, ``vehicle``, ``vbs``, ``environment``, ``sensors``,
    each merged into the matching file before validation.
    """
    p = Path(path) if path is not None else configs.path("plant.yaml")
    ov = overrides or {}
    unknown = set(ov) - {"plant", "vehicle", "vbs", "environment", "sensors"}
    if unknown:
        raise configs.ConfigError(overrides_source or "overrides", sorted(unknown)[0],
                                  "unknown section; allowed: plant, vehicle, vbs, environment, sensors")
    plant = configs.load("plant", p, ov.get("plant"), overrides_source)
    out = {"plant": plant}
    for kind in ("vehicle", "vbs", "environment", "sensors"):
        out[kind] = configs.load(kind, plant[kind], ov.get(kind), overrides_source)
    return out
