"""The navigation on the ground link: the estimator's health (ESTIMATOR_STATUS) and position fixes
from outside (GPS_INPUT, the convention an underwater GPS uses with ArduSub).

A position fix steers the vehicle: whoever can send one can take it anywhere. A GPS_INPUT is taken
only when the link is signed, the message carries a verified signature and it comes from one of
``mavlink.gcs_system_ids``; anything else is refused and counted (``gps_input_refused``), and a
fix the navigation filter's gate refuses counts there too (``gps_input_gated``).
"""

from __future__ import annotations

from pymavlink.dialects.v20 import common as mav

from autopilot.gcs.transport import MavMsg, Transport
from autopilot.interfaces import GroundHost

SOURCE_EXTERNAL = 3            # Navigator.last_fix_source of a GPS_INPUT (bus fixes: 1 GPS, 2 USBL)
UERE_M = 2.5                   # m per unit of HDOP, where a GPS_INPUT gives no horizontal accuracy
# the filter's mode (NAV_DVL lock) -> what ESTIMATOR_STATUS may claim of the velocity
_VELOCITY = (0, mav.ESTIMATOR_VELOCITY_HORIZ, mav.ESTIMATOR_VELOCITY_HORIZ)


class NavService:
    """ESTIMATOR_STATUS (a stream) and GPS_INPUT."""

    def __init__(self, ap: GroundHost, tr: Transport, stats: dict[str, int]) -> None:
        self.ap = ap
        self.tr = tr
        self.stats = stats
        stats.update(gps_input=0, gps_input_refused=0, gps_input_gated=0)

    def messages(self) -> dict:
        return {"GPS_INPUT": self._gps_input}

    def send_status(self, now_us: int) -> None:
        """ESTIMATOR_STATUS: the horizontal accuracy is the filter's sigma_h; its ratio is sigma_h over
        the navigation failsafe's limit (above 1: the failsafe's condition), as a test ratio is."""
        ap = self.ap
        nav, s = ap.nav, ap.sensors
        limit = ap.cfg["failsafe"]["nav"]["sigma_max_m"]
        sig = nav.sigma_h
        ratio = sig / limit if limit > 0.0 else 0.0
        flags = mav.ESTIMATOR_ATTITUDE if s.attitude_ok else 0
        flags |= _VELOCITY[nav.mode] if 0 <= nav.mode < 3 else 0
        if ratio <= 1.0:
            flags |= mav.ESTIMATOR_POS_HORIZ_REL | mav.ESTIMATOR_POS_HORIZ_ABS | mav.ESTIMATOR_PRED_POS_HORIZ_REL \
                | mav.ESTIMATOR_PRED_POS_HORIZ_ABS
        if s.depth_ok:
            flags |= mav.ESTIMATOR_POS_VERT_ABS
        if nav.mode == 0:
            flags |= mav.ESTIMATOR_CONST_POS_MODE        # no DVL lock of any kind: coasting
        if nav.fixes_refused:
            flags |= mav.ESTIMATOR_GPS_GLITCH
        self.tr.mav.estimator_status_send(now_us, flags, 0.0, ratio, 0.0, 0.0, 0.0, 0.0, sig, 0.1)

    def _gps_input(self, m: MavMsg) -> None:
        tr = self.tr
        if not (tr.signing and m.get_signed()) or not tr.authorised(m):
            self.stats["gps_input_refused"] += 1
            return
        if m.fix_type < 3:                       # 3: a 3D fix (0-1 none, 2 a 2D fix)
            self.stats["gps_input_refused"] += 1
            return
        ig = m.ignore_flags
        if not ig & mav.GPS_INPUT_IGNORE_FLAG_HORIZONTAL_ACCURACY and m.horiz_accuracy > 0.0:
            sigma = m.horiz_accuracy
        elif not ig & mav.GPS_INPUT_IGNORE_FLAG_HDOP and m.hdop > 0.0:
            sigma = m.hdop * UERE_M
        else:
            self.stats["gps_input_refused"] += 1    # a fix that says nothing of its accuracy
            return
        ap = self.ap
        if ap.external_fix(m.lat * 1e-7, m.lon * 1e-7, sigma, 0, SOURCE_EXTERNAL):
            self.stats["gps_input"] += 1
        else:
            self.stats["gps_input_gated"] += 1
