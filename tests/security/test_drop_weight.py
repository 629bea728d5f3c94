"""The drop weight is irreversible: one AP_EMERGENCY frame with drop_weight=1 released it, with no
failsafe active. The plant's release board now lets go only on a fire (2) after ARM_FRAMES arm
frames (1) in sequence, each counter +1 on the last, with a failsafe latched in the frames."""

import pytest

from configs.wire import ARM_FRAMES, Contract, LocalLink
from plant_sim.node import PlantNode
from plant_sim.plant import Plant, load_plant_config

DROP = {"vehicle": {"payload": [{"name": "cable", "mass": 0.0, "volume_l": 0.0, "position": [0.0, 0.0, 0.0]},
                                {"name": "drop_weight", "mass": 120.0, "volume_l": 0.0,
                                 "position": [0.0, 0.0, 0.1]}]}}


@pytest.fixture
def node():
    c = Contract()
    return PlantNode(Plant(load_plant_config(overrides=DROP)), LocalLink().a, c)


def _send(node, cod, code, failsafe=4):
    buf = cod.new_buffer()
    cod.encode_into([code, failsafe, 0, 0], buf)
    node.handle(cod.frame_id, bytes(buf))


def test_one_fire_frame_does_not_release(node):
    cod = Contract()["AP_EMERGENCY"]
    _send(node, cod, 2)
    _send(node, cod, 1)          # the old protocol's "release" is now only an arm frame
    assert node.plant.drop_weight_released_us < 0 and node.drop_refused == 1


def test_arm_then_fire_releases(node):
    cod = Contract()["AP_EMERGENCY"]
    for _ in range(ARM_FRAMES - 1):
        _send(node, cod, 1)
    _send(node, cod, 2)
    assert node.plant.drop_weight_released_us < 0       # one arm frame short
    for _ in range(ARM_FRAMES):
        _send(node, cod, 1)
    _send(node, cod, 2)
    assert node.plant.drop_weight_released_us >= 0 and node.drop_fired == 1


def test_no_release_without_a_failsafe_or_out_of_sequence(node):
    cod = Contract()["AP_EMERGENCY"]
    for _ in range(ARM_FRAMES):
        _send(node, cod, 1, failsafe=0)
    _send(node, cod, 2, failsafe=0)
    assert node.plant.drop_weight_released_us < 0
    for _ in range(ARM_FRAMES):
        _send(node, cod, 1)
    cod.tx_counter = (cod.tx_counter + 2) & 0xFF   # a frame missing before the fire: not in sequence
    _send(node, cod, 2)
    assert node.plant.drop_weight_released_us < 0 and node.drop_refused == 2


def test_a_rogue_arming_beside_the_autopilot_never_fires(node):
    """The autopilot sends 'safe' every output tick; a rogue forging arm frames with the counter
    after the last one it saw is interrupted by it each time, and its fire is refused."""
    ap, rogue = Contract()["AP_EMERGENCY"], Contract()["AP_EMERGENCY"]
    for k in range(5 * ARM_FRAMES):
        _send(node, ap, 0, failsafe=0)
        rogue.tx_counter = ap.tx_counter              # it read the bus: the next counter
        _send(node, rogue, 2 if k % ARM_FRAMES == ARM_FRAMES - 1 else 1)
        ap.tx_counter = rogue.tx_counter              # the autopilot's counter moves on past it
    assert node.plant.drop_weight_released_us < 0 and node.drop_refused >= 4
