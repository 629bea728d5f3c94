"""The compiled codec agrees with cantools bit for bit, and the contract's rules hold."""

import math

import cantools
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from configs.wire import DBC_PATH, Contract, ContractError

C = Contract()
RX = Contract()          # a receiver of its own: the E2E counters are per sender and per receiver
DB = cantools.database.load_file(str(DBC_PATH))
NAMES = sorted(C.frames)


def _raw_strategy(cod):
    return st.tuples(*[st.integers(lo, hi) for lo, hi in zip(cod.raw_min, cod.raw_max)])


@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_encode_decode_match_cantools(data):
    name = data.draw(st.sampled_from(NAMES))
    cod = C[name]
    raw = data.draw(_raw_strategy(cod))
    values = [r * s + o for r, s, o in zip(raw, cod.scales, cod.offsets)]
    buf = cod.new_buffer()
    assert cod.encode_into(values, buf)
    msg = DB.get_message_by_name(name)
    sig = dict(zip(cod.names, values))
    if cod.e2e:                  # the codec writes the E2E bytes itself (configs/wire/e2e.py)
        sig["e2e_crc"] = buf[-1]
        if cod.e2e_counter:
            sig["e2e_counter"] = buf[-2]
        values[-1] = buf[-1]
        if cod.e2e_counter:
            values[-2] = buf[-2]
    ref = msg.encode(sig, scaling=True, strict=False)
    assert bytes(buf) == ref
    out = cod.new_values()
    assert RX[name].decode_into(ref, out)
    dec = msg.decode(ref, decode_choices=False)
    for n, v in zip(cod.names, out):
        assert v == pytest.approx(dec[n], rel=1e-12, abs=1e-12)


def test_out_of_range_clamps_and_nonfinite_is_reported():
    cod = C["ACT_PLANES_1"]
    buf = cod.new_buffer()
    assert cod.encode_into([1e9, -1e9, 0.0, 0.0, 0.0], buf)       # clamped into the int16 range
    out = cod.new_values()
    assert cod.decode_into(buf, out)
    assert out[0] == pytest.approx(3.2767) and out[1] == pytest.approx(-3.2768)
    assert not cod.encode_into([math.nan, 0.0, math.inf, 0.0, 0.0], buf)
    assert cod.decode_into(buf, out)
    assert out[0] == 0.0 and out[2] == 0.0


def test_wrong_length_rejected():
    cod = C["NAV_DEPTH"]
    out = cod.new_values()
    assert not cod.decode_into(b"\x00" * 7, out) and out == [0.0, 0.0]


def test_contract_ids_and_senders():
    assert C["PLANT_TIME"].frame_id < C["NAV_DEPTH"].frame_id       # the lockstep frame has priority
    plant = C.ids_sent_by("PLANT")
    ap = C.ids_sent_by("AUTOPILOT")
    assert plant and ap and not plant & ap
    assert C["AP_SYNC"].frame_id in ap and C["PLANT_TIME"].frame_id in plant


def test_bit_fields_rejected(tmp_path):
    bad = tmp_path / "bad.dbc"
    bad.write_text(DBC_PATH.read_text().replace(" SG_ mode : 16|8@1+", " SG_ mode : 17|7@1+"))
    with pytest.raises(ContractError, match="AP_SYNC.mode"):
        Contract(bad)


def test_validity_bits_are_named_in_the_dbc_only():
    """NAV_ALTITUDE's validity bits have one set of names, the DBC's value table; the plant encodes
    and the autopilot decodes by those names."""
    bits = C.bits("NAV_ALTITUDE", "invalid")
    assert set(bits) == {"DEPTH", "ALTITUDE", "ATTITUDE", "RATES", "VELOCITY", "POSITION", "FORE_TANK", "AFT_TANK"}
    assert sorted(bits.values()) == [1 << i for i in range(8)]
    with pytest.raises(ContractError, match="NAV_DEPTH.depth has no value table"):
        C.bits("NAV_DEPTH", "depth")
    bad = DBC_PATH.read_text().replace('2 "ALTITUDE"', '3 "ALTITUDE"')
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d) / "bad.dbc"
        tmp.write_text(bad)
        with pytest.raises(ContractError, match="ALTITUDE=3 is not a single bit"):
            Contract(tmp).bits("NAV_ALTITUDE", "invalid")


def test_the_autopilot_decodes_the_validity_bits_by_name():
    from autopilot.busio import BusIO
    from autopilot.state import Sensors

    s = Sensors()
    io = BusIO(Contract(), None, s, None)
    tx = Contract()
    cod = tx["NAV_ALTITUDE"]
    bits = tx.bits("NAV_ALTITUDE", "invalid")
    buf = cod.new_buffer()
    cod.encode_into([12.0, bits["ATTITUDE"] | bits["POSITION"], 0], buf)
    io.handle(cod.frame_id, buf, 1000)
    assert (s.depth_ok, s.altitude_ok, s.attitude_ok, s.velocity_ok) == (True, True, False, True)
    s.derive()
    assert s.altitude_valid and s.altitude_range == pytest.approx(12.0, abs=0.01)
    cod.encode_into([12.0, bits["DEPTH"] | bits["ALTITUDE"], 0], buf)
    io.handle(cod.frame_id, buf, 2000)
    assert (s.depth_ok, s.altitude_ok, s.attitude_ok, s.velocity_ok) == (False, False, True, True)
    s.derive()
    assert not s.altitude_valid


def _codec_fields(c: Contract) -> dict:
    keep = ("name", "frame_id", "length", "names", "scales", "offsets", "raw_min", "raw_max", "units", "sender",
            "comment", "e2e", "e2e_counter", "choices", "harness_only")
    return {n: {k: getattr(cod, k) for k in keep} | {"struct": cod._struct.format} for n, cod in c.frames.items()}


def test_the_committed_description_is_the_dbcs_and_the_nodes_start_from_it(tmp_path):
    """configs/can/auv.dbc.json is what cantools reads in the DBC today (make describe-dbc writes
    it after an edit); a node builds the same codecs from it as from the DBC, without cantools."""
    import json

    from configs.wire.contract import describe, description_path

    committed = json.loads(description_path(DBC_PATH).read_text())
    assert committed == describe(DBC_PATH), "configs/can/auv.dbc.json is stale: run make describe-dbc"
    assert C.source == "description"
    # the same DBC without its description: read by cantools, the same codecs to the last field
    dbc = tmp_path / "auv.dbc"
    dbc.write_bytes(DBC_PATH.read_bytes())
    fresh = Contract(dbc)
    assert fresh.source == "cantools"
    assert _codec_fields(fresh) == _codec_fields(C)
    assert fresh.harness_only() == C.harness_only() and len(C.harness_only()) == 1


def test_an_edited_dbc_is_read_anew_not_from_its_stale_description(tmp_path):
    """A description of other bytes than the DBC's is not used: the edit takes effect (and a bad
    edit is refused as before)."""
    from configs.wire.contract import description_path

    dbc = tmp_path / "auv.dbc"
    description_path(dbc).write_bytes(description_path(DBC_PATH).read_bytes())
    dbc.write_text(DBC_PATH.read_text().replace('SG_ depth : 32|32@1- (0.001,0) [-2147483.648|2147483.647] "m"',
                                                'SG_ depth : 32|32@1- (0.01,0) [-21474836.48|21474836.47] "m"'))
    c = Contract(dbc)
    assert c.source == "cantools"
    assert c["NAV_DEPTH"].scales[1] == 0.01 != C["NAV_DEPTH"].scales[1]
    dbc.write_text(DBC_PATH.read_text().replace(" SG_ mode : 16|8@1+", " SG_ mode : 17|7@1+"))
    with pytest.raises(ContractError, match="AP_SYNC.mode"):
        Contract(dbc)
