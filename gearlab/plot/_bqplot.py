"""Interactive panels (bqplot): a figure that draws :class:`~gearlab.plot.views.View` objects,
the current one in colour and a baseline in grey, reusing its marks from one view to the next
so that an update is one burst of binary-buffer messages. Under each figure its text
alternative (:func:`~gearlab.plot.views.describe`, and the numbers as a table on request)
follows every redraw; the figure is an image named by its title and described by that text."""

from __future__ import annotations

import math

import html

import anywidget
import bqplot as bq
import ipywidgets as W
import numpy as np
import traitlets

from ._a11y import INSTALL_JS
from .views import View, describe, table

__all__ = ["Panel", "Grid"]

#: the text alternative under a figure: it names and describes the panel's bqplot figure (role
#: img, aria-label, aria-describedby), which bqplot leaves without either, as the figure appears
#: and at every change
_ALT_ESM = INSTALL_JS + r"""
let count = 0;
function render({ model, el }) {
  installPageFixes();
  const id = "gearlab-alt-" + (++count) + "-" + Math.random().toString(36).slice(2, 8);
  const text = document.createElement("p"); text.id = id; text.className = "gearlab-alt";
  text.style.cssText = "margin:2px 8px;font-size:12px;color:#333;max-width:60em";
  const more = document.createElement("details"); more.className = "gearlab-alt-table";
  more.style.cssText = "margin:0 8px 6px;font-size:12px;color:#333";
  const summary = document.createElement("summary");
  const body = document.createElement("div");
  more.append(summary, body); el.append(text, more);
  const name = () => {
    const fig = el.closest(".gearlab-panel")?.querySelector(".bqplot.figure");
    if (!fig) return false;
    fig.setAttribute("role", "img");
    fig.setAttribute("aria-label", model.get("label"));
    fig.setAttribute("aria-describedby", id);
    // the drawing inside is one image to assistive technology, not a heap of tick labels
    for (const svg of fig.querySelectorAll("svg")) svg.setAttribute("aria-hidden", "true");
    return true;
  };
  const update = () => {
    text.textContent = model.get("description"); body.innerHTML = model.get("table");
    // named by its figure: three panels are not three alike "numbers of this figure"
    summary.textContent = "numbers of “" + model.get("label") + "” as a table";
    name();
  };
  for (const trait of ["label", "description", "table"]) model.on("change:" + trait, update);
  update();
  // the figure is drawn after this view or later (and again when the panel is redrawn)
  const panel = () => el.closest(".gearlab-panel");
  const watch = new MutationObserver(() => name());
  const start = () => { const p = panel(); if (p) { watch.observe(p, {childList: true}); name(); } else requestAnimationFrame(start); };
  start();
  return () => watch.disconnect();
}
export default { render };
"""


class FigureText(anywidget.AnyWidget):
    """The text alternative of one figure (see the module doc): ``label`` names it,
    ``description`` says what it shows, ``table`` is the HTML table of its numbers."""

    _esm = _ALT_ESM
    label = traitlets.Unicode("").tag(sync=True)
    description = traitlets.Unicode("").tag(sync=True)
    table = traitlets.Unicode("").tag(sync=True)


def _table_html(view: View) -> str:
    head, rows = table(view)
    cells = lambda tag, row: "".join(f"<{tag} style='padding:1px 8px;text-align:left'>{html.escape(c)}</{tag}>"  # noqa: E731
                                     for c in row)
    return (f"<table><caption style='text-align:left'>{html.escape(view.title)}</caption>"
            f"<thead><tr>{cells('th', head)}</tr></thead><tbody>"
            + "".join(f"<tr>{cells('td', r)}</tr>" for r in rows) + "</tbody></table>")


_MARK = {"line": bq.Lines, "points": bq.Scatter, "vline": bq.Lines, "text": bq.Label}


def _tick_format(lo: float, hi: float) -> str:
    """SI prefixes (``12.3µ``) unless the numbers read well as they are (up to 99 999, written
    out in full: ``10450``, not ``1.045e+4``)."""
    m = max(abs(lo), abs(hi))
    return (".4~g" if m < 1e4 else ".5~g") if 1e-2 <= m < 1e5 else ".3~s"


def _decades(lo: float, hi: float, most: int = 7) -> np.ndarray | None:
    """Ticks at whole decades (every second, third … so that at most ``most`` show) for a log axis
    spanning more than three decades; None below that (the library's 1-2-5 ticks read well)."""
    if not (0 < lo < hi and math.isfinite(hi)) or math.log10(hi / lo) <= 3:
        return None
    first, last = math.floor(math.log10(lo)), math.ceil(math.log10(hi))
    step = max(1, math.ceil((last - first + 1) / most))
    return 10.0 ** np.arange(first, last + 1, step)


def _round_ticks(lo: float, hi: float, most: int = 6) -> np.ndarray | None:
    """Ticks at round values (steps of 1, 2 or 5 times a power of ten, multiples of the step,
    so 0 where the range crosses it), at most ``most`` of them; None for an empty range. (bqplot
    spaces an axis's ``num_ticks`` evenly over its range: ``-168µ, -112µ, -55.1µ, 1.52µ``.)"""
    if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo):
        return None
    for step in (m * 10.0 ** math.floor(math.log10((hi - lo) / most)) for m in (1, 2, 5, 10, 20)):
        first, last = math.ceil(lo / step - 1e-9), math.floor(hi / step + 1e-9)
        if last - first + 1 <= most:
            return np.arange(first, last + 1) * step
    return None


def _data_range(view: View, axis: str) -> tuple[float, float]:
    values = [np.asarray(getattr(s, axis), float) for s in view.series
              if s.kind in ("line", "points") and len(s.x)]
    if not values:
        return 0.0, 1.0
    v = np.concatenate(values)
    v = v[np.isfinite(v)]
    return (float(v.min()), float(v.max())) if v.size else (0.0, 1.0)


class Panel:
    """One interactive figure.

    Parameters
    ----------
    title : str
        Shown until the first view arrives.
    height : str
        CSS height of the figure.

    Examples
    --------
    >>> from gearlab.plot import Panel, views
    >>> p = Panel()
    >>> p.show(views.View("t", "t (s)", "y (m)", (views.Series([0, 1], [0, 2], label="a"),)))
    >>> p.mark("a").y.tolist()
    [0.0, 2.0]
    """

    def __init__(self, title: str = "", height: str = "300px"):
        self._log = False
        self.x_scale = bq.LinearScale()
        self.x_axis = bq.Axis(scale=self.x_scale)
        self.y_axis = bq.Axis(orientation="vertical", label_offset="55px", scale=bq.LinearScale())
        self.figure = bq.Figure(title=title, marks=[], axes=[self.x_axis, self.y_axis], animation_duration=0,
                                fig_margin=dict(top=40, bottom=45, left=75, right=15), legend_location="top-right",
                                layout=W.Layout(width="100%", height=height, min_width="320px"))
        self._pool = {kind: [] for kind in _MARK}
        self._current, self._base = {}, {}
        self.view = None
        self.text = FigureText(label=title)
        self.box = W.VBox([self.figure, self.text], layout=W.Layout(width="100%", min_width="0"))
        self.box.add_class("gearlab-panel")

    @property
    def widget(self) -> W.VBox:
        """The figure with its text alternative, to lay out in a page."""
        return self.box

    def mark(self, label: str, baseline: bool = False):
        """The mark drawing the series labelled ``label`` of the current view (or of its baseline)."""
        return (self._base if baseline else self._current)[label]

    def _y_scale(self, log_y: bool):
        if log_y != self._log:
            self._log, old = log_y, self.y_axis.scale
            self.y_axis.scale = bq.LogScale() if log_y else bq.LinearScale()
            for pool in self._pool.values():
                for mark in pool:
                    mark.scales = {"x": self.x_scale, "y": self.y_axis.scale}
            old.close()
        return self.y_axis.scale

    def show(self, view: View, baseline: View | None = None) -> None:
        """Draw ``view`` (and ``baseline`` in grey underneath); axes follow ``view``."""
        ys = self._y_scale(view.log_y)
        lo, hi = view.ylim if view.ylim is not None else _data_range(view, "y")
        x0, x1 = view.xlim if view.xlim is not None else _data_range(view, "x")
        # the axes first: the page redraws an axis for new data as a transition that labels it
        # in the format it has then, and one changed after the data is overwritten by it (the
        # trace read "1.2e+4, 1e+4, 8000" once one run took it from 8000 to 14000 m/s²)
        with self.x_axis.hold_sync():
            self.x_axis.label = view.xlabel
            self.x_axis.tick_format = _tick_format(x0, x1)
            self.x_axis.tick_values = (np.asarray(view.xticks, float) if view.xticks is not None
                                       else _round_ticks(x0, x1))
        with self.y_axis.hold_sync():
            self.y_axis.label = view.ylabel
            self.y_axis.tick_format = _tick_format(lo, hi)
            self.y_axis.tick_values = _decades(lo, hi) if view.log_y else None
        scales = {"x": self.x_scale, "y": ys}
        used = {kind: 0 for kind in _MARK}
        marks, current, base = [], {}, {}
        drawn = [(s.grey(), base, s.label) for s in (baseline.series if baseline is not None else ())
                 if s.kind == "line"]
        drawn += [(s, current, s.label) for s in view.series]
        for series, index, label in drawn:
            pool = self._pool[series.kind]
            if used[series.kind] == len(pool):
                pool.append(_MARK[series.kind](x=np.zeros(0), y=np.zeros(0), scales=scales))
            mark = pool[used[series.kind]]
            used[series.kind] += 1
            with mark.hold_sync():
                for name, value in self._traits(series, scales, lo, hi, view.legend != "none").items():
                    setattr(mark, name, value)
            marks.append(mark)
            if label:
                index[label] = mark
        with self.figure.hold_sync():
            if [m.model_id for m in self.figure.marks] != [m.model_id for m in marks]:
                self.figure.marks = marks
            self.figure.title = view.title
            if view.legend != "none":
                self.figure.legend_location = view.legend
        with self.text.hold_sync():
            self.text.label, self.text.description, self.text.table = view.title, describe(view), _table_html(view)
        for scale, (a, b) in ((self.x_scale, (view.xlim or (None, None))), (ys, (view.ylim or (None, None)))):
            with scale.hold_sync():
                scale.min, scale.max = a, b
        self._current, self._base, self.view = current, base, view

    @staticmethod
    def _traits(s, scales, lo, hi, legend: bool) -> dict:
        x = np.asarray(s.x, float)
        common = {"scales": scales, "colors": [s.color], "visible": True}
        if s.kind == "text":
            return {**common, "x": x, "y": np.asarray(s.y, float), "text": list(s.text), "font_size": "11px",
                    "align": "middle"}
        if s.kind == "points":
            return {**common, "x": x, "y": np.asarray(s.y, float), "default_size": int(s.width),
                    "marker": s.marker, "labels": [s.label], "display_legend": legend and bool(s.label)}
        if s.kind == "vline":
            if not math.isfinite(lo) or not math.isfinite(hi):
                lo, hi = 0.0, 1.0
            x2 = np.repeat(x[:, None], 2, axis=1)
            y2 = np.tile([lo, hi], (len(x), 1)).astype(float)
            return {**common, "x": x2, "y": y2, "stroke_width": s.width, "colors": [s.color] * max(len(x), 1),
                    "line_style": "dashed" if s.dashed else "solid", "display_legend": False}
        return {**common, "x": x, "y": np.asarray(s.y, float), "stroke_width": s.width,
                "line_style": "dashed" if s.dashed else "solid", "labels": [s.label],
                "display_legend": legend and bool(s.label)}

    def close(self) -> None:
        """Close every widget of the panel (its marks, scales, axes and figure)."""
        for pool in self._pool.values():
            for mark in pool:
                mark.close()
        for w in (self.x_scale, self.y_axis.scale, self.x_axis, self.y_axis, self.figure, self.text, self.box):
            w.close()
        self._current, self._base = {}, {}

    def _ipython_display_(self):
        from IPython.display import display
        display(self.box)


class Grid:
    """Panels side by side, wrapping to the page width.

    Parameters
    ----------
    views : sequence of View
        One panel each.
    baseline : sequence of View, optional
        A baseline for each (same order).
    """

    def __init__(self, views, baseline=None):
        self.panels = [Panel() for _ in views]
        for panel, view, base in zip(self.panels, views, baseline or [None] * len(views)):
            panel.show(view, base)
        self.widget = W.GridBox([p.widget for p in self.panels],
                                layout=W.Layout(grid_template_columns="repeat(auto-fit, minmax(420px, 1fr))",
                                                grid_gap="6px"))

    def close(self) -> None:
        """Close the panels and the box."""
        for p in self.panels:
            p.close()
        self.widget.close()

    def _ipython_display_(self):
        from IPython.display import display
        display(self.widget)
