"""gearlab's one plotting layer: every figure of the dashboards, the lessons, ``.plot()`` and
``gearlab report`` is drawn from the views in :mod:`gearlab.plot.views`.

* :func:`plot` draws a result (or views): interactive bqplot panels in a notebook, a static
  matplotlib ``Figure`` elsewhere or with ``backend="matplotlib"``.
* :class:`Panel` (bqplot, the ``[ui]`` extra) draws one view at a time with a grey baseline:
  the dashboards are made of them.
* :func:`figure` (matplotlib, the ``[plot]`` extra) lays views out in a static figure.

Every result type has ``.plot()`` (and ``.figure()`` for matplotlib), which comes here::

    r = gearlab.simulate(pair, op)
    r.plot()                         # trace, spectrum, phase portrait
    r.figure().savefig("run.pdf")    # the same, static
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING

from . import views
from .views import View

if TYPE_CHECKING:
    import matplotlib.figure

__all__ = ["plot", "views_of", "views", "View", "Panel", "Grid", "figure", "default_backend", "BACKENDS"]

#: the drawing libraries :func:`plot` knows
BACKENDS = ("bqplot", "matplotlib")


def views_of(result: object, **options) -> list[View]:
    """The standard views of a gearlab result: those of the function of :mod:`gearlab.plot.views`
    its class names (``_views``).

    Parameters
    ----------
    result : Response, Spectrum, SoundLevels, NoiseSweep, SpeedSweep, MonteCarloResult, MeshTable or MeshStiffness
        What to show (a :class:`View` or a list of views is passed through).
    **options : dict
        Passed to the view functions, e.g. ``coordinate="x"`` for a response.
    """
    if isinstance(result, View):
        return [result]
    if isinstance(result, (list, tuple)) and all(isinstance(v, View) for v in result):
        return list(result)
    make = getattr(views, getattr(result, "_views", ""), None)
    if make is None:
        raise TypeError(f"gearlab.plot cannot draw a {type(result).__name__}")
    made = make(result, **options)
    return made if isinstance(made, list) else [made]


def default_backend() -> str:
    """``"bqplot"`` inside a Jupyter kernel with the widgets installed, else ``"matplotlib"``."""
    shell = sys.modules.get("IPython") and sys.modules["IPython"].get_ipython()
    if shell is not None and getattr(shell, "kernel", None) is not None:
        try:
            import bqplot  # noqa: F401
            return "bqplot"
        except ImportError:
            pass
    return "matplotlib"


def plot(result: object, backend: str | None = None, baseline: object = None, **options) -> object:
    """Draw a result's standard figure.

    Parameters
    ----------
    result : a gearlab result, a View or a list of views
        See :func:`views_of`.
    backend : str, optional
        ``"bqplot"`` (interactive widgets: a :class:`Grid`) or ``"matplotlib"`` (a static
        ``matplotlib.figure.Figure``); by default bqplot in a notebook, matplotlib elsewhere.
    baseline : same type as ``result``, optional
        Drawn in grey underneath, for comparison.
    **options : dict
        Passed to the view functions (see :func:`views_of`).

    Returns
    -------
    Grid or matplotlib.figure.Figure
    """
    backend = backend or default_backend()
    if backend not in BACKENDS:
        raise ValueError(f"backend {backend!r} is not one of {', '.join(BACKENDS)}")
    shown = views_of(result, **options)
    base = views_of(baseline, **options) if baseline is not None else None
    if backend == "matplotlib":
        return figure(shown, base)
    from ._bqplot import Grid
    return Grid(shown, base)


def __getattr__(name):
    """``Panel`` and ``Grid`` need bqplot (``pip install 'gearlab[ui]'``): imported on first use."""
    if name in ("Panel", "Grid"):
        from . import _bqplot
        return getattr(_bqplot, name)
    raise AttributeError(f"module 'gearlab.plot' has no attribute {name!r}")


def figure(views: list, baseline: list | None = None, title: str | None = None, ncols: int | None = None,
           panel_size: tuple = (5.6, 3.4)) -> "matplotlib.figure.Figure":
    """A static matplotlib figure with one axes per view (needs ``gearlab[plot]``).

    Parameters
    ----------
    views : sequence of View
    baseline : sequence of View, optional
        A grey baseline for each view.
    title : str, optional
        Figure title.
    ncols : int, optional
        Number of columns of the grid.
    panel_size : tuple of float
        Width and height of one panel, inches.
    """
    try:
        from ._matplotlib import figure as make
    except ImportError as exc:
        raise ImportError("static figures need matplotlib: pip install 'gearlab[plot]'") from exc
    return make(views, baseline, title, ncols, panel_size)
