"""The in-process lockstep loop (sweep, compare, bench and many tests) survives a pause.

A pause of the plant while it handles the autopilot's answer (0.6 s: past the plant's 0.5 s
re-send timer; 3 s: most of its 5 s lockstep timeout) used to kill the loop: the plant re-sent
step k's frames, the autopilot later answered the stale PLANT_TIME(k) and returned, and the plant
waited out its timeout for AP_SYNC(k+1) (``AutopilotLost``). Any pause shorter than the timeout
must leave the flight identical to the last bit.
"""

import time

import numpy as np
import pytest

from sil.lockstep import InProcessLoop

STEPS = 600            # 12 s at 20 ms
PAUSE_AT = 200


def _loop() -> InProcessLoop:
    ov = {"initial": {"position_ned": [0.0, 0.0, 20.0], "body_velocity": [1.5, 0.0, 0.0], "thrust": 70.0}}
    loop = InProcessLoop(plant_overrides={"plant": ov})
    loop.at(0.02, lambda lp: lp.ap.hold_depth(22.0, 10.0, 1.5))
    return loop


def _fly(pause_s: float) -> tuple[np.ndarray, InProcessLoop]:
    loop = _loop()
    node = loop.node
    handle = node.handle
    done = []

    def paused_handle(frame_id, data):
        if not done and node.plant.step_index == PAUSE_AT:
            done.append(True)
            time.sleep(pause_s)             # the fault injected: the plant stops for pause_s
        return handle(frame_id, data)

    if pause_s:
        node.handle = paused_handle
    rec = loop.run(STEPS * 0.02)
    assert not pause_s or done, "the pause was not injected"
    loop.close()
    return rec.data.copy(), loop


@pytest.fixture(scope="module")
def reference():
    return _fly(0.0)


@pytest.mark.slow
@pytest.mark.parametrize("pause_s", [0.6, 3.0])
def test_pause_leaves_the_flight_identical(reference, pause_s):
    ref, ref_loop = reference
    got, loop = _fly(pause_s)
    assert got.shape == ref.shape
    # equal_nan: the navigation columns are NaN until the autopilot's first AP_NAV, in both
    assert np.array_equal(got, ref, equal_nan=True), f"max difference {np.nanmax(np.abs(got - ref))}"
    assert loop.ap.mode.name == ref_loop.ap.mode.name
    assert not loop.ap.failsafes.latched


def test_a_step_sent_twice_is_answered_not_flown_twice(reference):
    """What the plant's re-send after 0.5 s of silence (a paused autopilot process, a lost frame)
    puts on the bus: step k's batch twice. The autopilot answers the copy again (a plant that lost
    the first answer can go on) without running its tasks a second time."""
    ref, _ = reference
    loop = _loop()
    node = loop.node
    publish = node.publish

    def twice():
        publish()
        if node.plant.step_index == PAUSE_AT:
            node.publish = publish       # the re-send publishes once more, as after 0.5 s of silence
            node.resend()
            node.publish = twice

    node.publish = twice
    got = loop.run(STEPS * 0.02).data.copy()
    loop.close()
    assert loop.ap.stale_syncs == 1
    assert np.array_equal(got, ref, equal_nan=True)


@pytest.mark.slow
def test_the_16_bit_step_wraps_without_a_hitch():
    """PLANT_TIME's step is 16 bits (room for its CRC, configs/wire/e2e.py): 65 536 steps are 1311 s at
    50 Hz, and a run goes on across the wrap, every step answered once."""
    loop = _loop()
    loop.run(1400.0, record=False)
    ap, plant = loop.ap, loop.node.plant
    assert plant.step_index > 0x10000
    assert ap.answered_step == (plant.step_index - 1) & 0xFFFF     # the last step flown before the end
    assert ap.stale_syncs == 0 and not ap.failsafes.latched
    assert abs(ap.sensors.depth - 22.0) < 0.5
    loop.close()
