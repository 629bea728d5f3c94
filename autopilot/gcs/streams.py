"""Telemetry: the thirteen streams (rates in mavlink.rates_hz, changed by SET_MESSAGE_INTERVAL), the
messages a station may request once (REQUEST_MESSAGE), and the autopilot's events as STATUSTEXT
(mode changes, notes, failsafes). What each message carries: docs/ground-link.md.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from pymavlink.dialects.v20 import common as mav

from autopilot import modes as M
from autopilot.gcs.mission_service import MissionService
from autopilot.gcs.nav_service import NavService
from autopilot.gcs.transport import SEVERITY_CRITICAL, SEVERITY_INFO, SEVERITY_WARNING, MavMsg, Transport
from autopilot.interfaces import GroundHost

# ArduSub's numbers where the meaning is the same, so a ground station with ArduSub's table names
# them (MAVProxy: ALT_HOLD, AUTO, SURFACE, MANUAL); 21 is ArduSub 4.5's SURFTRAK (hold a distance
# over the seabed); idle has no ArduSub counterpart.
CUSTOM_MODE = {M.IDLE: 100, M.DEPTH_HOLD: 2, M.ALTITUDE_HOLD: 21, M.MISSION: 3, M.SURFACE: 9, M.MANUAL: 19}
MODE_OF_CUSTOM = {v: k for k, v in CUSTOM_MODE.items()}
MODE_LABEL = {100: "IDLE", 2: "ALT_HOLD (depth hold)", 21: "SURFTRAK (altitude hold)", 3: "AUTO (mission)",
              9: "SURFACE", 19: "MANUAL"}
CAPABILITIES = (mav.MAV_PROTOCOL_CAPABILITY_MISSION_INT | mav.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
                | mav.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST | mav.MAV_PROTOCOL_CAPABILITY_MAVLINK2)
VBS_NAMES = ("VBS_F_KG", "VBS_A_KG", "VBS_F_SET", "VBS_A_SET", "VBS_F_L", "VBS_A_L", "VBS_F_PA", "VBS_A_PA",
             "VBS_F_PC", "VBS_A_PC", "VBS_F_WAT", "VBS_A_WAT", "VBS_F_AIR", "VBS_A_AIR")
LOG_TELL_US = 10_000_000      # flight log records dropped: said at most this often (STATUSTEXT)
SENSORS = (mav.MAV_SYS_STATUS_SENSOR_3D_GYRO | mav.MAV_SYS_STATUS_SENSOR_3D_ACCEL | mav.MAV_SYS_STATUS_SENSOR_3D_MAG
           | mav.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE | mav.MAV_SYS_STATUS_SENSOR_LASER_POSITION)


class Stream:
    __slots__ = ("name", "period_us", "next_us", "send")

    def __init__(self, name: str, rate_hz: float, send: Callable[[int], None]) -> None:
        self.name = name
        self.send = send
        self.next_us = 0
        self.set_rate(rate_hz)

    def set_rate(self, rate_hz: float) -> None:
        self.period_us = int(round(1e6 / rate_hz)) if rate_hz > 0.0 else 0

    def due(self, now_us: int) -> bool:
        return bool(self.period_us) and now_us >= self.next_us

    def fire(self, now_us: int) -> None:
        """Send the sample and schedule the next: a period on, or from now if it fell a period behind."""
        self.send(now_us)
        self.next_us = now_us + self.period_us if now_us - self.next_us >= self.period_us else \
            self.next_us + self.period_us


def _i16(x: float) -> int:
    return int(max(-32767, min(32767, round(x))))


def _pwm(x: float) -> int:
    """-1..1 -> 1000..2000 us (1500 neutral): planes as a fraction of their limit, thrust of its maximum."""
    return int(round(1500 + 500 * max(-1.0, min(1.0, x))))


class TelemetryStreams:
    """The streams, sent in the budget the link's run leaves them, and the event texts."""

    def __init__(self, ap: GroundHost, tr: Transport, mission: MissionService, rates_hz: dict,
                 nav: NavService) -> None:
        self.ap = ap
        self.tr = tr
        self.mission = mission
        self.origin = mission.origin
        self._vbs_cursor = len(VBS_NAMES)
        self._mode_seen = ap.mode_changes
        self._notes_seen = ap.notes_total
        self._last_failsafe = 0
        self._log_dropped_told = 0          # the flight log's dropped records last said (STATUSTEXT)
        self._log_told_us = -LOG_TELL_US
        self._log_error_told = False
        r = rates_hz
        self.streams = [Stream("heartbeat", r["heartbeat"], self._heartbeat),
                        Stream("sys_status", r["sys_status"], self._sys_status),
                        Stream("attitude", r["attitude"], self._attitude),
                        Stream("local_position_ned", r["local_position_ned"], self._local_position),
                        Stream("global_position_int", r["global_position_int"], self._global_position),
                        Stream("vfr_hud", r["vfr_hud"], self._vfr_hud),
                        Stream("scaled_pressure", r["scaled_pressure"], self._scaled_pressure),
                        Stream("distance_sensor", r["distance_sensor"], self._distance_sensor),
                        Stream("battery_status", r["battery_status"], self._battery_status),
                        Stream("servo_output_raw", r["servo_output_raw"], self._servo_output),
                        Stream("vbs", r["vbs"], self._vbs_start),
                        Stream("mission_current", r["mission_current"], mission.send_current),
                        Stream("estimator_status", r["estimator_status"], nav.send_status)]
        self._stream_by_msg = {mav.MAVLINK_MSG_ID_HEARTBEAT: 0, mav.MAVLINK_MSG_ID_SYS_STATUS: 1,
                               mav.MAVLINK_MSG_ID_ATTITUDE: 2, mav.MAVLINK_MSG_ID_LOCAL_POSITION_NED: 3,
                               mav.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: 4, mav.MAVLINK_MSG_ID_VFR_HUD: 5,
                               mav.MAVLINK_MSG_ID_SCALED_PRESSURE: 6, mav.MAVLINK_MSG_ID_DISTANCE_SENSOR: 7,
                               mav.MAVLINK_MSG_ID_BATTERY_STATUS: 8, mav.MAVLINK_MSG_ID_SERVO_OUTPUT_RAW: 9,
                               mav.MAVLINK_MSG_ID_NAMED_VALUE_FLOAT: 10, mav.MAVLINK_MSG_ID_MISSION_CURRENT: 11,
                               mav.MAVLINK_MSG_ID_ESTIMATOR_STATUS: 12}

    def commands(self) -> dict[int, Callable[[MavMsg], int]]:
        return {mav.MAV_CMD_SET_MESSAGE_INTERVAL: self.cmd_set_interval,
                mav.MAV_CMD_REQUEST_MESSAGE: self.cmd_request_message,
                mav.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES: self.cmd_capabilities}

    def configure(self, cfg: dict) -> None:
        r = cfg["mavlink"]["rates_hz"]
        for s in self.streams:
            s.set_rate(r[s.name])

    def send(self, now_us: int, budget: int) -> int:
        """The rest of a named-value burst, then the streams that are due; returns the budget left."""
        while budget > 0 and self._vbs_cursor < len(VBS_NAMES):
            self._vbs_one(now_us, self._vbs_cursor)
            self._vbs_cursor += 1
            budget -= 1
        for s in self.streams:
            if budget <= 0:
                break
            if s.due(now_us):
                s.fire(now_us)
                budget -= 1
        return budget

    # -- commands
    def cmd_set_interval(self, m: MavMsg) -> int:
        idx = self._stream_by_msg.get(int(m.param1))
        if idx is None:
            return mav.MAV_RESULT_DENIED
        us = float(m.param2)
        s = self.streams[idx]
        if us == -1:
            s.period_us = 0
        elif us == 0:
            s.set_rate(self.ap.cfg["mavlink"]["rates_hz"][s.name])
        elif us > 0:
            s.period_us = max(int(us), 20_000)
        else:
            return mav.MAV_RESULT_DENIED
        return mav.MAV_RESULT_ACCEPTED

    def cmd_request_message(self, m: MavMsg) -> int:
        msg_id = int(m.param1)
        if msg_id == mav.MAVLINK_MSG_ID_AUTOPILOT_VERSION:
            self.tr.reply(self.autopilot_version)
            return mav.MAV_RESULT_ACCEPTED
        idx = self._stream_by_msg.get(msg_id)
        if idx is None:
            return mav.MAV_RESULT_DENIED
        s = self.streams[idx]
        self.tr.reply(lambda: s.send(self.ap.now_us))
        return mav.MAV_RESULT_ACCEPTED

    def cmd_capabilities(self, m: MavMsg) -> int:
        self.tr.reply(self.autopilot_version)
        return mav.MAV_RESULT_ACCEPTED

    def autopilot_version(self) -> None:
        self.tr.mav.autopilot_version_send(CAPABILITIES, 0x00010000, 0, 0, 0, b"\0" * 8, b"\0" * 8, b"\0" * 8, 0, 0,
                                           self.tr.sysid)

    # -- events -> STATUSTEXT
    def report_events(self) -> None:
        ap = self.ap
        tr = self.tr
        n = ap.mode_changes
        if n != self._mode_seen:
            new = min(n - self._mode_seen, len(ap.mode_log))
            for k in range(new, 0, -1):
                _, old, to, reason = ap.mode_log[-k]
                tr.text(SEVERITY_INFO, f"mode {to} ({reason})")
            self._mode_seen = n
        n = ap.notes_total
        if n != self._notes_seen:
            new = min(n - self._notes_seen, len(ap.notes))
            for k in range(new, 0, -1):
                tr.text(SEVERITY_WARNING, ap.notes[-k][1])
            self._notes_seen = n
        if ap.failsafe != self._last_failsafe:
            if ap.failsafe:
                tr.text(SEVERITY_CRITICAL, f"FAILSAFE {ap.failsafe}")
            else:
                tr.text(SEVERITY_INFO, "failsafe cleared")
            self._last_failsafe = ap.failsafe
        log = ap.flight_log
        if log is not None:
            d = log.dropped
            if d > self._log_dropped_told and ap.now_us - self._log_told_us >= LOG_TELL_US:
                tr.text(SEVERITY_WARNING, f"log: {d - self._log_dropped_told} records dropped ({d} in all)")
                self._log_dropped_told = d
                self._log_told_us = ap.now_us
            if log.w.write_error is not None and not self._log_error_told:
                tr.text(SEVERITY_CRITICAL, f"log not written: {log.w.write_error.strerror or log.w.write_error}"[:50])
                self._log_error_told = True

    # -- the streams
    def _boot_ms(self) -> int:
        return (self.ap.now_us // 1000) & 0xFFFFFFFF

    def _heartbeat(self, now_us: int) -> None:
        ap = self.ap
        base = mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | mav.MAV_MODE_FLAG_STABILIZE_ENABLED
        if ap.armed:
            base |= mav.MAV_MODE_FLAG_SAFETY_ARMED
        if ap.mode.number == M.MISSION:
            base |= mav.MAV_MODE_FLAG_AUTO_ENABLED
        if ap.mode.number in (M.DEPTH_HOLD, M.ALTITUDE_HOLD):
            base |= mav.MAV_MODE_FLAG_GUIDED_ENABLED
        if ap.failsafe or ap.faults:
            state = mav.MAV_STATE_CRITICAL
        elif ap.sensors.t_depth < 0:
            state = mav.MAV_STATE_BOOT
        elif ap.armed:
            state = mav.MAV_STATE_ACTIVE
        else:
            state = mav.MAV_STATE_STANDBY
        self.tr.mav.heartbeat_send(mav.MAV_TYPE_SUBMARINE, mav.MAV_AUTOPILOT_GENERIC, base,
                                CUSTOM_MODE[ap.mode.number], state)

    def _sys_status(self, now_us: int) -> None:
        ap = self.ap
        s = ap.sensors
        health = SENSORS
        if ap.faults & 1:
            health &= ~(mav.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE | mav.MAV_SYS_STATUS_SENSOR_3D_GYRO)
        if not s.altitude_valid:
            health &= ~mav.MAV_SYS_STATUS_SENSOR_LASER_POSITION
        load = min(int(ap.scheduler.load * 1000), 1000)
        errors = min(s.bad_frames, 0xFFFF)
        # errors_count1: the flight log's records dropped (its ring full: the disk not keeping up)
        dropped = min(ap.flight_log.dropped, 0xFFFF) if ap.flight_log is not None else 0
        self.tr.mav.sys_status_send(SENSORS, SENSORS, health, load, 0xFFFF, -1, int(max(0, min(100, s.battery))),
                                 0, errors, dropped, 0, 0, 0)

    def _attitude(self, now_us: int) -> None:
        s = self.ap.sensors
        self.tr.mav.attitude_send(self._boot_ms(), s.roll, s.pitch, s.yaw, s.p, s.q, s.r)

    def _ned_velocity(self) -> tuple[float, float, float]:
        s = self.ap.sensors
        cr, sr = math.cos(s.roll), math.sin(s.roll)
        cp, sp = math.cos(s.pitch), math.sin(s.pitch)
        cy, sy = math.cos(s.yaw), math.sin(s.yaw)
        u, v, w = s.u, s.v, s.w
        vn = cy * cp * u + (cy * sp * sr - sy * cr) * v + (cy * sp * cr + sy * sr) * w
        ve = sy * cp * u + (sy * sp * sr + cy * cr) * v + (sy * sp * cr - cy * sr) * w
        vd = -sp * u + cp * sr * v + cp * cr * w
        return vn, ve, vd

    def _local_position(self, now_us: int) -> None:
        s = self.ap.sensors
        vn, ve, vd = self._ned_velocity()
        nav = self.ap.nav                      # the estimate: no vehicle knows its true position
        self.tr.mav.local_position_ned_send(self._boot_ms(), nav.north, nav.east, s.depth, vn, ve, vd)

    def _global_position(self, now_us: int) -> None:
        s = self.ap.sensors
        lat, lon = self.origin.to_latlon(self.ap.nav.north, self.ap.nav.east)
        vn, ve, vd = self._ned_velocity()
        alt_mm = int(-s.depth * 1000)
        hdg = int(round(math.degrees(s.yaw) % 360.0 * 100)) % 36000
        self.tr.mav.global_position_int_send(self._boot_ms(), int(round(lat * 1e7)), int(round(lon * 1e7)), alt_mm,
                                          alt_mm, _i16(vn * 100), _i16(ve * 100), _i16(vd * 100), hdg)

    def _vfr_hud(self, now_us: int) -> None:
        ap = self.ap
        s = ap.sensors
        tmax = ap.cfg["thrust"]["max"]
        throttle = int(max(0.0, min(100.0, 100.0 * ap.act.thrust / tmax))) if tmax > 0 else 0
        heading = int(math.degrees(s.yaw) % 360.0)
        self.tr.mav.vfr_hud_send(s.u, math.hypot(s.u, s.v), heading, throttle, -s.depth, -s.z_rate)

    def _scaled_pressure(self, now_us: int) -> None:
        s = self.ap.sensors
        self.tr.mav.scaled_pressure_send(self._boot_ms(), s.pressure / 100.0, 0.0, 0, 0)

    def _distance_sensor(self, now_us: int) -> None:
        s = self.ap.sensors
        max_cm = 20000
        d = int(round(s.altitude_range * 100)) if s.altitude_valid else max_cm + 1
        self.tr.mav.distance_sensor_send(self._boot_ms(), 50, max_cm, min(max(d, 0), 0xFFFF),
                                      mav.MAV_DISTANCE_SENSOR_ULTRASOUND, 0, mav.MAV_SENSOR_ROTATION_PITCH_270, 0)

    def _battery_status(self, now_us: int) -> None:
        s = self.ap.sensors
        volts = [0xFFFF] * 10
        hj = int(min(s.energy_used / 100.0, 2**31 - 1))
        self.tr.mav.battery_status_send(0, mav.MAV_BATTERY_FUNCTION_ALL, mav.MAV_BATTERY_TYPE_LION, 0x7FFF, volts, -1,
                                     -1, hj, int(max(0, min(100, s.battery))))

    def _servo_output(self, now_us: int) -> None:
        ap = self.ap
        lim = ap.ctl.fin_limit
        f = ap.act.fin
        pwm = [_pwm(f[i] / lim) for i in range(6)]
        tmax = ap.cfg["thrust"]["max"]
        pwm.append(_pwm(ap.act.thrust / tmax if tmax > 0 else 0.0))
        self.tr.mav.servo_output_raw_send(now_us & 0xFFFFFFFF, 0, *pwm, 0)

    def _vbs_start(self, now_us: int) -> None:
        self._vbs_one(now_us, 0)
        self._vbs_cursor = 1

    def _vbs_one(self, now_us: int, k: int) -> None:
        ap = self.ap
        s = ap.sensors
        i = k & 1
        tank = ap.vbs.tanks[i]
        q = k >> 1
        if q == 0:
            v = tank.mass
        elif q == 1:
            v = tank.mass_set
        elif q == 2:
            v = s.tank_water[i] * 1000.0
        elif q == 3:
            v = s.tank_p_air[i] / 1000.0
        elif q == 4:
            v = s.tank_p_charge[i] / 1000.0
        elif q == 5:
            v = float(tank.water)
        else:
            v = float(tank.air.state)
        self.tr.mav.named_value_float_send(self._boot_ms(), VBS_NAMES[k].encode("ascii"), v)
