import pytest

from plant_sim.plant import Plant, load_plant_config


@pytest.fixture
def make_plant():
    def make(**overrides):
        return Plant(load_plant_config(overrides=overrides or None))
    return make
