import os
import sys

from sil.cli import main

try:
    code = main()
except BrokenPipeError:     # the reader left (`... | head`): not an error, as the Python docs advise
    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    code = 0
sys.exit(code)
