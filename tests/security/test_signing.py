"""MAVLink 2 signing against an attacker on the link (autopilot/gcs/signing.py): a forged packet
must not lock the station out, and a captured signed packet must not be accepted again, even by
an autopilot restarted since."""

import json
import os
import subprocess
import sys

import pytest
from pymavlink.dialects.v20 import common as mav

from autopilot.gcs.link import read_signing_key
from configs import ConfigError

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _key(tmp_path):
    p = tmp_path / "key"
    p.write_text("sea trial key")
    os.chmod(p, 0o600)
    return read_signing_key(str(p))


def _signed(s, key, timestamp=None, link_id=None, command=mav.MAV_CMD_COMPONENT_ARM_DISARM, p1=0.0):
    """The bytes of a COMMAND_LONG from the station's ids, signed with ``key`` (the station's
    own timestamp and link id unless given)."""
    enc = mav.MAVLink(None, srcSystem=255, srcComponent=190)
    enc.signing.secret_key = key
    enc.signing.sign_outgoing = True
    enc.signing.link_id = s.gcs.mav.signing.link_id if link_id is None else link_id
    enc.signing.timestamp = s.gcs.mav.signing.timestamp if timestamp is None else timestamp
    msg = enc.command_long_encode(1, 1, command, 0, p1, 0, 0, 0, 0, 0, 0)
    buf = msg.pack(enc)
    if timestamp is None:
        s.gcs.mav.signing.timestamp = enc.signing.timestamp
    return bytes(buf)


def _ack(s, seconds=1.0):
    s.run(seconds)
    return [m.result for m in s.take("COMMAND_ACK")]


def test_a_forged_packet_does_not_lock_the_station_out(session, tmp_path):
    """pymavlink stores a stream's timestamp before it checks the signature: one packet with a
    wrong signature and a timestamp near 2^48 on the station's link id made every later packet of
    the station 'old' until the autopilot restarted."""
    key = _key(tmp_path)
    s = session(key=key)
    s.gcs.setup_signing(key, sign_outgoing=True)
    s.gcs.write(_signed(s, b"\x01" * 32, timestamp=2 ** 48 - 100))     # forged: another key
    assert _ack(s) == []
    s.gcs.write(_signed(s, key))                                       # the station, signed
    assert _ack(s) == [mav.MAV_RESULT_ACCEPTED]                        # pymavlink's check: [] (locked out)
    assert not s.ap.armed
    assert s.link.guard.stats["forged"] == 1 and s.link.guard.stats["verified"] == 1


def test_a_captured_packet_is_refused_after_a_restart(session, tmp_path):
    """The specification keeps the timestamp across restarts; a captured signed command was
    accepted by an autopilot restarted 8.7 s later (its streams' timestamps were empty again)."""
    key = _key(tmp_path)
    state = str(tmp_path / "signing-state.json")
    s = session(key=key, signing_state=state)
    s.gcs.setup_signing(key, sign_outgoing=True)
    captured = _signed(s, key, command=mav.MAV_CMD_COMPONENT_ARM_DISARM, p1=0.0)
    s.gcs.write(captured)
    assert _ack(s) == [mav.MAV_RESULT_ACCEPTED] and not s.ap.armed
    s.gcs.write(captured)                                              # replayed in the session
    assert _ack(s) == [] and s.link.guard.stats["replayed"] == 1
    s.close()                                                          # the autopilot stops ...
    doc = json.loads(open(state).read())
    assert doc["version"] == 1 and doc["streams"]
    s2 = session(key=key, signing_state=state)                         # ... and starts again
    s2.gcs.setup_signing(key, sign_outgoing=True)
    assert s2.ap.armed
    s2.gcs.write(captured)                                             # the capture, replayed
    assert _ack(s2) == [] and s2.ap.armed                              # without the state file: accepted
    assert s2.link.guard.stats["replayed"] == 1
    s2.gcs.write(_signed(s2, key))                                     # the station itself: accepted
    assert _ack(s2) == [mav.MAV_RESULT_ACCEPTED] and not s2.ap.armed


def test_without_a_state_file_the_capture_would_pass(session, tmp_path):
    """The same restart without the state file (pymavlink's behaviour): the replay is accepted.
    This is what the state file is for, shown so that the test above means something."""
    key = _key(tmp_path)
    s = session(key=key)
    s.gcs.setup_signing(key, sign_outgoing=True)
    captured = _signed(s, key)
    s.gcs.write(captured)
    assert _ack(s) == [mav.MAV_RESULT_ACCEPTED]
    s.close()
    s2 = session(key=key)
    s2.gcs.setup_signing(key, sign_outgoing=True)
    s2.gcs.write(captured)
    assert _ack(s2) == [mav.MAV_RESULT_ACCEPTED] and not s2.ap.armed


def test_state_is_saved_at_most_once_a_period(session, tmp_path):
    key = _key(tmp_path)
    state = str(tmp_path / "signing-state.json")
    s = session(key=key, signing_state=state)
    s.gcs.setup_signing(key, sign_outgoing=True)
    for _ in range(20):                       # 20 verified packets within well under a second of wall time
        s.gcs.mav.heartbeat_send(mav.MAV_TYPE_GCS, mav.MAV_AUTOPILOT_INVALID, 0, 0, 0)
    s.run(0.5)
    g = s.link.guard
    assert g.stats["verified"] >= 20
    assert g.stats["saves"] <= 1 + int(20 / 1.0)   # bounded by the period, not by the packets
    saves = g.stats["saves"]
    s.close()
    assert g.stats["saves"] == saves + 1           # and once at close


@pytest.mark.parametrize("content, why", [
    ("{not json", "not a signing state file"),
    ('{"version": 2, "timestamp": 1, "streams": []}', "version 2"),
    ('{"version": 1, "timestamp": -5, "streams": []}', "negative timestamp"),
])
def test_a_bad_state_file_is_a_clear_error(tmp_path, content, why):
    from autopilot.gcs.signing import SigningGuard

    p = tmp_path / "signing-state.json"
    p.write_text(content)
    m = mav.MAVLink(None)
    m.signing.secret_key = b"\x00" * 32
    with pytest.raises(ConfigError, match=why):
        SigningGuard(m, str(p))


def test_autopilot_refuses_a_state_file_that_is_a_fifo(tmp_path):
    k = tmp_path / "key"
    k.write_text("sea trial key")
    os.chmod(k, 0o600)
    fifo = tmp_path / "state"
    os.mkfifo(fifo)
    r = subprocess.run([sys.executable, "-m", "autopilot", "run", "--bus", "auvbus:127.0.0.1:9", "--gcs",
                        "udpout:127.0.0.1:9", "--signing-key", str(k), "--signing-state", str(fifo),
                        "--steps", "1"], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert r.returncode == 2, r.stderr
    assert "not a regular file" in r.stderr and str(fifo) in r.stderr


def test_autopilot_refuses_a_key_file_that_is_a_fifo(tmp_path):
    """A key file that is a FIFO hung the start (open blocks until a writer comes)."""
    fifo = tmp_path / "key"
    os.mkfifo(fifo, 0o600)
    r = subprocess.run([sys.executable, "-m", "autopilot", "run", "--bus", "auvbus:127.0.0.1:9", "--gcs",
                        "udpout:127.0.0.1:9", "--signing-key", str(fifo), "--steps", "1"], capture_output=True,
                       text=True, cwd=ROOT, timeout=60)
    assert r.returncode == 2, r.stderr
    assert "not a regular file" in r.stderr and str(fifo) in r.stderr
