"""Widgets for notebooks and Voila: ``Dashboard`` is the explorer (``apps/explorer.ipynb``)."""
from .dashboard import TRACE_POINTS, Dashboard, Settings

__all__ = ["Dashboard", "Settings", "TRACE_POINTS"]
