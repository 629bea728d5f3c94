import os
import sys

from autopilot.cli import main

try:
    sys.exit(main())
except BrokenPipeError:     # the reader left (`... | head`): exit 0 quietly, as the Python docs advise
    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
