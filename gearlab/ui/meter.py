"""Moved to :mod:`gearlab.serving`: only ``deploy/`` still names this module (its settings and the
hub's configuration); remove it once they name :mod:`gearlab.serving`."""
from gearlab.serving.managers import LeanMappingKernelManager  # noqa: F401
from gearlab.serving.meter import MeteredConnection  # noqa: F401
