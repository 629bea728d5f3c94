"""The autopilot: task table, shared controllers, thin modes, and its lockstep and real-time loops.

The loop never allocates per tick: state, targets, outputs and wire buffers are built here once;
events (mode changes, notes) go to bounded rings.
"""

from __future__ import annotations

import functools
import math
import time
from array import array
from collections import deque
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar, cast

import configs
from autopilot import modes as M
from autopilot.authority import Authority
from autopilot.busio import BusIO
from autopilot.clock import LockstepClock, MonotonicClock
from autopilot.controllers import HydroplaneControl
from autopilot.failsafe import PLANT, Failsafes, first_failsafe
from autopilot.guidance import MissionItem, WaypointFollower
from autopilot.navigation import Navigator
from autopilot.scheduler import Scheduler, Task
from autopilot.state import Actuators, Sensors, Targets
from autopilot.terrain import Terrain
from autopilot.timeutil import u16_diff
from autopilot.vbs import VbsControl
from configs.wire import ARM_FRAMES, BusPort, Contract
from configs.wire.geo import Origin

if TYPE_CHECKING:
    from autopilot.flightlog import FlightLog
    from autopilot.gcs.link import GroundLink

NAV_MODE_HOLD_US = 2_000_000   # the navigation's mode is reported once it has held this long
NAV_MODE_TEXT = {0: "no DVL lock of any kind: on the thrust's speed and the current estimate", 1: "bottom lock",
                 2: "bottom lock lost: water track and the current estimate"}
COAST_THRUST_N = 0.5    # a thrust command at or below this is nothing left for speed control to take away
# when a command comes from outside the tasks (the flight log's CMD phase; autopilot/flightlog.py):
# between ticks (command line, harness), parameter sets before a tick's tasks, the ground link in
# the telemetry task; INSIDE: from the tasks themselves (failsafes, modes), not journaled
BETWEEN, PENDING, LINK, INSIDE = 0, 1, 2, -1


_F = TypeVar("_F", bound=Callable[..., Any])


def journaled(fn: _F) -> _F:
    """A command that the flight log journals (CMD) when it comes from outside the tasks, so that a
    replay gives it again at the same point; a command it gives in turn is not journaled twice."""
    name = fn.__name__

    @functools.wraps(fn)
    def command(self: Autopilot, *args: object, **kwargs: object) -> object:
        phase = self._cmd_phase
        if phase == INSIDE:
            return fn(self, *args, **kwargs)
        if self.flight_log is not None:
            self.flight_log.command(self.now_us, phase, name, (_plain(args), _plain(kwargs)))
        self._cmd_phase = INSIDE
        try:
            return fn(self, *args, **kwargs)
        finally:
            self._cmd_phase = phase
    return cast(_F, command)


def _plain(x: object) -> object:
    """A command's arguments as JSON takes them (mission items as their fields)."""
    if isinstance(x, MissionItem):
        return {"__item__": [x.north, x.east, x.kind, x.value, x.speed]}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    return x


def unplain(x: object) -> object:
    """The inverse of _plain (a replay's arguments)."""
    if isinstance(x, dict):
        if "__item__" in x:
            return MissionItem(*x["__item__"])
        return {k: unplain(v) for k, v in x.items()}
    if isinstance(x, list):
        return [unplain(v) for v in x]
    return x


def load_config(path: str | None = None, overrides: dict | None = None, source: str | None = None) -> dict:
    return configs.load("autopilot", path or configs.path("autopilot.yaml"), overrides, source)


class Autopilot:
    def __init__(self, cfg: dict, port: BusPort, contract: Contract | None = None, lockstep: bool = True) -> None:
        self.cfg = cfg
        self.contract = contract or Contract()
        self.lockstep = lockstep
        wire_clock = LockstepClock() if lockstep else None     # time from the plant's frames
        self.clock: LockstepClock | MonotonicClock = wire_clock if wire_clock is not None else MonotonicClock()
        self.sensors = Sensors()
        self.act = Actuators()
        self.targets = Targets()
        self.ctl = HydroplaneControl(cfg)
        self.terrain = Terrain(cfg)
        self.authority = Authority(cfg)        # what planes and VBS can do at this speed (issue 36)
        L = cfg["vehicle_length"]
        wp = cfg["waypoints"]
        self.waypoints = WaypointFollower(wp["hit_radius_lengths"] * L, wp["close_radius_lengths"] * L,
                                          wp["guidance"] == "ilos", wp["lookahead_lengths"] * L, wp["ilos_gain"],
                                          wp["sequencing"] == "along_track", wp["turn_radius_lengths"] * L)
        self.io = BusIO(self.contract, port, self.sensors, wire_clock)
        self.io.configure(cfg)
        self.port = port
        self.idle_mode = M.Mode(self)
        self.manual_mode = M.ManualMode(self)
        self.depth_mode = M.DepthHoldMode(self)
        self.altitude_mode = M.AltitudeHoldMode(self)
        self.mission_mode = M.MissionMode(self)
        self.surface_mode = M.SurfaceMode(self)
        self.modes = {m.number: m for m in (self.idle_mode, self.manual_mode, self.depth_mode, self.altitude_mode,
                                            self.mission_mode, self.surface_mode)}
        self.mode = self.idle_mode
        self.mode_log: deque = deque(maxlen=256)     # (time_us, from, to, reason)
        self.notes: deque = deque(maxlen=256)        # (time_us, text)
        self.items_reached: deque = deque(maxlen=1024)
        self.items_missed: deque = deque(maxlen=1024)
        self.mode_changes = self.notes_total = self.items_reached_total = 0    # totals (the rings forget)
        self.mission_items: list[MissionItem] = []     # the last mission loaded (ground link, command line)
        self.mission_end = ""                           # ... and its own end action ("": the config's)
        self.decisions: dict[str, int] = {}             # decide(): counts by kind
        self.decision_first: tuple[int, str] | None = None
        self.link: GroundLink | None = None     # the ground link (autopilot/gcs), if any
        self.flight_log: FlightLog | None = None   # the onboard log (autopilot/flightlog.py), if any
        self.answered_step = -1      # lockstep: the last step ticked and answered with AP_SYNC
        self.stale_syncs = 0         # lockstep: PLANT_TIMEs of a step already answered (re-sent or stale)
        self._pending_mode: tuple[int, str] | None = None
        self._cmd_phase = BETWEEN       # where a command comes from (the flight log's CMD phase)
        self.armed = bool(cfg["start_armed"])
        self.failsafe = 0
        self.faults = 0
        self.hb_counter = 0
        self._out_count = 0
        self._dw_armed = 0           # AP_EMERGENCY frames sent with the drop weight armed (0 safe, 1 arm, 2 fire)
        self.now_us = 0
        # optional hook(now_us) run before each lockstep tick (a harness': sil/driver.py)
        self.before_tick: Callable[[int], None] | None = None
        # a PLANT_HEARTBEAT saying the plant stopped (state 3) ends the run only when the SIL harness
        # agreed to it (``autopilot run --end-with-plant``); otherwise, as on a vehicle, a node that
        # says it stopped is a lost sensor source: the plant failsafe (anyone on a CAN bus can send
        # that frame; it made a deployed autopilot exit 0, which systemd does not restart)
        self.end_with_plant = False
        self.tick_lateness_us = array("q", bytes(8 * 65536))   # ring of tick start lateness (real time)
        self.tick_count_rt = 0

        fns = {"nav": self._task_nav, "failsafe": self._task_failsafe, "mode": self._task_mode,
               "attitude": self._task_attitude, "thrust": self._task_thrust, "output": self._task_output,
               "heartbeat": self._task_heartbeat, "vbs": self._task_vbs, "telemetry": self._task_telemetry}
        tick_us = int(round(1e6 / cfg["tick_hz"]))
        tasks = []
        for t in cfg["tasks"]:
            period = 1e6 / t["rate_hz"]
            if abs(period / tick_us - round(period / tick_us)) > 1e-9:
                raise configs.ConfigError("autopilot config", f"tasks.{t['name']}.rate_hz",
                                          f"{t['rate_hz']} Hz does not divide the tick rate {cfg['tick_hz']} Hz")
            tasks.append(Task(t["name"], t["rate_hz"], t["budget_us"], t["priority"], fns[t["name"]]))
        # budgets are measured on the wall clock in real time (preemption is part of the deadline) and
        # on this thread's CPU time in lockstep, where the tick's time is simulated: a run's overruns,
        # p99 times and the overrun failsafe then count the autopilot's own work, not what else the
        # machine ran meanwhile, and a lockstep run is the same on a loaded machine as on an idle one
        self.timing_clock = "thread_cpu" if lockstep else "wall"
        self.scheduler = Scheduler(tasks, tick_us, timer=time.perf_counter_ns, skip_late=not lockstep,
                                   cpu_timer=time.thread_time_ns if lockstep else None)
        self._dt = {t.name: t.period_us * 1e-6 for t in self.scheduler.tasks}
        ml = cfg["mavlink"]
        self._nav_noted = 1                    # the filter's mode last reported (bottom lock at the start)
        self._nav_since = -1
        self.nav = Navigator(cfg, Origin(ml["origin_lat_deg"], ml["origin_lon_deg"]), self._dt.get("nav", 0.02))
        vdt = self._dt.get("vbs", 0.1)
        self.vbs = VbsControl(cfg["vbs"], vdt, tuple(cfg["vbs"]["reference_water_l"]))
        self.vbs.auth = self.authority
        self.vbs.fin_lim = cfg["fins"]["limit_deg"] * math.pi / 180.0
        self.failsafes = Failsafes(self, cfg)
        self.plant_lost_wall_s: float | None = None        # lockstep: how long the plant had been silent when noticed
        fins = cfg["fins"]
        self._fore_idx = tuple(fins["fore"])
        self._aft1_idx = tuple(fins["aft_1"])
        self._aft2_idx = tuple(fins["aft_2"])

    # ------------------------------------------------------------------ modes and events
    @journaled
    def set_mode(self, number: int, reason: str) -> bool:
        new = self.modes[number]
        why_not = new.can_enter()
        if why_not is not None:
            self.note(f"cannot enter {new.name}: {why_not}")
            return False
        old = self.mode
        old.exit()
        new.enter(self.now_us)
        self.mode = new
        self.mode_log.append((self.now_us, old.name, new.name, reason))
        self.mode_changes += 1
        return True

    def request_mode(self, number: int, reason: str) -> None:
        """Change mode after the running mode's step (safe to call from inside a mode)."""
        self._pending_mode = (number, reason)

    @journaled
    def note(self, text: str) -> None:
        self.notes.append((self.now_us, text))
        self.notes_total += 1

    def decide(self, kind: str, text: str) -> None:
        """A decision the autopilot took on its own (a stop and climb, a raised depth or altitude, a
        slow-down, a missed waypoint): a note (a STATUSTEXT), and counted by kind in the status."""
        self.note(text)
        self.decisions[kind] = self.decisions.get(kind, 0) + 1
        if self.decision_first is None:
            self.decision_first = (self.now_us, kind)

    def on_item_reached(self, index: int) -> None:
        self.items_reached.append((self.now_us, index))
        self.items_reached_total += 1

    def on_item_missed(self, index: int, distance: float) -> None:
        """Item ``index``'s leg ended with its end passed outside the close-enough radius: a note (and
        a STATUSTEXT), and the next leg is taken (``waypoints.sequencing: along_track``)."""
        self.items_missed.append((self.now_us, index, distance))
        self.decide("item_missed", f"mission item {index} missed: its leg's end passed {distance:.0f} m from it,"
                                   " the next leg taken")

    @journaled
    def arm(self, armed: bool, reason: str) -> None:
        """Armed: the actuators follow the mode. Disarmed: thrust off, planes neutral, VBS holding."""
        if armed != self.armed:
            self.armed = armed
            self.note(f"{'armed' if armed else 'disarmed'} ({reason})")
            if not armed:
                self.failsafes.reset()
                self.act.drop_weight = 0
            elif self.flight_log is not None:
                self.flight_log.rotate(self, f"armed ({reason})")   # a new log at each arming

    def configure(self, cfg: dict) -> None:
        """Take a new validated config (a parameter set) between ticks, keeping every loop's state.

        Raises ValueError if a controller refuses the numbers; the caller restores the old config."""
        if self.flight_log is not None:        # LOG_FILE_MB, LOG_MAX_FILES take effect at once
            self.flight_log.max_file_bytes = cfg["log"]["max_file_mb"] << 20
            self.flight_log.max_files = cfg["log"]["max_files"]
        L = cfg["vehicle_length"]
        wp = cfg["waypoints"]
        r0, r1 = wp["hit_radius_lengths"] * L, wp["close_radius_lengths"] * L
        if r0 <= 0 or r1 < r0:
            raise ValueError(f"waypoint radii: need hit {r0:.1f} m <= close-enough {r1:.1f} m")
        if cfg["thrust"]["min"] >= cfg["thrust"]["max"]:
            raise ValueError("thrust: need THR_MIN < THR_MAX")
        if cfg["limits"]["min_depth_m"] >= cfg["limits"]["max_depth_m"]:
            raise ValueError("depth limits: need LIM_DEPTH_MIN < LIM_DEPTH_MAX")
        self.cfg = cfg
        self.waypoints.r0, self.waypoints.r1 = r0, r1
        self.waypoints.ilos = wp["guidance"] == "ilos"
        self.waypoints.lookahead, self.waypoints.sigma = wp["lookahead_lengths"] * L, wp["ilos_gain"]
        self.waypoints.pass_end = wp["sequencing"] == "along_track"
        if self.waypoints.turn_radius != wp["turn_radius_lengths"] * L:
            self.waypoints.turn_radius = wp["turn_radius_lengths"] * L
            self.waypoints.plan_turn()
        self.ctl.configure(cfg)
        self.terrain.configure(cfg)
        self.authority.configure(cfg)
        self.nav.configure(cfg)
        for m in self.modes.values():
            m.configure(cfg)
        self.vbs.configure(cfg["vbs"], tuple(cfg["vbs"]["reference_water_l"]))
        self.failsafes.configure(cfg)
        self.io.configure(cfg)
        if self.link is not None:
            self.link.configure(cfg)

    # set-point helpers used by the CLI, the harness and (later) the ground link
    def _hold(self, m: M.DepthHoldMode, heading: float | None, speed: float | None, pitch: float,
              use_planes: bool, reason: str) -> bool:
        m.pitch = pitch
        m.use_planes = use_planes
        m.heading = self.sensors.yaw if heading is None else heading
        m.speed = self.cfg["cruise_speed"] if speed is None else speed
        return self.mode is m or self.set_mode(m.number, reason)

    @journaled
    def hold_depth(self, depth: float, heading: float | None = None, speed: float | None = None,
                   reason: str = "command", pitch: float = 0.0, use_planes: bool = True) -> bool:
        self.depth_mode.depth = depth
        return self._hold(self.depth_mode, heading, speed, pitch, use_planes, reason)

    @journaled
    def hold_altitude(self, altitude: float, heading: float | None = None, speed: float | None = None,
                      reason: str = "command", pitch: float = 0.0, use_planes: bool = True) -> bool:
        self.altitude_mode.altitude = altitude
        return self._hold(self.altitude_mode, heading, speed, pitch, use_planes, reason)

    @journaled
    def manual(self, speed: float, pitch: float = 0.0, heading: float | None = None, fore: float = 0.0,
               reason: str = "command") -> bool:
        m = self.manual_mode
        m.speed, m.pitch, m.fore = speed, pitch, fore
        m.hold_heading = True
        m.heading = self.sensors.yaw if heading is None else heading
        return self.mode is m or self.set_mode(M.MANUAL, reason)

    @journaled
    def start_mission(self, items: list[MissionItem], reason: str = "command", end: str = "") -> bool:
        """Fly ``items``; ``end``: the mission's own end action ("": ``mission_end.action``)."""
        self.mission_items = list(items)
        self.mission_end = end
        self.waypoints.load(items, end)
        return self.set_mode(M.MISSION, reason)

    @journaled
    def set_mission_index(self, index: int) -> None:
        """Go on from mission item ``index`` (MISSION_SET_CURRENT)."""
        self.waypoints.set_index(index)

    @journaled
    def set_speed(self, speed: float) -> bool:
        """The running mode's speed set point (MAV_CMD_DO_CHANGE_SPEED); False if it has none."""
        mode = self.mode
        if not hasattr(mode, "speed") or mode.number == M.SURFACE:
            return False
        mode.speed = speed
        return True

    @journaled
    def external_fix(self, lat_deg: float, lon_deg: float, sigma_m: float, age_us: int, source: int) -> bool:
        """A position fix from the ground link (GPS_INPUT), taken now; False if the filter's gate refused it."""
        return self.nav.external_fix(lat_deg, lon_deg, sigma_m, age_us, source, self.now_us)

    def journal(self, name: str, *args: object) -> None:
        """A change given from outside that is not a command method (a parameter set): the flight
        log's CMD, for a replay to make again."""
        if self._cmd_phase != INSIDE and self.flight_log is not None:
            self.flight_log.command(self.now_us, self._cmd_phase, name, (_plain(args), {}))

    # ------------------------------------------------------------------ tasks
    def _task_nav(self, now_us: int) -> None:
        self.sensors.derive()
        nav = self.nav
        nav.update(self.sensors, now_us)
        # the filter's mode changes, visibly (STATUSTEXT): once it has held NAV_MODE_HOLD_US, so that
        # a beam flickering at the edge of its range does not flood the link
        if nav.mode == self._nav_noted:
            self._nav_since = -1
        elif self._nav_since < 0:
            self._nav_since = now_us
        elif now_us - self._nav_since >= NAV_MODE_HOLD_US:
            self._nav_noted = nav.mode
            self._nav_since = -1
            self.note(f"navigation: {NAV_MODE_TEXT.get(nav.mode, nav.mode)} (sigma {nav.sigma_h:.1f} m)")

    def _task_failsafe(self, now_us: int) -> None:
        self.failsafes.check(now_us)
        if self.failsafes.drop_weight:
            self.act.drop_weight = 1

    def _task_mode(self, now_us: int) -> None:
        self.terrain.update(self.sensors, self._dt["mode"], now_us)
        self.mode.run(now_us, self._dt["mode"])
        if self._pending_mode is not None:
            number, reason = self._pending_mode
            self._pending_mode = None
            self.set_mode(number, reason)
            self.mode.run(now_us, self._dt["mode"])

    def _task_attitude(self, now_us: int) -> None:
        s = self.sensors
        t = self.targets
        ctl = self.ctl
        dt = self._dt["attitude"]
        ctl.schedule(s.u, dt)
        if t.use_depth:
            af = ctl.depth(t.depth, s.depth, s.z_rate, dt, t.depth_rate, t.carrot)
        else:
            af = t.fore_fixed if t.use_fore_fixed else 0.0
            ctl.depth_pid.reset(-af, s.depth)
        ap = ctl.pitch(t.pitch, s.pitch, s.q, dt)
        ah = ctl.heading(t.heading, s.yaw, s.r, dt) if t.use_heading else 0.0
        if not t.use_heading:
            ctl.heading_pid.reset(0.0, s.yaw)
        if self.mode is self.idle_mode or not t.planes_enabled or not self.armed:
            af = ap = ah = 0.0
            ctl.depth_pid.reset(0.0, s.depth)
            ctl.pitch_pid.reset(0.0, s.pitch)
            ctl.heading_pid.reset(0.0, s.yaw)
        ctl.mix(self.act.fin, af, ap, ah)

    def _task_thrust(self, now_us: int) -> None:
        t = self.targets
        if t.thrust_off or self.mode is self.idle_mode or not self.armed:
            self.act.thrust = 0.0
            self.ctl.thrust_pid.reset(0.0)
        else:
            self.act.thrust = self.ctl.thrust(t.speed, self.sensors.u, self._dt["thrust"], t.brake)

    def _task_vbs(self, now_us: int) -> None:
        s = self.sensors
        fin = s.fin                      # measured angles (PLANE_FB): the VBS feeds on what the planes do
        af = 0.0
        for i in self._fore_idx:
            af += fin[i]
        af /= len(self._fore_idx)
        a1 = 0.0
        for i in self._aft1_idx:
            a1 += fin[i]
        a2 = 0.0
        for i in self._aft2_idx:
            a2 += fin[i]
        a_pitch = 0.5 * (a1 / len(self._aft1_idx) + a2 / len(self._aft2_idx))   # inverse of Eqs. 3.3-3.4
        t = self.targets
        v = self.vbs
        if self.mode is self.idle_mode or not self.armed:
            for tank in v.tanks:
                tank.idle()
        else:
            v.force_scale = self.ctl.force_scale()
            v.u_set = t.cruise if t.cruise > 0.0 else t.speed
            # coasting: the speed loop has nothing left to take away (thrust at or below zero) and
            # the vehicle is still over its set speed (vbs.speed_hold)
            coasting = self.act.thrust <= COAST_THRUST_N and s.u > t.speed and not t.thrust_off
            v.step(s, t.depth, t.pitch, t.use_depth, af, a_pitch, self._dt["vbs"], t.manoeuvre, t.no_heavier,
                   t.lift, t.pitch_manoeuvre, coasting, t.w_need, t.carry_cap)
        a = self.act
        for i, tank in enumerate(v.tanks):
            a.pump_level[i] = tank.pump_level
            a.pump_dir[i] = tank.pump_dir
            a.ff_open[i] = tank.ff_open
            a.valves[i] = tank.valves

    def _task_telemetry(self, now_us: int) -> None:
        if self.link is not None:
            self._cmd_phase = LINK
            try:
                self.link.run(now_us)
            finally:
                self._cmd_phase = INSIDE

    def _task_output(self, now_us: int) -> None:
        self._out_count += 1
        self.io.send_actuators(self.act, with_vbs=(self._out_count % 5 == 1))
        self.io.send_emergency(self._drop_code(), self.failsafe)
        nav = self.nav                         # the navigation solution, with every output
        x = nav.x
        sn, se, rho, sc = nav.ellipse()
        self.io.send_nav(x[0], x[1], nav.sigma_h, x[2], x[3], nav.mode, sn, se, rho, sc)

    def _drop_code(self) -> int:
        """AP_EMERGENCY's drop_weight for the frame being sent: 0 safe; once the release is latched,
        1 (arm) for ARM_FRAMES frames in sequence, then 2 (fire). The plant's release board lets go
        only after those arm frames (configs/wire/e2e.py): one forged frame cannot release it."""
        if not self.act.drop_weight:
            self._dw_armed = 0
            return 0
        if self._dw_armed < ARM_FRAMES:
            self._dw_armed += 1
            return 1
        return 2

    def _task_heartbeat(self, now_us: int) -> None:
        self.hb_counter += 1
        self._send_heartbeat(self.faults, 100.0 * self.scheduler.load)

    def _send_heartbeat(self, faults: int, load_pct: float) -> None:
        self.io.send_heartbeat(self.mode.number, 1 if self.armed else 0, first_failsafe(self.failsafe), faults,
                               load_pct, self.hb_counter)

    # ------------------------------------------------------------------ loops
    def attach_log(self, log: FlightLog) -> None:
        """Write the flight log from now on: the bus's frames as they pass, after each tick the
        records of the tasks that ran (``after_tick``)."""
        self.flight_log = log
        self.io.on_rx = log.rx
        log.watch(self.io)
        self.io.on_flush = log.sent

    def tick(self, now_us: int) -> None:
        self.now_us = now_us
        if self.flight_log is not None:
            self.flight_log.t_us = now_us
        try:
            if self.link is not None:
                self._cmd_phase = PENDING
                self.link.apply_pending()           # parameter sets land between ticks
            self._cmd_phase = INSIDE
            self.scheduler.run(now_us)
        finally:
            self._cmd_phase = BETWEEN

    def after_tick(self) -> None:
        """Work that must not delay a tick's tasks or frames (the flight log's records, persisting
        parameters): run after its frames went out."""
        if self.flight_log is not None:
            self.flight_log.after_tick(self)
        if self.link is not None:
            self.link.after_tick()

    def lockstep_once(self, timeout_s: float = 5.0) -> bool:
        """Wait for the next PLANT_TIME, run the due tasks, answer with AP_SYNC. False on timeout."""
        recv = self.port.recv
        io = self.io
        start = time.monotonic()
        deadline = start + timeout_s
        silent = False
        # the first read waits at once (what has arrived already is returned at once all the same):
        # a look without a wait right after answering would find nothing (a system call a step).
        # Without a wait allowed (a replay's port), the look is the read
        look = timeout_s <= 0.0
        while True:
            got = recv(0.0) if look else None
            look = True
            if got is None:
                now = time.monotonic()
                left = deadline - now
                if left <= 0.0:
                    if silent:
                        self.failsafes.act(PLANT)      # it is gone: the vehicle's last orders
                    return False
                if now - start >= self.failsafes.plant_us / 1e6 and not self.failsafes.latched & PLANT \
                        and self.sensors.t_rx >= 0:
                    # lockstep stands still without the plant: the loss is noticed on the wall clock
                    # and reported at once; the action waits, since simulated time does not move
                    # until the plant is back (a stall) or is taken when the wait gives up (gone)
                    silent = True
                    self.plant_lost_wall_s = now - start
                    lost = self.port.lost
                    why = f"the bus was lost ({lost})" if lost else f"no PLANT_TIME for {now - start:.2f} s (lockstep)"
                    self.failsafes.trigger(PLANT, why, act=False)
                    self._send_heartbeat(self.faults | 1, 0.0)     # between beats: the counter stays
                    self.io.send_emergency(self._drop_code(), self.failsafe)
                    self.io.flush()
                    if self.link is not None:
                        self.link.run(self.now_us)
                got = recv(min(left, 0.05))
                if got is None:
                    continue
            if io.handle(got[0], got[1], self.now_us):
                step = self.sensors.step
                if self.answered_step >= 0 and u16_diff(step, self.answered_step) <= 0:
                    # a step already answered, sent again (the plant re-sends after 0.5 s of silence,
                    # or a stale copy): answer it again so a plant that lost the answer can go on,
                    # but run no task: its time has been flown. Then wait for the next step.
                    self.stale_syncs += 1
                    io.send_sync(step, self.mode.number, self._sync_flags(), 100.0 * self.scheduler.load)
                    io.flush()
                    continue
                if silent:
                    self.failsafes.clear(PLANT, f"the plant resumed after {time.monotonic() - start:.2f} s")
                break
            if self.sensors.plant_state == 3 and self.end_with_plant:   # the end of the run, not a loss
                if silent:
                    self.failsafes.clear(PLANT, "the plant said it stopped")
                return False
        if self.before_tick is not None:
            self.before_tick(io.now_us)
        self.tick(io.now_us)
        self.answered_step = self.sensors.step
        io.send_sync(self.sensors.step, self.mode.number, self._sync_flags(), 100.0 * self.scheduler.load)
        io.flush()
        self.after_tick()
        return True

    def _sync_flags(self) -> int:
        return (1 if self.armed else 0) | (2 if self.failsafe else 0)

    def run_lockstep(self, max_steps: int | None = None, timeout_s: float = 5.0) -> int:
        n = 0
        while max_steps is None or n < max_steps:
            if not self.lockstep_once(timeout_s):
                break
            n += 1
        return n

    def run_realtime(self, duration_s: float | None = None, stop: Callable[[], bool] | None = None) -> None:
        """Tick on the monotonic clock at the table's base rate; frames are read in between."""
        period = self.scheduler.tick_us
        clock = self.clock
        next_tick = clock() + period
        end = None if duration_s is None else clock() + int(duration_s * 1e6)
        recv = self.port.recv
        while end is None or clock() < end:
            if stop is not None and stop():
                break
            if self.sensors.plant_state == 3 and self.end_with_plant:
                # the simulator said its run is over (PLANT_HEARTBEAT state 3) and the harness asked
                # for that to end the run: stop as in lockstep
                self.note("the plant stopped: end of the run")
                break
            now = clock()
            if now >= next_tick:
                self.tick_lateness_us[self.tick_count_rt & 0xFFFF] = now - next_tick
                self.tick_count_rt += 1
                self.tick(now)
                self.io.flush()
                self.after_tick()
                next_tick += period
                if clock() - next_tick > 10 * period:   # fell far behind: resynchronise, counted as slips
                    next_tick = clock() + period
                continue
            got = recv(min(0.002, (next_tick - now) / 1e6))
            while got is not None:
                self.io.handle(got[0], got[1], clock())
                got = recv(0.0)

    def wait_for_plant(self, timeout_s: float, stop: Callable[[], bool] | None = None) -> bool:
        """Real time: read frames until the depth sensor has spoken (True) or ``timeout_s`` passes."""
        clock = self.clock
        deadline = time.monotonic() + timeout_s
        recv = self.port.recv
        while self.sensors.t_depth < 0:
            if time.monotonic() > deadline or (stop is not None and stop()):
                return False
            got = recv(0.05)
            while got is not None:
                self.io.handle(got[0], got[1], clock())
                got = recv(0.0)
        self.sensors.derive()
        return True

    def lateness_stats(self) -> dict:
        """Tick start lateness in real time (us): median, p99, max over the last 65536 ticks."""
        n = min(self.tick_count_rt, len(self.tick_lateness_us))
        if n == 0:
            return {"ticks": 0, "median_us": 0, "p99_us": 0, "max_us": 0}
        v = sorted(self.tick_lateness_us[:n])
        return {"ticks": self.tick_count_rt, "median_us": v[n // 2], "p99_us": v[int(0.99 * (n - 1))], "max_us": v[-1]}

    def status(self) -> dict:
        sch = self.scheduler
        return {"mode": self.mode.name, "time_us": self.now_us, "load": sch.load,
                "tick_overruns": sch.tick_overruns, "late_ticks": sch.late_ticks,
                "timing_clock": self.timing_clock,
                "tasks": sch.stats(), "mode_log": list(self.mode_log), "notes": list(self.notes),
                "items_reached": list(self.items_reached),
                "items_missed": [[t, i, round(d, 1)] for t, i, d in self.items_missed],
                "decisions": dict(self.decisions),
                "decision_first": list(self.decision_first) if self.decision_first is not None else None,
                "failsafes": self.failsafes.status(),
                "failsafe_bits": self.failsafe, "plant_lost_wall_s": self.plant_lost_wall_s,
                "plant_stalls": self.failsafes.stalls, "stale_syncs": self.stale_syncs,
                "time_backward": getattr(self.clock, "backward", 0),
                "drop_weight": self.act.drop_weight,
                "refused_ids": {f"0x{k:03X}": v for k, v in self.io.refused.items()},
                "frames": self.sensors.frames, "bad_frames": self.sensors.bad_frames,
                "unknown_frames": self.sensors.unknown_frames, "armed": self.armed,
                "impostor_frames": self.sensors.impostor_frames, "depth_rejected": self.sensors.depth_rejected,
                "altitude_rejected": self.sensors.altitude_rejected,
                "bus_lost": self.port.lost,
                "impostor_ids": {f"0x{k:03X}": v for k, v in self.io.impostor.items()},
                "truth_frames": self.io.truth_frames,
                "nav_recoveries": self.failsafes.nav_recoveries,
                "e2e_rx": {c.name: dict(c.e2e_stats or {}) for c in self.io.e2e_rx},
                "navigation": {"north_m": self.nav.north, "east_m": self.nav.east, "sigma_h_m": self.nav.sigma_h,
                               "current_ned_mps": list(self.nav.current), "mode": self.nav.mode,
                               "fixes_taken": self.nav.fixes_taken, "fixes_refused": self.nav.fixes_refused},
                "link": dict(self.link.stats, endpoint=self.link.endpoint,
                             signing=dict(self.link.guard.stats) if self.link.guard is not None else None)
                if self.link is not None else None}

