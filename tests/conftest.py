"""Fixtures shared by every test."""

import os

import pytest
from hypothesis import HealthCheck, settings

from gearlab import presets

# property-based tests: a bounded run by default; HYPOTHESIS_PROFILE=long for a thorough one
settings.register_profile("default", max_examples=30, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("long", max_examples=500, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


@pytest.fixture(scope="session")
def study():
    """The study pair of seeds 000/001 and its operating point."""
    return presets.study_pair(), presets.study_operating()
