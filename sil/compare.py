"""``python -m sil compare``: Chapters 5 and 6 rerun, ours beside the thesis (RESULTS.md section 4).

Rows ``{"id", "metric", "thesis", "ours", "unit", "holds", "note"}``. With ``--from DIR`` the
vehicle rows are read from the runs that ``sil regress --out DIR`` made (the scenario library),
not run again. ``holds`` judges the thesis' stated outcome (the criterion is in ``note``);
``None`` where the thesis gives no number or claim for that metric (energy per consumer, our
extra guard runs). Runs are spread over two worker processes.
"""

from __future__ import annotations

import json
import math
import os
import sys
from pathlib import Path

from plant_sim.record import find as find_record
from plant_sim.record import load as load_record
from sil import thesis as T
from sil.quotes import row, verdict

SIN = {"azimuth_deg": 0.0, "components": [{"type": "flat", "depth": 100.0},
                                           {"type": "sinusoid", "amplitude": 2.0, "wavelength": 75.0,
                                            "phase_deg": 0.0}]}


def _clean(r: dict) -> dict:
    r = dict(r)
    r.pop("_rec", None)
    return r


# Fig 6.7's three gain sets on alpha_f (kg/deg, kg/(deg s)); P=6, I=0.01 is the shipped law (incline:coupled)
FIG_6_7_GAINS = {"p4": (4.0, 0.0), "p6": (6.0, 0.0)}
# Fig 6.5's proportional gains on the stern planes' pitch share (kg/deg): the thesis names only the one it
# chose, P=2 (the shipped law, pitch:coupled); we try half and twice it beside it
FIG_6_5_GAINS = {"p1": 1.0, "p4": 4.0}


def _run(job: str) -> tuple[str, dict]:
    kind, _, arg = job.partition(":")
    if kind == "fig5.10":
        return job, {f"{m}.{p:g}": v for (m, p), v in T.fig5_10().items()}
    if kind == "fig5.18":
        return job, T.fig5_18()
    if kind == "table5.2":
        from plant_sim.validate import table_5_2

        return job, {r["id"]: r for r in table_5_2()}
    if kind == "fig5.21":
        return job, T.fig5_21()
    if kind == "fig5.24":
        return job, T.fig5_24()
    if kind == "fig5.26":
        return job, T.fig5_26()
    if kind == "pitch":
        return job, T.pitch_step(arg)
    if kind == "aftgain":         # Fig 6.5: the pitch law's P on Fig 6.6's pitch step
        return job, T.pitch_step("coupled", vbs={"coupled": {"aft_kp_kg_per_deg": FIG_6_5_GAINS[arg]}})
    if kind == "incline":
        return job, _clean(T.bottom_follow(arg, T.incline(15.0, 200.0, 0.0)))
    if kind == "gains":           # Fig 6.7: the fore law's P (and I) on the incline of Fig 6.8
        kp, ki = FIG_6_7_GAINS[arg]
        return job, _clean(T.bottom_follow("coupled", T.incline(15.0, 200.0, 0.0),
                                           vbs={"coupled": {"fore_kp_kg_per_deg": kp, "fore_ki_kg_per_deg_s": ki}}))
    if kind == "sinusoid":
        vbs = {"coupled": {"filter": "none"}} if arg == "raw" else None
        return job, _clean(T.bottom_follow("coupled", SIN, vbs=vbs))
    if kind == "s6.3.1" and arg == "pumped":   # the coupled run with every litre out pumped against the sea
        return job, _clean(T.bottom_follow("coupled", T.incline(15.0, 200.0, 2.0), vbs={"air_mode": "static"}))
    if kind == "s6.3.1":
        return job, _clean(T.bottom_follow(arg, T.incline(15.0, 200.0, 2.0)))
    if kind == "s6.3.2":
        return job, _clean(T.bottom_follow(arg, T.incline(15.0, 200.0, 0.0), speed=1.2))
    if kind == "s6.3.3":
        return job, _clean(T.s6_3_3(arg))
    if kind == "s6.3.4":
        return job, _clean(T.s6_3_4(arg))
    raise ValueError(job)


# the scenario file of the library that each vehicle job of this comparison is (sil regress writes
# NAME.csv and NAME.metrics.json; `sil compare --from DIR` reads them instead of running again)
SCENARIO_OF = {
    "fig5.21": "fig5.21_vbs_depth", "fig5.24": "fig5.24_vbs_pitch", "fig5.26": "fig5.26_vbs_depth_pitch",
    "pitch:naive": "fig6.1_pitch_naive", "pitch:coupled": "fig6.6_pitch_coupled",
    "incline:naive": "fig6.3_naive", "incline:coupled": "fig6.8_coupled",
    "sinusoid:raw": "fig6.10_raw", "sinusoid:bessel": "fig6.12_bessel",
    **{f"{s}:{v}": f"{s}_{n}" for s in ("s6.3.1", "s6.3.2", "s6.3.3", "s6.3.4")
       for v, n in (("off", "novbs"), ("coupled", "vbs"), ("guard", "guard"))},
}


def _from_run(job: str, folder: Path) -> tuple[str, dict]:
    """The metrics of one job from a regression's (or sil run's) output folder."""
    from plant_sim.record import Recorder

    name = SCENARIO_OF[job]
    csv, met = find_record(folder, name), folder / f"{name}.metrics.json"
    if csv is None or not met.exists():
        raise FileNotFoundError(f"{folder}: no {name}.npz or .csv / {met.name} (run: python -m sil regress "
                                f"--out {folder})")
    rec = Recorder(0)
    rec.data = load_record(csv)
    rec.n = len(rec.data)
    m = json.loads(met.read_text())
    energy_j = {k[len("energy_"):-len("_kj")]: v * 1e3 for k, v in m.items()
                if k.startswith("energy_") and k.endswith("_kj") and k not in ("energy_total_kj", "energy_vbs_kj")}
    kind = job.split(":")[0]
    if kind == "fig5.21":
        return job, T.measure_5_21(rec, energy_j)
    if kind == "fig5.24":
        return job, T.measure_5_24(rec, energy_j)
    if kind == "fig5.26":
        return job, T.measure_5_26(rec, energy_j)
    if kind == "pitch":
        return job, T.measure_pitch_step(rec, energy_j)
    if kind in ("s6.3.3", "s6.3.4"):
        return job, T.measure_level(rec, energy_j, 50.0 if kind == "s6.3.3" else 4000.0)
    return job, T.measure_follow(rec, energy_j, 10.0)


JOBS = ["fig5.10", "fig5.18", "table5.2", "fig5.21", "fig5.24", "fig5.26", "pitch:naive", "pitch:coupled",
        "aftgain:p1", "aftgain:p4",
        "incline:naive", "incline:coupled", "gains:p4", "gains:p6",
        "sinusoid:raw", "sinusoid:bessel", "s6.3.1:pumped"] + [
            f"{s}:{v}" for s in ("s6.3.1", "s6.3.2", "s6.3.3", "s6.3.4") for v in ("off", "coupled", "guard")]


def chapter3_from(folder: Path) -> list[dict]:
    """Chapter 3's rows (sil/report.chapter3_rows) from the fig3 scenarios' runs in a regression's
    output folder: each run's record and metrics with the scenario file it flew."""
    import configs
    from sil.report import chapter3_rows

    results = []
    for path in sorted((Path(configs.__file__).parent / "scenarios").glob("fig3.*.yaml")):
        sc = configs.load("scenario", str(path))
        csv, met = find_record(folder, sc["name"]), folder / f"{sc['name']}.metrics.json"
        if sc["kind"] == "tank_bench" or csv is None or not met.exists():
            continue
        results.append({"name": sc["name"], "scenario_dict": sc, "metrics": json.loads(met.read_text()),
                        "data": load_record(csv)})
    return chapter3_rows(results)


def run_all(workers: int = 2, from_dir: str | None = None, cluster: str | None = None) -> dict[str, dict]:
    """Every job's metrics: on a Dask campaign (sil/campaign.py: a local cluster of ``workers``
    processes, or the scheduler at ``cluster``), or one after another in this process where
    ``workers`` <= 1 and no cluster is named."""
    from sil.campaign import Campaign

    res: dict[str, dict] = {}
    jobs = JOBS
    if from_dir is not None:
        folder = Path(from_dir)
        res = dict(_from_run(j, folder) for j in JOBS if j in SCENARIO_OF)
        res["chapter3"] = {"rows": chapter3_from(folder)}
        jobs = [j for j in JOBS if j not in SCENARIO_OF]        # the tank benches, the gain sweeps, ...
    with Campaign(cluster, workers if workers > 1 or cluster else 0, label="sil compare") as camp:
        out = camp.map(_run, jobs, keys=[j.replace(":", "-") for j in jobs])
    for j, r in zip(jobs, out):
        if isinstance(r, BaseException):
            raise RuntimeError(f"sil compare: job {j} failed: {type(r).__name__}: {r}") from r
        res[r[0]] = r[1]
    return res


_row = row          # one row shape for sil compare and the report (sil/quotes.py)


def rows(res: dict[str, dict]) -> list[dict]:
    """The comparison rows of the jobs in ``res`` (all of JOBS for ``sil compare``; a report has
    only those of the scenarios it ran, so each block needs only its own jobs)."""
    out = list(res.get("chapter3", {}).get("rows", []))      # Chapter 3, where read from a regression
    cyc = res.get("fig5.10", {})
    for key, c in cyc.items():
        mode, p = key.split(".", 1)
        holds = None
        note = "thesis: bars of Fig 5.10, no numbers in the text"
        if mode == "regen":
            assist = cyc[f"assist.{p}"]["energy_J"]
            if p == "15":
                # the thesis' bars: regen visibly below assist at 15 MPa
                holds = c["energy_J"] < 0.99 * assist and c["completed"]
                note = "Fig 5.10 shows regen cheaper than assist at 15 MPa; criterion regen < 0.99 x assist there"
                if not holds:
                    cheaper = [k.split(".", 1)[1] for k, v in cyc.items() if k.startswith("regen.")
                               and v["energy_J"] < 0.99 * cyc["assist." + k.split(".", 1)[1]]["energy_J"]]
                    note += (f". Not reproduced: regen {c['energy_J'] / 1e3:.2f} kJ, assist {assist / 1e3:.2f} kJ; "
                             f"regen is cheaper only at {', '.join(cheaper) or 'no'} MPa of the seven: elsewhere "
                             "its cycle regenerates nothing measurable (not examined further yet)")
            else:
                holds = c["energy_J"] <= assist * (1 + 1e-9) and c["completed"]
                note = "criterion: regen <= assist at every other pressure"
        out.append(_row(f"fig5.10.{mode}.{p}", "energy_kJ", None, c["energy_J"] / 1e3, "kJ", holds, note))
        if mode == "static" and p == "40":
            out.append(_row(f"fig5.10.{mode}.{p}", "failure_s", None, c.get("failure_s"), "s",
                            not c["completed"], "criterion: static mode fails at 40 MPa (eta_v = 0)"))
    for rid, r in res.get("table5.2", {}).items():
        out.append(_row(rid, "pressure_pct", r["thesis"], r["ours"], "%", r["holds"],
                        f"P_a as a percentage of P1, the tank pumped from 50 % to {75 if rid.endswith('V2') else 25} "
                        f"% full; criterion: the printed value +-0.5 % ({r['note']})"))
    if "fig5.18" in res:
        _rows_5_18(out, res["fig5.18"])
    if "fig5.21" in res:
        _rows_5_21(out, res["fig5.21"])
    if "fig5.24" in res:
        p = res["fig5.24"]
        out.append(_row("fig5.24", "reach_s", 400.0, p["reach_s"], "s", p["reach_s"] <= 400.0,
                        "VBS-only pitch 10 deg; thesis 'within ~400 s'; criterion 9.5 deg by 400 s"))
        out.append(_row("fig5.24", "rise_m", None, p["rise_m"], "m", None,
                        f"its depth left alone, the vehicle rises {p['rise_m']:.0f} m while it pitches (the thesis "
                        "does not say)"))
    if "fig5.26" in res:
        _rows_5_26(out, res["fig5.26"])
    if "pitch:naive" in res:
        _rows_6_1(out, res["pitch:naive"], res.get("pitch:coupled"))
    if "aftgain:p1" in res and "aftgain:p4" in res and "pitch:coupled" in res:
        _rows_6_5(out, res["aftgain:p1"], res["pitch:coupled"], res["aftgain:p4"])
    if "incline:naive" in res:
        _rows_6_3(out, res["incline:naive"], res.get("incline:coupled"))
    if "gains:p4" in res and "gains:p6" in res and "incline:coupled" in res:
        _rows_6_7(out, res["gains:p4"], res["gains:p6"], res["incline:coupled"])
    if "sinusoid:raw" in res and "sinusoid:bessel" in res:
        _rows_6_10(out, res["sinusoid:raw"], res["sinusoid:bessel"])
    _rows_6_3_x(out, res)
    return out


def _rows_6_1(out: list, nv: dict, cp: dict | None) -> None:
    """Figs 6.1 and 6.6: the 10 deg pitch step with planes and VBS together (Section 6.1, 6.2)."""
    for fig, m in (("fig6.1", nv), ("fig6.6", cp)):
        if m is None:
            continue
        out.append(_row(fig, "reach_s", 20.0, m["reach_s"], "s", m["reach_s"] <= 20.0,
                        "10 deg at 1.5 m/s 'in less than 20 seconds'; criterion 9.5 deg within 20 s"))
    out.append(_row("fig6.1", "aft_peak_deg", 5.0, nv["aft_peak_deg"], "deg", 5.0 <= nv["aft_peak_deg"] <= 7.0,
                    "the stern planes' pitch share 'reaches just over 5 deg'; criterion 5-7 deg"))
    ratio = nv["aft_steady_deg"] / nv["aft_peak_deg"]
    out.append(_row("fig6.1", "aft_steady_deg", None, nv["aft_steady_deg"], "deg", 0.6 <= ratio <= 1.0,
                    "'and then reduces to a slightly lower steady-state value'; criterion 60-100 % of the peak "
                    f"once the pitch is there (55-65 s): ours {100 * ratio:.0f} %"
                    + ("" if ratio >= 0.6 else
                       ". Not reproduced: the level is the stern planes' lift against the CoG's restoring moment "
                       "(347 N m at 10 deg), and our NACA 0021 stand-in lifts 0.11 per degree; with 60 % of that "
                       "slope the level is 77 % of the peak but the step takes 28.8 s: no one slope gives both "
                       "(docs/model.md, 'Fig 6.1's steady stern planes')")))
    if cp is None:
        return
    small = max(abs(nv["mass_fore_change_kg"]), abs(nv["mass_aft_change_kg"]))
    big = max(abs(cp["mass_fore_change_kg"]), abs(cp["mass_aft_change_kg"]))
    out.append(_row("fig6.1", "vbs_change_kg", None, small, "kg", small <= big / 3.0,
                    "'little VBS reaction' (the pitch error is gone before the slow VBS acts), against Fig 6.6 "
                    f"where 'the VBS can be seen to slowly respond'; criterion under a third of Fig 6.6's ({big:.1f} "
                    f"kg); fore {nv['mass_fore_change_kg']:+.2f}, aft {nv['mass_aft_change_kg']:+.2f} kg"))
    falls = cp["aft_min_deg"] <= 0.5 * cp["aft_steady_deg"]
    out.append(_row("fig6.6", "aft_min_deg", 0.0, cp["aft_min_deg"], "deg", falls,
                    "with the VBS on the planes' deflection 'the aft ... slowly reduces toward 0 deg' (a P law: "
                    "some remains); criterion at most half its level once the pitch is there "
                    f"({cp['aft_steady_deg']:.2f} deg); at the end {cp['aft_final_deg']:.2f} deg"))
    shift = cp["mass_aft_change_kg"] > 0.0 > cp["mass_fore_change_kg"]
    out.append(_row("fig6.6", "mass_shift_kg", None, cp["mass_aft_change_kg"] - cp["mass_fore_change_kg"], "kg",
                    shift, "'increasing the aft VBS mass and reducing the fore'; criterion aft up, fore down "
                    f"(fore {cp['mass_fore_change_kg']:+.2f}, aft {cp['mass_aft_change_kg']:+.2f} kg)"))


def _rows_6_5(out: list, p1: dict, p2: dict, p4: dict) -> None:
    """Fig 6.5: the VBS pitch law's P on the stern planes' pitch share, on Fig 6.6's pitch step; the
    steady-state error is that share over the last 60 s (the law drives it toward 0)."""
    e = {"1": p1["aft_final_deg"], "2": p2["aft_final_deg"], "4": p4["aft_final_deg"]}
    best = min(e, key=lambda k: e[k])
    holds = best == "2"
    note = (f"criterion: P=2 leaves the least pitch share of the three we try (the thesis names only P=2); "
            f"over the last 60 s P=1 {e['1']:.2f}, P=2 {e['2']:.2f}, P=4 {e['4']:.2f} deg")
    if not holds:
        note += (f". Not reproduced on these three: a P law on the plane angle leaves less error the higher its "
                 f"gain, and ours does (P={best} least, without oscillating); P=2 would be least only were it the "
                 "highest the thesis tried, and it names neither of the others")
    out.append(_row("fig6.5", "aft_final_deg", None, e["2"], "deg", holds, note))
    for k, m in (("1", p1), ("4", p4)):
        out.append(_row("fig6.5", f"aft_final_p{k}_deg", None, m["aft_final_deg"], "deg", None,
                        f"P={k}: tanks fore {m['mass_fore_change_kg']:+.2f}, aft {m['mass_aft_change_kg']:+.2f} kg; "
                        f"reach {m['reach_s']:.1f} s"))


def _rows_6_7(out: list, p4: dict, p6: dict, p6i: dict) -> None:
    """Fig 6.7: P=4, P=6 and P=6 with I=0.01 on the fore planes' angle, on Fig 6.8's incline; the
    steady-state error is the fore angle left over the last 200 s."""
    a, b, c = (abs(m["mean_fore_deg"]) for m in (p4, p6, p6i))
    lim = [m.get("vbs_at_limit_s") or 0.0 for m in (p4, p6, p6i)]
    why = ""
    if min(lim) > 100.0:
        why = (f". Not reproduced: a tank sits at its mass limit in all three ({lim[0]:.0f}, {lim[1]:.0f}, "
               f"{lim[2]:.0f} s of the run), so the fore angle left is the limit's, not the law's")
    out.append(_row("fig6.7", "p6_vs_p4_fore_deg", None, b, "deg", b < a,
                    "'an increase in the proportional gain showed some improvement on the steady state error'; "
                    f"criterion fore angle at P=6 below P=4's ({b:.2f} vs {a:.2f} deg){why}"))
    out.append(_row("fig6.7", "p6i_vs_p6_fore_deg", None, c, "deg", c <= 0.5 * b,
                    "'the integral term was necessary to have a significant effect'; criterion with I=0.01 at most "
                    f"half of P=6's ({c:.2f} vs {b:.2f} deg){why}"))


def _rows_5_18(out: list, m: dict) -> None:
    out.append(_row("fig5.18", "rise_s", 60.0, m["rise_s"], "s", m["rise_s"] <= 90.0,
                    "0 to 20 kg by free fill, thesis ~60 s; criterion <= 90 s"))
    out.append(_row("fig5.18", "fall_s", 200.0, m["fall_s"], "s", 100.0 <= m["fall_s"] <= 300.0,
                    "back to 0 kg with charge air and free flow, thesis ~200 s; criterion 100-300 s"))


def _rows_5_21(out: list, d: dict) -> None:
    out.append(_row("fig5.21", "settle_s", 250.0, d["settle_s"], "s", d["settle_s"] <= 375.0,
                    "VBS-only depth 20 m, hovering, within 0.5 m; thesis 'near 250 s'; criterion <= 1.5x"))
    out.append(_row("fig5.21", "overshoot_m", 0.0, d["overshoot_m"], "m", d["overshoot_m"] < 0.5,
                    "thesis: without overshoot; criterion < 0.5 m. Ours overshoots: the hull's heave drag "
                    "(Table 2.2, Cd 0.025) barely damps a hovering vehicle, and D = 6 kg/(m/s) does not make up "
                    "for it; at 1.5 m/s the planes damp it (no overshoot) but it then takes ~520 s"))
    out.append(_row("fig5.21", "energy_kJ", None, d["energy_kJ"], "kJ", None, f"VBS {d['vbs_energy_kJ']:.1f} kJ"))


def _rows_5_26(out: list, c: dict) -> None:
    # one measure for both figures (the thesis: 5.26 repeats 5.21's depth response): within 0.5 m for good
    out.append(_row("fig5.26", "depth_settle_s", 430.0, c["depth_settle_s"], "s", c["depth_settle_s"] <= 645.0,
                    "depth and pitch together; thesis 430 s; measured as Fig 5.21 (within 0.5 m of the new depth "
                    "for good); criterion <= 1.5x"))
    out.append(_row("fig5.26", "depth_reach_s", None, c["depth_reach_s"], "s", None,
                    "first within 0.5 m (before any overshoot): not the thesis' measure"))
    out.append(_row("fig5.26", "pitch_settle_s", None, c["pitch_settle_s"], "s", math.isfinite(c["pitch_settle_s"]),
                    "thesis: pitch achieved 'in a slightly longer time'; criterion: within 1 deg by the end"))


def _rows_6_3(out: list, nv: dict, cp: dict | None) -> None:
    out.append(_row("fig6.3", "mean_fore_deg", 15.0, nv["mean_fore_deg"], "deg", nv["mean_fore_deg"] > 12.0,
                    "VBS on the same errors as the planes: the planes win; criterion mean fore > 12 deg"))
    out.append(_row("fig6.3", "vbs_mass_change_kg", None, 0.5 * (nv["mass_fore_change_kg"] + nv["mass_aft_change_kg"]),
                    "kg", None, "thesis: 'a small offset'"))
    if cp is None:
        return
    # the thesis: the fore planes from ~15 deg (naive) to ~5 deg; read off its figure to +-1.5 deg
    holds = bool(cp["mean_fore_deg"] <= 6.5)
    note = "plane-deflection feedback: thesis fore planes ~15 -> ~5 deg; criterion mean fore <= 6.5 deg"
    if not holds:
        first = cp.get("vbs_limit_first_s")
        lim = (f"a tank is at its 28 kg limit from {first:.0f} s ({cp['vbs_at_limit_s']:.0f} s of the run), so the "
               "VBS has no lift left to unload the planes further" if first is not None else "no tank at its limit")
        note += (f". Not reproduced: ours {cp['mean_fore_deg']:.1f} deg (naive {nv['mean_fore_deg']:.1f}); {lim}; "
                 f"after 300 s the vehicle holds {cp['speed_mean_late_mps']:.2f} m/s against 1.5 only by coasting or "
                 f"braking (thrust at or below 0 N {cp['thrust_zero_late_pct']:.0f} % of the time): the buoyancy the "
                 "VBS adds drives it up the incline")
    out.append(_row("fig6.8", "mean_fore_deg", 5.0, cp["mean_fore_deg"], "deg", holds, note))
    out.append(_row("fig6.8", "mean_fore_vs_naive", None, cp["mean_fore_deg"] / nv["mean_fore_deg"], "times", None,
                    "ours over the naive run's (the earlier, re-based criterion was < 0.75)"))
    _limit_row(out, "fig6.8", cp)
    out.append(_row("fig6.8", "mean_aft_deg", None, cp["mean_aft_deg"], "deg", cp["mean_aft_deg"] < nv["mean_aft_deg"],
                    "thesis: aft angle 'begins to reduce'; criterion below the naive run's"))


def _limit_row(out: list, id_: str, r: dict) -> None:
    """Every VBS run: the time a tank spends at its mass limit (28 kg each way), no verdict: the
    thesis gives no tank size limit for these runs."""
    first = r.get("vbs_limit_first_s")
    out.append(_row(id_, "vbs_at_limit_s", None, r.get("vbs_at_limit_s"), "s", None,
                    f"a tank at its mass limit, first at {first:.0f} s" if first is not None else "never at the limit"))


def _rows_6_10(out: list, raw: dict, filt: dict) -> None:
    a, b = raw["fore_filt_std_0.1_deg"], raw["fore_filt_std_0.01_deg"]
    out.append(_row("fig6.11", "fore_filt_std_deg", None, b, "deg", b < a,
                    "Fig 6.10's fore planes through the Bessel filter at 0.1 and 0.01 rad/s: 'the lower frequency "
                    f"passband show[s] a less fluctuating feedback signal'; criterion std at 0.01 < at 0.1 rad/s "
                    f"(after 300 s: {b:.2f} vs {a:.2f} deg)"))
    out.append(_row("fig6.10", "vbs_energy_kJ", None, raw["vbs_energy_kJ"], "kJ", None,
                    f"raw plane angles; total {raw['energy_kJ']:.0f} kJ (thesis 339 kJ, run length not stated)"))
    vbs_less = 1.0 - filt["vbs_energy_kJ"] / raw["vbs_energy_kJ"] if raw["vbs_energy_kJ"] > 0 else math.nan
    out.append(_row("fig6.12", "vbs_energy_kJ", None, filt["vbs_energy_kJ"], "kJ", None,
                    f"Bessel 0.01 rad/s: the VBS alone uses {100 * vbs_less:.0f} % less than raw (not the thesis' "
                    "criterion, which is the total below)"))
    # the thesis' claim (Section 6.2.2): the filter takes the total from 339 to 264 kJ, 22 % less
    less = 1.0 - filt["energy_kJ"] / raw["energy_kJ"] if raw["energy_kJ"] > 0 else math.nan
    holds = bool(less >= 0.2)
    share = raw["vbs_energy_kJ"] / raw["energy_kJ"] if raw["energy_kJ"] > 0 else math.nan
    note = (f"thesis: total 339 -> 264 kJ (22 % less); ours {raw['energy_kJ']:.0f} -> {filt['energy_kJ']:.0f} kJ "
            f"({100 * less:.0f} % less) over 900 s; criterion >= 20 % less total")
    if not holds:
        note += (f". Not reproduced: thrust and planes cost the same in both runs, and our VBS is "
                 f"{100 * share:.0f} % of the raw run's total, so saving {100 * vbs_less:.0f} % of it moves the "
                 "total less than the thesis' (its VBS is dearer; see the 6.3.1 energy rows)")
    out.append(_row("fig6.12", "energy_kJ", 264.0, filt["energy_kJ"], "kJ", holds, note))
    _limit_row(out, "fig6.10", raw)
    _limit_row(out, "fig6.12", filt)


def _rows_6_3_x(out: list, res: dict) -> None:
    """Sections 6.3.1-6.3.4, each without VBS, coupled and guarded; a run with VBS is judged against
    the one without, so it has a verdict only where that run is there too."""
    cp = res.get("s6.3.1:coupled")
    if cp is not None and "fore_filt_end_deg" in cp:
        f, a = cp["fore_filt_end_deg"], cp["aft_filt_end_deg"]
        out.append(_row("fig6.16", "fore_filt_end_deg", 5.0, f, "deg", abs(f) <= 6.5,
                        "6.3.1 with the VBS, the fore planes through the 0.01 rad/s filter 'reducing to approximately "
                        "5 deg'; criterion <= 6.5 deg at the end (the figure read to +-1.5 deg)"))
        edge = " (ours at the edge of that reading)" if abs(abs(a) - 6.0) > 1.2 else ""
        out.append(_row("fig6.16", "aft_filt_end_deg", 6.0, a, "deg", 4.5 <= abs(a) <= 7.5,
                        "the stern planes' pitch share filtered 'ending around a stable 6 deg'; criterion 4.5-7.5 "
                        f"deg in magnitude (the figure read to +-1.5 deg){edge}"))
    if res.get("s6.3.1:off") is not None and res.get("s6.3.1:coupled") is not None:
        _rows_6_3_1_energy(out, res["s6.3.1:off"], res["s6.3.1:coupled"], res.get("s6.3.1:pumped"))
    for sc, crit in (("s6.3.1", "saturation"), ("s6.3.2", "depth"), ("s6.3.3", "failure"), ("s6.3.4", "fore")):
        off = res.get(f"{sc}:off")
        for suffix, job in ((".novbs", "off"), (".vbs", "coupled"), (".guard", "guard")):
            r = res.get(f"{sc}:{job}")
            if r is None or (suffix != ".novbs" and off is None):
                continue
            h_sat = h_dep = h_fail = h_fore = None
            if crit == "saturation":
                h_sat = (r["saturation_s"] > 10.0) if suffix == ".novbs" else (r["saturation_s"] < off["saturation_s"])
            if crit == "depth":
                h_dep = (r["failure_s"] is not None) if suffix == ".novbs" else (r["failure_s"] is None)
            if crit == "failure":
                h_fail = (r["failure_s"] is not None) if suffix == ".novbs" else (r["failure_s"] is None)
            if crit == "fore":
                h_fore = (r["mean_fore_deg"] > 1.0) if suffix == ".novbs" else None
                if suffix == ".vbs":
                    h_fore = abs(r["mean_fore_deg"]) < 0.5 * abs(off["mean_fore_deg"])
            iid = f"{sc}{suffix}"
            th_e = _THESIS_E.get(iid)
            why = ""
            if th_e and abs(r["energy_kJ"] - th_e) > 0.25 * th_e:
                why = "; differs by more than 25 %: " + _WHY.get(iid, "")
            out.append(_row(iid, "energy_kJ", th_e, r["energy_kJ"], "kJ", None, _consumers(r) + why))
            if suffix != ".novbs":
                _limit_row(out, iid, r)
            note = _NOTE[sc]
            if iid == "s6.3.2.novbs" and h_dep is False:
                note += (f". Not reproduced: ours follows on the planes alone (fore {r['mean_fore_deg']:.1f} deg): "
                         "most of their angle is the climb's inflow (15 deg at any speed), and our hull, 0.25 % "
                         "buoyant there, needs little lift beyond it; trimmed 15 kg heavy ours diverges at 1.2 m/s "
                         "but then holds ~20 deg at 1.5, not the thesis' 15 (docs/model.md, 6.3.2)")
            out.append(_row(iid, "saturation_s", None, r["saturation_s"], "s", h_sat,
                            note if h_sat is not None else ""))
            out.append(_row(iid, "depth_rms_m", None, r["depth_rms_m"], "m", h_dep, note if h_dep is not None else ""))
            out.append(_row(iid, "mean_fore_deg", _THESIS_FORE.get(iid), r["mean_fore_deg"], "deg", h_fore,
                            _NOTE[sc] if h_fore is not None else ""))
            out.append(_row(iid, "failure_s", 900.0 if iid == "s6.3.3.novbs" else None, r["failure_s"], "s",
                            h_fail if h_fail is not None else (h_dep if crit == "depth" else None),
                            note if (h_fail is not None or crit == "depth") else ""))


def _rows_6_3_1_energy(out: list, off: dict, cp: dict, pumped: dict | None) -> None:
    """Section 6.3.1's energy: the thesis' VBS run costs 797 kJ against 273 without (2.9x). Ours, and
    where the difference goes: the VBS itself, the thrust (braking the glide the lighter hull makes
    up the incline), and the same run with every litre out pumped against the sea (air_mode static)."""
    th = 797.0 / 273.0
    ratio = cp["energy_kJ"] / off["energy_kJ"]
    holds = 0.75 * th <= ratio <= 1.25 * th
    d_thrust = cp["thrust_energy_kJ"] - off["thrust_energy_kJ"]
    note = (f"criterion: ours with over without within 25 % of the thesis' {th:.2f}; ours {cp['energy_kJ']:.0f} "
            f"over {off['energy_kJ']:.0f} kJ: the VBS {cp['vbs_energy_kJ']:.0f} kJ, thrust {d_thrust:+.0f} kJ "
            f"(after 300 s the thrust at or below 0 N {cp['thrust_zero_late_pct']:.0f} % of the time: the tanks "
            "lighten the hull and it glides up the incline, so the thruster brakes)")
    if not holds:
        note += (". Not reproduced: our VBS empties with its charge air and the sea fills it (regen, the "
                 "thesis' own mode), so free flow moves most of the water and the pump works against little")
        if pumped is not None:
            p_ratio = pumped["energy_kJ"] / off["energy_kJ"]
            note += (f"; the same run with every litre out pumped against the sea (air_mode static) costs "
                     f"{pumped['vbs_energy_kJ']:.0f} kJ of VBS, {pumped['energy_kJ']:.0f} kJ in all, {p_ratio:.2f}x: "
                     f"the thesis' figure is the size of a VBS that pumps, and it does not break its 797 kJ down")
    out.append(_row("s6.3.1.vbs", "energy_ratio", round(th, 3), ratio, "times", holds, note))
    if pumped is not None:
        out.append(_row("s6.3.1.pumped", "energy_kJ", None, pumped["energy_kJ"], "kJ", None,
                        "the coupled run, air_mode static (no charge air: emptying pumps against the sea): "
                        + _consumers(pumped)))
        _limit_row(out, "s6.3.1.pumped", pumped)


_THESIS_E = {"s6.3.1.novbs": 273.0, "s6.3.1.vbs": 797.0, "s6.3.3.novbs": 431.0, "s6.3.3.vbs": 409.0}
_WHY = {
    "s6.3.1.novbs": "the thesis' run length is not stated (ours 900 s, thrust 85 % of it)",
    "s6.3.1.vbs": "the VBS mostly free-floods and empties on charge air (see energy_ratio); the thesis' run "
                  "length is not stated",
    "s6.3.3.vbs": "the tanks take water in by free flood at 50 m (VBS ~54 kJ), and with the planes near "
                  "7 deg instead of 20 the thrust falls from 382 to 215 kJ",
}
_THESIS_FORE = {"s6.3.1.novbs": 15.0, "s6.3.1.vbs": 5.0, "s6.3.2.vbs": 3.0, "s6.3.3.vbs": 0.0,
                "s6.3.4.novbs": 5.0, "s6.3.4.vbs": 0.0}
_NOTE = {"s6.3.1": "15 deg incline + 2 m / 75 m sinusoid at 1.5 m/s: saturates without VBS; criterion: less "
                   "saturation with it (the thesis: none)",
         "s6.3.2": "15 deg incline at 1.2 m/s: thesis: depth diverges without VBS, followed with it; criterion: "
                   "altitude error beyond 5 m for good (failure_s) without, never with",
         "s6.3.3": "80 kg paid out at 0.09 kg/s at 50 m: without VBS the planes saturate and the vehicle rises "
                   "(thesis just past 900 s); criterion: depth lost (> 2 m) without VBS, held with it",
         "s6.3.4": "level at 4000 m, negatively buoyant: criterion fore > 1 deg held without VBS, and less than "
                   "half that with it"}


def _consumers(r: dict) -> str:
    return ", ".join(f"{k} {v:.1f}" for k, v in r["by_consumer_kJ"].items() if v > 0.05)


def verdict_changes(old: list[dict], new: list[dict]) -> list[dict]:
    """The rows whose verdict differs between two row lists (an earlier ``--json`` and now), with
    rows that appeared or went away; each ``{"id", "metric", "was", "now", "ours_was", "ours", "note"}``."""
    def key(r: dict) -> tuple[str, str]:
        return r["id"], r["metric"]

    def word(r: dict | None) -> str:
        return "absent" if r is None else r.get("verdict") or verdict(r["holds"])

    before, after = {key(r): r for r in old}, {key(r): r for r in new}
    out = []
    for k in list(after) + [k for k in before if k not in after]:
        a, b = before.get(k), after.get(k)
        if word(a) != word(b):
            out.append({"id": k[0], "metric": k[1], "was": word(a), "now": word(b),
                        "ours_was": a["ours"] if a else None, "ours": b["ours"] if b else None,
                        "note": (b or a or {}).get("note", "")})
    return out


def main(as_json: bool = False, workers: int = 2, from_dir: str | None = None, against: str | None = None,
         cluster: str | None = None) -> int:
    old = None
    if against is not None:
        try:
            old = json.loads(Path(against).read_text())["rows"]
        except (OSError, ValueError, KeyError, TypeError) as exc:
            print(f"sil compare: --against {against}: not the output of sil compare --json ({exc})", file=sys.stderr)
            return 2
    try:
        res = run_all(workers, from_dir, cluster)
    except (OSError, TimeoutError) as exc:
        from sil.campaign import unreachable

        named = cluster or os.environ.get("AUV_DASK_SCHEDULER")
        print(unreachable("sil compare", cluster, exc) if named else f"sil compare: {exc}", file=sys.stderr)
        return 2
    rs = rows(res)
    changes = verdict_changes(old, rs) if old is not None else None
    if as_json:
        print(json.dumps({"rows": rs, **({"changes": changes} if changes is not None else {})}, indent=1,
                         default=str))
        return 0
    print(f"{'id':24} {'metric':20} {'thesis':>8} {'ours':>10} {'unit':5} verdict")
    for r in rs:
        th = "-" if r["thesis"] is None else f"{r['thesis']:g}"
        ours = "-" if r["ours"] is None else f"{r['ours']:.4g}"
        print(f"{r['id']:24} {r['metric']:20} {th:>8} {ours:>10} {r['unit']:5} {r['verdict']}")
    print("\nthe thesis' words, our criterion and what we found, row by row (a verdict only on the thesis' own "
          "claim; 'information' where it makes none):")
    for r in rs:
        if r["holds"] is None and not r["note"]:
            continue
        print(f"\n{r['id']} {r['metric']}: {r['verdict'].upper()}")
        print(f"  thesis {r['quote']}" if r["quote"] else "  thesis: no claim on this figure")
        if r["note"]:
            print(f"  {r['note']}")
    if changes is not None:
        print(f"\nverdicts changed against {against}: {len(changes)}")
        for c in changes:
            was = "-" if c["ours_was"] is None else f"{c['ours_was']:.4g}"
            now = "-" if c["ours"] is None else f"{c['ours']:.4g}"
            print(f"  {c['id']} {c['metric']}: {c['was']} ({was}) -> {c['now']} ({now})")
    return 0
