"""Campaigns of independent runs on Dask's distributed scheduler (``sil sweep``, ``compare``, ``regress``).

One code path for every machine count: the variants go to a Dask scheduler, a ``LocalCluster`` of
``workers`` processes on this machine by default, or the scheduler at ``--cluster ADDRESS`` (or
``$AUV_DASK_SCHEDULER``) with workers on as many machines as joined it (``dask scheduler`` on one,
``dask worker tcp://HOST:8786`` on each; README "Campaigns on several machines"). ``workers=0`` runs
the variants one after the other in this process, without Dask: the reference a campaign's results
are compared with, to the bit (each variant is a lockstep run, deterministic wherever it runs).

* A worker that dies takes its variants with it; the scheduler runs them again on another worker
  (Dask's own bookkeeping, up to ``distributed.scheduler.allowed-failures``), and the campaign says
  which were re-run (``Campaign.rescheduled``). A variant that raises is not retried: its error is
  the result (a deterministic run fails the same way twice).
* Ctrl-C (or SIGTERM, as Ctrl-C: ``sil.procs.sigterm_as_interrupt``) cancels the variants not yet
  done and closes the local cluster, whose worker processes end with it; a remote scheduler and
  its workers are the user's and stay up, with this campaign's tasks cancelled.
* A progress bar (tqdm) counts the variants done; where the cluster serves Dask's dashboard (with
  ``bokeh`` installed) its address is printed.

``dask.distributed`` belongs to the simulator's ``sim`` extra; the autopilot never imports it.
"""

from __future__ import annotations

import logging
import os
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from typing import Any

ENV_SCHEDULER = "AUV_DASK_SCHEDULER"


POLL_S = 0.1             # how often a campaign looks for finished runs and for Ctrl-C


class Campaign:
    """``with Campaign(cluster, workers) as c: results = c.map(fn, items, keys)``."""

    def __init__(self, cluster: str | None = None, workers: int = 2, label: str = "runs",
                 progress: bool = True) -> None:
        self.address = cluster or os.environ.get(ENV_SCHEDULER) or None
        self.workers = workers
        self.label = label
        self.progress = progress
        self.client: Any = None
        self.cluster: Any = None
        self.rescheduled: dict[str, int] = {}        # variant key -> times it was started again elsewhere
        self.where: str = "this process"

    # ------------------------------------------------------------------------------------ set-up
    def __enter__(self) -> Campaign:
        if self.address is None and self.workers <= 0:
            return self
        # Ctrl-C while the cluster starts: Dask's start-up can wait it out (CI saw an interrupt sent as
        # the workers spawned end up ignored), so it is noted here and raised once the start returns
        try:
            with _Interrupts() as hits:
                self._connect()
            if hits:
                raise KeyboardInterrupt
            return self
        except BaseException:          # Ctrl-C or a failure while the cluster starts: none of it left
            self.close()
            raise

    def _connect(self) -> Campaign:
        from distributed import Client, LocalCluster

        if self.address is not None:
            self.client = Client(self.address, timeout="30s")
            if not self.client.scheduler_info(n_workers=-1).get("workers"):
                print(f"{self.label}: waiting for a worker to join {self.address}", file=sys.stderr, flush=True)
                self.client.wait_for_workers(1)
            n = len(self.client.scheduler_info(n_workers=-1).get("workers", {}))
            self.where = f"the Dask scheduler at {self.address} ({n} worker{'s' if n != 1 else ''})"
        else:
            try:
                import bokeh  # noqa: F401  (the dashboard needs it; without it none is served)

                dash: str | None = "127.0.0.1:0"
            except ImportError:
                dash = None
            # one thread per worker process: a run holds the interpreter for its whole length
            # sil.dask_worker: its worker processes ignore SIGINT, so that a Ctrl-C reaches this
            # harness alone, which cancels the campaign and closes the cluster (before, each worker
            # printed the nanny's KeyboardInterrupt traceback first)
            self.cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1, processes=True,
                                        host="127.0.0.1", dashboard_address=dash,
                                        silence_logs=logging.CRITICAL,   # its own shutdown chatter too
                                        preload=["sil.dask_worker"])
            self.client = Client(self.cluster)
            self.where = f"a local Dask cluster of {self.workers} worker process{'es' if self.workers != 1 else ''}"
            if dash is None:
                return self
        link = getattr(self.client, "dashboard_link", None)
        if link:
            print(f"dask dashboard: {link}", file=sys.stderr, flush=True)
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        if self.client is not None:
            try:
                self.client.close()
            finally:
                self.client = None
        if self.cluster is not None:
            try:
                self.cluster.close()
            finally:
                self.cluster = None

    # ------------------------------------------------------------------------------------ running
    def map(self, fn: Callable[[Any], Any], items: Sequence[Any], keys: Iterable[str] | None = None,
            on_result: Callable[[int, Any], None] | None = None) -> list[Any]:
        """``fn(item)`` for every item, results in the items' order; ``on_result(i, result)`` as
        each comes in (the first submitted are the first scheduled). A variant that raised has its
        exception as its result (``isinstance(r, BaseException)``); the caller reports it."""
        keys = list(keys) if keys is not None else [f"{self.label}-{i}" for i in range(len(items))]
        bar = self._bar(len(items))
        done = on_result or (lambda i, r: None)
        try:
            if self.client is None:
                out = []
                for i, it in enumerate(items):
                    try:
                        out.append(fn(it))
                    except Exception as exc:  # noqa: BLE001 - the variant's error is its result
                        out.append(exc)
                    done(i, out[-1])
                    bar.update(1)
                return out
            return self._map_dask(fn, items, keys, bar, done)
        finally:
            bar.close()

    def _map_dask(self, fn: Callable[[Any], Any], items: Sequence[Any], keys: list[str], bar: Any,
                  done: Callable[[int, Any], None]) -> list[Any]:
        from distributed import as_completed

        # a campaign's own keys (a second campaign on the same scheduler must not share them)
        tag = f"{os.getpid()}-{id(self):x}"
        dkeys = [f"{k}-{tag}" for k in keys]
        futures = self.client.map(fn, items, key=dkeys, pure=False, retries=0)
        by_key = dict(zip(dkeys, range(len(items))))
        out: list[Any] = [None] * len(items)
        try:
            with _Interrupts() as hits:
                # Ctrl-C and SIGTERM are noted, not raised where they land: inside Dask's waits an
                # interrupt became a cancelled result (CI: every run 'failed', exit 0); checked here.
                # One as_completed for the campaign, looked at every POLL_S: a distributed.wait
                # with a timeout over the pending futures, called every 0.5 s, left a waiter per
                # future behind each call (the 1000-run campaign grew 4.5 MB/s and stopped
                # answering SIGTERM)
                ready = as_completed(futures)
                while not ready.is_empty():
                    if hits:
                        raise KeyboardInterrupt
                    finished = ready.next_batch(block=False)
                    if not finished:
                        time.sleep(POLL_S)
                        continue
                    for fut in finished:
                        i = by_key[fut.key]
                        try:
                            out[i] = fut.result()
                        except Exception as exc:  # noqa: BLE001 - the variant's error is its result
                            out[i] = exc
                        if hits:
                            raise KeyboardInterrupt
                        done(i, out[i])
                        bar.update(1)
        except BaseException:
            # Ctrl-C or a lost scheduler: what is not done is cancelled, nothing left running for us
            try:
                self.client.cancel(futures, force=True)
            except Exception:  # noqa: BLE001 - closing follows either way
                pass
            raise
        self.rescheduled = self._rescheduled(dkeys, keys)
        return out

    def _rescheduled(self, dkeys: list[str], keys: list[str]) -> dict[str, int]:
        """Variants the scheduler had to start again (a worker died under them), from its story of
        each key: more than one transition into 'processing'."""
        out: dict[str, int] = {}
        try:
            story = self.client.story(*dkeys, on_error="ignore")
        except Exception:  # noqa: BLE001 - an old scheduler without stories: say nothing rather than guess
            return out
        # the scheduler's transitions, (source, key, start, finish, recommendations, stimulus, time): a
        # variant taken away from a worker it was processing on (its worker left or died) goes
        # processing -> released; counted once each time
        wanted = set(dkeys)
        count: dict[str, int] = {}
        for s in story:
            if len(s) > 3 and s[0] == "scheduler" and s[1] in wanted and s[2] == "processing" \
                    and s[3] in ("released", "waiting", "queued", "no-worker"):
                count[s[1]] = count.get(s[1], 0) + 1
        for dk, k in zip(dkeys, keys):
            if count.get(dk):
                out[k] = count[dk]
        return out

    def _bar(self, n: int) -> Any:
        if not self.progress:
            return _Lines(n, self.label, quiet=True)
        if sys.stderr.isatty():
            from tqdm import tqdm

            return tqdm(total=n, desc=self.label, unit="run", file=sys.stderr)
        return _Lines(n, self.label)


def unreachable(prog: str, cluster: str | None, exc: BaseException) -> str:
    """What ``sil sweep``, ``sil regress`` and ``sil compare`` say when the scheduler named by
    ``--cluster`` (or $AUV_DASK_SCHEDULER) does not answer (they exit 2)."""
    where = cluster or os.environ.get("AUV_DASK_SCHEDULER")
    return (f"{prog}: --cluster {where}: no Dask scheduler answered ({exc}); start one with `dask scheduler` "
            f"(README, 'Campaigns on several machines')")


class _Interrupts(list):
    """``with _Interrupts() as hits``: SIGINT and SIGTERM append their number to ``hits`` instead of
    raising where they land; the caller raises at a point of its own. Only in the main thread
    (where Python runs signal handlers); elsewhere it changes nothing."""

    def __enter__(self) -> _Interrupts:
        import signal
        import threading

        self._old: dict = {}
        if threading.current_thread() is threading.main_thread():
            for sg in (signal.SIGINT, signal.SIGTERM):
                self._old[sg] = signal.getsignal(sg)
                signal.signal(sg, lambda signum, frame: self.append(signum))
        return self

    def __exit__(self, *exc: object) -> None:
        import signal

        for sg, h in self._old.items():
            signal.signal(sg, h)


class _Lines:
    """Progress where stderr is not a terminal (a CI log): a line at each tenth of the campaign."""

    def __init__(self, n: int, label: str, quiet: bool = False) -> None:
        self.n, self.label, self.quiet, self.done = n, label, quiet, 0
        self.step = max(1, n // 10)

    def update(self, k: int) -> None:
        self.done += k
        if not self.quiet and (self.done % self.step == 0 or self.done == self.n):
            print(f"{self.label}: {self.done} of {self.n} runs done", file=sys.stderr, flush=True)

    def close(self) -> None:
        pass


# ------------------------------------------------------------------------------------ the outcome
def wilson(k: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """The Wilson score interval of a rate k/n (95 % by default): sound at 0 of n and n of n, where
    the normal approximation gives a zero-width interval."""
    if n <= 0:
        return 0.0, 1.0
    p = k / n
    d = 1.0 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * ((p * (1 - p) / n + z * z / (4 * n * n)) ** 0.5) / d
    return max(0.0, c - h), min(1.0, c + h)


def distributions(values: dict[str, list[float]]) -> dict[str, dict[str, float]]:
    """Per metric over the runs that have it: n, mean, std, min, p5, p50, p95, max."""
    import numpy as np

    out = {}
    for k, v in values.items():
        a = np.asarray([x for x in v if x is not None and np.isfinite(x)], dtype=float)
        if len(a) == 0:
            continue
        p5, p50, p95 = np.percentile(a, [5, 50, 95])
        out[k] = {"n": int(len(a)), "mean": float(a.mean()), "std": float(a.std(ddof=1)) if len(a) > 1 else 0.0,
                  "min": float(a.min()), "p5": float(p5), "p50": float(p50), "p95": float(p95), "max": float(a.max())}
    return out


def failure_rates(results: list[dict]) -> dict[str, dict[str, float]]:
    """Per check, and for the run as a whole ('all checks'), the runs that failed it, the rate and
    its Wilson 95 % interval; a run that raised counts as failed."""
    n = len(results)
    fails: dict[str, int] = {"all checks": sum(1 for r in results if not r.get("passed"))}
    for r in results:
        for c in r.get("checks") or []:
            fails.setdefault(c["name"], 0)
            if not c["passed"]:
                fails[c["name"]] += 1
    out = {}
    for name, k in fails.items():
        lo, hi = wilson(k, n)
        out[name] = {"failed": k, "runs": n, "rate": k / n if n else 0.0, "ci95_low": lo, "ci95_high": hi}
    return out


def write_table(path_stem: Any, header: list[str], rows: list[list[Any]]) -> list[str]:
    """The campaign's one table as CSV and, where pyarrow is installed, Parquet; the files written."""
    import csv
    from pathlib import Path

    stem = Path(path_stem)
    with open(stem.with_suffix(".csv"), "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    files = [stem.with_suffix(".csv").name]
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return files
    cols: dict[str, list[Any]] = {h: [] for h in header}
    for r in rows:
        for h, v in zip(header, r):
            cols[h].append(v)
    arrays = {}
    for h, v in cols.items():
        kinds = {type(x) for x in v if x is not None}
        if kinds <= {int, float} and kinds:
            arrays[h] = pa.array([None if x is None else float(x) for x in v], pa.float64()) \
                if float in kinds else pa.array(v, pa.int64())
        elif kinds == {bool}:
            arrays[h] = pa.array(v, pa.bool_())
        else:
            arrays[h] = pa.array([None if x is None else str(x) for x in v], pa.string())
    pq.write_table(pa.table(arrays), stem.with_suffix(".parquet"))
    return [*files, stem.with_suffix(".parquet").name]


def distribution_plot(values: dict[str, list[float]], path: Any, title: str, limits: dict[str, float]) -> str:
    """A histogram per metric (up to 12), with the check's limit where one applies."""
    import math

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    names = [k for k, v in values.items() if any(x is not None and np.isfinite(x) for x in v)][:12]
    cols = 3
    rows = max(1, math.ceil(len(names) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(12, 3.0 * rows), squeeze=False)
    for ax, k in zip(axes.flat, names):
        a = np.asarray([x for x in values[k] if x is not None and np.isfinite(x)], dtype=float)
        ax.hist(a, bins=min(40, max(5, len(a) // 5)), color="C0")
        if k in limits:
            ax.axvline(limits[k], color="r", lw=1.0, label="check limit")
            ax.legend(fontsize=7)
        ax.set_title(k, fontsize=9)
    for ax in list(axes.flat)[len(names):]:
        ax.axis("off")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return str(getattr(path, "name", path))
