"""The autopilot's own position: DVL dead reckoning with the water current, corrected by fixes.

A four-state linear Kalman filter, run by the ``nav`` task (50 Hz), in plain floats on
preallocated storage (nothing allocated per tick; the target has no numpy).

State and covariance::

    x = [n, e, c_n, c_e]      horizontal position (m, NED about the origin) and water current (m/s)
    P = 4 x 4                 stored as four 2 x 2 blocks: A (position), B (position-current), C (current)

The DVL's velocity is turned into NED by the AHRS attitude (heading + ``magnetic_variation_deg``):
``v = R(phi, theta, psi) v_body``, its horizontal part. Propagation over dt (Fossen 2021, Handbook
of Marine Craft Hydrodynamics and Motion Control, 2nd ed., ch. 13; Kinsey, Eustice and Whitcomb
2006, "A survey of underwater vehicle navigation", IFAC MCMC):

* bottom lock (velocity over ground ``v_g``):  ``p += v_g dt`` (the trapezoid of two ticks'
  velocities);  F = I;  Q_p = (s_dvl dt)^2 I
* water track only (``v_w`` through the water): ``p += (v_w + c) dt``;  F = [[I, dt I], [0, I]];
  Q_p = (s_water dt)^2 I: the current estimate carries the position, and its error grows it
* neither (within 2 m of the surface the DVL has no water layer to track; both tracks dropped):
  the speed through the water is the one the measured thrust holds against the hull's drag,
  ``u = sqrt(T / thrust_drag_n_per_mps2)`` along the heading (dead reckoning at the surface,
  issue 37: the estimate used to stand still while the vehicle moved ~15 m), ``p += (u + c) dt``,
  each axis' sigma growing by ``surface_speed_sigma_mps`` a second, linearly; with no thrust
  (or the model off) the vehicle is taken to drift with the current estimate, ``p += c dt``, its
  sigma growing by ``no_lock_sigma_mps`` a second (a velocity that is not known)
* always: the current is a random walk, Q_c = q_c^2 dt I
* always: the sensors' systematic errors (the AHRS heading bias and the DVL's scale factor and
  misalignment), which no state models, grow the error in proportion to the distance run, not as
  the square root of time: each axis' sigma grows by ``drift_fraction`` of the distance of the step,
  ``P_ii += 2 sqrt(P_ii) k ds + (k ds)^2`` (the linear growth of a bias's error; the "percent of
  distance travelled" that DVL-aided navigation is specified by, Kinsey et al. 2006 Sec. 3), and
  a heading bias beyond the sensors' (``heading_bias_deg``: an uncalibrated compass) adds
  ``sin(bias) / sqrt(2)`` per axis in quadrature (a 2.5 deg bias: 3.1 % of the distance per axis)

Measurements, ``z = H x + r``, ``K = P H' (H P H' + R)^-1``, ``x += K (z - H x)``, ``P -= K H P``:

* with bottom lock and water track both: ``z = v_g - v_w = c`` (H picks the current), R = s_dvl^2 + s_water^2
* a fix (GPS at the surface, USBL over the acoustic link): ``z = p(t_fix)`` (H picks the
  position), R = sigma_fix^2. A fix is ``age`` old on arrival: its innovation is taken against the
  estimate of then (a ring of the last 80 s of estimates) and applied now, the usual approximation
  for a delayed measurement of a slowly varying error. A fix whose normalised innovation
  ``y' S^-1 y`` exceeds ``fix_gate`` (chi-square, 2 degrees of freedom) is refused and counted.

``sigma_h = sqrt(P_nn + P_ee)`` is the horizontal uncertainty (DRMS) the failsafe and the ground
link report. An external fix from the ground station (MAVLink GPS_INPUT, the underwater-GPS
convention) is taken the same way as one from the bus (``external_fix``).
"""

from __future__ import annotations

import math
from array import array

from autopilot.state import Sensors
from configs.wire.geo import Origin

RING_S = 80.0            # the estimates kept for delayed fixes (a NAV_FIX_INFO age is at most 65.5 s)
BOTTOM, WATER = 1, 2     # NAV_DVL lock (the DBC's VAL_; the autopilot's BusIO checks the names)


class Navigator:
    """Horizontal position, velocity over ground and the current, with their uncertainty."""

    def __init__(self, cfg: dict, origin: Origin, dt: float) -> None:
        self.origin = origin
        self.dt = dt
        n = int(RING_S / dt) + 2
        self._rt = array("q", bytes(8 * n))         # ring of past estimates: time (us), north, east
        self._rn = array("d", bytes(8 * n))
        self._re = array("d", bytes(8 * n))
        self._head = 0
        self._filled = 0
        self.x = [0.0, 0.0, 0.0, 0.0]
        # P as blocks: A = [a0 a1; a1 a2] (position), B = [b0 b1; b2 b3], C = [c0 c1; c1 c2]
        self.P = [0.0] * 10
        self._k = [0.0] * 8                          # a gain, 4 x 2
        self.vn = self.ve = 0.0                      # velocity over ground, NED
        self._started = False                        # a velocity of the last tick to average with
        self.mode = 0                                # 1 bottom lock, 2 water track, 0 neither
        self.fixes_taken = self.fixes_refused = 0
        self.last_fix_us = -1
        self.last_fix_source = 0
        self.last_innovation_m = 0.0
        self._fixes_seen = 0
        self.configure(cfg)
        self.reset(cfg["navigation"]["start_north_m"], cfg["navigation"]["start_east_m"],
                   cfg["navigation"]["start_sigma_m"])

    def configure(self, cfg: dict) -> None:
        c = cfg["navigation"]
        self.variation = math.radians(c["magnetic_variation_deg"])
        self.s_dvl = c["dvl_sigma_mps"]
        self.s_water = c["water_sigma_mps"]
        self.q_c = c["current_walk"]
        self.s_cur0 = c["current_sigma_mps"]
        self.gate = c["fix_gate"]
        b = math.sin(math.radians(c["heading_bias_deg"]))
        self.k_drift = math.sqrt(c["drift_fraction"] ** 2 + 0.5 * b * b)
        self.s_lost = c["no_lock_sigma_mps"]
        self.k_thrust = c["thrust_drag_n_per_mps2"]
        self.s_surface = c["surface_speed_sigma_mps"]

    def reset(self, north: float, east: float, sigma: float) -> None:
        """Start over at a known point (the launch point) with a 1-sigma of ``sigma`` per axis."""
        x = self.x
        x[0], x[1], x[2], x[3] = north, east, 0.0, 0.0
        P = self.P
        for i in range(10):
            P[i] = 0.0
        P[0] = P[2] = sigma * sigma
        P[7] = P[9] = self.s_cur0 * self.s_cur0
        self._filled = 0
        self._started = False

    # -- the outputs
    @property
    def north(self) -> float:
        return self.x[0]

    @property
    def east(self) -> float:
        return self.x[1]

    @property
    def current(self) -> tuple[float, float]:
        return self.x[2], self.x[3]

    @property
    def sigma_h(self) -> float:
        """Horizontal uncertainty, sqrt(P_nn + P_ee) (m)."""
        return math.sqrt(self.P[0] + self.P[2])

    def ellipse(self) -> tuple[float, float, float, float]:
        """The position's 1-sigma north and east (m), their correlation, and the current's 1-sigma
        per axis (m/s): what AP_NAV_COV carries."""
        P = self.P
        sn, se = math.sqrt(P[0]), math.sqrt(P[2])
        rho = P[1] / (sn * se) if sn > 0.0 and se > 0.0 else 0.0
        return sn, se, rho, math.sqrt(0.5 * (P[7] + P[9]))

    # -- the task
    def update(self, s: Sensors, now_us: int) -> None:
        dt = self.dt
        x, P = self.x, self.P
        sr, cr = math.sin(s.roll), math.cos(s.roll)
        sp, cp = math.sin(s.pitch), math.cos(s.pitch)
        psi = s.yaw + self.variation
        sy, cy = math.sin(psi), math.cos(psi)
        # the horizontal rows of R(phi, theta, psi), body -> NED
        r00, r01, r02 = cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr
        r10, r11, r12 = sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr
        lock = s.dvl_lock if s.t_dvl >= 0 else BOTTOM        # no NAV_DVL at all: NAV_VELOCITY alone
        uw = 0.0                                             # no lock: the speed the thrust holds (m/s)
        if lock != BOTTOM and lock != WATER and self.k_thrust > 0.0 and s.thrust > 0.0:
            uw = math.sqrt(s.thrust / self.k_thrust)
        qc = self.q_c * self.q_c * dt
        # the water track in NED (the whole rotation: its w counts where the hull is pitched)
        wn = r00 * s.u_water + r01 * s.v_water + r02 * s.w_water
        we = r10 * s.u_water + r11 * s.v_water + r12 * s.w_water
        if lock == BOTTOM:
            vn = r00 * s.u + r01 * s.v + r02 * s.w
            ve = r10 * s.u + r11 * s.v + r12 * s.w
            q = self.s_dvl * dt
        elif lock == WATER:
            vn, ve = wn + x[2], we + x[3]
            q = self.s_water * dt
        else:                                            # no lock of any kind: the thrust's speed, the current
            vn, ve = x[2] + uw * cp * cy, x[3] + uw * cp * sy
            q = 0.0
        # the trapezoid over the step, as the plant integrates
        x[0] += 0.5 * (self.vn + vn) * dt if self._started else vn * dt
        x[1] += 0.5 * (self.ve + ve) * dt if self._started else ve * dt
        self.vn, self.ve = vn, ve
        self.mode = lock
        if lock != BOTTOM:
            # P = F P F' with F = [[I, dt I], [0, I]]: A += dt (B + B') + dt^2 C; B += dt C
            a0, a1, a2 = P[0], P[1], P[2]
            b0, b1, b2, b3 = P[3], P[4], P[5], P[6]
            c0, c1, c2 = P[7], P[8], P[9]
            d2 = dt * dt
            P[0] = a0 + 2.0 * dt * b0 + d2 * c0
            P[1] = a1 + dt * (b1 + b2) + d2 * c1
            P[2] = a2 + 2.0 * dt * b3 + d2 * c2
            P[3], P[4], P[5], P[6] = b0 + dt * c0, b1 + dt * c1, b2 + dt * c1, b3 + dt * c2
        P[0] += q * q
        P[2] += q * q
        ks = self.k_drift * math.sqrt(vn * vn + ve * ve) * dt
        if lock != BOTTOM and lock != WATER:
            ks += (self.s_surface if uw > 0.0 else self.s_lost) * dt
        if ks > 0.0:
            P[0] += ks * (2.0 * math.sqrt(P[0]) + ks)
            P[2] += ks * (2.0 * math.sqrt(P[2]) + ks)
        P[7] += qc
        P[9] += qc
        if lock == BOTTOM and s.t_dvl >= 0:
            # bottom and water track together observe the current
            rc = self.s_dvl * self.s_dvl + self.s_water * self.s_water
            self._update(2, vn - wn - x[2], ve - we - x[3], rc, 0.0)
        self._started = True
        # this estimate, for fixes that will arrive later
        h = self._head
        self._rt[h], self._rn[h], self._re[h] = now_us, x[0], x[1]
        self._head = h + 1 if h + 1 < len(self._rt) else 0
        if self._filled < len(self._rt):
            self._filled += 1
        if s.fixes != self._fixes_seen:
            self._fixes_seen = s.fixes
            self._fix(s, now_us)

    def _fix(self, s: Sensors, now_us: int) -> None:
        zn, ze = self.origin.to_ne(s.fix_lat, s.fix_lon)
        self.take_fix(zn, ze, s.fix_sigma, s.fix_age_us, s.fix_source, now_us)

    def external_fix(self, lat: float, lon: float, sigma: float, age_us: int, source: int, now_us: int) -> bool:
        """A fix from outside the bus (the ground link's GPS_INPUT): taken as a bus fix is; False if
        the gate refused it."""
        zn, ze = self.origin.to_ne(lat, lon)
        return self.take_fix(zn, ze, sigma, age_us, source, now_us)

    def take_fix(self, zn: float, ze: float, sigma: float, age_us: int, source: int, now_us: int) -> bool:
        """The position fix (zn, ze) of 1-sigma ``sigma`` per axis, ``age_us`` old: True if taken."""
        then = now_us - age_us
        # the estimate of the fix's time: back through the ring (one entry a tick)
        pn, pe = self.x[0], self.x[1]
        n = len(self._rt)
        i = self._head - 1
        for _ in range(self._filled):
            if i < 0:
                i += n
            if self._rt[i] <= then:
                pn, pe = self._rn[i], self._re[i]
                break
            i -= 1
        sig = sigma if sigma > 0.1 else 0.1
        if self._update(0, zn - pn, ze - pe, sig * sig, self.gate):
            self.fixes_taken += 1
            self.last_fix_us = now_us
            self.last_fix_source = source
            self.last_innovation_m = math.hypot(zn - pn, ze - pe)
            return True
        self.fixes_refused += 1
        return False

    def _update(self, k0: int, y0: float, y1: float, r: float, gate: float) -> bool:
        """The measurement of states k0, k0 + 1 (0: position, 2: current) with innovation (y0, y1)
        and noise r I; refused (False) if ``gate`` > 0 and y' S^-1 y exceeds it."""
        P = self.P
        a0, a1, a2 = P[0], P[1], P[2]
        b0, b1, b2, b3 = P[3], P[4], P[5], P[6]
        c0, c1, c2 = P[7], P[8], P[9]
        # rows of P for the full state, as 4 x 4 entries P[i][j] written out: columns k0, k0+1
        if k0 == 0:
            s00, s01, s11 = a0 + r, a1, a2 + r
            # P H' (4 x 2): column 0 = P[:, 0], column 1 = P[:, 1]
            h00, h01 = a0, a1
            h10, h11 = a1, a2
            h20, h21 = b0, b2
            h30, h31 = b1, b3
        else:
            s00, s01, s11 = c0 + r, c1, c2 + r
            h00, h01 = b0, b1
            h10, h11 = b2, b3
            h20, h21 = c0, c1
            h30, h31 = c1, c2
        det = s00 * s11 - s01 * s01
        if det <= 0.0:
            return False
        i00, i01, i11 = s11 / det, -s01 / det, s00 / det
        if gate > 0.0 and y0 * (i00 * y0 + i01 * y1) + y1 * (i01 * y0 + i11 * y1) > gate:
            return False
        k = self._k
        k[0], k[1] = h00 * i00 + h01 * i01, h00 * i01 + h01 * i11
        k[2], k[3] = h10 * i00 + h11 * i01, h10 * i01 + h11 * i11
        k[4], k[5] = h20 * i00 + h21 * i01, h20 * i01 + h21 * i11
        k[6], k[7] = h30 * i00 + h31 * i01, h30 * i01 + h31 * i11
        x = self.x
        x[0] += k[0] * y0 + k[1] * y1
        x[1] += k[2] * y0 + k[3] * y1
        x[2] += k[4] * y0 + k[5] * y1
        x[3] += k[6] * y0 + k[7] * y1
        # P -= K (H P) with H P = (P H')' : entry (i, j) -= k[i,0] h[j,0] + k[i,1] h[j,1]
        P[0] = a0 - (k[0] * h00 + k[1] * h01)
        P[1] = a1 - (k[0] * h10 + k[1] * h11)
        P[2] = a2 - (k[2] * h10 + k[3] * h11)
        P[3] = b0 - (k[0] * h20 + k[1] * h21)
        P[4] = b1 - (k[0] * h30 + k[1] * h31)
        P[5] = b2 - (k[2] * h20 + k[3] * h21)
        P[6] = b3 - (k[2] * h30 + k[3] * h31)
        P[7] = c0 - (k[4] * h20 + k[5] * h21)
        P[8] = c1 - (k[4] * h30 + k[5] * h31)
        P[9] = c2 - (k[6] * h30 + k[7] * h31)
        return True
