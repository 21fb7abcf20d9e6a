"""Static figures (matplotlib) of :class:`~gearlab.plot.views.View` objects, for slides,
papers and ``gearlab report``. No pyplot state: each call builds its own ``Figure``."""

from __future__ import annotations

import math

from matplotlib.figure import Figure

from .views import View

__all__ = ["draw", "figure"]

_MARKERS = {"circle": "o", "triangle-down": "v"}


def draw(view: View, ax, baseline: View | None = None):
    """Draw ``view`` (over ``baseline`` in grey) on the matplotlib axes ``ax``; returns ``ax``."""
    lines = [s.grey() for s in baseline.series if s.kind == "line"] if baseline is not None else []
    for s in lines + list(view.series):
        style = "--" if s.dashed else "-"
        if s.kind == "line":
            ax.plot(s.x, s.y, color=s.color, lw=s.width, ls=style, label=s.label or None)
        elif s.kind == "points":
            ax.scatter(s.x, s.y, s=s.width, marker=_MARKERS[s.marker], color=s.color, label=s.label or None,
                       zorder=3)
        elif s.kind == "vline":
            for x in s.x:
                ax.axvline(x, color=s.color, lw=s.width, ls=style)
        else:
            for x, y, t in zip(s.x, s.y, s.text):
                ax.text(x, y, t, ha="center", va="bottom", fontsize=8, color=s.color)
    if view.log_y:
        ax.set_yscale("log")
    if view.xlim is not None:
        ax.set_xlim(*view.xlim)
    if view.ylim is not None and all(math.isfinite(v) for v in view.ylim):
        ax.set_ylim(*view.ylim)
    if view.xticks is not None:
        ax.set_xticks(view.xticks)
    ax.set_title(view.title, fontsize=9)
    ax.set_xlabel(view.xlabel)
    ax.set_ylabel(view.ylabel)
    ax.grid(alpha=0.25)
    if view.legend != "none" and any(s.label for s in view.series if s.kind in ("line", "points")):
        ax.legend(fontsize=7, loc={"top-right": "upper right", "top-left": "upper left"}[view.legend])
    return ax


def figure(views, baseline=None, title: str | None = None, ncols: int | None = None,
           panel_size: tuple[float, float] = (5.6, 3.4)) -> Figure:
    """A matplotlib ``Figure`` with one axes per view.

    Parameters
    ----------
    views : sequence of View
    baseline : sequence of View, optional
        A grey baseline for each view (same order).
    title : str, optional
        Figure title.
    ncols : int, optional
        Columns of the grid (default: up to 3).
    panel_size : tuple of float
        Width and height of one panel, inches.
    """
    views = list(views)
    ncols = ncols or min(3, len(views))
    nrows = math.ceil(len(views) / ncols)
    fig = Figure(figsize=(panel_size[0] * ncols, panel_size[1] * nrows + (0.4 if title else 0)),
                 layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
    for ax, view, base in zip(axes, views, baseline or [None] * len(views)):
        draw(view, ax, base)
    for ax in axes[len(views):]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig
