"""The project's configuration: YAML data with declared schemas, and the loader both sides use.

``configs/`` holds the wire contract and every tunable number. Its Python part is deliberately
tiny (schema validation only) so the autopilot and the plant can both import it without
importing each other.
"""

from pathlib import Path

from configs.schema import ConfigError, deep_merge, load, read_yaml, validate

CONFIG_DIR = Path(__file__).resolve().parent


def path(name: str) -> Path:
    """Absolute path of a file shipped in configs/ (``path('vehicle.yaml')``)."""
    return CONFIG_DIR / name


__all__ = ["CONFIG_DIR", "ConfigError", "deep_merge", "load", "path", "read_yaml", "validate"]
