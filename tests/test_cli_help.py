"""Every command says what it is called and what each option does (issue 35): the console scripts'
usage names the script (auv-sil run, not python -m sil run), and no option is without help."""

import argparse
import subprocess
import sys
from pathlib import Path

import pytest

BIN = Path(sys.executable).parent


@pytest.mark.parametrize("script, args, usage", [
    ("auv-sil", ["run", "--help"], "usage: auv-sil run "),
    ("auv-sil", ["regress", "--help"], "usage: auv-sil regress "),
    ("auv-autopilot", ["run", "--help"], "usage: auv-autopilot run "),
    ("auv-plant", ["node", "--help"], "usage: auv-plant node "),
    ("auv-hil-bridge", ["--help"], "usage: auv-hil-bridge "),
])
def test_a_console_script_says_its_own_name(script, args, usage):
    exe = BIN / script
    if not exe.exists():
        pytest.skip(f"{exe}: not installed (pip install -e . makes it)")
    r = subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and r.stdout.startswith(usage), r.stdout[:200] + r.stderr


def test_python_m_keeps_its_form():
    r = subprocess.run([sys.executable, "-m", "sil", "run", "--help"], capture_output=True, text=True, timeout=120)
    assert r.stdout.startswith("usage: python -m sil run "), r.stdout[:200]


def _parsers():
    from autopilot.cli import build_parser as autopilot_parser
    from hil_bridge.cli import build_parser as bridge_parser

    todo = [("autopilot", autopilot_parser()), ("hil_bridge", bridge_parser())]
    while todo:
        name, p = todo.pop()
        yield name, p
        for a in p._actions:
            if isinstance(a, argparse._SubParsersAction):
                todo += [(f"{name} {n}", sp) for n, sp in a.choices.items()]


def test_every_option_of_the_autopilot_and_the_bridge_has_help():
    missing = [f"{name} {'/'.join(a.option_strings)}" for name, p in _parsers() for a in p._actions
               if a.option_strings and not a.help and a.help != argparse.SUPPRESS]
    assert not missing, missing
