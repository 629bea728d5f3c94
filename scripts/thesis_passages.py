"""Write tests/data/thesis_passages.json: for each quote of sil/quotes.py, the thesis' paragraph(s)
it is taken from, verbatim, with their line numbers in the thesis' text and a SHA-256 of the
passage. tests/sil/test_quotes.py checks every quote against these passages in any clone, and the
passages against the thesis where ../shared/reference/thesis.md is present.

    python scripts/thesis_passages.py [THESIS_MD]      # after a quote is added or changed
"""

from __future__ import annotations

import hashlib
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sil.quotes import QUOTES  # noqa: E402

OUT = ROOT / "tests" / "data" / "thesis_passages.json"
THESIS = ROOT.parent / "shared" / "reference" / "thesis.md"


def fold(s: str) -> str:
    """Whitespace folded, case ignored (the captions are in capitals): how a quote is matched."""
    return re.sub(r"\s+", " ", s).strip().lower()


def in_order(text: str, quote: str) -> bool:
    pos = 0
    for part in quote.split(" ... "):
        found = text.find(fold(part), pos)
        if found < 0:
            return False
        pos = found + len(fold(part))
    return True


def passage(lines: list[str], quote: str) -> tuple[int, int]:
    """The 0-based [first, last] lines of the paragraphs holding ``quote``, its parts in order."""
    n = len(lines)
    for i in range(n):
        if not in_order(fold(" ".join(lines[i:min(n, i + 60)])), quote):
            continue
        # the first line from which it is found: now the shortest end, then out to paragraph breaks
        j = i
        while not in_order(fold(" ".join(lines[i:j + 1])), quote):
            j += 1
        while in_order(fold(" ".join(lines[i + 1:j + 1])), quote):
            i += 1
        first, last = i, j
        while first > 0 and lines[first - 1].strip():
            first -= 1
        while last + 1 < n and lines[last + 1].strip():
            last += 1
        return first, last
    raise SystemExit(f"thesis_passages: not in the thesis: {quote!r}")


def sha(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def main(argv: list[str]) -> int:
    thesis = Path(argv[0]) if argv else THESIS
    lines = thesis.read_text(encoding="utf-8").splitlines()
    entries = []
    for pid, metric, section, quote in QUOTES:
        first, last = passage(lines, quote)
        text = "\n".join(lines[first:last + 1])
        entries.append({"id": pid, "metric": metric, "section": section, "lines": [first + 1, last + 1],
                        "sha256": sha(text), "passage": text})
    doc = {"source": "the thesis' text, ../shared/reference/thesis.md (lines are 1-based)",
           "thesis_sha256": sha("\n".join(lines)), "passages": entries}
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(doc, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    print(f"thesis_passages: {len(entries)} passages, {sum(len(e['passage']) for e in entries)} characters, "
          f"to {OUT.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
