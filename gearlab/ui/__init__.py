"""Widgets for notebooks and Voila: ``Dashboard`` is the explorer (``apps/explorer.ipynb``),
``NoiseDashboard`` the tooth-pair, waviness and sound dashboard (``apps/noise.ipynb``);
``exercise`` and ``predict`` the course's answer widgets."""
from .dashboard import TRACE_POINTS, Dashboard, Settings
from .noise import NoiseDashboard, NoiseSettings
from .meshview import MeshView
from .question import Question, exercise, predict
from .serve import harden_served_kernel, limit_served_memory

harden_served_kernel()          # a page Voila serves gets no tracebacks or versions (see there)
limit_served_memory()           # and its kernel a memory cap where the server sets one

__all__ = ["Dashboard", "Settings", "NoiseDashboard", "NoiseSettings", "TRACE_POINTS", "Question", "exercise",
           "predict", "MeshView"]
