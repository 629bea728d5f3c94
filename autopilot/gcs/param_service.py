"""The MAVLink parameter protocol: list, read and set, rate-limited, applied between ticks and
written atomically to the parameter file (the table itself: autopilot/gcs/params.py)."""

from __future__ import annotations

from array import array
from collections import deque
from collections.abc import Callable
from functools import partial

from autopilot.gcs.params import Param, ParamTable
from autopilot.gcs.transport import SEVERITY_CRITICAL, SEVERITY_WARNING, MavMsg, Transport, refill
from autopilot.interfaces import GroundHost
from configs import ConfigError


def apply_param(ap: GroundHost, params: ParamTable, prm: Param, value: float) -> str | None:
    """Set one parameter on a running autopilot, between ticks: journaled (the flight log's CMD,
    so a replay sets it at the same point), then the new config, or the old one back if a
    controller refuses it. None if taken, else why not."""
    ap.journal("param", prm.name, value)
    old = ap.cfg
    try:
        new_cfg = params.with_value(old, prm, value)
    except ConfigError as exc:
        return f"{prm.name}: {exc.problem}"
    try:
        ap.configure(new_cfg)
    except ValueError as exc:            # cross-key rules of the controllers (r0 <= r1, min < max)
        ap.configure(old)
        return f"{prm.name} refused: {exc}"
    return None


def param_name(param_id: object) -> str:
    if isinstance(param_id, bytes):
        param_id = param_id.decode("ascii", "replace")
    return str(param_id).rstrip("\0")


class ParameterService:
    """PARAM_REQUEST_LIST, PARAM_REQUEST_READ, PARAM_SET."""

    def __init__(self, ap: GroundHost, tr: Transport, ml: dict, params: ParamTable | None,
                 param_file: str | None) -> None:
        self.ap = ap
        self.tr = tr
        self.params = params or ParamTable()
        self.param_file = param_file
        self.stats = tr.stats
        # the list is streamed with the replies' leftover budget
        self._param_cursor = len(self.params)
        self._pending_params: deque[tuple[Param, float]] = deque(maxlen=32)   # (param, value) between ticks
        self._params_dirty = False
        # a flood of PARAM_SETs: at most max_param_sets_per_s taken (a token bucket on the wall
        # clock, a second's worth), the file written at most every param_save_period_s
        self._set_rate_per_ns = ml["max_param_sets_per_s"] * 1e-9
        self._set_burst = max(1.0, ml["max_param_sets_per_s"])
        self._set_tokens = array("d", [self._set_burst])
        self._set_tokens_ns = array("q", [tr.wall_ns()])
        self._set_warned_ns = array("q", [0])
        self._save_period_ns = int(ml["param_save_period_s"] * 1e9)
        self._saved_ns = tr.wall_ns() - self._save_period_ns

    def messages(self) -> dict[str, Callable[[MavMsg], None]]:
        return {"PARAM_REQUEST_LIST": self.request_list, "PARAM_REQUEST_READ": self.request_read,
                "PARAM_SET": self.set}

    def send(self, prm: Param) -> None:
        v = self.params.get(self.ap.cfg, prm)
        self.tr.mav.param_value_send(prm.name.encode("ascii"), v, prm.mav_type, len(self.params), prm.number)

    def send_list(self, budget: int) -> int:
        """Send the pending list's next values within ``budget``; returns the budget left."""
        params = self.params
        while budget > 0 and self._param_cursor < len(params):
            self.send(params.params[self._param_cursor])
            self._param_cursor += 1
            budget -= 1
        return budget

    def request_list(self, m: MavMsg) -> None:
        self._param_cursor = 0

    def request_read(self, m: MavMsg) -> None:
        if m.param_index >= 0:
            prm = self.params.params[m.param_index] if m.param_index < len(self.params) else None
        else:
            prm = self.params.lookup(param_name(m.param_id))
        if prm is not None:
            self.tr.reply(lambda: self.send(prm))

    def set(self, m: MavMsg) -> None:
        tr = self.tr
        name = param_name(m.param_id)
        prm = self.params.lookup(name)
        if prm is None:
            tr.text(SEVERITY_WARNING, f"no parameter {name}{self.params.suggest(name)}")
            return
        if not tr.authorised(m):
            self.stats["param_refused"] += 1
            tr.text(SEVERITY_WARNING, f"{name}: sysid {m.get_srcSystem()} may not set")
            tr.reply(lambda: self.send(prm))
            return
        if self._set_rate_per_ns:
            w = self.tr.wall_ns()
            tokens = refill(self._set_tokens, self._set_tokens_ns, self._set_rate_per_ns, self._set_burst, w)
            if tokens < 1.0:
                # beyond the rate: not taken and no reply (the station retries a set it got no
                # PARAM_VALUE for); said once a second at most
                self._set_tokens[0] = tokens
                self.stats["param_sets_too_fast"] += 1
                if w - self._set_warned_ns[0] >= 1_000_000_000:
                    self._set_warned_ns[0] = w
                    tr.text(SEVERITY_WARNING, "parameter sets too fast: some not taken")
                return
            self._set_tokens[0] = tokens - 1.0
        value = float(m.param_value)
        why = self.params.check(prm, value)
        new_cfg = None
        if why is None:
            try:
                new_cfg = self.params.with_value(self.ap.cfg, prm, value)
            except ConfigError as exc:
                why = f"{name}: {exc.problem}"
        if why is not None or new_cfg is None:
            self.stats["param_refused"] += 1
            tr.text(SEVERITY_WARNING, why or f"{name}: refused")
            tr.reply(lambda: self.send(prm))       # the unchanged value: the set was refused
            return
        # applied before the next tick's tasks, on the config as it is then (two sets in one tick
        # both land: a new config computed here would lose the first)
        self._pending_params.append((prm, value))

    def apply_pending(self) -> None:
        """Before a tick's tasks: parameter sets take effect between ticks."""
        ap = self.ap
        tr = self.tr
        while self._pending_params:
            prm, value = self._pending_params.popleft()
            why = apply_param(ap, self.params, prm, value)
            if why is not None:
                self.stats["param_refused"] += 1
                tr.text(SEVERITY_WARNING, why[:50])
                tr.reply(partial(self.send, prm))
                continue
            self.stats["param_sets"] += 1
            self._params_dirty = True
            if ap.flight_log is not None:
                ap.flight_log.param(ap.now_us, prm.name, self.params.get(ap.cfg, prm))
            tr.reply(partial(self.send, prm))

    def save(self, force: bool = False) -> None:
        """Persist changed parameters, at most every ``param_save_period_s`` (a flood of sets is one
        write a period, not one a tick) unless ``force`` (at exit)."""
        if self._params_dirty and self.param_file:
            now = self.tr.wall_ns()
            if not force and now - self._saved_ns < self._save_period_ns:
                return
            self._params_dirty = False
            self._saved_ns = now
            try:
                self.params.save(self.param_file, self.ap.cfg)
                self.stats["param_saves"] += 1
            except OSError as exc:
                self.tr.text(SEVERITY_CRITICAL, f"param file not written: {exc.strerror}"[:50])
