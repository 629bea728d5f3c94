import pytest

import configs
from plant_sim.plant import Plant, load_plant_config


@pytest.fixture
def make_plant():
    """A plant with perfect sensors (every error the schema marks zeroed) under ``overrides``: the
    plant's tests set the sensor errors they test, on top of none."""
    def make(**overrides):
        ov = configs.deep_merge({"sensors": configs.perfect_overrides("sensors")}, overrides)
        return Plant(load_plant_config(overrides=ov))
    return make
