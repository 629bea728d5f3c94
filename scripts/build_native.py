"""Compile the loop's modules (configs/native.py: MODULES) with mypyc into ``<venv>/auv-native``.

    .venv/bin/python scripts/build_native.py        # make native; part of make run and make test

The sources are hashed before they are compiled and the manifest is written last (and atomically),
so a build that fails or is stopped leaves no manifest and the Python sources run. Exit 0 on
success; 1 if the compiler failed (its messages above), the Python sources then running as before.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ["AUV_PURE_PYTHON"] = "1"          # this process imports nothing compiled

from configs.native import GROUP, MANIFEST, MODULES, NATIVE_DIR, digest  # noqa: E402


def main() -> int:
    try:
        from mypyc.build import mypycify
        from setuptools import Distribution
    except ImportError as exc:
        print(f"build_native: {exc}: mypyc comes with mypy (the sim and dev extras)", file=sys.stderr)
        return 1
    t0 = time.monotonic()
    os.chdir(ROOT)                                   # mypyc names the modules by their paths from here
    digests = {rel: digest(rel) for rel in MODULES}
    if NATIVE_DIR.exists():
        shutil.rmtree(NATIVE_DIR)
    with tempfile.TemporaryDirectory(prefix="auv-native-") as tmp:
        try:
            exts = mypycify(list(MODULES), opt_level="3", multi_file=True, separate=[(list(MODULES), GROUP)],
                            target_dir=os.path.join(tmp, "c"))
        except SystemExit as exc:                   # mypyc reports type errors and exits
            print(f"build_native: mypyc refused the sources (exit {exc.code})", file=sys.stderr)
            return 1
        dist = Distribution({"ext_modules": exts, "script_name": "build_native", "script_args": []})
        cmd = dist.get_command_obj("build_ext")
        cmd.build_lib = str(NATIVE_DIR)
        cmd.build_temp = os.path.join(tmp, "o")
        cmd.parallel = os.cpu_count() or 1
        try:
            dist.run_command("build_ext")
        except Exception as exc:  # noqa: BLE001 - distutils raises its own kinds; all mean the same
            print(f"build_native: the C compiler failed: {exc}", file=sys.stderr)
            shutil.rmtree(NATIVE_DIR, ignore_errors=True)
            return 1
    tmp_man = NATIVE_DIR / (MANIFEST + ".tmp")
    tmp_man.write_text(json.dumps({"python": sys.version, "modules": digests}, indent=1))
    os.replace(tmp_man, NATIVE_DIR / MANIFEST)
    n = sum(1 for _ in NATIVE_DIR.rglob("*.so"))
    print(f"build_native: {len(MODULES)} modules compiled into {NATIVE_DIR} ({n} extension files) "
          f"in {time.monotonic() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
