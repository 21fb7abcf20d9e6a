"""Widgets for notebooks and Voila: ``Dashboard`` is the explorer (``apps/explorer.ipynb``),
``NoiseDashboard`` the tooth-pair, waviness and sound dashboard (``apps/noise.ipynb``);
``exercise`` and ``predict`` the course's answer widgets.

They are imported on first use (about two seconds of widgets, plots and scipy's signal
package): a served kernel of the pool loads them with :func:`gearlab.ui.serve.preheat`, at
the lowest CPU priority, before its student comes.
"""
import importlib

from .serve import harden_served_kernel, limit_served_memory

harden_served_kernel()          # a page Voila serves gets no tracebacks or versions (see there)
limit_served_memory()           # and its kernel a memory cap where the server sets one

#: what this package exports, and the module of each
EXPORTS = {"Dashboard": "dashboard", "Settings": "dashboard", "TRACE_POINTS": "dashboard",
           "NoiseDashboard": "noise", "NoiseSettings": "noise", "MeshView": "meshview",
           "Question": "question", "exercise": "question", "predict": "question"}
__all__ = list(EXPORTS)


def __getattr__(name):
    if name in EXPORTS:
        return getattr(importlib.import_module(f".{EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module 'gearlab.ui' has no attribute {name!r}")
