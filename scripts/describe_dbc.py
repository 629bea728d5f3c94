"""Write the description of the contract's DBC beside it (configs/can/auv.dbc.json).

A node builds its codecs from the description while the DBC's bytes are the ones it describes
(their SHA-256 is in it), without importing cantools; after an edit of the DBC it reads the DBC
with cantools again until this is run (``make describe-dbc``). tests/wire/test_contract.py fails
while the committed description is not the DBC's.

    python scripts/describe_dbc.py [DBC]
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from configs.wire.contract import DBC_PATH, ContractError, describe, description_path  # noqa: E402


def main(argv: list[str]) -> int:
    dbc = Path(argv[0]) if argv else DBC_PATH
    try:
        desc = describe(dbc)
    except ContractError as exc:
        print(f"describe_dbc: {exc}", file=sys.stderr)
        return 2
    out = description_path(dbc)
    tmp = out.with_name(out.name + ".tmp")
    tmp.write_text(json.dumps(desc, indent=1) + "\n", encoding="utf-8")
    tmp.replace(out)
    print(f"describe_dbc: {len(desc['frames'])} frames of {dbc} described in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
