"""The ground link against a pymavlink ground station on loopback, the autopilot and plant in one
process in lockstep: telemetry, parameters, missions, commands, signing and who may command."""

import math
import os

import pytest
from pymavlink import mavutil
from pymavlink.dialects.v20 import common as mav

from autopilot.gcs.link import CUSTOM_MODE, VBS_NAMES, read_signing_key
from autopilot.gcs.params import ParamTable
from autopilot.modes import ALTITUDE_HOLD, DEPTH_HOLD, IDLE, MANUAL, MISSION, SURFACE
from configs import ConfigError

LAT0, LON0, R = 17.0, -162.0, 6371000.0


def latlon(n, e):
    return (int(round((LAT0 + math.degrees(n / R)) * 1e7)),
            int(round((LON0 + math.degrees(e / (R * math.cos(math.radians(LAT0))))) * 1e7)))


# ------------------------------------------------------------------ telemetry
def test_streams_at_their_rates_and_what_they_say(session):
    s = session(depth=20.0)
    s.inbox.clear()
    s.run(10.0)
    rates = s.ap.cfg["mavlink"]["rates_hz"]
    count = {}
    for m in s.inbox:
        count[m.get_type()] = count.get(m.get_type(), 0) + 1
    for name, msg in (("heartbeat", "HEARTBEAT"), ("sys_status", "SYS_STATUS"), ("attitude", "ATTITUDE"),
                      ("local_position_ned", "LOCAL_POSITION_NED"), ("global_position_int", "GLOBAL_POSITION_INT"),
                      ("vfr_hud", "VFR_HUD"), ("scaled_pressure", "SCALED_PRESSURE"),
                      ("distance_sensor", "DISTANCE_SENSOR"), ("battery_status", "BATTERY_STATUS"),
                      ("servo_output_raw", "SERVO_OUTPUT_RAW"), ("mission_current", "MISSION_CURRENT")):
        assert abs(count.get(msg, 0) - rates[name] * 10.0) <= 1, (msg, count.get(msg))
    assert count["NAMED_VALUE_FLOAT"] == pytest.approx(len(VBS_NAMES) * rates["vbs"] * 10.0, abs=len(VBS_NAMES))
    hb = s.take("HEARTBEAT")[-1]
    assert hb.type == mav.MAV_TYPE_SUBMARINE and hb.autopilot == mav.MAV_AUTOPILOT_GENERIC
    assert hb.custom_mode == CUSTOM_MODE[DEPTH_HOLD] and mavutil.mode_string_v10(hb) == "ALT_HOLD"
    assert hb.base_mode & mav.MAV_MODE_FLAG_SAFETY_ARMED and hb.system_status == mav.MAV_STATE_ACTIVE
    sen = s.ap.sensors
    gp = s.take("GLOBAL_POSITION_INT")[-1]
    assert gp.relative_alt == pytest.approx(-sen.depth * 1000, abs=100)
    nav = s.ap.nav                       # the autopilot's estimate: it has no true position
    assert gp.lat == pytest.approx(latlon(nav.north, nav.east)[0], abs=20)
    assert nav.north == pytest.approx(s.loop.plant.pos[0], abs=1.0)      # 10 s of dead reckoning at 1.5 m/s
    lp = s.take("LOCAL_POSITION_NED")[-1]
    assert lp.z == pytest.approx(sen.depth, abs=0.1) and lp.vx == pytest.approx(1.5, abs=0.1)
    assert lp.x == pytest.approx(nav.north, abs=0.5)
    sp = s.take("SCALED_PRESSURE")[-1]
    assert sp.press_abs == pytest.approx(sen.pressure / 100.0, rel=1e-3)
    ds = s.take("DISTANCE_SENSOR")[-1]
    assert ds.orientation == mav.MAV_SENSOR_ROTATION_PITCH_270
    bat = s.take("BATTERY_STATUS")
    assert bat[-1].energy_consumed > bat[0].energy_consumed >= 0           # hJ, from POWER_STATE
    assert bat[-1].energy_consumed == pytest.approx(sen.energy_used / 100.0, abs=20)
    names = {m.name for m in s.take("NAMED_VALUE_FLOAT")}
    assert names == set(VBS_NAMES)
    hud = s.take("VFR_HUD")[-1]
    assert hud.alt == pytest.approx(-sen.depth, abs=0.1) and hud.throttle > 0
    so = s.take("SERVO_OUTPUT_RAW")[-1]
    assert all(1000 <= getattr(so, f"servo{i}_raw") <= 2000 for i in range(1, 8))


def test_mode_changes_and_failsafe_reach_the_ground_station(session):
    s = session()
    s.inbox.clear()
    s.ap.hold_depth(25.0)          # same mode: no change
    s.ap.set_mode(SURFACE, "test")
    s.run(1.0)
    assert any(t == "mode surface (test)" for t in s.texts())
    s.ap.failsafe = 1
    s.run(1.2)
    assert "FAILSAFE 1" in s.texts()
    assert s.take("HEARTBEAT")[-1].system_status == mav.MAV_STATE_CRITICAL


def test_link_task_sends_no_more_than_its_cap_per_run(session):
    s = session()
    link = s.link
    link.params._param_cursor = 0                      # a parameter list pending, and every stream due
    for st in link.streams:
        st.next_us = 0
    tx = link.stats["tx"]
    link.run(s.ap.now_us + 10_000_000)
    assert link.stats["tx"] - tx == s.ap.cfg["mavlink"]["max_sends_per_tick"]
    # the telemetry task is the last of the table: the outputs of a tick are out before it runs
    order = [t.name for t in s.ap.scheduler.tasks]
    assert order[-1] == "telemetry" and order.index("output") < order.index("telemetry")


# ------------------------------------------------------------------ parameters
def test_parameter_list_has_every_parameter(session):
    s = session()
    s.inbox.clear()
    s.gcs.mav.param_request_list_send(1, 1)
    s.run(2.0)
    got = {m.param_id: m for m in s.take("PARAM_VALUE")}
    table = ParamTable()
    assert set(got) == {p.name for p in table.params}
    assert all(m.param_count == len(table) for m in got.values())
    assert got["DEPTH_KP"].param_value == 4.0 and got["DEPTH_KP"].param_type == mav.MAV_PARAM_TYPE_REAL32
    assert got["VBS_STRATEGY"].param_type == mav.MAV_PARAM_TYPE_INT32
    s.gcs.mav.param_request_read_send(1, 1, b"HDG_KP", -1)
    assert s.wait_for("PARAM_VALUE", param_id="HDG_KP").param_value == 3.0


def test_parameter_set_lands_between_ticks_and_is_persisted(session, tmp_path):
    pf = tmp_path / "params.yaml"
    s = session(param_file=str(pf))
    kp0 = s.ap.ctl.depth_pid.kp
    s.gcs.mav.param_set_send(1, 1, b"DEPTH_KP", 4.5, mav.MAV_PARAM_TYPE_REAL32)
    # handled in a telemetry task run: not yet applied inside that tick
    link = s.link
    for _ in range(100):
        link.run(s.ap.now_us)
        if link.params._pending_params:
            break
    assert link.params._pending_params and s.ap.ctl.depth_pid.kp == kp0
    s.run(0.1)
    assert s.ap.ctl.depth_pid.kp == pytest.approx(4.5 * math.pi / 180)
    assert s.ap.cfg["depth"]["kp_deg_per_m"] == 4.5
    assert s.wait_for("PARAM_VALUE", param_id="DEPTH_KP").param_value == 4.5
    text = pf.read_text()
    assert "DEPTH_KP: 4.5\n" in text and not list(tmp_path.glob(".params.yaml.*"))   # no temporary left
    # the next start loads it
    table = ParamTable()
    from autopilot.core import load_config

    assert table.load_file(pf, load_config())["depth"]["kp_deg_per_m"] == 4.5


def test_parameter_set_out_of_range_is_refused_with_the_unchanged_value(session):
    s = session()
    s.gcs.mav.param_set_send(1, 1, b"THR_MAX", 1e6, mav.MAV_PARAM_TYPE_REAL32)
    m = s.wait_for("PARAM_VALUE", param_id="THR_MAX")
    assert m.param_value == 400.0 and s.ap.cfg["thrust"]["max"] == 400.0
    assert any("THR_MAX: 1e+06 outside [1, 20000]" in t for t in s.texts())
    # a cross-key rule: the hit radius may not exceed the close-enough radius
    s.gcs.mav.param_set_send(1, 1, b"WP_HIT_L", 10.0, mav.MAV_PARAM_TYPE_REAL32)
    m = s.wait_for("PARAM_VALUE", param_id="WP_HIT_L")
    assert m.param_value == 2.0 and s.ap.waypoints.r0 == pytest.approx(14.8)
    assert any("WP_HIT_L refused" in t for t in s.texts())
    assert s.link.stats["param_refused"] == 2


def test_text_choice_parameter_switches_the_vbs_strategy(session):
    s = session()
    table = ParamTable()
    prm = table.lookup("VBS_STRATEGY")
    s.gcs.mav.param_set_send(1, 1, b"VBS_STRATEGY", float(prm.choices.index("guard")), mav.MAV_PARAM_TYPE_INT32)
    s.wait_for("PARAM_VALUE", param_id="VBS_STRATEGY")
    assert s.ap.vbs.strategy == "guard"
    s.gcs.mav.param_set_send(1, 1, b"VBS_STRATEGY", 2.5, mav.MAV_PARAM_TYPE_INT32)
    assert s.wait_for("PARAM_VALUE", param_id="VBS_STRATEGY").param_value == prm.choices.index("guard")
    assert any("not a whole number" in t for t in s.texts())


def test_stream_rate_parameter_changes_the_stream(session):
    s = session()
    s.gcs.mav.param_set_send(1, 1, b"SR_ATTITUDE", 1.0, mav.MAV_PARAM_TYPE_REAL32)
    s.wait_for("PARAM_VALUE", param_id="SR_ATTITUDE")
    s.inbox.clear()
    s.run(5.0)
    assert abs(len(s.take("ATTITUDE")) - 5) <= 1


# ------------------------------------------------------------------ missions
def upload(s, items, sysid_ok=True):
    """The ground-station side of the upload: MISSION_COUNT, answer each request, return the ACK."""
    s.inbox.clear()
    s.gcs.mav.mission_count_send(1, 1, len(items), 0)
    for _ in range(len(items) + 1):
        got = None
        for _ in range(50):
            s.run(0.02)
            req = s.take("MISSION_REQUEST_INT")
            ack = s.take("MISSION_ACK")
            if ack:
                return ack[0]
            if req:
                got = req[-1]
                break
        assert got is not None, "the vehicle stopped requesting items"
        f, cmd, p2, n, e, z = items[got.seq]
        x, y = latlon(n, e)
        s.gcs.mav.mission_item_int_send(1, 1, got.seq, f, cmd, 0, 1, 0, p2, 0, 0, x, y, z, 0)
    return s.wait_for("MISSION_ACK")


WP = mav.MAV_CMD_NAV_WAYPOINT
REL = mav.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT
TERRAIN = mav.MAV_FRAME_GLOBAL_TERRAIN_ALT_INT


@pytest.mark.slow
def test_mission_upload_download_set_current_and_reached(session):
    s = session(depth=20.0, speed=2.0)
    items = [(mav.MAV_FRAME_MISSION, mav.MAV_CMD_DO_CHANGE_SPEED, 2.0, 0, 0, 0),
             (REL, WP, 0, 60.0, 0.0, -20.0), (REL, WP, 0, 120.0, 0.0, -22.0), (TERRAIN, WP, 0, 180.0, 0.0, 15.0)]
    ack = upload(s, items)
    assert ack.type == mav.MAV_MISSION_ACCEPTED
    wps = s.ap.mission_items
    assert [(round(w.north), round(w.east), w.kind, w.value, w.speed) for w in wps] == [
        (60, 0, 0, 20.0, 2.0), (120, 0, 0, 22.0, 2.0), (180, 0, 1, 15.0, 2.0)]
    # download returns what was uploaded
    s.inbox.clear()
    s.gcs.mav.mission_request_list_send(1, 1, 0)
    assert s.wait_for("MISSION_COUNT").count == 4
    for seq in range(4):
        s.gcs.mav.mission_request_int_send(1, 1, seq, 0)
        it = s.wait_for("MISSION_ITEM_INT", seq=seq)
        f, cmd, p2, n, e, z = items[seq]
        assert (it.frame, it.command, it.z) == (f, cmd, z)
        if cmd == WP:
            assert (it.x, it.y) == latlon(n, e)
    s.gcs.mav.mission_ack_send(1, 1, 0, 0)
    # start it (MISSION_START), fly it: every item reached, with its MAVLink sequence number
    s.gcs.mav.command_long_send(1, 1, mav.MAV_CMD_MISSION_START, 0, 0, 0, 0, 0, 0, 0, 0)
    assert s.wait_for("COMMAND_ACK", command=mav.MAV_CMD_MISSION_START).result == mav.MAV_RESULT_ACCEPTED
    assert s.ap.mode.number == MISSION
    s.run(120.0)
    assert [m.seq for m in s.take("MISSION_ITEM_REACHED")] == [1, 2, 3]
    assert s.ap.mode.number == SURFACE               # mission done: its end action (mission_end.action)
    # set current: back to item 2 and start again from there
    s.inbox.clear()
    s.gcs.mav.mission_set_current_send(1, 1, 2)
    assert s.wait_for("MISSION_CURRENT").seq == 2
    s.gcs.mav.command_long_send(1, 1, mav.MAV_CMD_DO_SET_MODE, 0, mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
                                CUSTOM_MODE[MISSION], 0, 0, 0, 0, 0)
    s.wait_for("COMMAND_ACK", command=mav.MAV_CMD_DO_SET_MODE)
    assert s.ap.waypoints.index == 1
    s.run(1.0)
    assert s.ap.mode.number == MISSION and s.ap.waypoints.index == 1    # flying to it, from where it is
    # clear
    s.gcs.mav.mission_clear_all_send(1, 1, 0)
    assert s.wait_for("MISSION_ACK").type == mav.MAV_MISSION_ACCEPTED
    assert s.ap.mission_items == [] and s.ap.mode.number == DEPTH_HOLD
    s.gcs.mav.mission_request_list_send(1, 1, 0)
    assert s.wait_for("MISSION_COUNT").count == 0


@pytest.mark.parametrize("item, result, text", [
    ((REL, WP, 0, 60.0, 0.0, -7000.0), mav.MAV_MISSION_INVALID_PARAM7, "beyond the limit 6000"),
    ((REL, WP, 0, 60.0, 0.0, 5.0), mav.MAV_MISSION_INVALID_PARAM7, "shallower than"),
    ((TERRAIN, WP, 0, 60.0, 0.0, 1.0), mav.MAV_MISSION_INVALID_PARAM7, "below the floor 3"),
    ((mav.MAV_FRAME_LOCAL_NED, WP, 0, 60.0, 0.0, 10.0), mav.MAV_MISSION_UNSUPPORTED_FRAME, "frame 1 unsupported"),
    ((REL, mav.MAV_CMD_NAV_LAND, 0, 60.0, 0.0, -10.0), mav.MAV_MISSION_UNSUPPORTED, "command 21 unsupported"),
    ((REL, WP, 0, 200_000.0, 0.0, -10.0), mav.MAV_MISSION_INVALID_PARAM5_X, "km from the origin"),
])
def test_mission_is_validated_before_it_is_accepted(session, item, result, text):
    s = session()
    ack = upload(s, [(REL, WP, 0, 60.0, 0.0, -20.0), item])
    assert ack.type == result
    assert any(text in t for t in s.texts()), text
    assert s.ap.mission_items == [] and s.link.mission.raw == []


def test_mission_too_long_and_other_types(session):
    s = session()
    s.gcs.mav.mission_count_send(1, 1, 1000, 0)
    assert s.wait_for("MISSION_ACK").type == mav.MAV_MISSION_NO_SPACE
    s.gcs.mav.mission_count_send(1, 1, 3, mav.MAV_MISSION_TYPE_FENCE)
    assert s.wait_for("MISSION_ACK").type == mav.MAV_MISSION_UNSUPPORTED


# ------------------------------------------------------------------ commands
def cmd(s, command, *params):
    p = list(params) + [0.0] * (7 - len(params))
    s.gcs.mav.command_long_send(1, 1, command, 0, *p)
    return s.wait_for("COMMAND_ACK", command=command).result


def test_arm_disarm_and_modes(session):
    s = session(depth=20.0)
    assert cmd(s, mav.MAV_CMD_COMPONENT_ARM_DISARM, 0) == mav.MAV_RESULT_ACCEPTED
    s.run(1.0)
    assert not s.ap.armed and s.ap.act.thrust == 0.0 and all(f == 0.0 for f in s.ap.act.fin)
    hb = s.take("HEARTBEAT")[-1]
    assert not hb.base_mode & mav.MAV_MODE_FLAG_SAFETY_ARMED and hb.system_status == mav.MAV_STATE_STANDBY
    assert cmd(s, mav.MAV_CMD_COMPONENT_ARM_DISARM, 1) == mav.MAV_RESULT_ACCEPTED
    s.run(1.0)
    assert s.ap.armed and s.ap.act.thrust > 0.0
    flag = mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
    for number in (SURFACE, MANUAL, IDLE, DEPTH_HOLD, ALTITUDE_HOLD):
        assert cmd(s, mav.MAV_CMD_DO_SET_MODE, flag, CUSTOM_MODE[number]) == mav.MAV_RESULT_ACCEPTED
        assert s.ap.mode.number == number
    assert cmd(s, mav.MAV_CMD_DO_SET_MODE, flag, 77) == mav.MAV_RESULT_DENIED
    assert cmd(s, mav.MAV_CMD_DO_SET_MODE, flag, CUSTOM_MODE[MISSION]) == mav.MAV_RESULT_DENIED   # no mission
    assert any("no mission to start" in t for t in s.texts())
    # the SET_MODE message (older ground stations)
    s.gcs.mav.set_mode_send(1, flag, CUSTOM_MODE[SURFACE])
    s.run(0.2)
    assert s.ap.mode.number == SURFACE


def test_depth_and_altitude_set_points(session):
    s = session(depth=20.0)
    assert cmd(s, mav.MAV_CMD_DO_CHANGE_ALTITUDE, -30.0, mav.MAV_FRAME_GLOBAL_RELATIVE_ALT) == mav.MAV_RESULT_ACCEPTED
    assert s.ap.mode.number == DEPTH_HOLD and s.ap.depth_mode.depth == 30.0
    assert cmd(s, mav.MAV_CMD_DO_CHANGE_ALTITUDE, 12.0, mav.MAV_FRAME_GLOBAL_TERRAIN_ALT) == mav.MAV_RESULT_ACCEPTED
    assert s.ap.mode.number == ALTITUDE_HOLD and s.ap.altitude_mode.altitude == 12.0
    assert cmd(s, mav.MAV_CMD_DO_CHANGE_ALTITUDE, -7000.0, mav.MAV_FRAME_GLOBAL) == mav.MAV_RESULT_DENIED
    assert cmd(s, mav.MAV_CMD_DO_CHANGE_ALTITUDE, 1.0, mav.MAV_FRAME_GLOBAL_TERRAIN_ALT) == mav.MAV_RESULT_DENIED
    assert cmd(s, mav.MAV_CMD_DO_CHANGE_SPEED, 0, 1.2) == mav.MAV_RESULT_ACCEPTED
    assert s.ap.altitude_mode.speed == pytest.approx(1.2)      # float32 on the wire
    assert cmd(s, mav.MAV_CMD_NAV_LAND) == mav.MAV_RESULT_UNSUPPORTED
    assert cmd(s, mav.MAV_CMD_REQUEST_MESSAGE, mav.MAVLINK_MSG_ID_AUTOPILOT_VERSION) == mav.MAV_RESULT_ACCEPTED
    v = s.wait_for("AUTOPILOT_VERSION")
    assert v.capabilities & mav.MAV_PROTOCOL_CAPABILITY_MISSION_INT
    assert v.capabilities & mav.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST


def test_only_configured_ground_stations_may_command(session):
    s = session(gcs_sysid=42)
    assert cmd(s, mav.MAV_CMD_COMPONENT_ARM_DISARM, 0) == mav.MAV_RESULT_DENIED
    assert s.ap.armed
    s.gcs.mav.param_set_send(1, 1, b"DEPTH_KP", 9.0, mav.MAV_PARAM_TYPE_REAL32)
    assert s.wait_for("PARAM_VALUE", param_id="DEPTH_KP").param_value == 4.0
    assert upload(s, [(REL, WP, 0, 60.0, 0.0, -20.0)]).type == mav.MAV_MISSION_DENIED
    assert s.link.stats["denied_sysid"] >= 3
    # reading is allowed: telemetry and the parameter list are not commands
    s.gcs.mav.param_request_read_send(1, 1, b"DEPTH_KP", -1)
    assert s.wait_for("PARAM_VALUE", param_id="DEPTH_KP").param_value == 4.0


def test_commands_for_another_vehicle_are_ignored(session):
    s = session()
    s.gcs.mav.command_long_send(7, 1, mav.MAV_CMD_COMPONENT_ARM_DISARM, 0, 0, 0, 0, 0, 0, 0, 0)
    s.run(1.0)
    assert not s.take("COMMAND_ACK") and s.ap.armed


# ------------------------------------------------------------------ signing
def key_file(tmp_path, text, mode=0o600):
    p = tmp_path / "key"
    p.write_text(text)
    os.chmod(p, mode)
    return str(p)


def test_signing_key_file_rules(tmp_path):
    assert len(read_signing_key(key_file(tmp_path, "a passphrase\n"))) == 32
    hexkey = "ab" * 32
    assert read_signing_key(key_file(tmp_path, hexkey)) == bytes.fromhex(hexkey)
    with pytest.raises(ConfigError, match=r"mode 0644 lets others read"):
        read_signing_key(key_file(tmp_path, "x", 0o644))
    with pytest.raises(ConfigError, match="cannot read the key file"):
        read_signing_key(str(tmp_path / "missing"))


def test_signed_link_rejects_unsigned_and_wrongly_signed_commands(session, tmp_path):
    key = read_signing_key(key_file(tmp_path, "sea trial key"))
    s = session(key=key)
    # unsigned: no answer, counted
    s.gcs.mav.command_long_send(1, 1, mav.MAV_CMD_COMPONENT_ARM_DISARM, 0, 0, 0, 0, 0, 0, 0, 0)
    s.run(1.0)
    assert not s.take("COMMAND_ACK") and s.ap.armed
    assert s.link.stats["rejected_signature"] >= 1
    # signed with another key: the same
    s.gcs.setup_signing(b"\x01" * 32, sign_outgoing=True)
    s.gcs.mav.command_long_send(1, 1, mav.MAV_CMD_COMPONENT_ARM_DISARM, 0, 0, 0, 0, 0, 0, 0, 0)
    s.run(1.0)
    assert not s.take("COMMAND_ACK") and s.ap.armed
    s.gcs.mav.param_set_send(1, 1, b"DEPTH_KP", 9.0, mav.MAV_PARAM_TYPE_REAL32)
    s.run(1.0)
    assert s.ap.cfg["depth"]["kp_deg_per_m"] == 4.0
    # signed with the key: accepted; the vehicle signs what it sends
    s.gcs.setup_signing(key, sign_outgoing=True)
    assert cmd(s, mav.MAV_CMD_COMPONENT_ARM_DISARM, 0) == mav.MAV_RESULT_ACCEPTED
    assert not s.ap.armed
    assert s.gcs.mav.signing.goodsig_count > 0


def test_autopilot_refuses_a_world_readable_key_file(tmp_path):
    import subprocess
    import sys

    k = key_file(tmp_path, "secret", 0o644)
    r = subprocess.run([sys.executable, "-m", "autopilot", "run", "--bus", "virtual:keytest", "--gcs",
                        "udpout:127.0.0.1:9", "--signing-key", k, "--steps", "1"], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 2
    assert "lets others read or change the key" in r.stderr and k in r.stderr


@pytest.mark.slow
def test_sil_run_in_real_time_streams_to_a_ground_station(tmp_path):
    """``sil run SCENARIO --realtime --gcs udpout:...``: the station hears the vehicle at the
    configured rates of wall-clock time."""
    import sys
    from pathlib import Path

    import yaml

    from tests.station import listen_while

    root = Path(__file__).resolve().parents[2]
    sc = yaml.safe_load((root / "configs/scenarios/gcs_mission.yaml").read_text())
    sc["duration_s"] = 6.0
    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump(sc))
    code, out, got = listen_while(lambda port: [sys.executable, "-m", "sil", "run", str(path), "--realtime", "--out",
                                                str(tmp_path / "o"), "--gcs", f"udpout:127.0.0.1:{port}"], root, 60.0)
    assert code == 0, out
    att = [t for t, m in got if m.get_type() == "ATTITUDE"]
    hb = [m for _, m in got if m.get_type() == "HEARTBEAT"]
    assert hb and all(m.type == mav.MAV_TYPE_SUBMARINE for m in hb)
    span = att[-1] - att[0]
    assert span > 4.0
    assert len(att) / span == pytest.approx(10.0, rel=0.2)      # 10 Hz of wall-clock time


def test_serial_endpoint(tmp_path):
    """A serial radio on a target (/dev/ttyS0,57600): here a pseudo-terminal stands in for it."""
    import pty
    import tty

    from autopilot.core import Autopilot, load_config
    from autopilot.gcs.link import GroundLink
    from configs.wire import LocalLink

    master, slave = pty.openpty()
    tty.setraw(master)
    tty.setraw(slave)
    ap = Autopilot(load_config(), LocalLink().a)
    link = ap.link = GroundLink(ap, f"{os.ttyname(slave)},57600")
    try:
        parser = mav.MAVLink(None)
        got = []
        for k in range(60):
            ap.tick(k * 20_000)
            os.set_blocking(master, False)
            try:
                data = os.read(master, 4096)
            except BlockingIOError:
                data = b""
            msgs = parser.parse_buffer(data) or []
            got += [m.get_type() for m in msgs]
        assert "HEARTBEAT" in got and "ATTITUDE" in got
    finally:
        link.close()
        os.close(master)
        os.close(slave)


@pytest.mark.slow
def test_ground_link_lost_failsafe(session):
    """Once a ground station was heard, its silence beyond failsafe.gcs_timeout_s (wall clock: the
    link's, injected here) latches the gcs failsafe and takes its configured action (here: surface)."""
    s = session(ap_overrides={"failsafe": {"gcs_timeout_s": 1.0, "gcs_action": "surface"}})
    wall = [10**12]
    s.link.wall_ns = lambda: wall[0]
    for _ in range(3):
        s.gcs.mav.heartbeat_send(mav.MAV_TYPE_GCS, mav.MAV_AUTOPILOT_INVALID, 0, 0, 0)
        s.run(0.2)
    assert s.link.gcs_last_ns == wall[0] and s.ap.failsafe == 0
    wall[0] += 900_000_000                     # 0.9 s of silence: nothing yet
    s.run(0.5)
    assert s.ap.failsafe == 0
    wall[0] += 150_000_000                     # 1.05 s: latched within one failsafe-task period
    s.run(0.11)
    fs = s.ap.failsafes.status()
    assert [f["name"] for f in fs] == ["gcs"] and s.ap.mode.number == SURFACE
    assert any(t.startswith("FAILSAFE gcs") for t in s.texts())
    s.run(150.0)                                   # and up it comes
    assert s.loop.plant.frame.depth <= 0.6 and s.ap.surface_mode.surfaced


def test_shutdown_sends_what_is_queued_then_says_it_stops(session):
    """An item reached and notes made in the last ticks: the per-tick send cap had not sent them
    when the run ended (the MAVProxy session once logged MISSION_ITEM_REACHED 1, 2 but not 3). At
    shutdown the link sends all of it, then its last word, and closes."""
    s = session()
    s.run(1.0)
    s.collect()
    s.inbox.clear()
    ap = s.ap
    ap.on_item_reached(0)
    for k in range(12):                        # three times the per-tick cap
        ap.note(f"note {k}")
    s.link.shutdown("end of the run")
    got = []
    for _ in range(200):
        m = s.gcs.recv_match(blocking=True, timeout=0.05)
        if m is None:
            break
        got.append(m)
    s.inbox.extend(got)
    assert [m.seq for m in s.take("MISSION_ITEM_REACHED")] == [0]
    texts = s.texts()
    assert [t for t in texts if t.startswith("note")] == [f"note {k}" for k in range(12)]
    assert texts[-1] == "autopilot stopped: end of the run"


def test_bandwidth_limit_on_the_wall_clock(session):
    """A lockstep run at 20x real time would send its streams 20 times faster than configured and
    a loaded ground station drops what its socket cannot hold (MAVProxy lost 107 of 21 555 messages
    at 20x with two CPU hogs, once a MISSION_ITEM_REACHED). With ``max_msgs_per_s`` the link never
    sends more than that a wall-clock second: replies and events first, the heartbeat first of the
    streams, other stream samples skipped."""
    s = session(ap_overrides={"mavlink": {"max_msgs_per_s": 100.0}})
    s.run(1.0)
    s.collect()
    s.inbox.clear()
    wall = [s.link.wall_ns()]

    def clock():                     # 1 ms of wall time per telemetry run of 20 ms: 20x real time
        wall[0] += 1_000_000
        return wall[0]

    s.link.wall_ns = clock
    s.link.transport._tokens_ns[0] = wall[0]
    s.link.transport._tokens[0] = 0.0
    s.ap.note("a note the station must get")
    tx0 = s.link.stats["tx"]
    s.run(10.0)                      # 500 runs, 0.5 s of wall time: at most 50 messages
    s.collect()
    sent = s.link.stats["tx"] - tx0
    assert len(s.inbox) == sent and 45 <= sent <= 50, sent
    hb = [m for m in s.inbox if m.get_type() == "HEARTBEAT"]
    assert 9 <= len(hb) <= 11                                  # 1 Hz of simulated time, kept
    assert "a note the station must get" in s.texts()


def test_with_signing_only_a_signed_heartbeat_proves_the_station_is_there(session, tmp_path):
    """Unsigned heartbeats are let through for the hello, but anyone can send one: with signing on
    they used to keep the ground-link-loss failsafe from latching. Only signed ones count."""
    key = read_signing_key(key_file(tmp_path, "sea trial key"))
    s = session(key=key)
    for _ in range(3):
        s.gcs.mav.heartbeat_send(mav.MAV_TYPE_GCS, mav.MAV_AUTOPILOT_INVALID, 0, 0, 0)
        s.run(0.2)
    assert s.link.gcs_last_ns == 0 and s.link.stats["unsigned_heartbeats"] >= 3
    s.gcs.setup_signing(key, sign_outgoing=True)
    s.gcs.mav.heartbeat_send(mav.MAV_TYPE_GCS, mav.MAV_AUTOPILOT_INVALID, 0, 0, 0)
    s.run(0.2)
    assert s.link.gcs_last_ns > 0 and s.link.gcs_sysid == 255


# ------------------------------------------------------------------ navigation
def test_estimator_status_says_the_filters_uncertainty(session):
    s = session(depth=20.0)
    s.inbox.clear()
    s.run(5.0)
    es = s.take("ESTIMATOR_STATUS")
    rate = s.ap.cfg["mavlink"]["rates_hz"]["estimator_status"]
    assert abs(len(es) - rate * 5.0) <= 1
    m = es[-1]
    nav, limit = s.ap.nav, s.ap.cfg["failsafe"]["nav"]["sigma_max_m"]
    assert m.pos_horiz_accuracy == pytest.approx(nav.sigma_h, abs=0.05)
    assert m.pos_horiz_ratio == pytest.approx(nav.sigma_h / limit, abs=1e-3)
    want = (mav.ESTIMATOR_ATTITUDE | mav.ESTIMATOR_VELOCITY_HORIZ | mav.ESTIMATOR_POS_HORIZ_REL
            | mav.ESTIMATOR_POS_HORIZ_ABS | mav.ESTIMATOR_POS_VERT_ABS)
    assert m.flags & want == want                      # bottom lock, well within the limit


def _gps_input(s, north, east, acc=1.0, fix_type=3):
    lat, lon = latlon(north, east)
    s.gcs.mav.gps_input_send(0, 0, 0, 0, 0, fix_type, lat, lon, 0.0, 1.0, 1.0, 0, 0, 0, 0, acc, 0, 10)


def test_gps_input_is_taken_only_signed_and_from_an_allowed_station(session, tmp_path):
    key = read_signing_key(key_file(tmp_path, "sea trial key"))
    s = session(key=key)
    stats, nav = s.link.stats, s.ap.nav
    truth_n, truth_e = s.loop.plant.pos[0], s.loop.plant.pos[1]
    # unsigned: refused by the signature (a fix steers the vehicle: anyone could send one)
    _gps_input(s, truth_n + 5.0, truth_e)
    s.run(0.5)
    assert stats["gps_input"] == 0 and nav.fixes_taken == 0
    # signed, from the station: taken (the estimate moves toward it)
    s.gcs.setup_signing(key, sign_outgoing=True)
    n0 = nav.north
    _gps_input(s, s.loop.plant.pos[0] + 5.0, s.loop.plant.pos[1])
    s.run(0.5)
    assert stats["gps_input"] == 1 and nav.fixes_taken == 1 and nav.last_fix_source == 3
    assert nav.north > n0 + 1.0
    # a 2-D fix, or one that says nothing of its accuracy: refused
    _gps_input(s, s.loop.plant.pos[0], s.loop.plant.pos[1], fix_type=2)
    s.run(0.5)
    assert stats["gps_input_refused"] == 1 and nav.fixes_taken == 1
    # far from where the filter is sure it is: refused by its gate
    _gps_input(s, s.loop.plant.pos[0] + 500.0, s.loop.plant.pos[1])
    s.run(0.5)
    assert stats["gps_input_gated"] == 1 and nav.fixes_refused == 1


def test_gps_input_from_a_station_not_allowed_is_refused(session, tmp_path):
    key = read_signing_key(key_file(tmp_path, "sea trial key"))
    s = session(key=key, gcs_sysid=77)            # signed with the key, but not one of gcs_system_ids
    s.gcs.setup_signing(key, sign_outgoing=True)
    _gps_input(s, s.loop.plant.pos[0] + 5.0, s.loop.plant.pos[1])
    s.run(0.5)
    assert s.link.stats["gps_input"] == 0 and s.link.stats["gps_input_refused"] == 1
    assert s.ap.nav.fixes_taken == 0


# ------------------------------------------------------------------ flight logs
def _logging_session(session, tmp_path, **kw):
    from autopilot.flightlog import FlightLog, next_log_path
    s = session(**kw)
    log = FlightLog(next_log_path(tmp_path / "logs"))
    s.ap.attach_log(log)
    log.start(s.ap, "test", "0" * 64, list(ParamTable().values(s.ap.cfg).items()))
    return s, log


def test_a_flight_log_is_listed_and_downloaded_while_the_vehicle_flies(session, tmp_path):
    (tmp_path / "logs").mkdir()
    (tmp_path / "logs" / "00000007.BIN").write_bytes(b"\xa3\x95" + bytes(300))     # an older log
    s, log = _logging_session(session, tmp_path)                                     # this one: 8
    # what the download may take of the flight, counted (not timed: wall-clock overruns belong in the
    # benchmarks, and a loaded machine made them flaky here): the link never sends more than its
    # per-tick cap, and every task runs at its rate throughout
    tr, most = s.link.transport, [0]
    spent = tr.spent

    def counting(n: int) -> None:
        most[0] = max(most[0], n)
        spent(n)

    tr.spent = counting
    s.run(2.0)
    runs0 = {t.name: t.runs for t in s.ap.scheduler.tasks}
    now0 = s.ap.now_us
    s.inbox.clear()
    s.gcs.mav.log_request_list_send(1, 1, 0, 0xFFFF)
    s.run(0.5)
    entries = sorted(s.take("LOG_ENTRY"), key=lambda m: m.id)
    assert [e.id for e in entries] == [7, 8] and all(e.num_logs == 2 and e.last_log_num == 8 for e in entries)
    assert entries[0].size == 302
    # the log being written: fetched whole as of the request, in 90-byte LOG_DATA, while it flies
    size = entries[1].size
    s.gcs.mav.log_request_data_send(1, 1, 8, 0, 0xFFFFFFFF)
    got, t = {}, 0.0
    while t < 600.0:
        s.run(0.5)
        t += 0.5
        for m in s.take("LOG_DATA"):
            got[m.ofs] = bytes(m.data[:m.count])
        if got and max(got) + len(got[max(got)]) >= size and any(len(v) < 90 for v in got.values()):
            break
    data = b"".join(got[k] for k in sorted(got))
    assert len(data) >= size
    with open(log.path, "rb") as f:
        assert data == f.read(len(data))                    # byte for byte the file's
    assert 0 < most[0] <= tr.max_send, (most[0], tr.max_send)
    flown_us = s.ap.now_us - now0
    for task in s.ap.scheduler.tasks:          # lockstep: none skipped for the download, each at its rate
        assert abs((task.runs - runs0[task.name]) - flown_us / task.period_us) <= 1, task.name
        assert task.skips == 0, task.name
    # erased: every log but the one being written
    s.gcs.mav.log_erase_send(1, 1)
    s.run(0.5)
    assert not (tmp_path / "logs" / "00000007.BIN").exists() and log.path.exists()
    log.close()


def test_only_an_allowed_station_may_list_fetch_or_erase_logs(session, tmp_path):
    s, log = _logging_session(session, tmp_path, gcs_sysid=77)
    s.run(1.0)
    s.inbox.clear()
    s.gcs.mav.log_request_list_send(1, 1, 0, 0xFFFF)
    s.gcs.mav.log_request_data_send(1, 1, 1, 0, 0xFFFFFFFF)
    s.gcs.mav.log_erase_send(1, 1)
    s.run(1.0)
    assert not s.take("LOG_ENTRY") and not s.take("LOG_DATA") and log.path.exists()
    assert s.link.stats["denied_sysid"] >= 3
    log.close()


def test_records_the_flight_log_dropped_are_said_in_sys_status_and_statustext(session, tmp_path):
    """A disk that cannot keep up: here a log whose ring is never drained (no writer thread), so
    that it fills within a second and every record after is dropped, as on a stalled disk."""
    from autopilot.flightlog import FlightLog

    s = session()
    log = FlightLog(tmp_path / "stalled.bin", ring_bytes=1 << 16, thread=False)
    s.ap.attach_log(log)
    log.start(s.ap, "test", "0" * 64, list(ParamTable().values(s.ap.cfg).items()))
    s.run(3.0)
    assert log.dropped > 1000
    st = s.take("SYS_STATUS")[-1]
    assert st.errors_count1 == min(log.dropped, 0xFFFF) or st.errors_count1 > 1000
    told = [t for t in s.texts() if t.startswith("log: ")]
    assert len(told) == 1 and "records dropped" in told[0]        # once, then at most every 10 s
    s.run(11.0)
    assert len([t for t in s.texts() if t.startswith("log: ")]) == 1
    assert s.ap.mode.name == "depth" and not s.ap.failsafe          # control goes on
