"""Widgets for notebooks and Voila: ``Dashboard`` is the explorer (``apps/explorer.ipynb``),
``NoiseDashboard`` the tooth-pair, waviness and sound dashboard (``apps/noise.ipynb``);
``exercise`` and ``predict`` the course's answer widgets.

They are imported on first use (about two seconds of widgets, plots and scipy's signal
package): a served kernel of the pool loads them with :func:`gearlab.serving.kernel.preheat`,
at the lowest CPU priority, before its student comes. Importing this package changes nothing in
the kernel (a served kernel is hardened at its start: :mod:`gearlab.serving.kernel`).
"""
import importlib

#: what this package exports, and the module of each
EXPORTS = {"Dashboard": "dashboard", "Settings": "dashboard", "TRACE_POINTS": "dashboard",
           "NoiseDashboard": "noise", "NoiseSettings": "noise", "MeshView": "meshview",
           "Question": "question", "exercise": "question", "predict": "question"}
__all__ = list(EXPORTS)


def __getattr__(name):
    if name in EXPORTS:
        return getattr(importlib.import_module(f".{EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module 'gearlab.ui' has no attribute {name!r}")
