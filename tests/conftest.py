import pytest

from railride.model.vehicle import preset


@pytest.fixture
def coach():
    return preset()
