"""End-to-end protection of the safety-relevant frames (configs/wire/e2e.py): the CRC and the alive
counter as the receiver's codec checks them."""

import pytest

from configs.wire import DBC_PATH, MAX_DELTA, RESYNC_FRAMES, Contract, ContractError, crc8
from configs.wire.e2e import TABLE


def test_crc8_is_sae_j1850():
    c = 0xFF
    for b in b"123456789":
        c = TABLE[c ^ b]
    assert c ^ 0xFF == 0x4B          # the catalogued check value of CRC-8/SAE-J1850


def test_the_crc_covers_the_frame_id():
    data = bytes(7)
    assert crc8(0x90, data, 7) != crc8(0x91, data, 7)


def _pair(name):
    return Contract()[name], Contract()[name]


def test_a_corrupted_frame_fails_its_crc():
    tx, rx = _pair("ACT_PLANES_1")
    buf = tx.new_buffer()
    tx.encode_into([0.1, 0.2, 0.3, 0, 0], buf)
    out = rx.new_values()
    bad = bytearray(buf)
    bad[0] ^= 0x01
    assert not rx.decode_into(bad, out) and out == [0.0] * 5
    assert rx.e2e_stats["crc"] == 1
    assert rx.decode_into(buf, out) and out[0] == pytest.approx(0.1)


def test_counter_repeats_jumps_and_losses():
    tx, rx = _pair("ACT_THRUST")
    frames = []
    for k in range(16):
        buf = tx.new_buffer()
        tx.encode_into([float(k), 0, 0], buf)
        frames.append(bytes(buf))
    out = rx.new_values()
    assert rx.decode_into(frames[0], out)
    assert not rx.decode_into(frames[0], out)              # the same frame again: a repeat
    assert rx.e2e_stats["repeated"] == 1
    assert rx.decode_into(frames[3], out)                  # two lost: taken, counted
    assert rx.e2e_stats["lost"] == 2
    far = 3 + MAX_DELTA + 1
    for k in range(RESYNC_FRAMES - 1):                     # beyond MAX_DELTA: a wrong sequence ...
        assert not rx.decode_into(frames[far + k], out)
    assert rx.e2e_stats["sequence"] == RESYNC_FRAMES - 1
    assert rx.decode_into(frames[far + RESYNC_FRAMES - 1], out)   # ... taken up once it goes on (a restart)
    assert out[0] == pytest.approx(far + RESYNC_FRAMES - 1)
    assert rx.e2e_errors() == 1 + RESYNC_FRAMES            # the repeat and the jump's frames (lost ones are not)


def test_a_second_sender_out_of_step_is_ignored():
    """A rogue sending the same id with counters of its own: its frames are dropped, the taken
    sequence keeps its place (it used to be resynchronised by each one, dropping the real frames)."""
    real, rx = _pair("ACT_THRUST")
    rogue = Contract()["ACT_THRUST"]
    rogue.tx_counter = 100
    out = rx.new_values()
    buf = real.new_buffer()
    real.encode_into([1.0, 0, 0], buf)
    assert rx.decode_into(buf, out)                         # the real sender first: its sequence is taken
    taken = []
    for k in range(10):
        # the two in either order each round: the rogue twice in a row now and then
        for cod, v in ((real, 1.0), (rogue, -99.0)) if k % 2 else ((rogue, -99.0), (real, 1.0)):
            buf = cod.new_buffer()
            cod.encode_into([v, 0, 0], buf)
            if rx.decode_into(buf, out):
                taken.append(out[0])
    assert taken == [1.0] * 10
    assert rx.e2e_stats["sequence"] == 10


def test_e2e_signals_must_be_the_last_bytes(tmp_path):
    bad = tmp_path / "bad.dbc"
    text = DBC_PATH.read_text().replace(" SG_ e2e_counter : 16|8@1+ (1,0) [0|255] \"\" PLANT\n SG_ e2e_crc : 24|8@1+",
                                        " SG_ e2e_crc : 16|8@1+ (1,0) [0|255] \"\" PLANT\n SG_ e2e_counter : 24|8@1+")
    assert text != DBC_PATH.read_text()
    bad.write_text(text)
    with pytest.raises(ContractError, match="ACT_THRUST.e2e_c"):
        Contract(bad)


def test_the_contract_protects_the_safety_frames():
    c = Contract()
    for name in ("ACT_THRUST", "ACT_PLANES_1", "ACT_PLANES_2", "VBS_FORE_CMD", "VBS_AFT_CMD", "AP_EMERGENCY",
                 "AP_HEARTBEAT", "PLANT_HEARTBEAT"):
        assert c[name].e2e and c[name].e2e_counter, name
    for name in ("AP_SYNC", "PLANT_TIME"):
        assert c[name].e2e and not c[name].e2e_counter, name     # their step is their sequence
