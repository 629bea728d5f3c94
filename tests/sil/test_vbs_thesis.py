"""Chapters 5 and 6 in closed loop: the rows of `python -m sil compare`, each judged as its note says.

Where our model does not reproduce the thesis the test pins what it does instead, with the reason,
so a change that moves it shows up (docs/model.md, "VBS control").
"""

import os
import shutil
from pathlib import Path

import pytest

from sil import compare

pytestmark = pytest.mark.slow      # closed-loop simulations: pytest -m "not slow" leaves them out


# CI runs the scenario regression before the tests and names its output folder here: the vehicle runs
# are then read from it (`sil compare --from`, the same lockstep runs, deterministic) instead of being
# flown a second time; test_compare_reads_the_regression_runs checks that the two agree to the bit
REGRESS_OUT = os.environ.get("AUV_REGRESS_OUT")


@pytest.fixture(scope="module")
def rows():
    res = compare.run_all(workers=2, from_dir=REGRESS_OUT) if REGRESS_OUT else compare.run_all(workers=2)
    return {(r["id"], r["metric"]): r for r in compare.rows(res)}, res


HOLD = [("table5.2.static.V2", "pressure_pct"), ("table5.2.static.V3", "pressure_pct"),
        ("table5.2.expanded.V2", "pressure_pct"), ("table5.2.expanded.V3", "pressure_pct"),
        ("fig5.10.regen.2.5", "energy_kJ"), ("fig5.10.regen.5", "energy_kJ"), ("fig5.10.regen.10", "energy_kJ"),
        ("fig5.10.regen.20", "energy_kJ"), ("fig5.10.regen.30", "energy_kJ"),
        ("fig5.10.regen.40", "energy_kJ"), ("fig5.10.static.40", "failure_s"),
        ("fig6.11", "fore_filt_std_deg"), ("fig6.16", "fore_filt_end_deg"),
        ("fig6.1", "reach_s"), ("fig6.1", "aft_peak_deg"), ("fig6.1", "vbs_change_kg"),
        ("fig6.6", "reach_s"), ("fig6.6", "aft_min_deg"), ("fig6.6", "mass_shift_kg"),
        ("fig5.18", "rise_s"), ("fig5.18", "fall_s"), ("fig5.24", "reach_s"),
        ("fig5.26", "depth_settle_s"), ("fig5.26", "pitch_settle_s"), ("fig6.3", "mean_fore_deg"),
        ("fig6.8", "mean_aft_deg"),
        ("s6.3.1.novbs", "saturation_s"), ("s6.3.1.vbs", "saturation_s"), ("s6.3.1.guard", "saturation_s"),
        ("s6.3.2.guard", "failure_s"),
        ("s6.3.3.novbs", "failure_s"), ("s6.3.3.vbs", "failure_s"), ("s6.3.3.guard", "failure_s"),
        ("s6.3.4.novbs", "mean_fore_deg"), ("s6.3.4.vbs", "mean_fore_deg")]


@pytest.mark.parametrize("key", HOLD, ids=[f"{a}:{b}" for a, b in HOLD])
def test_thesis_outcome_holds(rows, key):
    r = rows[0][key]
    assert r["holds"] is True, r


def test_every_verdict_has_the_thesis_words(rows):
    """A row judged holds or not reproduced carries the claim it judges, in the thesis' words
    (sil/quotes.py; tests/sil/test_quotes.py checks them against the text)."""
    judged = [r for r in rows[0].values() if r["holds"] is not None]
    assert len(judged) > 40
    missing = [(r["id"], r["metric"]) for r in judged if not r["quote"]]
    assert not missing, missing
    assert {r["verdict"] for r in judged} <= {"holds", "not reproduced"}


def test_fig_6_12_is_judged_on_the_total_energy_and_not_reproduced(rows):
    """The thesis' claim for the 0.01 rad/s filter is the total energy, 339 -> 264 kJ (22 % less).
    The row used to re-base to the VBS's energy alone and say 'holds'. Ours saves over 20 % of the
    VBS's energy, but the total only ~13 %: not reproduced, and the row says why."""
    tot = rows[0][("fig6.12", "energy_kJ")]
    vbs = rows[0][("fig6.12", "vbs_energy_kJ")]
    raw = rows[1]["sinusoid:raw"]
    assert tot["holds"] is False and "Not reproduced" in tot["note"], tot
    assert 0.05 < 1.0 - tot["ours"] / raw["energy_kJ"] < 0.2, tot          # measured 13 %
    assert vbs["holds"] is None and vbs["ours"] <= 0.8 * raw["vbs_energy_kJ"], vbs


def test_fig_6_8_is_judged_on_the_thesis_5_deg_and_not_reproduced(rows):
    """The thesis: plane-deflection feedback takes the fore planes from ~15 to ~5 deg. The row used
    to judge 'below 0.75 x the naive run' and say holds. Ours falls to ~7 deg (0.43 x naive), but a
    tank sits at its 28 kg limit for the last ~380 s and the vehicle coasts or brakes almost all the
    time after 300 s; the row says so (issue 21)."""
    r = rows[0][("fig6.8", "mean_fore_deg")]
    assert r["holds"] is False and "Not reproduced" in r["note"] and "28 kg limit" in r["note"], r
    assert 6.5 < r["ours"] < 10.0, r                                      # measured 7.1 deg
    lim = rows[0][("fig6.8", "vbs_at_limit_s")]
    assert lim["ours"] > 200.0, lim                                       # measured 381 s


def test_fig_5_10_regen_is_judged_at_15_mpa_where_the_thesis_shows_it_cheaper(rows):
    """Regen and assist cost the same at 6 of 7 pressures; the thesis shows regen cheaper at 15 MPa.
    Judged there strictly (< 0.99 x assist): not reproduced, and the row says where it is cheaper."""
    r = rows[0][("fig5.10.regen.15", "energy_kJ")]
    assert r["holds"] is False and "cheaper only at 10 MPa" in r["note"], r


def test_figs_5_21_and_5_26_are_measured_alike(rows):
    """One measure for both (within 0.5 m of the new depth for good): 5.21 494 s (not reproduced:
    thesis ~250 s), 5.26 568 s (holds: thesis 430 s, within 1.5x); the first reach is kept as
    information only. Fig 5.24 says how far the vehicle rises while it pitches."""
    a, b = rows[0][("fig5.21", "settle_s")], rows[0][("fig5.26", "depth_settle_s")]
    assert a["holds"] is False and b["holds"] is True and b["ours"] > rows[0][("fig5.26", "depth_reach_s")]["ours"]
    assert rows[0][("fig5.26", "depth_reach_s")]["holds"] is None
    assert rows[0][("fig5.24", "rise_m")]["ours"] > 20.0                 # measured 50 m


def test_reduced_speed_with_the_thesis_vbs_leaves_the_5_m_band_at_the_true_speed(rows):
    """Section 6.3.2 with the thesis' coupled VBS no longer holds on its criterion (never 5 m off).
    Until the thruster could brake, the VBS-lightened vehicle ran at 1.55 m/s, not the commanded
    1.2 (speed RMS error 0.45 m/s), and held; held at 1.2 m/s, its planes have 0.64 of that
    authority: the bow planes saturate for 185 s, the altitude error passes 5 m near 400 s and the
    altitude RMS error is 4.3 m.
    Pinned so that a change that moves it shows (docs/model.md)."""
    r = rows[0][("s6.3.2.vbs", "failure_s")]
    assert r["holds"] is False and 350.0 < r["ours"] < 450.0, r
    rms = rows[0][("s6.3.2.vbs", "depth_rms_m")]
    assert rms["ours"] < 5.0, rms          # measured 4.34 m (0.79 m at the 1.55 m/s it used to fly)


def test_fig_6_1_steady_stern_planes_are_lower_than_the_thesis_says(rows):
    """Fig 6.1: the stern planes' pitch share peaks 'just over 5 deg' (ours 5.3) and then falls to
    'a slightly lower' steady value; ours falls to about 56 % of the peak: not reproduced."""
    r = rows[0][("fig6.1", "aft_steady_deg")]
    peak = rows[0][("fig6.1", "aft_peak_deg")]["ours"]
    assert r["holds"] is False and 0.45 < r["ours"] / peak < 0.6 and "Not reproduced" in r["note"]
    assert "restoring moment" in r["note"], r          # the cause, measured (docs/model.md)


def test_6_3_1_energy_ratio_and_where_it_goes(rows):
    """Section 6.3.1: the thesis' VBS run costs 2.9x the run without (797 / 273 kJ); ours ~1.4x, not
    reproduced, because our VBS moves most of its water by free flow (regen). Pumping every litre out
    against the sea (air_mode static) brings ours to the thesis' size: that explanation is measured,
    not assumed (docs/model.md, 'Section 6.3.1's energy')."""
    r = rows[0][("s6.3.1.vbs", "energy_ratio")]
    assert r["holds"] is False and 1.2 < r["ours"] < 1.6 and "Not reproduced" in r["note"], r
    res = rows[1]
    pumped, off = res["s6.3.1:pumped"], res["s6.3.1:off"]
    assert 0.75 * r["thesis"] <= pumped["energy_kJ"] / off["energy_kJ"] <= 1.25 * r["thesis"], pumped
    assert pumped["vbs_energy_kJ"] > 5 * res["s6.3.1:coupled"]["vbs_energy_kJ"]


def test_fig_6_5_pitch_gain_error_falls_with_the_gain(rows):
    """Fig 6.5: the thesis chose P=2 on the stern planes' pitch share 'as it resulted in the smallest
    steady state error' and names neither of the other two gains. Ours, at P=1, 2 and 4: the share
    left falls as P rises (1.98, 1.53, 1.03 deg measured), so P=2 is not the least of these three."""
    r = rows[0][("fig6.5", "aft_final_deg")]
    p1 = rows[0][("fig6.5", "aft_final_p1_deg")]["ours"]
    p4 = rows[0][("fig6.5", "aft_final_p4_deg")]["ours"]
    assert p1 > r["ours"] > p4 > 0.0, (p1, r, p4)
    assert r["holds"] is False and "Not reproduced" in r["note"] and r["quote"].startswith("6.2, Fig 6.5")


def test_fig_6_16_filtered_stern_planes_sit_at_the_edge_of_the_thesis_6_deg(rows):
    """Fig 6.16: the stern planes' filtered pitch share 'ending around a stable 6 deg'; ours ends
    near 7.5 deg, at the edge of the +-1.5 deg the figure is read to: the row says so, whichever
    side of the edge a change puts it."""
    r = rows[0][("fig6.16", "aft_filt_end_deg")]
    assert 7.0 < abs(r["ours"]) < 8.0 and "at the edge" in r["note"]


def test_fig_6_7_gains_make_no_difference_at_the_tank_limit(rows):
    """Fig 6.7: P=4, P=6, P=6 with I=0.01 on the fore angle. With the thesis' 60 L tanks a tank sits
    at its limit in all three runs, so the fore angle left is the same to a few hundredths of a
    degree: the thesis' ranking is not reproduced, and the rows say why."""
    a = rows[0][("fig6.7", "p6_vs_p4_fore_deg")]
    b = rows[0][("fig6.7", "p6i_vs_p6_fore_deg")]
    assert a["holds"] is False and b["holds"] is False and "mass limit in all three" in b["note"]
    assert abs(a["ours"] - b["ours"]) < 0.2


def test_every_issue_row_is_there(rows):
    ids = {k[0] for k in rows[0]}
    for base in ("fig5.18", "fig5.21", "fig5.24", "fig5.26", "fig6.1", "fig6.6", "fig6.3", "fig6.8", "fig6.10",
                 "fig6.12", "table5.2.static.V2"):
        assert base in ids
    for s in ("s6.3.1", "s6.3.2", "s6.3.3", "s6.3.4"):
        for suffix in (".vbs", ".novbs", ".guard"):
            for metric in ("energy_kJ", "saturation_s", "depth_rms_m", "mean_fore_deg", "failure_s"):
                assert (s + suffix, metric) in rows[0]
    for mode in ("static", "expanded", "assist", "regen"):
        for p in ("2.5", "5", "10", "15", "20", "30", "40"):
            assert (f"fig5.10.{mode}.{p}", "energy_kJ") in rows[0]


def test_expanded_mode_pays_at_low_pressure_and_saves_at_high(rows):
    """Section 5.2.3.1: expanded costs more than static at low P_sw and less as P_sw nears 15 MPa."""
    r = rows[0]
    e = {p: r[(f"fig5.10.expanded.{p}", "energy_kJ")]["ours"] for p in ("2.5", "15")}
    s = {p: r[(f"fig5.10.static.{p}", "energy_kJ")]["ours"] for p in ("2.5", "15")}
    assert e["2.5"] > s["2.5"] and e["15"] < s["15"]


def test_guard_saves_the_energy_the_coupled_controller_spends_at_depth(rows):
    """Beyond the thesis: at 4000 m the planes need ~3 deg; the guard leaves that to them and uses no
    VBS energy, where the thesis' controller pumps against 40 MPa to zero the mean plane angle."""
    res = rows[1]
    guard, coupled = res["s6.3.4:guard"], res["s6.3.4:coupled"]
    assert guard["vbs_energy_kJ"] == 0.0 and guard["saturation_s"] == 0.0
    assert coupled["vbs_energy_kJ"] > 1000.0
    # and with mass loss the guard still holds the depth, where the planes alone lose it
    assert res["s6.3.3:guard"]["failure_s"] is None and res["s6.3.3:off"]["failure_s"] is not None


# -------- where the model differs: pinned, with the reason in docs/model.md "VBS control" -----------------
def test_vbs_only_depth_overshoots_when_hovering(rows):
    """Fig 5.21 (thesis: no overshoot, settled near 250 s). Hovering, ours overshoots by ~3.7 m and is
    within 0.5 m after ~490 s: the hull's heave drag (Table 2.2's Cd 0.025) hardly damps it and the pump
    moves 4 L/min near the surface. At 1.5 m/s the planes damp it (no overshoot) but it takes ~520 s."""
    s, o = rows[0][("fig5.21", "settle_s")], rows[0][("fig5.21", "overshoot_m")]
    assert s["holds"] is False and o["holds"] is False
    assert 400.0 < s["ours"] < 600.0 and 2.0 < o["ours"] < 5.0
    from sil import thesis

    moving = thesis.fig5_21(speed=1.5)
    assert moving["overshoot_m"] < 0.5 and 400.0 < moving["settle_s"] < 650.0


def test_reduced_speed_does_not_fail_without_vbs(rows):
    """6.3.2: at 1.2 m/s our vehicle still follows the 15 deg incline on planes alone (mean fore 13.6 deg,
    no saturation): it is 0.25 % positively buoyant at 400 m, while the thesis' vehicle needed lift."""
    off = rows[1]["s6.3.2:off"]
    assert off["failure_s"] is None and off["saturation_s"] == 0.0 and 12.0 < off["mean_fore_deg"] < 16.0


def test_reduced_speed_diverges_when_the_vehicle_is_heavy(rows):
    """6.3.2's mechanism, measured (docs/model.md): most of the bow planes' angle on the climb is its
    inflow angle, the same at any speed; what a weight needs beyond it goes with 1/u^2. Trimmed 150 N
    heavy at 420 m ours diverges at 1.2 m/s on planes alone, as the thesis' does (at 1.5 m/s it then
    follows with ~20 deg of bow plane, where the thesis shows 15: the row says 'differs')."""
    from sil import thesis

    heavy = {"trim": {"depth": 420.0, "tank_water_l": [30.0, 30.0], "net_buoyancy": -150.0}}
    r = thesis.bottom_follow("off", thesis.incline(15.0, 200.0, 0.0), speed=1.2, vehicle=heavy)
    assert r["failure_s"] is not None and r["saturation_s"] > 300.0, {k: v for k, v in r.items() if k != "_rec"}
    assert "Not reproduced" in rows[0][("s6.3.2.novbs", "failure_s")]["note"]


def test_compare_reads_the_regression_runs(tmp_path):
    """`sil compare --from DIR` reads the runs `sil regress --out DIR` made; for a scenario whose
    definition matches the in-process one exactly, the metrics are the same to the last bit."""
    import subprocess
    import sys

    from sil import compare, thesis

    if REGRESS_OUT:        # CI's regression made it already: its fig5.24 run alone
        for f in Path(REGRESS_OUT).glob("fig5.24_vbs_pitch.*"):
            shutil.copy(f, tmp_path / f.name)
    else:
        r = subprocess.run([sys.executable, "-m", "sil", "regress", "--only", "fig5.24_vbs_pitch", "--out",
                            str(tmp_path)], capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stdout + r.stderr
    _, from_run = compare._from_run("fig5.24", tmp_path)
    direct = thesis.fig5_24()
    for k in ("reach_s", "settle_s", "final_deg", "energy_kJ", "vbs_energy_kJ"):
        assert from_run[k] == direct[k], k
    missing = subprocess.run([sys.executable, "-m", "sil", "compare", "--from", str(tmp_path)],
                             capture_output=True, text=True, timeout=300)
    assert missing.returncode == 2 and "no fig5.21_vbs_depth.npz or .csv" in missing.stderr
