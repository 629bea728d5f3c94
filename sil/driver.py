"""The SIL harness' scenario driver: a scenario's commands and faults, applied to an autopilot from
outside, through its public command interface (hold_depth, hold_altitude, manual, set_mode,
start_mission) and its task table.

The autopilot itself knows nothing of scenarios: ``autopilot run`` takes its mode from the command
line or the ground link. The harness runs ``python -m sil.apnode`` instead, which is ``autopilot
run`` with a ``--scenario``; the in-process loops (sweeps, the envelope) use ``ScenarioDriver``
directly. None of this is installed on a target (scripts/build_target_wheel.py takes autopilot/
and configs/ only).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Protocol


class Commandable(Protocol):
    """The autopilot's command interface, as a scenario uses it."""

    def hold_depth(self, depth: float, heading: float, speed: float | None, reason: str = ...,
                   pitch: float = ..., use_planes: bool = ...) -> None: ...

    def hold_altitude(self, altitude: float, heading: float, speed: float | None, reason: str = ...,
                      pitch: float = ..., use_planes: bool = ...) -> None: ...

    def manual(self, speed: float, pitch: float, heading: float, reason: str = ...) -> None: ...

    def set_mode(self, number: int, reason: str) -> None: ...

    def start_mission(self, items: list, reason: str = ...) -> None: ...

    def note(self, text: str) -> None: ...


def scenario_mission(scenario: dict) -> list:
    """The mission items of a validated scenario's ``mission`` list."""
    from autopilot.guidance import ALTITUDE, DEPTH, MissionItem

    return [MissionItem(w["north"], w["east"], ALTITUDE if w["kind"] == "altitude" else DEPTH, w["value"],
                        w["speed"]) for w in scenario["mission"]]


def command(ap: Commandable, c: dict, reason: str) -> None:
    """Apply a scenario command (the 'command' section or a command event)."""
    d = math.radians
    mode = c["mode"]
    if mode == "depth":
        ap.hold_depth(c["depth"], d(c["heading_deg"]), c["speed"], reason, d(c["pitch_deg"]), c["use_planes"])
    elif mode == "altitude":
        ap.hold_altitude(c["altitude"], d(c["heading_deg"]), c["speed"], reason, d(c["pitch_deg"]), c["use_planes"])
    elif mode == "manual":
        ap.manual(c["speed"], d(c["pitch_deg"]), d(c["heading_deg"]), reason=reason)
    elif mode == "surface":
        from autopilot.modes import SURFACE

        ap.set_mode(SURFACE, reason)
    elif mode == "idle":
        from autopilot.modes import IDLE

        ap.set_mode(IDLE, reason)


def inject_busy(ap: object, task: str, busy_us: int, originals: dict[str, Callable[[int], None]]) -> None:
    """Fault injection (scenario event 'inject'): the autopilot's task ``task`` takes ``busy_us``
    longer from now on (0: as it was), busy on the clock its budgets are measured on. ``originals``
    keeps each task's function from before its first injection."""
    sched = ap.scheduler
    for t in sched.tasks:
        if t.name != task:
            continue
        orig = originals.setdefault(task, t.fn)
        if busy_us <= 0:
            t.fn = orig
            return
        perf = sched.cpu_timer or sched.timer       # the clock the budgets are measured on
        extra = busy_us * 1000

        def slow(now_us: int, fn: Callable[[int], None] = orig, perf: Callable[[], int] = perf,
                 extra: int = extra) -> None:
            fn(now_us)
            end = perf() + extra
            while perf() < end:
                pass

        t.fn = slow
        ap.note(f"fault injected: task {task} +{busy_us} us")
        return
    raise ValueError(f"no task {task!r}")


def launch_point(scenario: dict) -> dict:
    """The scenario's autopilot overrides, with the launch point the operator enters before the dive
    (``navigation.start_north_m/east_m``) where the plant starts, unless the scenario sets it."""
    from configs import deep_merge
    from plant_sim.config import load_plant_config

    over = dict(scenario["autopilot"] or {})
    nav = over.get("navigation") or {}
    if "start_north_m" in nav or "start_east_m" in nav:
        return over
    start = load_plant_config(overrides=scenario["plant"] or None)["plant"]["initial"]["position_ned"]
    return deep_merge(over, {"navigation": {"start_north_m": float(start[0]), "start_east_m": float(start[1])}})


class ScenarioDriver:
    """A scenario's command (after the first exchange) and its timed events, on one autopilot.

    ``kinds`` chooses the events it applies: ``command`` and ``inject`` (the autopilot-side faults);
    the plant's own events are the plant's (plant_sim.events)."""

    def __init__(self, scenario: dict, path: str = "scenario", kinds: tuple[str, ...] = ("command", "inject"),
                 reason: str = "scenario") -> None:
        self.scenario = scenario
        self.path = path
        self.reason = reason
        self.overrides = launch_point(scenario)
        self.pending = sorted((e for e in scenario["events"] if e["type"] in kinds), key=lambda e: e["t"])
        self.ap: object | None = None
        self._originals: dict[str, Callable[[int], None]] = {}

    def start(self, ap: object, lockstep: bool = True) -> None:
        """Set the scenario's mode; in lockstep the events follow, each before its tick."""
        from configs import ConfigError

        self.ap = ap
        c = self.scenario["command"]
        if c["mode"] == "mission" and lockstep:
            items = scenario_mission(self.scenario)
            if not items:
                raise ConfigError(self.path, "mission", "mode mission needs at least one waypoint")
            ap.start_mission(items, reason=self.reason)
        else:
            command(ap, c, self.reason)
        if lockstep:
            ap.before_tick = self.before_tick

    def before_tick(self, now_us: int) -> None:
        pending = self.pending
        while pending and pending[0]["t"] * 1e6 <= now_us + 1:
            e = pending.pop(0)
            if e["type"] == "inject":
                inject_busy(self.ap, e["task"], e["busy_us"], self._originals)
            else:
                command(self.ap, e, f"{self.reason} event")
