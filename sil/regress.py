"""``python -m sil regress [--quick] [--update]``: the scenario library as a regression.

Runs every scenario of ``configs/scenarios/`` (``--quick``: the subset in QUICK) exactly as
``sil run`` does (separate processes over the software bus, lockstep), then fails on any failed
check and on any metric that drifted from its baseline (``configs/baselines/NAME.json``) by more
than the tolerance. Lockstep runs are deterministic, so the tolerance is small: 0.5 % relative
plus a small absolute floor, enough for another machine's libm, not for a change in behaviour.
Timing metrics (overruns, p99, real-time factor) are budgets in the checks, not baselines. The
scenarios are a campaign on Dask (sil/campaign.py): a local cluster of ``--workers`` processes, a
scheduler with workers on several machines (``--cluster``), or one after another in this process
(``--workers 0``); each run on its own channel of ``--bus`` or on a bus of its own.
``--update`` rewrites the baselines from this run (commit them with the reason). Each run's
trajectory is kept as ``NAME.npz`` (plant_sim/record.py: exact, cheap); a run that fails gets its
``NAME.csv`` beside it. The bus' traffic is in each run's flight log (``NAME.autopilot.bin``: CANR,
CANT); ``--can-log`` adds the plant's ``NAME.asc`` as ``sil run`` writes it.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

import configs
from autopilot.fileio import write_atomically
from configs import command_name
from plant_sim.record import load as load_record
from plant_sim.record import save as save_record
from sil.metrics import WALL_CLOCK
from sil.procs import (
    BROKER,
    ChildFailed,
    ProcessGroup,
    bus_reachable,
    channel_of,
    close_fork_server,
    out_dir,
    sigterm_as_interrupt,
)
from sil.report import cut_short_text
from sil.run import run_one

BASELINES = configs.CONFIG_DIR / "baselines"
QUICK = ("fig3.4_speed", "fig3.8_depth", "fig3.15_heading", "fig5.24_vbs_pitch", "s6.3.3_vbs")
REL_TOL = 0.005
ABS_TOL = {"_deg": 0.05, "_m": 0.02, "_s": 0.5, "_kj": 0.5, "_kg": 0.05}
NOT_BASELINED = (*WALL_CLOCK, "rx_bad_frames", "mode_changes", "final_mode", "failsafe_first", "refused")


def _abs_tol(name: str) -> float:
    for suffix, tol in ABS_TOL.items():
        if name.endswith(suffix):
            return tol
    return 1e-6


def drift(metrics: dict, baseline: dict) -> list[dict]:
    out = []
    for k, ref in baseline.items():
        v = metrics.get(k)
        if isinstance(ref, (int, float)) and ref is not None:
            if not isinstance(v, (int, float)) or v is None or not math.isfinite(v):
                out.append({"metric": k, "baseline": ref, "value": v, "reason": "missing or not finite"})
                continue
            tol = max(REL_TOL * abs(ref), _abs_tol(k))
            if abs(v - ref) > tol:
                out.append({"metric": k, "baseline": ref, "value": v, "tolerance": tol, "reason": "drift"})
    return out


def baseline_of(metrics: dict) -> dict:
    return {k: v for k, v in metrics.items()
            if k not in NOT_BASELINED and not k.startswith("task_") and isinstance(v, (int, float))}


def _sim_length(f: Path) -> float:
    """A scenario's simulated duration (0 where the file does not say: run_one reports the error; a
    tank bench, which runs in the harness' own process, counts a sixtieth: fig5.10's 30 000 s take
    about the wall time of a 500 s scenario)."""
    import yaml

    try:
        sc = yaml.safe_load(f.read_text(encoding="utf-8")) or {}
        n = float(sc.get("duration_s") or 0.0)
        return n / 60.0 if sc.get("kind") == "tank_bench" else n
    except (OSError, ValueError, TypeError, yaml.YAMLError, AttributeError):
        return 0.0


def fly(task: dict) -> dict:
    """One scenario exactly as ``sil run`` flies it (plant and autopilot as processes over the
    software bus, lockstep), on whichever worker of the campaign takes it: on the channel
    ``task['bus']`` of a bus this machine reaches, or on a two-node bus of its own (``auvpair:``). Its files
    go to ``task['out']`` on the machine that flies it; the result is what the verdict needs (the
    record stays in its CSV)."""
    f, out = Path(task["path"]), Path(task["out"])
    out.mkdir(parents=True, exist_ok=True)
    try:
        with ProcessGroup(out / "logs" / f.stem, fork=True) as group:
            bus = task["bus"]
            if bus is None:                           # a pair of their own (no broker)
                bus = group.pair_spec(f.stem)
            elif bus == BROKER:                       # a software bus of their own
                _, ports = group.start_bus()
                bus = f"auvbus:{ports['unix']}"
            # the record as .npz: exact, and ~3 s of a 900 s scenario's ~18 CPU-s cheaper than the
            # CSV (written, then parsed for the metrics); a run that fails its checks gets its CSV too
            r = run_one(str(f), out, bus, group, progress=None, record=".npz", can_log=task.get("can_log", False),
                        spin_us=task.get("spin_us"))
    except (ChildFailed, configs.ConfigError) as exc:
        return {"name": f.stem, "error": str(exc)}
    if not r["passed"] and r.get("data") is not None:
        save_record(out / f"{r['name']}.csv", r["data"])
    return {k: r[k] for k in ("name", "passed", "metrics", "checks", "wall_s", "cut_short") if k in r}


def main(argv: list[str] | None = None) -> int:
    sigterm_as_interrupt()
    ap = argparse.ArgumentParser(prog=command_name("python -m sil regress"),
                                 description="the scenario library as a regression")
    ap.add_argument("--quick", action="store_true", help=f"only {', '.join(QUICK)}")
    ap.add_argument("--update", action="store_true", help="rewrite the baselines from this run")
    ap.add_argument("--only", nargs="+", default=None, help="only these scenario names")
    ap.add_argument("--out", default="out/regress", help="output folder")
    ap.add_argument("--bus", default=None, help="bus spec (a software bus: a channel a run), or 'broker': a software "
                    "bus a run; default: each run's plant and autopilot on a pair of their own (auvpair:)")
    ap.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1),
                    help="worker processes of the local Dask cluster, a scenario at a time each (default: "
                         "min(2, cores): each run is a plant and an autopilot process taking turns on a core); "
                         "0: one after another in this process")
    ap.add_argument("--cluster", default=None, metavar="ADDRESS",
                    help="fly the scenarios on this Dask scheduler's workers (default: $AUV_DASK_SCHEDULER, else "
                         "a local cluster); each run's files stay under --out on the machine that flew it")
    ap.add_argument("--can-log", action="store_true",
                    help="the plant's CAN log of each run too (NAME.asc; ~13 %% of a run's CPU time): without it "
                         "every frame is still in the flight log (NAME.autopilot.bin, its CANR and CANT records)")
    ap.add_argument("--baselines", default=str(BASELINES),
                    help="folder of NAME.json baselines (default configs/baselines)")
    args = ap.parse_args(argv)
    baselines = Path(args.baselines)
    if not baselines.is_dir() and not args.update:
        print(f"sil regress: --baselines {args.baselines}: no such folder", file=sys.stderr)
        return 2
    files = sorted(configs.path("scenarios").glob("*.yaml"))
    if args.quick:
        files = [f for f in files if f.stem in QUICK]
    if args.only:
        unknown = set(args.only) - {f.stem for f in files}
        if unknown:
            print(f"sil regress: no scenario {', '.join(sorted(unknown))} in {configs.path('scenarios')}",
                  file=sys.stderr)
            return 2
        files = [f for f in files if f.stem in args.only]
    if not bus_reachable(args.bus, "sil regress"):
        return 2
    out = out_dir(args.out, "sil regress")
    if out is None or (args.update and out_dir(args.baselines, "sil regress", "--baselines") is None):
        return 2
    by_name: dict[str, dict] = {}
    t0 = time.monotonic()
    # the longest first (by simulated time, which the wall time follows): the workers then finish
    # together instead of one flying the last long scenario alone
    todo = sorted(files, key=_sim_length, reverse=True)
    def bus_of(f: Path) -> str | None:
        # none given or 'broker': each run a bus of its own where it is flown; the software bus:
        # each run a channel of its own (parallel runs never see each other's frames); any other
        # bus is one bus, which runs cannot share: one at a time
        if args.bus is None or args.bus == BROKER:
            return args.bus
        if args.bus.startswith(("auvbus:", "socketcand:")):
            return channel_of(args.bus, f"regress-{f.stem}")
        return args.bus

    shared = args.bus is not None and args.bus != BROKER and not args.bus.startswith(("auvbus:", "socketcand:"))
    if shared and len(todo) > 1:
        print(f"sil regress: --bus {args.bus} is one bus that parallel runs would share: running one at a time",
              flush=True)
        args.workers, args.cluster = 0, None
    # runs side by side keep every core busy: a node polling for its peer's answer (--spin-us) would
    # take the core another run needs (8 scenarios of 900 s on 2 workers: 50.5 s without the poll,
    # 52.9 s with it); one run at a time has a core to spare for it
    spin = 0 if args.cluster or os.environ.get("AUV_DASK_SCHEDULER") or args.workers > 1 else None
    tasks = [{"path": str(f), "out": str(out.resolve()), "bus": bus_of(f), "can_log": args.can_log,
              "spin_us": spin} for f in todo]

    def judge(i: int, r: object) -> None:
        if isinstance(r, BaseException):
            r = {"name": todo[i].stem, "error": f"{type(r).__name__}: {r}"}
        assert isinstance(r, dict)
        if "error" in r:
            by_name[r["name"]] = {"name": r["name"], "passed": False, "error": r["error"]}
            print(f"{r['name']}: ERROR {r['error']}", flush=True)
            return
        base_path = baselines / f"{r['name']}.json"
        if args.update:
            write_atomically(base_path, json.dumps(baseline_of(r["metrics"]), indent=1, sort_keys=True) + "\n")
        dr = drift(r["metrics"], json.loads(base_path.read_text())) if base_path.exists() else \
            [{"metric": "*", "reason": f"no baseline {base_path.name} (run with --update)"}]
        ok = r["passed"] and not dr
        npz, csv = out / f"{r['name']}.npz", out / f"{r['name']}.csv"
        if not ok and npz.exists() and not csv.exists():       # drifted: the CSV for whoever looks into it
            save_record(csv, load_record(npz))
        bad_checks = [c["name"] for c in r["checks"] if not c["passed"]]
        flown = r["metrics"].get("duration_s", (r.get("cut_short") or {}).get("sim_s")) or 0.0
        lines = [f"{r['name']:28} {'ok' if ok else 'FAIL'}  {flown:6.0f} s sim in "
                 f"{r['wall_s']:5.1f} s" + (f"  {cut_short_text(r)}" if r.get("cut_short") else "")
                 + (f"  checks failed: {bad_checks}" if bad_checks else "")
                 + (f"  drift: {[d['metric'] for d in dr]}" if dr else "")]
        for d in dr:              # the figures, so that a CI log says how far and what is allowed
            if "tolerance" in d:
                lines.append(f"    {d['metric']}: baseline {d['baseline']:.6g}, now {d['value']:.6g} "
                             f"({d['value'] - d['baseline']:+.3g}; allowed +-{d['tolerance']:.3g})")
            else:
                lines.append(f"    {d['metric']}: {d['reason']}")
        for c in r["checks"]:
            if not c["passed"] or not c.get("judged", True):      # failed, or not judged (host steal)
                lines.append(f"    check {c['name']}: value {c.get('value')}")
        by_name[r["name"]] = {"name": r["name"], "passed": ok, "checks": r["checks"], "drift": dr,
                              **({"cut_short": r["cut_short"]} if r.get("cut_short") else {})}
        print("\n".join(lines), flush=True)

    from sil.campaign import Campaign, unreachable

    def verdict(stopped: str | None = None) -> bool:
        rows = [by_name[f.stem] for f in files if f.stem in by_name]
        failed = stopped is not None or not all(r["passed"] for r in rows) or len(rows) < len(files)
        doc = {"passed": not failed, "runs": rows, **({"stopped": stopped} if stopped else {}),
               "not_flown": [f.stem for f in files if f.stem not in by_name]}
        (out / "regress.json").write_text(json.dumps(doc, indent=1, default=str))
        return failed

    # an earlier regression's verdict must not stand for this one while it flies or if it is stopped
    verdict("under way")
    try:
        with Campaign(args.cluster, max(0, args.workers), label="sil regress") as camp:
            print(f"sil regress: {len(files)} scenarios on {camp.where}", flush=True)
            camp.map(fly, tasks, keys=[f"regress-{f.stem}" for f in todo], on_result=judge)
            if camp.rescheduled:
                print(f"sil regress: a worker was lost: {', '.join(camp.rescheduled)} flown again on another",
                      flush=True)
    except KeyboardInterrupt:
        print("sil regress: interrupted; the campaign cancelled, its local workers and their children stopped",
              file=sys.stderr)
        verdict("interrupted (SIGINT or SIGTERM) before every scenario was flown")
        return 1
    except (OSError, TimeoutError) as exc:
        print(unreachable("sil regress", args.cluster, exc), file=sys.stderr)
        return 2
    finally:
        close_fork_server()           # the one this process started flying runs itself (--workers 0)
    failed = verdict()
    rows = [by_name[f.stem] for f in files if f.stem in by_name]
    n_ok = sum(r["passed"] for r in rows)
    print(f"{n_ok} passed, {len(rows) - n_ok} failed ({time.monotonic() - t0:.0f} s)")
    return 1 if failed else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
