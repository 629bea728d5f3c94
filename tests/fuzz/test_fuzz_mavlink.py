"""Hostile MAVLink (hypothesis): garbage bytes, messages with any field values (out-of-range
parameter sets and mission items, NaN, huge counts), command floods. The link never raises, keeps
answering, refuses what is out of range, and the control loop keeps ticking."""

import math
import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import common as mav  # noqa: E402

from tests.station import Session  # noqa: E402

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
HANDLED = (mav.MAVLink_param_set_message, mav.MAVLink_param_request_read_message, mav.MAVLink_mission_count_message,
           mav.MAVLink_mission_item_int_message, mav.MAVLink_mission_request_int_message,
           mav.MAVLink_mission_set_current_message, mav.MAVLink_command_long_message,
           mav.MAVLink_command_int_message, mav.MAVLink_set_mode_message, mav.MAVLink_mission_clear_all_message,
           mav.MAVLink_file_transfer_protocol_message, mav.MAVLink_param_request_list_message,
           mav.MAVLink_mission_request_list_message)


@pytest.fixture(scope="module")
def sess():
    """One vehicle for the module (hypothesis runs many examples against it); closed at the end."""
    s = Session(depth=30.0)
    yield s
    s.close()


def value_for(ftype, draw, length):
    base = ftype.split("[")[0]
    if base == "char":
        return draw(st.binary(min_size=0, max_size=length or 16))
    if base in ("float", "double"):
        v = draw(st.one_of(st.floats(allow_nan=True, allow_infinity=True, width=32), st.sampled_from([0.0, 1.0, -1.0])))
        return [v] * length if length else v
    bits = int("".join(c for c in base if c.isdigit()) or 8)
    lo, hi = (-(2 ** (bits - 1)), 2 ** (bits - 1) - 1) if base.startswith("int") else (0, 2 ** bits - 1)
    if length:
        return [draw(st.integers(lo, hi)) for _ in range(length)]
    return draw(st.one_of(st.integers(lo, hi), st.sampled_from([0, 1, hi])))


@st.composite
def messages(draw):
    cls = draw(st.sampled_from(HANDLED))
    args = []
    for name, ftype, length in zip(cls.fieldnames, cls.fieldtypes, cls.array_lengths if hasattr(cls, "array_lengths")
                                   else [0] * len(cls.fieldnames)):
        if name in ("target_system",):
            args.append(draw(st.sampled_from([0, 1, 1, 1, 7])))
        elif name == "target_component":
            args.append(draw(st.sampled_from([0, 1, 1, 190])))
        elif name == "param_id":
            args.append(draw(st.one_of(st.sampled_from([b"DEPTH_KP", b"THR_MAX", b"VBS_STRATEGY", b"FS_MAX_DEPTH",
                                                         b"SR_ATTITUDE", b"WP_HIT_L"]), st.binary(max_size=16))))
        else:
            args.append(value_for(ftype, draw, length))
    return cls(*args)


def alive(s):
    """The vehicle still answers and the control loop still ticks. Asked up to three times, as a
    ground station does: garbage that holds a MAVLink start byte makes the parser take the next
    datagram's first bytes as the rest of that frame (its CRC then fails), so one message after
    garbage can be lost."""
    t0 = s.ap.now_us
    for _ in range(3):
        s.inbox.clear()
        s.gcs.mav.param_request_read_send(1, 1, b"HDG_KP", -1)
        s.run(0.5)
        got = s.take("PARAM_VALUE", param_id="HDG_KP")
        if got:
            assert s.ap.now_us > t0 and math.isfinite(got[0].param_value)
            return
    raise AssertionError("the vehicle stopped answering")


@SETTINGS
@given(st.lists(st.binary(min_size=1, max_size=280), min_size=1, max_size=20))
def test_garbage_bytes(sess, blobs):
    s = sess
    addr = next(iter(s.gcs.clients))
    for b in blobs:
        s.gcs.port.sendto(b, addr)
    s.run(0.2)
    alive(s)


@pytest.mark.slow
@SETTINGS
@given(st.lists(messages(), min_size=1, max_size=12))
def test_messages_with_any_field_values(sess, msgs):
    s = sess
    for m in msgs:
        try:
            s.gcs.mav.send(m)
        except Exception:          # noqa: BLE001 - values pymavlink itself cannot pack never reach the wire
            pass
    s.run(0.3)
    cfg = s.ap.cfg
    # whatever was set is inside its bounds, and the controllers run on finite gains
    from autopilot.gcs.params import ParamTable

    t = ParamTable()
    for p in t.params:
        v = t.get(cfg, p)
        assert p.lo <= v <= p.hi and math.isfinite(v), p.name
    for it in s.ap.mission_items:
        assert math.isfinite(it.north) and math.isfinite(it.east) and it.value >= 0.0
    if s.ap.armed is False:
        s.ap.arm(True, "test")
    alive(s)


def test_command_flood_does_not_stop_the_loop(sess):
    s = sess
    before = s.link.stats["commands"]
    for _ in range(2000):
        s.gcs.mav.command_long_send(1, 1, mav.MAV_CMD_REQUEST_MESSAGE, 0, mav.MAVLINK_MSG_ID_ATTITUDE, 0, 0, 0, 0, 0, 0)
        s.gcs.mav.param_set_send(1, 1, b"DEPTH_KP", 1e9, mav.MAV_PARAM_TYPE_REAL32)
    s.run(3.0)
    handled = s.link.stats["commands"] - before
    assert handled > 0                                  # bounded per tick, the rest waits or is dropped
    assert s.ap.cfg["depth"]["kp_deg_per_m"] <= 1000.0
    alive(s)
