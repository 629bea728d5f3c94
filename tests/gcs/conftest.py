import pytest

from tests.station import Session


@pytest.fixture
def session():
    made = []

    def make(**kw):
        s = Session(**kw)
        made.append(s)
        return s

    yield make
    for s in made:
        s.close()
