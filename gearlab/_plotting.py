"""``.plot()`` and ``.figure()`` for every result type; the drawing is :mod:`gearlab.plot`'s."""

from __future__ import annotations

from typing import ClassVar


class Plottable:
    """Mixin of the result classes: they draw themselves through :func:`gearlab.plot.plot`."""

    #: the function of :mod:`gearlab.plot.views` that makes this result's standard view (or list of
    #: views), named here so that the plotting layer needs no result module (see
    #: :func:`gearlab.plot.views_of`)
    _views: ClassVar[str]

    def plot(self, backend: str | None = None, baseline=None, **options):
        """This result's standard figure: interactive (bqplot) in a notebook, a static
        matplotlib ``Figure`` elsewhere or with ``backend="matplotlib"``.

        Parameters
        ----------
        backend : str, optional
            ``"bqplot"`` or ``"matplotlib"``.
        baseline : same type, optional
            Drawn in grey underneath.
        **options
            Passed to the views, e.g. ``coordinate="x"`` (see :func:`gearlab.plot.views_of`).
        """
        from .plot import plot
        return plot(self, backend=backend, baseline=baseline, **options)

    def figure(self, baseline=None, **options):
        """This result's standard figure as a static ``matplotlib.figure.Figure``
        (``fig.savefig("run.pdf")``); the arguments are those of :meth:`plot`.

        Parameters
        ----------
        baseline : same type, optional
            Drawn in grey underneath.
        **options
            Passed to the views.
        """
        return self.plot(backend="matplotlib", baseline=baseline, **options)
