"""Waypoint following (Section 3.5) and the lawnmower mission generator.

A waypoint is acquired when the vehicle is within the hit radius r0 (Eq. 3.18), or when it is
within the close-enough radius r1 and moving away, having come as close as it will (Eqs. 3.20-3.21).
With ``pass_end`` (``waypoints.sequencing: along_track``, the default; the thesis' figures fly
``radius``) a leg also ends when its end is passed, whatever the cross-track: the vehicle's progress
along the leg (from the previous waypoint, or where the mission began, to the active one) reaches
its length. That waypoint is **missed** (counted in ``missed``, its distance in the events), and the
next leg is taken: a lawnmower in a 0.35 m/s cross current passed waypoint 2 86 m off, outside the
close-enough radius, and followed the leg's extension for 5 km.

Turn anticipation (``turn_radius``, ``waypoints.turn_radius_lengths``; along-track sequencing only):
a fly-by waypoint. The turn onto the next leg starts where it can join it, ``R tan(dchi/2)`` before
the corner along the leg (``dchi`` the course change, the distance at most 2 R): a vehicle that
turns only there overshoots the next leg by its turning circle (this plant's, at 0.8-2.0 m/s: 78-91
m of advance for 90 deg, a 290 m transfer for 180 deg). The waypoint is then reached (``turned``)
if the vehicle is within R of the leg there (sqrt(d^2 + R^2) of the waypoint: a leg shorter than
the turning circle's transfer, a lawnmower's 300 m cross leg, is turned through, never flown on),
else missed. The last item is flown to.

Heading, two ways (``waypoints.guidance``):

* ``aim``: the line of sight to the active waypoint (the thesis' Eq. 3.15, NED: atan2(dE, dN)), from
  wherever the vehicle is. A current or a wide turn leaves it off the line between waypoints.
* ``ilos``: integral line-of-sight along the leg from the previous waypoint (the mission's start for
  the first) to the active one (Borhaug, Pavlov and Pettersen 2008; Fossen 2021, Sec. 12.4.3): with
  the leg's angle alpha and the cross-track error e (positive to starboard of the leg),
  ``psi_d = alpha - atan((e + sigma y_int) / Delta)``, ``y_int' = Delta e / ((e + sigma y_int)^2 + Delta^2)``;
  the integral takes up the crab angle a cross current needs, so the line is held, not just aimed at.
"""

from __future__ import annotations

import math

DEPTH, ALTITUDE = 0, 1
MAX_ITEMS = 256
END_ACTIONS = ("", "surface", "loiter", "depth_hold")     # after the last item ("": the config's)


class MissionItem:
    __slots__ = ("north", "east", "kind", "value", "speed")

    def __init__(self, north: float, east: float, kind: int, value: float, speed: float = 0.0) -> None:
        if kind not in (DEPTH, ALTITUDE):
            raise ValueError("kind must be DEPTH or ALTITUDE")
        vals = (north, east, value, speed)
        if not all(math.isfinite(x) for x in vals):
            raise ValueError("mission item values must be finite")
        self.north, self.east, self.kind, self.value, self.speed = float(north), float(east), kind, float(value), \
            float(speed)

    def __repr__(self) -> str:
        k = "depth" if self.kind == DEPTH else "altitude"
        return f"MissionItem(N {self.north:.1f}, E {self.east:.1f}, {k} {self.value:.1f}, speed {self.speed:.2f})"


class WaypointFollower:
    __slots__ = ("r0", "r1", "items", "index", "d_min", "reached", "last_reason", "distance", "_events",
                 "_n_events", "ilos", "lookahead", "sigma", "y_int", "leg_n", "leg_e", "leg_set", "cross_track",
                 "pass_end", "missed", "turn_radius", "turn_d", "turned", "end_action")

    def __init__(self, hit_radius: float, close_radius: float, ilos: bool = False, lookahead: float = 30.0,
                 sigma: float = 0.2, pass_end: bool = False, turn_radius: float = 0.0) -> None:
        if hit_radius <= 0 or close_radius < hit_radius:
            raise ValueError("need 0 < hit radius <= close-enough radius")
        self.r0 = hit_radius
        self.r1 = close_radius
        self.items: list[MissionItem] = []
        self.index = 0
        self.d_min = math.inf
        self.reached = 0
        self.last_reason = ""
        self.distance = math.inf
        self._events = [(0, 0, 0.0)] * 64      # (index, 0 hit / 1 close enough, closest distance) ring
        self._n_events = 0
        self.ilos = ilos                  # integral line of sight along the legs (else: aim, Eq. 3.15)
        self.lookahead = lookahead        # Delta (m)
        self.sigma = sigma                # the integral's gain
        self.y_int = 0.0
        self.leg_n = self.leg_e = 0.0     # where the active leg starts
        self.leg_set = False              # the first leg starts where the vehicle is when it begins
        self.cross_track = 0.0            # e of the active leg (m, + starboard)
        self.pass_end = pass_end          # a leg also ends where its end is passed (along-track)
        self.missed = 0                   # waypoints passed outside the close-enough radius
        self.turn_radius = turn_radius    # R: turn anticipation (0: none, fly to each waypoint)
        self.turn_d = 0.0                 # the active leg's: its turn starts this far before its end
        self.turned = 0                   # waypoints reached by their turn (fly-by)
        self.end_action = ""              # the mission's own end action ("": mission_end.action's)

    def load(self, items: list[MissionItem], end: str = "") -> None:
        """A new mission; ``end``: its own end action (surface, loiter, depth_hold; "": the config's)."""
        if len(items) > MAX_ITEMS:
            raise ValueError(f"at most {MAX_ITEMS} mission items")
        if end not in END_ACTIONS:
            raise ValueError(f"end action {end!r}: one of {', '.join(a for a in END_ACTIONS if a)} (or none)")
        self.end_action = end
        self.items = list(items)
        self.index = 0
        self.d_min = math.inf
        self.reached = 0
        self.missed = 0
        self.turned = 0
        self.distance = math.inf
        self.leg_set = False
        self.y_int = 0.0
        self.turn_d = 0.0

    def set_index(self, index: int) -> None:
        """Make item ``index`` the active one (MAVLink: set current): its leg starts where the vehicle
        is at the next update, as ArduPilot's does (from the item before, a vehicle already past
        that leg's end would end it at once, and every leg after it it had passed: a restart from
        item 2 at the surface ended the mission in one tick)."""
        self.index = min(max(int(index), 0), len(self.items))
        self.d_min = math.inf
        self.distance = math.inf
        self.leg_set = False
        self.y_int = 0.0
        self.turn_d = 0.0

    def plan_turn(self) -> None:
        """The active leg's anticipation distance: R tan(dchi / 2) for the course change dchi onto
        the next leg, at most 2 R (a reversal cannot be joined on a circle) and half the leg; none
        for the last item, a leg not yet begun, or without along-track sequencing."""
        self.turn_d = 0.0
        i = self.index
        if not self.pass_end or self.turn_radius <= 0.0 or not self.leg_set or i + 1 >= len(self.items):
            return
        wp, nx = self.items[i], self.items[i + 1]
        a_n, a_e = wp.north - self.leg_n, wp.east - self.leg_e
        b_n, b_e = nx.north - wp.north, nx.east - wp.east
        if a_n * a_n + a_e * a_e < 1e-6 or b_n * b_n + b_e * b_e < 1e-6:
            return
        dchi = abs(math.atan2(a_n * b_e - a_e * b_n, a_n * b_n + a_e * b_e))     # 0 .. pi
        r = self.turn_radius
        d = r * math.tan(0.5 * dchi)
        if d > 2.0 * r:                 # from 127 deg on (tan 63.4 deg = 2)
            d = 2.0 * r
        # at most half the leg: a leg shorter than its turn would end where it begins (a restart
        # from an item behind the vehicle ended the mission in one tick)
        half = 0.5 * math.sqrt(a_n * a_n + a_e * a_e)
        self.turn_d = d if d < half else half

    @property
    def active(self) -> MissionItem | None:
        return self.items[self.index] if self.index < len(self.items) else None

    @property
    def done(self) -> bool:
        return self.index >= len(self.items)

    def update(self, north: float, east: float, dt: float = 0.0) -> float:
        """Advance if the active waypoint is acquired; returns the heading to steer (rad): to the
        active waypoint, or along its leg (ilos, whose integral advances by ``dt``)."""
        if not self.leg_set:
            self.leg_n, self.leg_e, self.leg_set = north, east, True
            self.plan_turn()
        while self.index < len(self.items):
            wp = self.items[self.index]
            dn = wp.north - north
            de = wp.east - east
            d = math.hypot(dn, de)
            self.distance = d
            if d <= self.r0:
                self._advance(0, d)
                continue
            if d > self.d_min and d <= self.r1:      # came as close as it will: moving away
                self._advance(1, self.d_min)
                continue
            if d < self.d_min:
                self.d_min = d
            ln, le = wp.north - self.leg_n, wp.east - self.leg_e
            ll = ln * ln + le * le
            if self.pass_end and ll >= 1e-6:
                s_ll = (north - self.leg_n) * ln + (east - self.leg_e) * le     # along-track x length
                if s_ll >= ll:
                    # its end passed: within r1 as close as it comes (the closest point is abeam),
                    # else missed; the next leg either way
                    self._advance(1 if d <= self.r1 else 2, d)
                    continue
                td = self.turn_d
                if td > 0.0 and s_ll >= ll - td * math.sqrt(ll):
                    # where the turn onto the next leg starts: reached by it if the vehicle is
                    # within a turning radius of the leg (a leg shorter than the turning circle's
                    # transfer is never flown on), else missed
                    r = self.turn_radius
                    self._advance(3 if d * d <= td * td + r * r else 2, d)
                    continue
            if not self.ilos or ll < 1e-6:
                return math.atan2(de, dn)
            alpha = math.atan2(le, ln)
            e = -(north - self.leg_n) * math.sin(alpha) + (east - self.leg_e) * math.cos(alpha)
            self.cross_track = e
            D = self.lookahead
            u = e + self.sigma * self.y_int
            self.y_int += dt * D * e / (u * u + D * D)
            return alpha - math.atan(u / D)
        return math.nan

    def _advance(self, how: int, d: float) -> None:
        self._events[self._n_events & 63] = (self.index, how, d)
        self._n_events += 1
        self.last_reason = ("hit", "close enough", "missed: its leg's end passed", "turned: its turn begun")[how]
        if how == 2:
            self.missed += 1
        elif how == 3:
            self.turned += 1
        wp = self.items[self.index]
        self.leg_n, self.leg_e, self.leg_set = wp.north, wp.east, True    # the next leg starts here
        self.y_int = 0.0
        self.index += 1
        if how != 2:
            self.reached += 1
        self.d_min = math.inf
        self.plan_turn()

    def events(self) -> list[tuple[int, int, float]]:
        """Acquisitions so far (oldest first, the last 64): (index, 0 hit / 1 close enough / 2 missed /
        3 turned, distance)."""
        n = self._n_events
        if n <= 64:
            return self._events[:n]
        k = n & 63
        return self._events[k:] + self._events[:k]


def lawnmower(north0: float, east0: float, heading_deg: float, leg_length: float, spacing: float, legs: int,
              kind: int = DEPTH, value: float = 20.0, speed: float = 0.0) -> list[MissionItem]:
    """A grid survey: ``legs`` parallel legs of ``leg_length`` along ``heading_deg``, ``spacing`` apart,
    turning to starboard first. Two waypoints per leg."""
    if legs < 1 or leg_length <= 0 or spacing <= 0:
        raise ValueError("need legs >= 1, leg_length > 0, spacing > 0")
    h = math.radians(heading_deg)
    an, ae = math.cos(h), math.sin(h)          # along track
    cn, ce = -math.sin(h), math.cos(h)         # cross track (starboard)
    out = []
    for k in range(legs):
        off = k * spacing
        start, end = (0.0, leg_length) if k % 2 == 0 else (leg_length, 0.0)
        for s in (start, end):
            out.append(MissionItem(north0 + s * an + off * cn, east0 + s * ae + off * ce, kind, value, speed))
    return out
