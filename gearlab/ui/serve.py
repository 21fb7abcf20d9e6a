"""Moved to :mod:`gearlab.serving`: only ``deploy/`` still names this module (its settings and the
hub's configuration); remove it once they name :mod:`gearlab.serving`."""
from gearlab.serving.client import RepollingKernelClient  # noqa: F401
from gearlab.serving.settings import VOILA_FLAGS  # noqa: F401
