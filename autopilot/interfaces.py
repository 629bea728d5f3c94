"""What each part of the autopilot may see of the rest: narrow interfaces as ``typing.Protocol``s.

PX4's modules see only their uORB topics; here the modes, the failsafes and the ground link each
get a protocol naming the state they read and the commands they may give, and ``Autopilot``
satisfies all of them (the type checker, ``make test``'s mypy, holds both sides to it). A part that
needs more has to say so here first.

    Commands      the command interface: hold depth or altitude, manual, mission, modes, arming
    ModeHost      what a flight mode reads (state topics, controllers) and may ask (a mode change)
    FailsafeHost  what the failsafe monitor reads (bus, scheduler, link) and the actions it takes
    GroundHost    what the ground link shows and may command, and the parameters it may apply
"""

from __future__ import annotations

from collections import deque
from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from autopilot.authority import Authority
    from autopilot.busio import BusIO
    from autopilot.controllers import HydroplaneControl
    from autopilot.failsafe import Failsafes
    from autopilot.flightlog import FlightLog
    from autopilot.gcs.link import GroundLink
    from autopilot.guidance import MissionItem, WaypointFollower
    from autopilot.modes import DepthHoldMode, MissionMode, Mode, SurfaceMode
    from autopilot.navigation import Navigator
    from autopilot.scheduler import Scheduler
    from autopilot.state import Actuators, Sensors, Targets
    from autopilot.terrain import Terrain
    from autopilot.vbs import VbsControl
    from configs.wire import BusPort


class Commands(Protocol):
    """The autopilot's command interface (the ground link, the command line, a harness)."""

    def hold_depth(self, depth: float, heading: float | None = None, speed: float | None = None,
                   reason: str = "command", pitch: float = 0.0, use_planes: bool = True) -> bool: ...

    def hold_altitude(self, altitude: float, heading: float | None = None, speed: float | None = None,
                      reason: str = "command", pitch: float = 0.0, use_planes: bool = True) -> bool: ...

    def manual(self, speed: float, pitch: float = 0.0, heading: float | None = None, fore: float = 0.0,
               reason: str = "command") -> bool: ...

    def start_mission(self, items: list[MissionItem], reason: str = "command", end: str = "") -> bool: ...

    def set_mode(self, number: int, reason: str) -> bool: ...

    def arm(self, armed: bool, reason: str) -> None: ...

    def note(self, text: str) -> None: ...

    def set_mission_index(self, index: int) -> None: ...

    def set_speed(self, speed: float) -> bool: ...

    def external_fix(self, lat_deg: float, lon_deg: float, sigma_m: float, age_us: int, source: int) -> bool: ...

    def journal(self, name: str, *args: object) -> None: ...


class ModeHost(Protocol):
    """A flight mode's view: the state topics and controllers it drives, and a mode change request."""

    cfg: dict
    sensors: Sensors
    targets: Targets
    ctl: HydroplaneControl
    terrain: Terrain
    authority: Authority
    vbs: VbsControl
    waypoints: WaypointFollower
    nav: Navigator
    failsafes: Failsafes
    depth_mode: DepthHoldMode
    surface_mode: SurfaceMode

    def note(self, text: str) -> None: ...

    def decide(self, kind: str, text: str) -> None: ...

    def on_item_reached(self, index: int) -> None: ...

    def on_item_missed(self, index: int, distance: float) -> None: ...

    def request_mode(self, number: int, reason: str) -> None: ...


class FailsafeHost(Commands, Protocol):
    """The failsafe monitor's view: what it watches, and the commands of its actions."""

    cfg: dict
    sensors: Sensors
    targets: Targets
    ctl: HydroplaneControl
    authority: Authority
    vbs: VbsControl
    waypoints: WaypointFollower
    nav: Navigator
    io: BusIO
    port: BusPort
    scheduler: Scheduler
    link: GroundLink | None      # the ground link, if any (its last heartbeat from a station)
    mode: Mode
    surface_mode: SurfaceMode
    armed: bool
    failsafe: int
    faults: int
    now_us: int
    end_with_plant: bool


class GroundHost(Commands, Protocol):
    """The ground link's view: what it shows, what it may command, the parameters it applies."""

    cfg: dict
    flight_log: FlightLog | None
    sensors: Sensors
    act: Actuators
    ctl: HydroplaneControl
    vbs: VbsControl
    nav: Navigator
    scheduler: Scheduler
    waypoints: WaypointFollower
    mode: Mode
    mission_mode: MissionMode
    mission_items: list[MissionItem]
    mission_end: str
    armed: bool
    failsafe: int
    faults: int
    now_us: int
    # the event rings the link reports from (and their totals: the rings forget)
    mode_log: deque
    notes: deque
    items_reached: deque
    mode_changes: int
    notes_total: int
    items_reached_total: int

    def configure(self, cfg: dict) -> None: ...
