"""Fixtures shared by every test."""

import pytest

from gearlab import presets


@pytest.fixture(scope="session")
def seed():
    """The seed pair and its operating point."""
    return presets.seed_pair(), presets.seed_operating()
