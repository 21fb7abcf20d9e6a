"""What each gearlab figure shows, independent of the library that draws it.

A *view* function turns one result into a :class:`View`: titled axes with SI units and a list
of :class:`Series` (lines, points, vertical marks, text). The interactive panels
(:class:`gearlab.plot.Panel`, bqplot) and the static figures (:func:`gearlab.plot.figure`,
matplotlib) both draw views, so a dashboard, a lesson, a script and ``gearlab report`` show the
same figure. Long series are reduced to a min/max envelope of at most ``points`` points, which
looks the same at any screen or print resolution and keeps the browser fast.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from typing import TYPE_CHECKING

import numpy as np

from ..analysis import envelope, phase_portrait, poincare_section
from ..model import COORDINATES

if TYPE_CHECKING:
    from ..acoustics import NoiseSweep, SoundLevels
    from ..analysis import Spectrum
    from ..model import MeshTable
    from ..montecarlo import MonteCarloResult
    from ..params import GearPair
    from ..simulate import Response
    from ..stiffness import MeshStiffness
    from ..sweep import SpeedSweep

__all__ = ["Series", "View", "trace", "spectrum", "phase", "stiffness", "sound", "pair_loads",
           "speed_sweep", "noise_sweep", "distribution", "POINTS", "GREY", "COLORS"]

#: the most points a view gives any one series
POINTS = 1600
#: colour of a baseline
GREY = "#b0b0b0"
#: colours of the pinion, the gear, and further series in turn
COLORS = {"pinion": "#1f77b4", "gear": "#d62728"}
_CYCLE = ("#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2")


@dataclass(frozen=True)
class Series:
    """One thing drawn on a view.

    Attributes
    ----------
    x, y : ndarray
        Data in the view's axis units (``y`` is ignored for ``kind="vline"``).
    label : str
        Legend entry (empty: none).
    color : str
        CSS/matplotlib colour.
    kind : str
        ``"line"``, ``"points"``, ``"vline"`` (a vertical line at each ``x``) or ``"text"``
        (``text`` at each (x, y)).
    dashed : bool
        Dashed line.
    width : float
        Line width (points: marker area), px.
    text : tuple of str
        The labels of a ``"text"`` series.
    marker : str
        Marker of a ``"points"`` series: ``"circle"`` or ``"triangle-down"``.
    """

    x: np.ndarray
    y: np.ndarray
    label: str = ""
    color: str = "#1f77b4"
    kind: str = "line"
    dashed: bool = False
    width: float = 1.2
    text: tuple = ()
    marker: str = "circle"

    def grey(self) -> "Series":
        """This series as a baseline: grey, thin, no legend entry."""
        return replace(self, color=GREY, label="", width=1.0 if self.kind == "line" else self.width)


@dataclass(frozen=True)
class View:
    """Axes and what is on them.

    Attributes
    ----------
    title, xlabel, ylabel : str
        The axis labels carry SI units, e.g. ``"t (s)"``.
    series : tuple of Series
    log_y : bool
        Logarithmic y axis.
    xlim, ylim : tuple of float, optional
        Axis ranges (None: fit the data).
    xticks : tuple of float, optional
        Where the x ticks go (None: the drawing library's choice).
    legend : str
        The corner the legend takes: ``"top-right"`` or ``"top-left"`` (a spectrum's, whose mesh
        harmonics are labelled along the top, and whose low frequencies leave the top left free),
        or ``"none"`` where the title says it all (a phase portrait, whose orbit fills the corners).
    """

    title: str
    xlabel: str
    ylabel: str
    series: tuple = ()
    log_y: bool = False
    xlim: tuple | None = None
    ylim: tuple | None = None
    xticks: tuple | None = field(default=None)
    legend: str = "top-right"


def _unit(coordinate: str, kind: str = "acceleration") -> str:
    base = "rad" if coordinate == "theta" else "m"
    return base + {"displacement": "", "velocity": "/s", "acceleration": "/s²"}[kind]


def _legend_top(lo: float, hi: float, entries: int, log: bool = False) -> float:
    """The top of a y axis whose data spans ``lo`` … ``hi`` that leaves a band above the data for a
    legend of ``entries`` rows (a row takes about a tenth of a panel's height), so that it covers none."""
    share = 0.05 + 0.1 * entries
    if log:
        return 10 ** (math.log10(lo) + (math.log10(hi) - math.log10(lo)) / (1 - share))
    return lo + (hi - lo) / (1 - share)


def _check(name: str, value, options) -> None:
    if value not in options:
        raise ValueError(f"{name} {value!r} is not one of {', '.join(map(str, options))}")


def trace(response: "Response", coordinate: str = "y", periods: float | None = 10, points: int = POINTS) -> View:
    """Accelerations of the pinion and the gear in one coordinate against time.

    Parameters
    ----------
    response : Response
    coordinate : str
        ``"x"``, ``"y"`` or ``"theta"``.
    periods : float or None
        Show the last this number of mesh periods at full resolution; None: the whole run
        as a min/max envelope.
    points : int
        The most points per series.
    """
    _check("coordinate", coordinate, ("x", "y", "theta"))
    unit = _unit(coordinate)
    t = response.t
    n = len(t) if periods is None else min(len(t), math.ceil(periods / response.mesh_frequency * response.sample_rate))
    series = tuple(Series(*envelope(t[-n:], response.acceleration[f"{m}_{coordinate}"][-n:], points // 2),
                          label=m, color=COLORS[m]) for m in ("pinion", "gear"))
    span = "whole run" if periods is None else f"last {periods:g} mesh periods"
    lo, hi = min(float(s.y.min()) for s in series), max(float(s.y.max()) for s in series)
    pad = 0.05 * (hi - lo) or 0.05 * abs(hi) or 1.0                   # the axis contains every sample
    return View(f"{coordinate.replace('theta', 'θ')} acceleration, {span}", "t (s)",
                f"{coordinate} acceleration ({unit})", series, ylim=(lo - pad, _legend_top(lo - pad, hi + pad, 2)))


def spectrum(spec: "Spectrum", f_max: float | None = None, points: int = POINTS, sidebands: bool = True) -> View:
    """A power spectral density on a log scale, with the mesh harmonics marked and the
    sidebands at shaft orders shown as ▼.

    Parameters
    ----------
    spec : Spectrum
        From :func:`gearlab.psd`.
    f_max : float, optional
        Highest frequency shown, Hz (default 3.5 f_m); at most the spectrum's own highest, its
        Nyquist frequency (a fast pinion's 2 f_m can lie beyond it: no harmonic is marked where
        there is no spectrum).
    points : int
        The most points of the curve.
    sidebands : bool
        Mark the sidebands found by :meth:`Spectrum.peaks`.
    """
    fm = spec.mesh_frequency
    f_max = min(3.5 * fm if f_max is None else float(f_max), float(spec.frequency[-1]))
    keep = spec.frequency <= f_max
    f, p = envelope(spec.frequency[keep], np.maximum(spec.density[keep], np.finfo(float).tiny), points // 2)
    top = float(p.max())
    bottom = max(float(p.min()), top * 1e-10)          # ten decades, not the numerical floor
    harmonics = np.arange(1, int(f_max // fm) + 1) * fm
    series = [Series(f, p, label="PSD", color="#2ca02c")]
    if harmonics.size:
        series += [Series(harmonics, np.zeros_like(harmonics), color="#555555", kind="vline", dashed=True, width=0.8),
                   Series(harmonics, np.full_like(harmonics, top * 10), color="#333333", kind="text",
                          text=tuple("f_m" if h == 1 else f"{h}f_m" for h in range(1, len(harmonics) + 1)))]
    if sidebands:
        peaks = [pk for pk in spec.peaks() if "×f_" in pk.label]
        if peaks:
            series.append(Series(np.array([pk.frequency for pk in peaks]), np.array([pk.density * 3 for pk in peaks]),
                                 label="sidebands (shaft orders)", color="#ff7f0e", kind="points", width=30,
                                 marker="triangle-down"))
    name = spec.quantity.replace("_theta", " θ").replace("_", " ")
    return View(f"{name} {spec.kind} spectrum (Welch)", "f (Hz)", f"PSD (({spec.unit})²/Hz)",
                tuple(series), log_y=True, xlim=(0.0, f_max),
                ylim=(bottom, _legend_top(bottom, top * 30, sum(bool(s.label) for s in series), log=True)),
                xticks=tuple(np.arange(0, f_max + 1e-9, fm)), legend="top-left")


def phase(response: "Response", quantity: str = "dte", points: int = POINTS) -> View:
    """The phase portrait of the DTE (or a coordinate) over its last ``points`` samples, with
    the Poincaré section (one point per mesh period) on it.

    Parameters
    ----------
    response : Response
    quantity : str
        ``"dte"`` or a coordinate name (``pinion_y`` …).
    points : int
        Samples shown (the most recent), and the most Poincaré points.
    """
    _check("quantity", quantity, ("dte",) + COORDINATES)
    x, v = phase_portrait(response, quantity)
    px, pv = poincare_section(response, quantity)
    unit = "rad" if quantity.endswith("theta") else "m"
    name = "DTE" if quantity == "dte" else quantity.replace("_", " ")
    return View(f"{name} phase portrait (•: once per mesh period)",
                f"{name} ({unit})", f"{name} velocity ({unit}/s)",
                (Series(x[-points:], v[-points:], label="trajectory", color="#9467bd", width=0.8),
                 Series(px[-points:], pv[-points:], label="Poincaré", color="black", kind="points", width=12)),
                legend="none")


def stiffness(mesh: "MeshStiffness | MeshTable", pair: "GearPair | None" = None, n: int = 720) -> View:
    """Mesh stiffness over one mesh period: the total and each tooth pair slot.

    Parameters
    ----------
    mesh : MeshStiffness or MeshTable
        From :func:`gearlab.mesh_stiffness` or :func:`gearlab.mesh_table`.
    pair : GearPair, optional
        Unused by the view itself; accepted so ``mesh.plot(pair)`` reads naturally.
    n : int
        Phases evaluated for a :class:`MeshTable`.
    """
    if hasattr(mesh, "slot_stiffness"):                 # a MeshTable
        phase_ = np.arange(n) / n
        slots = mesh.slot_stiffness(phase_).T
        total = slots.sum(axis=0)
    else:
        phase_, slots, total = mesh.phase, mesh.pairs, mesh.stiffness
    series = [Series(phase_, total, label="total", color="black", width=1.8)]
    series += [Series(phase_, k, label=f"pair slot {j}", color=_CYCLE[j % len(_CYCLE)])
               for j, k in enumerate(slots)]
    return View("mesh stiffness over one mesh period", "phase in the mesh period (1)",
                "stiffness (N/m)", tuple(series), ylim=(0.0, 1.08 * float(total.max())))


def sound(levels: "SoundLevels", points: int = POINTS) -> View:
    """Sound pressure level of every line and at the mesh harmonics.

    Parameters
    ----------
    levels : SoundLevels
        From :func:`gearlab.acoustics.sound_pressure_levels`.
    points : int
        The most points of the line spectrum.
    """
    f, y = envelope(levels.line_frequencies, levels.line_total, points // 2)
    top = float(max(levels.line_total.max(), levels.total.max()))
    f_m = levels.mesh_frequency
    estimate = " — estimate" if levels.transfer_functions.is_estimate else ""
    return View(f"SPL of the {levels.member} (LOA + OLOA){estimate}", "f (Hz)",
                "SPL (dB re 20 µPa)",
                (Series(f, y, label="all lines", color="#2ca02c", width=1.0),
                 Series(levels.frequencies, levels.total, label="mesh harmonics", color="#d62728",
                        kind="points", width=40)),
                xlim=(0.0, (len(levels.frequencies) + 0.5) * f_m), ylim=(top - 90.0, _legend_top(top - 90.0, top + 5.0, 2)),
                xticks=tuple(levels.frequencies))


def pair_loads(response: "Response", periods: int = 3, points: int = POINTS) -> View:
    """Normal load of each tooth pair slot and their total over the last whole mesh periods,
    against the time in mesh periods from the start of the window: two runs of one pair at one
    speed share the window and the mesh phase, so a baseline lies under the run it compares.

    Parameters
    ----------
    response : Response
    periods : int
        Number of mesh periods shown.
    points : int
        The most points per series.
    """
    cycles = response.t * response.mesh_frequency                    # the mesh phase, in periods
    start = math.floor(cycles[-1] + 1e-9) - periods
    keep = slice(int(np.searchsorted(cycles, start - 1e-9)), int(np.searchsorted(cycles, start + periods + 1e-9)))
    x = cycles[keep] - start
    series = [Series(*envelope(x, response.pair_loads[keep, i], points // 2), label=f"slot {i}",
                     color=_CYCLE[i % len(_CYCLE)]) for i in range(response.pair_loads.shape[1])]
    series.append(Series(*envelope(x, response.mesh_force[keep], points // 2), label="total", color="black",
                         dashed=True, width=1.0))
    return View(f"tooth pair loads, last {periods:g} whole mesh periods", "t (mesh periods)",
                "normal load (N)", tuple(series), xlim=(0.0, float(periods)), xticks=tuple(range(periods + 1)))


_SWEPT = {"rms_dte": ("RMS DTE", "m"), "dynamic_factor": ("dynamic factor", "1"),
          "separated": ("time out of contact", "1")}


def speed_sweep(sweep: "SpeedSweep", quantity: str = "rms_dte") -> View:
    """A speed sweep: RMS DTE (or one coordinate's acceleration std) against speed.

    Parameters
    ----------
    sweep : SpeedSweep
        From :func:`gearlab.speed_sweep`.
    quantity : str
        ``"rms_dte"``, ``"dynamic_factor"`` (largest mesh force over the static load),
        ``"separated"`` (fraction of the time), or a coordinate name (``pinion_y`` …) for its
        acceleration std.
    """
    _check("quantity", quantity, tuple(_SWEPT) + COORDINATES)
    if quantity in _SWEPT:
        y, (name, unit) = getattr(sweep, quantity), _SWEPT[quantity]
    else:
        c = quantity.split("_")[1]
        y, name, unit = sweep.acceleration_std[:, COORDINATES.index(quantity)], f"{quantity} acc. std", _unit(c)
    f_peak, rpm_peak = sweep.peak()
    return View(f"{name} against speed (RMS DTE peak at {rpm_peak:.0f} rpm, f_m = {f_peak:.0f} Hz)",
                "speed (rpm)",
                f"{name} ({unit})", (Series(sweep.speed_rpm, y, label=f"{name}, {sweep.direction}", color="#1f77b4"),
                                     Series(sweep.speed_rpm, y, color="#1f77b4", kind="points", width=16)))


def noise_sweep(sweep: "NoiseSweep") -> View:
    """Sound pressure levels at each mesh harmonic, and overall, against the swept parameter
    (logarithmic parameter axis in doublings).

    Parameters
    ----------
    sweep : NoiseSweep
        From :func:`gearlab.acoustics.noise_sweep`.
    """
    unit = {"torque": "N·m", "speed": "rpm", "waviness": "m"}[sweep.parameter]
    series = [Series(sweep.values, sweep.levels[:, k], label=f"{k + 1} f_m", color=_CYCLE[k % len(_CYCLE)])
              for k in range(sweep.levels.shape[1])]
    series.append(Series(sweep.values, sweep.overall, label=f"overall ({sweep.per_doubling(True):+.1f} dB/doubling)",
                         color="black", width=2.0))
    return View(f"sound pressure level against {sweep.parameter}", f"{sweep.parameter} ({unit})",
                "SPL (dB re 20 µPa)", tuple(series))


def distribution(result: "MonteCarloResult", coordinate: str = "pinion_y", bins: int = 30) -> View:
    """Histograms of a Monte Carlo ensemble's acceleration std, one per scenario, with the
    ensemble mean (solid) and its 95 % confidence interval (dashed).

    Parameters
    ----------
    result : MonteCarloResult
        From :func:`gearlab.monte_carlo`.
    coordinate : str
        ``pinion_x`` … ``gear_theta``.
    bins : int
        Histogram bins (shared by the scenarios).
    """
    _check("coordinate", coordinate, COORDINATES)
    i = COORDINATES.index(coordinate)
    samples = result.samples[:, :, i]
    edges = np.histogram_bin_edges(samples, bins=bins)
    series = []
    for k in range(samples.shape[0]):
        counts, _ = np.histogram(samples[k], edges)
        colour = _CYCLE[k % len(_CYCLE)]
        est = result.std(coordinate, k)
        sc = result.scenarios[k]
        what = " + ".join(n for n, on in (("random error", sc.random_error), ("random friction", sc.random_friction))
                          if on) or "deterministic"
        series.append(Series(np.repeat(edges, 2), np.concatenate([[0], np.repeat(counts, 2), [0]]),
                             label=f"{what}: {est}", color=colour))
        series.append(Series(np.array([est.mean]), np.zeros(1), color=colour, kind="vline"))
        if np.isfinite(est.low):
            series.append(Series(np.array([est.low, est.high]), np.zeros(2), color=colour, kind="vline", dashed=True))
    unit = _unit(coordinate.split("_")[1])
    return View(f"{coordinate} acceleration std over {samples.shape[1]} realisations (mean, 95 % interval)",
                f"{coordinate} acceleration std ({unit})", "realisations (count)", tuple(series))
