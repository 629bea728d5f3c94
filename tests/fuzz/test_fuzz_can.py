"""Hostile CAN input (hypothesis): unknown ids, wrong lengths, extreme values, floods. Nothing
raises, every frame is counted once, and what the autopilot and the plant do stays finite."""

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from autopilot.busio import BusIO
from autopilot.state import Sensors
from configs.wire import Contract, LocalLink
from plant_sim.node import PlantNode
from plant_sim.plant import Plant, load_plant_config

C = Contract()
KNOWN = sorted(C.by_id)
frame = st.tuples(st.one_of(st.sampled_from(KNOWN), st.integers(0, 0x7FF)), st.binary(min_size=0, max_size=8))
frames = st.lists(frame, min_size=1, max_size=200)
SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(frames)
def test_autopilot_decoder_survives_anything(fs):
    s = Sensors()
    io = BusIO(C, LocalLink().a, s, None)
    for fid, data in fs:
        io.handle(fid, data, 1000)
    # every frame counted once: taken, bad, unknown, impostor, or the simulation's truth (refused)
    assert s.frames + s.bad_frames + s.unknown_frames + s.impostor_frames + io.truth_frames == len(fs)
    assert io.truth_frames == sum(1 for fid, _ in fs if fid in C.harness_only())
    assert s.impostor_frames == sum(1 for fid, _ in fs if fid in C.ids_sent_by("AUTOPILOT"))
    own = C.ids_sent_by("AUTOPILOT")
    assert sum(io.refused.values()) <= s.unknown_frames
    assert all(i not in C.ids_sent_by("PLANT") for i in io.refused)         # refused = not the plant's
    assert all(i in own or i not in C.by_id for i in io.refused)
    for name in ("depth", "pressure", "roll", "pitch", "yaw", "u", "v", "w", "u_water", "fix_lat", "fix_lon",
                 "battery"):
        assert math.isfinite(getattr(s, name))
    assert all(math.isfinite(x) for x in s.fin + s.tank_p_air + s.tank_water + s.tank_flow)


@pytest.mark.slow
@SETTINGS
@given(frames)
def test_plant_node_survives_anything_and_steps_on(fs):
    p = Plant(load_plant_config())
    node = PlantNode(p, LocalLink().a, C)
    for fid, data in fs:
        node.handle(fid, data)
    assert node.rx_frames + node.rx_bad + node.rx_unknown + sum(node.impostor.values()) == len(fs)
    assert all(i not in C.ids_sent_by("AUTOPILOT") for i in node.refused)
    for _ in range(25):          # half a second with whatever commands got through
        p.step()
    f = p.frame
    assert all(math.isfinite(x) for x in (f.depth, f.roll, f.pitch, f.yaw, f.u, f.v, f.w, p.thrust))
    assert all(abs(a) <= p.plane_max + 1e-9 for a in p.plane_angle)          # saturated, whatever came
    assert p.thrust_min - 1e-9 <= p.thrust <= p.thrust_max + 1e-9
    for t in p.tanks:
        assert 0.0 <= t.cmd.pump_level <= 1.0 and 0.0 <= t.cmd.ff_open <= 1.0


@pytest.mark.slow
@SETTINGS
@given(frames)
def test_bridge_forwards_only_the_other_sides_frames(fs):
    import can

    from configs.wire import open_bus
    from hil_bridge.bridge import CanBridge

    ch = f"fuzz{abs(hash(tuple(fs))) % 10**9}"
    sim_end, sim = open_bus(f"virtual:{ch}a"), open_bus(f"virtual:{ch}a")
    tgt_end, tgt = open_bus(f"virtual:{ch}b"), open_bus(f"virtual:{ch}b")
    br = CanBridge(sim, tgt, C)
    br.start()
    try:
        for fid, data in fs:
            sim_end.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False))
        want = [(fid, data) for fid, data in fs if fid in C.ids_sent_by("PLANT") and len(data) == C.by_id[fid].length]
        got = []
        while len(got) < len(want):
            m = tgt_end.recv(2.0)
            assert m is not None, f"{len(want) - len(got)} frames lost"
            got.append((m.arbitration_id, bytes(m.data)))
        assert got == want
        assert tgt_end.recv(0.05) is None
    finally:
        br.stop()
        for b in (sim_end, sim, tgt_end, tgt):
            b.shutdown()
    d = br.to_target
    assert d.frames == len(want) and d.frames + d.filtered + d.rejected == len(fs) and d.errors == 0
