"""``python -m sil sweep SCENARIO.yaml (--grid KEY=V1,V2 ... | --monte-carlo N --seed S)``.

Runs variants of one scenario in parallel worker processes, each an in-process lockstep loop
(the same frames, codec and trajectory as two processes over the bus; see the tests), and writes
one table: ``sweep.csv`` (and ``sweep.json``) with the varied values, every metric and whether the
scenario's checks passed.

* ``--grid a.b.c=1,2,3``: every combination of the listed values; KEY is a dotted path into the
  scenario (``autopilot.depth.kp_deg_per_m``, ``plant.environment.current_ned``, ``command.speed``).
* ``--monte-carlo N --seed S``: N seeded draws of sensor noise (depth, attitude, rates, velocity,
  altitude), a water current, a mass error and a buoyancy error at trim, and +-10 % on the plane
  and VBS gains.
* ``--resume``: a campaign stopped or killed part-way goes on where it stopped: the runs that
  ``runs.jsonl`` in ``--out`` holds for this campaign's variants (the same drawn or listed values,
  the same whole scenario) are kept, the rest are flown. ``--verify K`` flies K of the kept runs
  again and stops unless every metric but the wall clock's comes out the same (lockstep is
  deterministic, so the kept runs are what this code flies).
"""

from __future__ import annotations

import argparse
import hashlib
import itertools
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import yaml

import configs
from configs import command_name
from configs.schema import deep_merge
from sil.procs import out_dir, sigterm_as_interrupt


def set_path(d: dict, path: str, value: object) -> dict:
    """A copy of ``d`` with the dotted ``path`` set; a number in the path indexes a list
    (``plant.environment.seabed.components.1.slope_deg``)."""
    out = json.loads(json.dumps(d))
    keys = path.split(".")
    cur: object = out
    for n, k in enumerate(keys):
        last = n == len(keys) - 1
        if isinstance(cur, list):
            if not k.isdigit() or int(k) >= len(cur):
                raise configs.ConfigError("--grid", path, f"{'.'.join(keys[:n]) or 'the scenario'} is a list of "
                                          f"{len(cur)}: {k!r} is not an index into it")
            if last:
                cur[int(k)] = value
            else:
                cur = cur[int(k)]
        elif isinstance(cur, dict):
            if last:
                cur[k] = value
            else:
                cur = cur.setdefault(k, {})
        else:
            raise configs.ConfigError("--grid", path, f"{'.'.join(keys[:n])} is not a section")
    return out


def _value(tok: str) -> object:
    """A grid value as YAML reads it, except YAML 1.1's off/on/yes/no, which stay text
    (``autopilot.vbs.strategy=off``): only true and false are booleans."""
    v = yaml.safe_load(tok)
    if isinstance(v, bool) and tok.strip().lower() not in ("true", "false"):
        return tok.strip()
    return v


def run_variant(sc: dict) -> dict:
    """One scenario (validated dict) in one process; returns its metrics and checks."""
    from plant_sim.events import PlantEvents
    from sil.driver import ScenarioDriver
    from sil.lockstep import InProcessLoop
    from sil.metrics import evaluate, metrics

    loop = InProcessLoop(plant_overrides=sc["plant"] or None, ap_overrides=sc["autopilot"] or None)
    ap, plant = loop.ap, loop.plant
    events = PlantEvents(sc["events"], plant)
    # the scenario's command events from the first tick, its command after the first exchange
    driver = ScenarioDriver(sc, kinds=("command",), reason="sweep")
    driver.ap = ap
    ap.before_tick = driver.before_tick

    steps = int(round(sc["duration_s"] * 1e6 / plant.dt_us))
    from plant_sim.record import Recorder

    rec = Recorder(steps)
    rec.record(plant, ap, loop.node.nav_estimate())
    node = loop.node
    for k in range(steps):
        if k == 1:               # as `autopilot run`: the command after the first exchange
            driver.start(ap)
        events.apply_due()
        node.publish()
        loop.exchange()
        plant.step()
        rec.record(plant, ap, node.nav_estimate())
    psum = {"energy_kJ": {k: v / 1e3 for k, v in plant.energy.items()}, "seabed": plant.seabed_summary(),
            "drop_weight_released_s": plant.drop_weight_released_us * 1e-6
            if plant.drop_weight_released_us >= 0 else None}
    st = ap.status()
    mets = metrics(rec.data[: rec.n], sc, psum, st)
    checks = evaluate(sc["checks"], mets)
    return {"metrics": mets, "passed": all(c["passed"] for c in checks), "checks": checks}


def _draw(rng: np.random.Generator, sc: dict, base_ap: dict | None = None) -> tuple[dict, dict]:
    """One Monte Carlo variant: (overrides applied, scenario). ``base_ap``: the scenario's
    autopilot configuration, loaded once for a campaign (``_base_autopilot``)."""
    drawn = {
        "noise_depth_m": float(rng.uniform(0.0, 0.05)),
        "noise_attitude_rad": float(rng.uniform(0.0, math.radians(0.3))),
        "noise_rates_rad_s": float(rng.uniform(0.0, math.radians(0.2))),
        "noise_velocity_m_s": float(rng.uniform(0.0, 0.02)),
        "noise_altitude_m": float(rng.uniform(0.0, 0.2)),
        "current_north_m_s": float(rng.normal(0.0, 0.1)),
        "current_east_m_s": float(rng.normal(0.0, 0.1)),
        "mass_error_kg": float(rng.normal(0.0, 5.0)),
        "buoyancy_error_n": float(rng.normal(0.0, 20.0)),
        "gain_scale": float(rng.uniform(0.9, 1.1)),
        "seed": int(rng.integers(0, 2**31)),
    }
    chan = {k: {"noise_std": drawn[f"noise_{n}"], "bias": 0.0, "latency_ms": 0.0, "dropout": 0.0}
            for k, n in (("depth", "depth_m"), ("attitude", "attitude_rad"), ("rates", "rates_rad_s"),
                         ("velocity", "velocity_m_s"), ("altitude", "altitude_m"))}
    if base_ap is None:
        base_ap = _base_autopilot(sc)
    g = drawn["gain_scale"]
    gains = {"depth": {k: v * g for k, v in base_ap["depth"].items()},
             "pitch": {k: v * g for k, v in base_ap["pitch"].items()},
             "heading": {k: v * g for k, v in base_ap["heading"].items()},
             "vbs": {"coupled": {k: (v * g if isinstance(v, float) and k.endswith(("deg", "deg_s")) else v)
                                 for k, v in base_ap["vbs"]["coupled"].items()}}}
    plant_ov = deep_merge(sc["plant"], {
        "sensors": {"seed": drawn["seed"], "channels": chan},
        "environment": {"current_ned": [drawn["current_north_m_s"], drawn["current_east_m_s"], 0.0]},
        "vehicle": {"mass": 2200.0 + drawn["mass_error_kg"],
                    "trim": {"depth": 0.0, "tank_water_l": [30.0, 30.0], "net_buoyancy": drawn["buoyancy_error_n"]}},
    })
    out = dict(sc, plant=plant_ov, autopilot=deep_merge(sc["autopilot"], gains))
    return drawn, out


def _base_autopilot(sc: dict) -> dict:
    """The autopilot configuration the scenario flies, whose gains a draw scales."""
    return configs.load("autopilot", configs.path("autopilot.yaml"), sc["autopilot"] or None, "sweep")


def write_outcome(out: Path, variants: list[tuple[dict, dict]], results: list[dict], rescheduled: dict[str, int],
                  title: str, run_ids: list[int] | None = None, planned: int | None = None) -> dict:
    """The campaign's outcome in ``out``: sweep.csv and sweep.parquet (one row a run: its varied
    values, whether it passed, every metric), sweep.json (each run whole), summary.json (failure
    rates with their 95 % intervals, per-metric distributions, the runs a lost worker's death made
    run again) and distributions.png (histograms of the checked metrics). ``run_ids`` and ``planned``:
    a campaign stopped before its end, its finished runs (their numbers in the campaign) of
    ``planned``; summary.json then says ``stopped``."""
    from sil.campaign import distribution_plot, distributions, failure_rates, write_table

    keys = sorted({k for r in results for k, v in r["metrics"].items() if isinstance(v, (int, float))
                   and not isinstance(v, bool)})
    pkeys = list(variants[0][0])
    ids = run_ids if run_ids is not None else list(range(len(results)))
    rows = [[i, *[params.get(k) for k in pkeys], r["passed"], *[r["metrics"].get(k) for k in keys]]
            for i, (params, _), r in zip(ids, variants, results)]
    # a metric named as a varied key (duration_s) gets its own column name: a table's columns are unique
    mcols = [f"{k} (measured)" if k in pkeys else k for k in keys]
    files = write_table(out / "sweep", ["run", *pkeys, "passed", *mcols], rows)
    (out / "sweep.json").write_text(json.dumps([{"run": i, "params": p, **r} for i, (p, _), r in
                                                zip(ids, variants, results)], indent=1, default=str))
    values = {k: [r["metrics"].get(k) for r in results] for k in keys}
    checks = variants[0][1].get("checks") or []
    limits = {c["metric"]: c["limit"] for c in checks if "limit" in c}
    shown = [c["metric"] for c in checks if c["metric"] in values and not c["metric"].startswith("task_")
             and c["metric"] != "overruns"]
    shown += [k for k in ("altitude_rms_m", "depth_rms_m", "seabed_clearance_min_m", "energy_total_kj",
                          "saturation_fore_s", "vbs_at_limit_s") if k in values and k not in shown]
    summary = {"runs": len(results), "failure_rates": failure_rates(results),
               "distributions": distributions(values), "rescheduled": rescheduled,
               "errors": {str(i): r["error"] for i, r in zip(ids, results) if "error" in r}, "files": files}
    if planned is not None and planned != len(results):
        summary["stopped"] = {"runs_done": len(results), "runs_planned": planned}
    if shown and len(results) > 1:
        summary["files"].append(distribution_plot({k: values[k] for k in shown}, out / "distributions.png",
                                                  f"{title}: {len(results)} runs", limits))
    (out / "summary.json").write_text(json.dumps(summary, indent=1, default=str))
    return summary


def variant_digest(sc: dict) -> str:
    """The whole scenario a run flies, hashed: a kept run is resumed only for the same one."""
    return hashlib.sha256(json.dumps(sc, sort_keys=True, default=str).encode()).hexdigest()[:16]


def code_version() -> str:
    """The checkout's commit (``-dirty`` with uncommitted changes), recorded beside each run; "" outside git."""
    root = Path(__file__).resolve().parent.parent
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "--short=10", "HEAD"], capture_output=True,
                              text=True, timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""
    return head + ("-dirty" if dirty else "")


def resumable(path: Path, variants: list[tuple[dict, dict]],
              digests: list[str]) -> tuple[dict[int, dict], dict[int, str], dict[str, int]]:
    """The results ``path`` (a campaign's runs.jsonl) holds for these variants (``digests``: each
    one's ``variant_digest``), by run number; the commit that flew each ("" where unrecorded); and
    what was left out: lines cut short (the campaign killed while writing), runs of other variants
    (other values, another scenario, another campaign), runs that raised (flown again)."""
    kept: dict[int, dict] = {}
    flown_by: dict[int, str] = {}
    left = {"unreadable": 0, "other_variant": 0, "errors": 0, "no_scenario_digest": 0}
    if not path.exists():
        return kept, flown_by, left
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            try:
                rec = json.loads(line)
                i = int(rec["run"])
                params = rec["params"]
            except (ValueError, KeyError, TypeError):
                left["unreadable"] += 1
                continue
            if not 0 <= i < len(variants) or params != json.loads(json.dumps(variants[i][0], default=str)):
                left["other_variant"] += 1
                continue
            if "variant" in rec and rec["variant"] != digests[i]:
                left["other_variant"] += 1
                continue
            if "error" in rec:
                left["errors"] += 1
                continue
            if "variant" not in rec:
                left["no_scenario_digest"] += 1   # kept on its values alone (written before the digest was)
            kept[i] = {k: v for k, v in rec.items() if k not in ("run", "params", "variant", "code")}
            flown_by[i] = rec.get("code", "")
    return kept, flown_by, left


def _as_result(r: object) -> dict:
    """A run's result as the outcome tables it: a variant that raised is a failed run with its error."""
    if isinstance(r, BaseException):
        return {"metrics": {}, "passed": False, "checks": [], "error": f"{type(r).__name__}: {r}"}
    assert isinstance(r, dict)
    return r


def main(argv: list[str] | None = None) -> int:
    sigterm_as_interrupt()
    ap = argparse.ArgumentParser(prog=command_name("python -m sil sweep"),
                                 description="parameter grid or Monte Carlo of a scenario")
    ap.add_argument("scenario")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--grid", action="append", metavar="KEY=V1,V2", help="dotted scenario key and its values")
    g.add_argument("--monte-carlo", type=int, metavar="N", help="number of seeded draws")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--workers", type=int, default=2,
                    help="worker processes of the local Dask cluster (0: the runs one after another in this process)")
    ap.add_argument("--cluster", default=None, metavar="ADDRESS",
                    help="a running Dask scheduler, e.g. tcp://10.0.0.5:8786 (default: $AUV_DASK_SCHEDULER, else a "
                         "local cluster of --workers processes)")
    ap.add_argument("--out", default="out/sweep")
    ap.add_argument("--resume", action="store_true",
                    help="keep the runs OUT/runs.jsonl holds for these variants (a campaign stopped part-way) "
                         "and fly only the rest")
    ap.add_argument("--verify", type=int, default=0, metavar="K",
                    help="with --resume: fly K of the kept runs again, spread over them, and stop (exit 1) "
                         "unless every metric but the wall clock's is the same")
    ap.add_argument("--map", metavar="X,Y[,PANEL]",
                    help="draw envelope.png: grid keys (or their last part) as axes and panels, per cell the "
                         "minimum seabed clearance and the altitude RMS")
    args = ap.parse_args(argv)
    try:
        base_raw = configs.read_yaml(args.scenario)
        configs.validate("scenario", base_raw, args.scenario, Path(args.scenario).parent)
        variants: list[tuple[dict, dict]] = []
        if args.grid:
            axes = []
            for spec in args.grid:
                if "=" not in spec:
                    raise configs.ConfigError("--grid", spec, "expected KEY=V1,V2,...")
                key, vals = spec.split("=", 1)
                axes.append((key, [_value(v) for v in vals.split(",")]))
            for combo in itertools.product(*[v for _, v in axes]):
                raw = base_raw
                params = {}
                for (key, _), v in zip(axes, combo):
                    raw = set_path(raw, key, v)
                    params[key] = v
                variants.append((params, configs.validate("scenario", raw, f"{args.scenario} with {params}",
                                                          Path(args.scenario).parent)))
        else:
            if args.monte_carlo < 1:
                raise configs.ConfigError("--monte-carlo", "", "needs N >= 1")
            base = configs.validate("scenario", base_raw, args.scenario, Path(args.scenario).parent)
            rng = np.random.default_rng(args.seed)
            base_ap = _base_autopilot(base)
            variants = [_draw(rng, base, base_ap) for _ in range(args.monte_carlo)]
        from autopilot.core import load_config as load_ap
        from plant_sim.plant import load_plant_config
        from sil.metrics import check_names, flight_metrics

        map_keys = None
        if args.map:
            if not args.grid:
                raise configs.ConfigError("--map", args.map, "needs --grid axes")
            names = args.map.split(",")
            if len(names) not in (2, 3):
                raise configs.ConfigError("--map", args.map, "expected X,Y or X,Y,PANEL")
            from sil.envelope import resolve

            map_keys = [resolve(list(variants[0][0]), n) for n in names]
        for params, sc in variants:      # every variant complete and valid before any worker starts
            check_names(sc, args.scenario)
            load_plant_config(overrides=sc["plant"] or None, overrides_source=f"{args.scenario} with {params}")
            load_ap(None, sc["autopilot"] or None, f"{args.scenario} with {params}")
    except configs.ConfigError as exc:
        print(f"configuration error: {exc}", file=sys.stderr)
        return 2
    out = out_dir(args.out, "sil sweep")
    if out is None:
        return 2
    from sil.campaign import Campaign, unreachable

    label = f"sil sweep {Path(args.scenario).stem}"
    code = code_version()
    runs_path = out / "runs.jsonl"
    digests = [variant_digest(sc) for _, sc in variants]
    got: dict[int, dict] = {}
    flown_by: dict[int, str] = {}                 # the commit that flew each run ("": unrecorded)
    if args.resume:
        got, flown_by, left = resumable(runs_path, variants, digests)
        why = ", ".join(f"{n} {k.replace('_', ' ')}" for k, n in left.items() if n and k != "no_scenario_digest")
        print(f"sil sweep: --resume: {len(got)} of {len(variants)} runs kept from {runs_path}"
              + (f" ({left['no_scenario_digest']} on their values alone: their lines carry no scenario digest)"
                 if left["no_scenario_digest"] else "") + (f"; left out: {why}" if why else ""), flush=True)
    todo = [i for i in range(len(variants)) if i not in got]
    # --verify: kept runs flown again, spread evenly over them
    kept_ids = sorted(got)
    k = min(max(0, args.verify), len(kept_ids))
    check_ids = [kept_ids[(j * len(kept_ids)) // k] for j in range(k)] if k else []
    # each run's result on disk as it comes in (runs.jsonl, a line a run, flushed): a campaign
    # stopped, killed or lost keeps what it flew; Ctrl-C also writes the outcome of those runs. A
    # resumed campaign's file is written anew (atomically) with the runs it keeps, then appended to
    tmp = runs_path.with_name(runs_path.name + ".tmp")

    def line(i: int) -> str:
        return json.dumps({"run": i, "params": variants[i][0], "variant": digests[i], "code": flown_by[i], **got[i]},
                          default=str) + "\n"

    with open(tmp, "w", encoding="utf-8") as fh:
        fh.writelines(line(i) for i in kept_ids)
    os.replace(tmp, runs_path)
    again: dict[int, dict] = {}
    # the kept runs flown again first: a campaign whose kept runs this code would not fly so stops early
    jobs = [("verify", i) for i in check_ids] + [("run", i) for i in todo]
    with open(runs_path, "a", encoding="utf-8") as runs_log:

        def keep(j: int, r: object) -> None:
            kind, i = jobs[j]
            if kind == "verify":
                again[i] = _as_result(r)
                return
            got[i], flown_by[i] = _as_result(r), code
            runs_log.write(line(i))
            runs_log.flush()

        rescheduled: dict[str, int] = {}
        try:
            with Campaign(args.cluster, max(0, args.workers) if jobs else 0, label=label) as camp:
                print(f"sil sweep: {len(todo)} runs" + (f" (and {len(check_ids)} kept ones again, --verify)"
                                                        if check_ids else "")
                      + f" on {camp.where}; each run's result in {runs_path} as it comes in", flush=True)
                camp.map(run_variant, [variants[i][1] for _, i in jobs],
                         keys=[f"{kind}{i}" for kind, i in jobs], on_result=keep)
                rescheduled = camp.rescheduled
        except KeyboardInterrupt:
            msg = "sil sweep: interrupted: the campaign's runs cancelled, its local workers stopped"
            if got:
                ids = sorted(got)
                write_outcome(out, [variants[i] for i in ids], [got[i] for i in ids], {},
                              f"{label} (stopped: {len(ids)} of {len(variants)} runs)", run_ids=ids,
                              planned=len(variants))
                msg += (f"; the {len(ids)} of {len(variants)} runs that finished are in {out} (summary.json: "
                        f"stopped; --resume goes on from them)")
            print(msg, file=sys.stderr)
            return 1
        except (OSError, TimeoutError) as exc:
            print(unreachable("sil sweep", args.cluster, exc), file=sys.stderr)
            return 2
    if check_ids:
        bad = {}
        for i in check_ids:
            a, b = flight_metrics(got[i]["metrics"]), flight_metrics(again[i].get("metrics", {}))
            differ = sorted(m for m in set(a) | set(b) if a.get(m) != b.get(m))
            if differ or "error" in again[i]:
                bad[i] = differ or [again[i]["error"]]
        if bad:
            for i, d in bad.items():
                print(f"sil sweep: --verify: run {i} (kept, flown by {flown_by[i] or 'unrecorded code'}) "
                      f"came out otherwise now: {', '.join(map(str, d[:6]))}", file=sys.stderr)
            print(f"sil sweep: --verify: {len(bad)} of {len(check_ids)} kept runs differ from this code's: the kept "
                  f"runs are not what it flies; start the campaign afresh (without --resume)", file=sys.stderr)
            return 1
        print(f"sil sweep: --verify: {len(check_ids)} kept runs flown again, every metric but the wall clock's "
              f"the same", flush=True)
    results = [got[i] for i in range(len(variants))]
    summary = write_outcome(out, variants, results, rescheduled, label)
    by_code: dict[str, int] = {}
    for c in flown_by.values():
        by_code[c or "unrecorded"] = by_code.get(c or "unrecorded", 0) + 1
    summary["flown_by"] = by_code                 # the code each run was flown by (its commit): runs
    if check_ids:
        summary["verified"] = {"runs": check_ids, "same": True}
    (out / "summary.json").write_text(json.dumps(summary, indent=1, default=str))
    fr = summary["failure_rates"]["all checks"]
    n_ok = len(results) - fr["failed"]
    print(f"{len(results)} runs: {n_ok} passed their checks, {fr['failed']} failed (failure rate "
          f"{100 * fr['rate']:.1f} %, 95 % interval {100 * fr['ci95_low']:.1f}-{100 * fr['ci95_high']:.1f} %); "
          f"table: {out / 'sweep.csv'}")
    for name, f in summary["failure_rates"].items():
        if name != "all checks" and f["failed"]:
            print(f"  check {name}: {f['failed']} of {f['runs']} failed ({100 * f['ci95_low']:.1f}-"
                  f"{100 * f['ci95_high']:.1f} %)")
    for i, r in enumerate(results):
        if "error" in r:
            print(f"  run {i}: {r['error']}", file=sys.stderr)
    if rescheduled:
        print(f"  a worker was lost: {', '.join(f'{k} (started again {n}x)' for k, n in rescheduled.items())} "
              "run again on another worker")
    if map_keys:
        from sil.envelope import draw

        png = draw([{"params": p, **r} for (p, _), r in zip(variants, results)], map_keys[0], map_keys[1],
                   map_keys[2] if len(map_keys) > 2 else None, out / "envelope.png", Path(args.scenario).stem)
        print(f"envelope map: {png}")
    # a run that raised is a child that died (exit 1); failed checks are the campaign's finding (0)
    return 1 if summary["errors"] else 0
