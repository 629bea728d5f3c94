"""`python -m hil_bridge` and the console script (pyproject.toml [project.scripts])."""

import os
import sys

from hil_bridge.cli import main


def console() -> None:
    """The console script's entry point: exit with main()'s code."""
    try:
        sys.exit(main())
    except BrokenPipeError:     # the reader left (`... | head`): exit 0 quietly, as the Python docs advise
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(0)


if __name__ == "__main__":
    console()
