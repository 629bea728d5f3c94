"""The autopilot as the SIL harness runs it: ``autopilot run`` and a scenario.

    python -m sil.apnode --scenario configs/scenarios/NAME.yaml --bus SPEC [autopilot run options]

The scenario's autopilot overrides, its command and its command and fault (``inject``) events are
applied from here, through the autopilot's public interface (sil.driver); the autopilot package
itself carries no scenario code, so the target's install has none.
"""

from __future__ import annotations

import argparse
import sys


def main(argv: list[str] | None = None) -> int:
    import configs
    from autopilot.cli import add_run_arguments, cmd_run
    from configs import ConfigError
    from configs.wire import BusSpecError
    from sil.driver import ScenarioDriver

    p = argparse.ArgumentParser(prog="python -m sil.apnode",
                                description="autopilot run, driven by a scenario (the SIL harness)")
    add_run_arguments(p)
    p.add_argument("--scenario", required=True,
                   help="scenario YAML: autopilot overrides, command, command and inject events")
    args = p.parse_args(argv)
    try:
        driver = ScenarioDriver(configs.load("scenario", args.scenario), args.scenario)
        return cmd_run(args, driver)
    except (ConfigError, BusSpecError) as exc:
        print(f"configuration error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
