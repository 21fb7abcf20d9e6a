"""Widgets for notebooks and Voila: ``Dashboard`` is the explorer (``apps/explorer.ipynb``),
``NoiseDashboard`` the tooth-pair, waviness and sound dashboard (``apps/noise.ipynb``)."""
from .dashboard import TRACE_POINTS, Dashboard, Settings
from .noise import NoiseDashboard, NoiseSettings

__all__ = ["Dashboard", "Settings", "NoiseDashboard", "NoiseSettings", "TRACE_POINTS"]
