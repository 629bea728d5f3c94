"""The thesis' words beside each verdict (sil/quotes.py) are the thesis' words.

Each quote, cut at " ... ", must occur in that order (whitespace folded, case ignored: the captions
are in capitals) in the thesis' paragraph it is taken from. The paragraphs are kept in the project,
verbatim with their line numbers (tests/data/thesis_passages.json, written from the thesis by
scripts/thesis_passages.py), so every clone runs these checks; where the thesis itself
(../shared/reference/thesis.md) is beside the project, each paragraph is checked against it too.
"""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

import pytest

from sil.quotes import QUOTES, quote, row

THESIS = Path(__file__).resolve().parents[3] / "shared" / "reference" / "thesis.md"
PASSAGES = Path(__file__).resolve().parents[1] / "data" / "thesis_passages.json"
DOC = json.loads(PASSAGES.read_text(encoding="utf-8"))


def _fold(s: str) -> str:
    return re.sub(r"\s+", " ", s).strip().lower()


def _passage(entry) -> dict:
    found = [p for p in DOC["passages"] if (p["id"], p["metric"], p["section"]) == entry[:3]]
    assert found, f"{entry[0]} {entry[1]}: no passage in {PASSAGES.name} (python scripts/thesis_passages.py)"
    return found[0]


@pytest.mark.parametrize("entry", QUOTES, ids=[f"{e[0]}:{e[1]}" for e in QUOTES])
def test_quote_is_the_thesis_text(entry):
    text = _fold(_passage(entry)["passage"])
    pos = 0
    for part in entry[3].split(" ... "):
        found = text.find(_fold(part), pos)
        assert found >= 0, f"{entry[0]} {entry[1]} ({entry[2]}): {part!r} is not in its passage after offset {pos}"
        pos = found + len(part)


def test_the_passages_are_the_thesis_paragraphs():
    """Each kept paragraph is unchanged since it was taken (its SHA-256), one per quote; with the
    thesis beside the project, each is the thesis' text at its lines."""
    assert len(DOC["passages"]) == len(QUOTES)
    for p in DOC["passages"]:
        assert hashlib.sha256(p["passage"].encode("utf-8")).hexdigest() == p["sha256"], p["lines"]
        assert p["lines"][0] <= p["lines"][1] and p["passage"].count("\n") == p["lines"][1] - p["lines"][0]
    if THESIS.exists():
        lines = THESIS.read_text(encoding="utf-8").splitlines()
        for p in DOC["passages"]:
            first, last = p["lines"]
            assert "\n".join(lines[first - 1:last]) == p["passage"], f"{p['id']}: lines {first}-{last} differ"


def test_lookup_and_row():
    assert quote("fig6.8", "mean_fore_deg")[0] == "6.2, Fig 6.8"
    assert quote("fig5.10.regen.15", "energy_kJ")[0].startswith("5.2.3.3")      # the specific entry first
    assert quote("fig5.10.regen.20", "energy_kJ")[1].startswith("Since the Regenerative")
    assert quote("fig5.10.static.20", "energy_kJ") is None
    r = row("fig6.12", "energy_kJ", 264.0, 250.0, "kJ", False, "x")
    assert r["verdict"] == "not reproduced" and r["quote"].startswith('6.2, Fig 6.12: "The inclusion')
    assert row("fig6.12", "energy_kJ", 264.0, float("nan"), "kJ", None)["ours"] is None
    assert row("s6.3.1.vbs", "energy_kJ", None, 1.0, "kJ", None)["verdict"] == "information"


def test_verdict_changes_between_two_listings():
    from sil.compare import verdict_changes

    old = [{"id": "a", "metric": "m", "ours": 1.0, "holds": True, "note": ""},        # an old listing: no 'verdict'
           {"id": "b", "metric": "m", "ours": 2.0, "holds": None, "note": ""},
           {"id": "gone", "metric": "m", "ours": 3.0, "holds": True, "note": "x"}]
    new = [row("a", "m", None, 1.5, "", False, "why"), row("b", "m", None, 2.0, "", None),
           row("c", "m", None, 4.0, "", True)]
    ch = {(c["id"], c["was"], c["now"]) for c in verdict_changes(old, new)}
    assert ch == {("a", "holds", "not reproduced"), ("c", "absent", "holds"), ("gone", "holds", "absent")}
