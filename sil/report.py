"""The report of a SIL run: figures (PNG) and ``report.md``.

``report.md`` opens with the runs side by side (the figures an operator reads first: altitude or
depth error, seabed clearance, plane saturation, speed, energy), then the thesis' values beside
ours where a run reproduces a thesis figure (the rows and verdicts of ``sil compare``), then each
run's checks and metrics.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from plant_sim.record import COLUMNS
from sil.metrics import set_points
from sil.quotes import row

DEG = 180.0 / math.pi

# (label, metric, format) of the side-by-side table
SIDE_BY_SIDE = (
    ("altitude RMS error (m)", "altitude_rms_m", ".2f"),
    ("altitude max error (m)", "altitude_max_err_m", ".2f"),
    ("depth RMS error (m)", "depth_rms_m", ".2f"),
    ("minimum seabed clearance (m)", "seabed_clearance_min_m", ".2f"),
    ("on the seabed (s)", "seabed_contact_s", ".2f"),
    ("fore planes saturated (s)", "saturation_fore_s", ".1f"),
    ("aft planes saturated (s)", "saturation_aft_s", ".1f"),
    ("speed RMS error (m/s)", "speed_rms_err_mps", ".3f"),
    ("speed mean error (m/s)", "speed_mean_err_mps", "+.3f"),
    ("thrust at zero (s)", "thrust_zero_s", ".1f"),
    ("a VBS tank at its mass limit (s)", "vbs_at_limit_s", ".1f"),
    ("energy, total (kJ)", "energy_total_kj", ".1f"),
    ("energy, VBS (kJ)", "energy_vbs_kj", ".1f"),
    ("first failsafe (s)", "failsafe_first_s", ".1f"),
    ("first failsafe", "failsafe_first", ""),
    ("final mode", "final_mode", ""),
)


def contact_warning(metrics: dict) -> str | None:
    """A line saying the hull touched the seabed, or None. With the plant's contact force the bottom
    stopped it (how hard is said); without it (``seabed.contact.enabled: false``) the hull flew on
    through the bottom and the run's figures past then are not physical."""
    if not metrics.get("seabed_contact_s"):
        return None
    when = (f"for {metrics['seabed_contact_s']:.2f} s from {metrics.get('seabed_first_contact_s', float('nan')):.2f} s "
            f"(down to {max(0.0, -metrics['seabed_clearance_min_m']):.3f} m into it")
    if "seabed_force_max_kn" in metrics:
        return (f"the hull was on the seabed {when}, the bottom pushing back with up to "
                f"{metrics['seabed_force_max_kn']:.2f} kN)")
    return f"the hull was in the seabed {when}; no contact force was modelled, so it flew on through it)"


def _fmt(v: object, spec: str = ".4g") -> str:
    if v is None:
        return "-"
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return str(v)
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    return format(v, spec or ".4g")


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)] + ["| " + " | ".join(r) + " |"
                                                                            for r in rows]


def _dict_table(name: str, d: dict) -> list[str]:
    """A nested dict (such as ``refused``) as a table of its leaves: path | value."""
    rows: list[list[str]] = []

    def walk(prefix: str, x: object) -> None:
        if isinstance(x, dict):
            if not x:
                rows.append([prefix, "none"])
            for k, v in x.items():
                walk(f"{prefix}.{k}", v)
        else:
            rows.append([prefix, _fmt(x)])

    walk(name, d)
    return _table([name, "value"], rows)


def thesis_rows(results: list[dict], out: Path) -> list[dict]:
    """The rows of ``sil compare`` for the scenarios among ``results`` (read from their files in
    ``out``), or [] where none reproduces a thesis figure."""
    from sil import compare

    # a run cut short is no result to set beside the thesis' (its report says what was flown)
    names = {r["name"] for r in results if r.get("data") is not None and not r.get("cut_short")}
    jobs = [j for j, n in compare.SCENARIO_OF.items() if n in names]
    if not jobs:
        return chapter3_rows(results)
    res = dict(compare._from_run(j, out) for j in jobs)
    ids = {compare.SCENARIO_OF[j] for j in jobs}
    rows = compare.rows(res)
    # the rows of our scenarios only (a with-VBS row is judged against the run without, if present)
    # the rows' ids: s6.3.1_vbs -> s6.3.1.vbs, fig6.8_coupled -> fig6.8
    prefix = {n.replace("_", ".") if n.startswith("s6.") else n.split("_")[0] for n in ids}
    return chapter3_rows(results) + [r for r in rows if any(r["id"] == p or r["id"].startswith(p + ".")
                                                            for p in prefix)]


def _first_at(t: np.ndarray, mask: np.ndarray, after: float) -> float | None:
    idx = np.where(mask & (t >= after))[0]
    return float(t[idx[0]] - after) if len(idx) else None


_row = row          # one row shape for sil compare and the report (sil/quotes.py)


def chapter3_rows(results: list[dict]) -> list[dict]:
    """Chapter 3's claims (RESULTS.md section 4) for the fig3 scenarios among ``results``, judged on
    the thesis' own words; ``sil compare`` covers Chapters 5 and 6."""
    out: list[dict] = []
    for r in results:
        if r.get("data") is None or r.get("cut_short") or not r["name"].startswith("fig3."):
            continue
        d, sc, name = r["data"], r["scenario_dict"], r["name"].split("_")[0]
        t = d[:, COLUMNS.index("t")]
        ev = next((e for e in sc["events"] if e["type"] == "command"), None)
        if name == "fig3.4" and ev:
            u, v = d[:, COLUMNS.index("u")], ev["speed"]
            t95 = _first_at(t, u >= 0.95 * v, ev["t"])
            out.append(_row(name, "t95_s", 20.0, t95, "s", t95 is not None and t95 <= 20.0,
                            f"0 to {v:g} m/s 'reached in approximately 20 seconds'; criterion 95 % within 20 s"))
            over = max(0.0, float(u.max() - v) / v * 100.0)
            out.append(_row(name, "overshoot_pct", 0.0, over, "%", over < 0.5,
                            "'with no overshoot'; criterion < 0.5 % (ours: the PI's zero, docs/model.md)"))
        elif name == "fig3.8" and ev:
            z = d[:, COLUMNS.index("depth")]
            reach = _first_at(t, z >= ev["depth"], ev["t"])
            out.append(_row(name, "reach_s", 60.0, reach, "s", reach is not None and reach <= 60.0,
                            "20 m deeper 'within 60 s' at 2 m/s; criterion: the new depth reached within 60 s"))
        elif name in ("fig3.14", "fig3.15") and ev:
            col, target = ("pitch", ev["pitch_deg"]) if name == "fig3.14" else ("yaw", ev["heading_deg"])
            y = d[:, COLUMNS.index(col)] * DEG
            reach = _first_at(t, y >= 0.95 * target, ev["t"])
            out.append(_row(name, "reach_s", 20.0, reach, "s", reach is not None and reach <= 20.0,
                            f"0 to {target:g} deg, 'the desired set point ... within 20 seconds'; "
                            "criterion 95 % within 20 s"))
            peak = float(y[t >= ev["t"]].max())
            out.append(_row(name, "peak_deg", target, peak, "deg", peak <= 1.05 * target,
                            "'the derivative term ... remove[s] the overshoot'; criterion peak within 5 % "
                            "(ours: the planes' 1 deg/s of Section 3.2; at 1 rad/s, 57.3 deg/s, fig3.15 peaks at "
                            "10.0 deg and settles in 8.3 s: docs/model.md)"))
            from sil.metrics import settle_time

            settle = settle_time(t, y, target, 0.05 * target, ev["t"]) - ev["t"]
            settle_v = settle if math.isfinite(settle) else None
            out.append(_row(name, "settle_s", 20.0, settle_v, "s", settle_v is not None and settle_v <= 20.0,
                            f"at {target:g} deg 'within 20 seconds' with no overshoot: criterion within 5 % "
                            f"({0.05 * target:g} deg) for good within 20 s"))
        elif name == "fig3.16" and ev:
            z = d[:, COLUMNS.index("depth")]
            reach = _first_at(t, z >= ev["depth"] - 1.0, ev["t"])
            out.append(_row(name, "reach_s", 1100.0, reach, "s", None,
                            f"1000 m 'in < 1100 s' at 1.5 m/s; this scenario flies {ev['speed']:g} m/s: at 1.5 m/s "
                            "ours takes ~1800 s, not reproduced (docs/model.md)"))
        elif name == "fig3.17":
            _rows_3_17(out, r, d, sc, t)
        elif name == "fig3.21":
            m = r["metrics"]
            n, k = m.get("items_total"), m.get("items_acquired", 0)
            out.append(_row(name, "items_acquired", n, k, "items", n is not None and k == n,
                            "lawnmower at 2 m/s, 'every hit zone entered'; criterion: every item acquired"))
    return out


def _rows_3_17(out: list[dict], r: dict, d: np.ndarray, sc: dict, t: np.ndarray) -> None:
    """Fig 3.17, the 1000 m dive as a 'circular spiral descent': the heading turned and the track's
    distance from the centre of the mission's circle while the vehicle descends (to within 10 m of
    the waypoints' depth, or the run's end)."""
    wp = sc["mission"]
    cn, ce = float(np.mean([w["north"] for w in wp])), float(np.mean([w["east"] for w in wp]))
    radius = float(np.mean([math.hypot(w["north"] - cn, w["east"] - ce) for w in wp]))
    z = d[:, COLUMNS.index("depth")]
    goal = max(w["value"] for w in wp)
    there = np.where(z >= goal - 10.0)[0]
    end = int(there[0]) if len(there) else len(t) - 1
    yaw = np.unwrap(d[: end + 1, COLUMNS.index("yaw")])
    turn = abs(float(yaw[-1] - yaw[0])) * DEG
    dist = np.hypot(d[: end + 1, COLUMNS.index("north")] - cn, d[: end + 1, COLUMNS.index("east")] - ce)
    late = t[: end + 1] >= 60.0            # after the first turn onto the circle
    lo, hi = (float(dist[late].min()), float(dist[late].max())) if late.any() else (math.nan, math.nan)
    spread = 100.0 * (hi - lo) / radius
    pitch = d[: end + 1, COLUMNS.index("pitch")] * DEG
    rate = float(z[end] - z[0]) / max(float(t[end] - t[0]), 1e-9)
    why = ""
    if not (turn >= 360.0 and spread <= 25.0):
        why = (f". Not reproduced: the X stern planes do both pitch and heading, and a diving turn asks more "
               f"than 20 deg of a diagonal: clipped alone (the thesis' mixing), the turn takes pitch with it, "
               f"the dive holds {float(np.median(pitch[late])) if late.any() else math.nan:.0f} deg (not -45), "
               f"descends {rate:.2f} m/s and the track drifts from {lo:.0f} to {hi:.0f} m off the centre; with "
               "the pitch kept first (fins.mix pitch_first) the -45 deg dive takes all 20 deg and nothing is "
               "left to turn (docs/model.md 'Fig 3.17'). The thesis does not say what turned its vehicle")
    out.append(_row("fig3.17", "turn_deg", None, turn, "deg", turn >= 360.0,
                    f"a circular spiral descent to {goal:g} m around the waypoints of a {radius:.0f} m circle; "
                    f"criterion at least one whole turn ({turn:.0f} deg) while descending" + why))
    out.append(_row("fig3.17", "radius_spread_pct", None, spread, "%", spread <= 25.0,
                    f"'circular': the track within 25 % of the circle's radius of its own distance from the "
                    f"centre ({lo:.0f}-{hi:.0f} m against {radius:.0f} m)"))
    out.append(_row("fig3.17", "depth_end_m", float(goal), float(z[end]), "m", None,
                    f"depth reached by {t[end]:.0f} s (Fig 3.16's row judges the dive's time)"))


def cut_short_text(r: dict) -> str:
    """How a run was cut short ("cut short at 188.0 of 900 s simulated: the plant exited ..."), or ""
    for a run flown to its scenario's end."""
    c = r.get("cut_short")
    if not c:
        return ""
    at = f"at {c['sim_s']:.1f} of {c['duration_s']:g} s simulated" if c.get("sim_s") is not None else \
        f"(of {c['duration_s']:g} s, how much was simulated is unknown)"
    return f"cut short {at}: {c['reason']}"


def report(results: list[dict], out: Path, figs: list[str], thesis: list[dict] | None = None) -> None:
    names = [r["name"] for r in results]
    n_ok = sum(r["passed"] for r in results)
    # a run cut short says so in the first line: what a glance (or `head -1`) takes from the report
    cut = [f"{r['name']} FAILED, {cut_short_text(r)}" for r in results if r.get("cut_short")]
    lines = [f"# SIL report: {', '.join(names)}" + (f": {'; '.join(cut)}" if cut else ""), ""]
    if any(r["checks"] for r in results):
        lines += [f"**{n_ok} of {len(results)} run{'s' if len(results) != 1 else ''} passed every check.**", ""]
    for r in results:
        touched = contact_warning(r["metrics"])
        verdict = "" if not r["checks"] else f" ({'PASSED' if r['passed'] else 'FAILED'})"
        lines.append(f"- **{r['name']}**{verdict}: {r['description']}"
                     + (f" **Seabed contact:** {touched}." if touched else ""))
    lines += ["", "## The runs side by side", ""]
    rows = [["checks passed"] + [f"{sum(c['passed'] for c in r['checks'])}/{len(r['checks'])}" for r in results]] \
        if any(r["checks"] for r in results) else []
    for label, key, spec in SIDE_BY_SIDE:
        if any(key in r["metrics"] for r in results):
            rows.append([label] + [_fmt(r["metrics"].get(key), spec) for r in results])
    lines += _table(["", *names], rows) + [""]
    if thesis:
        lines += ["## Beside the thesis", "",
                  "The thesis' value where it states one, ours, and the verdict on the criterion beside it "
                  "(`python -m sil compare` gives every row).", ""]
        # 'information': a figure the thesis states no criterion for, or one without a figure of the thesis'
        verdict = {True: "holds", False: "**not reproduced**", None: "information"}

        def with_unit(v: object, unit: str, spec: str = ".4g") -> str:
            return "-" if v is None else f"{_fmt(v, spec)} {unit}".rstrip()

        lines += _table(["result", "metric", "thesis", "ours", "verdict", "the thesis' words", "criterion"],
                        [[t["id"], t["metric"], with_unit(t["thesis"], t["unit"], "g"), with_unit(t["ours"], t["unit"]),
                          verdict[t["holds"]], t.get("quote") or "-", t["note"] or "-"] for t in thesis]) + [""]
    if figs:
        lines += ["## Figures", ""] + [f"![{f}]({f})" for f in figs] + [""]
    for r in results:
        how = ("the autopilot's tank controller against the plant's tank at a fixed sea pressure"
               if r.get("kind") == "tank_bench" else
               "plant and autopilot as separate processes over the bus, in lockstep")
        if r.get("kind") == "flight_log":
            lines += [f"## {r['name']}", "", r["description"], "",
                      f"From the autopilot's flight log `{r['scenario']}`: {r['metrics']['duration_s']:.0f} s flown, "
                      "what the autopilot measured and decided (no simulation's truth: no navigation error, the "
                      "seabed is the depth plus the altimeter's range).", ""]
        else:
            flown = r["metrics"].get("duration_s", (r.get("cut_short") or {}).get("sim_s"))
            lines += [f"## {r['name']}: {'PASSED' if r['passed'] else 'FAILED'}", "", r["description"], "",
                      f"Scenario `{r['scenario']}`; {_fmt(flown, '.0f')} s simulated in {r['wall_s']:.1f} "
                      f"s wall, {how}.", ""]
            if r.get("cut_short"):
                lines += [f"**Cut short:** {cut_short_text(r)}. The checks below judge only the part flown; "
                          "the run fails whatever they say.", ""]
        touched = contact_warning(r["metrics"])
        if touched:
            lines += [f"**Seabed contact:** {touched}.", ""]
        if r["checks"]:
            lines += _table(["check", "value", "limit", "passed"],
                            [[c["name"], _fmt(c["value"]), _fmt(c["limit"], "g"), "yes" if c["passed"] else "NO"]
                             for c in r["checks"]]) + [""]
        plain = {k: v for k, v in r["metrics"].items() if not isinstance(v, dict)}
        lines += _table(["metric", "value"], [[k, _fmt(v)] for k, v in plain.items()]) + [""]
        for k, v in r["metrics"].items():
            if isinstance(v, dict):
                lines += _dict_table(k, v) + [""]
    (out / "report.md").write_text("\n".join(lines) + "\n", encoding="utf-8")


def plots(results: list[dict], out: Path) -> list[str]:
    """trajectory.png (depth and seabed, altitude, pitch, planes, speed and thrust, VBS), one colour
    per run across every panel; energy_pressure.png; energy_by_consumer.png; navigation.png where a
    run moved 100 m or more over ground."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from autopilot.core import load_config

    files = []
    title = ", ".join(r["name"] for r in results)

    def col(r: dict, c: str) -> np.ndarray:
        return r["data"][:, COLUMNS.index(c)]

    fig, ax = plt.subplots(6, 1, figsize=(10, 17), sharex=True)
    floor = None
    for i, r in enumerate(results):
        c = f"C{i}"
        n = r["name"]
        t = col(r, "t")
        cfg = load_config(None, r["scenario_dict"]["autopilot"] or None, "report")
        sp = r.get("set_points")          # a flight log's own (sil.fromlog), else the scenario's
        kind, target, speed = sp if sp is not None else set_points(t, r["scenario_dict"], r.get("reached", []),
                                                                   cfg["cruise_speed"], col(r, "depth"),
                                                                   cfg["mission_end"]["action"])
        ax[0].plot(t, col(r, "depth"), color=c, label=f"{n} depth")
        # each run has its own seabed under it: the runs need not cover the same distance
        ax[0].plot(t, col(r, "seabed"), color=c, lw=0.8, alpha=0.5, label=f"{n} seabed")
        dep = np.where(kind == "depth", target, np.nan)
        if np.isfinite(dep).any():
            ax[0].plot(t, dep, ":", color=c, lw=0.9, label=f"{n} depth set point")
        alt = col(r, "seabed") - col(r, "depth")
        ax[1].plot(t, alt, color=c, label=f"{n} altitude")
        alt_set = np.where(kind == "altitude", target, np.nan)
        if np.isfinite(alt_set).any():
            ax[1].plot(t, alt_set, ":", color=c, lw=0.9, label=f"{n} set point")
            floor = cfg["altitude"]["floor_m"]
        ax[2].plot(t, col(r, "pitch") * DEG, color=c, label=n)
        ax[3].plot(t, col(r, "fin0") * DEG, color=c, label=f"{n} fore")
        ax[3].plot(t, 0.5 * (col(r, "fin2") + col(r, "fin4")) * DEG, "--", color=c, label=f"{n} aft (pitch share)")
        ax[4].plot(t, col(r, "u"), color=c, label=f"{n} speed")
        ax[4].plot(t, np.where(speed > 0, speed, np.nan), ":", color=c, lw=0.9, label=f"{n} set point")
        ax[5].plot(t, col(r, "mass_fore"), color=c, label=f"{n} fore")
        ax[5].plot(t, col(r, "mass_aft"), "--", color=c, label=f"{n} aft")
    thrust_ax = ax[4].twinx()
    for i, r in enumerate(results):
        thrust_ax.plot(col(r, "t"), col(r, "thrust"), color=f"C{i}", lw=0.7, alpha=0.45)
    thrust_ax.set_ylabel("thrust (N), faint")
    if floor is not None:
        ax[1].axhline(floor, color="r", lw=0.8, label=f"floor {floor:g} m")
    ax[1].axhline(0.0, color="k", lw=0.8)
    ax[0].invert_yaxis()
    ax[0].set_ylabel("depth (m)")
    ax[0].set_title(f"{title}: trajectory")
    ax[1].set_ylabel("altitude over the seabed (m)")
    ax[2].set_ylabel("pitch (deg)")
    for lim in (20, -20):
        ax[3].axhline(lim, color="r", lw=0.8)
    ax[3].set_ylabel("plane angle (deg)")
    ax[4].set_ylabel("speed (m/s)")
    ax[5].set_ylabel("VBS mass (kg)")
    ax[5].set_xlabel("time (s)")
    files.append(_save(fig, ax, out / "trajectory.png"))

    fig, ax = plt.subplots(2, 1, figsize=(10, 7))
    for i, r in enumerate(results):
        t = col(r, "t")
        ax[0].plot(t, col(r, "energy") / 1e3, color=f"C{i}", label=r["name"])
        ax[1].plot(t, col(r, "p_air_fore") / 1e6, color=f"C{i}", label=f"{r['name']} P_a fore")
        ax[1].plot(t, col(r, "p_charge_fore") / 1e6, ":", color=f"C{i}", label=f"{r['name']} P_c fore")
    ax[0].set_title(f"{title}: energy and VBS pressures")
    ax[0].set_ylabel("energy (kJ)")
    ax[1].set_ylabel("pressure (MPa)")
    ax[1].set_xlabel("time (s)")
    files.append(_save(fig, ax, out / "energy_pressure.png"))

    fig, ax = plt.subplots(figsize=(10, 4))
    names = sorted({k for r in results for k in r["metrics"] if k.startswith("energy_") and k.endswith("_kj")
                    and k not in ("energy_total_kj", "energy_vbs_kj")})
    w = 0.8 / max(1, len(results))
    for i, r in enumerate(results):
        ax.bar(np.arange(len(names)) + i * w, [r["metrics"].get(n, 0.0) for n in names], w, color=f"C{i}",
               label=r["name"])
    ax.set_xticks(np.arange(len(names)) + 0.4 - w / 2)
    ax.set_xticklabels([n[7:-3] for n in names], rotation=30, fontsize=8)
    ax.set_ylabel("energy (kJ)")
    ax.set_title(f"{title}: energy by consumer")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "energy_by_consumer.png", dpi=80)
    plt.close(fig)
    files.append("energy_by_consumer.png")
    nav = [r for r in results if r["metrics"].get("nav_distance_m", 0.0) >= 100.0]
    if nav:
        files.append(navigation_plot(nav, out / "navigation.png", col))
    missions = [r for r in results if r["scenario_dict"]["command"]["mode"] == "mission"
                and r["scenario_dict"].get("mission")]
    if missions:
        files.append(mission_plot(missions, out / "mission.png", col))
    deep = [r for r in results if np.ptp(col(r, "depth")) >= 100.0
            and max(np.ptp(col(r, "north")), np.ptp(col(r, "east"))) >= 100.0]
    if deep:
        files.append(track_3d_plot(deep, out / "track3d.png", col))
    return files


def mission_plot(results: list[dict], path: Path, col: Callable[[dict, str], np.ndarray]) -> str:
    """Plan view of each mission run: the legs as planned (the start, then each item, dashed), the
    items numbered, the true track, and where each leg ended (o reached, x missed), so a fly-by
    turn, a missed waypoint or a loiter reads at a glance (issue 37)."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 9))
    for i, r in enumerate(results):
        c = f"C{i}"
        sc = r["scenario_dict"]
        t, n, e = col(r, "t"), col(r, "north"), col(r, "east")
        items = sc["mission"]
        pn = [float(n[0])] + [w["north"] for w in items]
        pe = [float(e[0])] + [w["east"] for w in items]
        ax.plot(pe, pn, "--", color=c, lw=0.9, alpha=0.6, label=f"{r['name']} legs")
        for k, w in enumerate(items):
            ax.annotate(str(k), (w["east"], w["north"]), fontsize=8, color=c, xytext=(3, 3),
                        textcoords="offset points")
        ax.plot(e, n, color=c, lw=1.2, label=f"{r['name']} track")
        ended = r.get("reached", [])
        missed = {j for _, j in (r.get("missed") or [])}
        for ts, j in ended:
            k = min(int(np.searchsorted(t, ts)), len(t) - 1)
            ax.plot(e[k], n[k], "x" if j in missed else "o", color=c, ms=6, mfc="none")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_aspect("equal", adjustable="datalim")
    _min_span(ax, TRACK_MIN_SPAN_M)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=8)
    ax.set_title("plan view: the mission's legs (dashed), the track, where each leg ended (o; x missed)")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path.name


TRACK_MIN_SPAN_M = 10.0     # the least span of a track plot's axis (m)


def _min_span(ax: Any, span: float) -> None:
    """Each of ``ax``'s axes (x, y and, in 3D, z) widened about its middle to at least ``span``,
    its ticks in plain numbers (no offset, no scientific scale)."""
    for name in ("x", "y", "z"):
        get = getattr(ax, f"get_{name}lim", None)
        if get is None:
            continue
        lo, hi = get()
        if abs(hi - lo) < span:
            mid = 0.5 * (lo + hi)
            lo, hi = (mid - span / 2, mid + span / 2) if hi >= lo else (mid + span / 2, mid - span / 2)
            getattr(ax, f"set_{name}lim")(lo, hi)
    try:
        ax.ticklabel_format(useOffset=False, style="plain")
    except (AttributeError, TypeError):
        pass


def track_3d_plot(results: list[dict], path: Path, col: Callable[[dict, str], np.ndarray]) -> str:
    """The track in 3D as the thesis draws Fig 3.17: top, side and front views and an isometric one."""
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(12, 10))
    views = [fig.add_subplot(2, 2, k) for k in (1, 2, 3)] + [fig.add_subplot(2, 2, 4, projection="3d")]
    for i, r in enumerate(results):
        n, e, z = col(r, "north"), col(r, "east"), col(r, "depth")
        c = f"C{i}"
        views[0].plot(e, n, color=c, label=r["name"])
        views[1].plot(e, z, color=c)
        views[2].plot(n, z, color=c)
        views[3].plot(e, n, -z, color=c)
    for ax, (xl, yl, title) in zip(views[:3], (("east (m)", "north (m)", "a) top"),
                                               ("east (m)", "depth (m)", "b) side"),
                                               ("north (m)", "depth (m)", "c) front"))):
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_title(title)
        ax.grid(True, lw=0.3)
    # a straight track's sideways span is float noise (1e-12 m): drawn on its own scale it looked
    # like two tracks diverging; every axis spans at least TRACK_MIN_SPAN_M, in plain metres
    for ax in views:
        _min_span(ax, TRACK_MIN_SPAN_M)
    views[0].set_aspect("equal", adjustable="datalim")
    views[1].invert_yaxis()
    views[2].invert_yaxis()
    views[3].set_xlabel("east (m)")
    views[3].set_ylabel("north (m)")
    views[3].set_zlabel("-depth (m)")
    views[3].set_title("d) isometric")
    views[0].legend(fontsize=8)
    fig.suptitle(", ".join(r["name"] for r in results) + ": track in 3D")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path.name


ELLIPSES = 12             # uncertainty ellipses drawn along each estimated track


def navigation_plot(results: list[dict], path: Path, col: Callable[[dict, str], np.ndarray]) -> str:
    """True and estimated track with the estimate's 2-sigma ellipse (AP_NAV_COV, 86 % of the fixes
    of a 2-D Gaussian) at ELLIPSES points, and the error against the filter's sigma_h over time."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Ellipse

    fig, ax = plt.subplots(1, 2, figsize=(14, 6.5), gridspec_kw={"width_ratios": [1.2, 1]})
    for i, r in enumerate(results):
        c, name = f"C{i}", r["name"]
        t, n, e = col(r, "t"), col(r, "north"), col(r, "east")
        en, ee = col(r, "nav_north"), col(r, "nav_east")
        ok = np.isfinite(en) & np.isfinite(ee)
        ax[0].plot(e, n, color=c, lw=1.2, label=f"{name} true")
        ax[0].plot(ee[ok], en[ok], "--", color=c, lw=0.9, label=f"{name} estimated")
        sn, se, rho = col(r, "nav_sig_n"), col(r, "nav_sig_e"), col(r, "nav_rho")
        for k in np.flatnonzero(ok)[:: max(1, int(ok.sum()) // ELLIPSES)][1:]:
            # the 2 x 2 covariance in (east, north) axes; its eigenvectors are the ellipse's axes
            cov = np.array([[se[k] ** 2, rho[k] * sn[k] * se[k]], [rho[k] * sn[k] * se[k], sn[k] ** 2]])
            w, v = np.linalg.eigh(cov)
            w = np.sqrt(np.maximum(w, 0.0))
            ang = np.degrees(np.arctan2(v[1, 1], v[0, 1]))
            ax[0].add_patch(Ellipse((ee[k], en[k]), 4.0 * w[1], 4.0 * w[0], angle=ang, fill=False, color=c,
                                    lw=0.8, alpha=0.8))
        err = np.hypot(n - en, e - ee)
        ax[1].plot(t[ok], err[ok], color=c, label=f"{name} error")
        ax[1].plot(t[ok], col(r, "nav_sigma")[ok], ":", color=c, label=f"{name} sigma_h (filter)")
        fixes = col(r, "gps_fixes")
        if fixes[-1] > 0:
            t0 = t[np.flatnonzero(fixes > 0)[0]]
            ax[1].axvline(t0, color=c, lw=0.7, alpha=0.6, label=f"{name} first GPS fix")
        lost = col(r, "dvl_lock") != 1
        if lost.any():
            ax[1].fill_between(t, 0, 1, where=lost, color=c, alpha=0.08, transform=ax[1].get_xaxis_transform(),
                               label=f"{name} no bottom lock")
    ax[0].set_xlabel("east (m)")
    ax[0].set_ylabel("north (m)")
    ax[0].set_aspect("equal", adjustable="datalim")
    ax[0].set_title("track: true, estimated, 2-sigma ellipses")
    ax[1].set_xlabel("time (s)")
    ax[1].set_ylabel("horizontal error (m)")
    ax[1].set_title("navigation error and the filter's uncertainty")
    return _save(fig, ax, path)


def _save(fig: Any, axes: Any, path: Path) -> str:
    """Grid and legend on each of ``axes``, then the figure written to ``path``; its file name."""
    import matplotlib.pyplot as plt

    for a in axes:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path.name
