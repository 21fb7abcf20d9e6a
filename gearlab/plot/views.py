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

from ..signals import COORDINATES, envelope, phase_portrait, poincare_section

if TYPE_CHECKING:
    from ..acoustics import NoiseSweep, SoundLevels
    from ..model import MeshTable
    from ..montecarlo import MonteCarloResult
    from ..params import GearPair
    from ..simulate import Response
    from ..spectra import Spectrum
    from ..stiffness import MeshStiffness
    from ..sweep import SpeedSweep

__all__ = ["Series", "View", "trace", "spectrum", "phase", "stiffness", "sound", "pair_loads",
           "speed_sweep", "noise_sweep", "distribution", "response_views", "monte_carlo_views", "POINTS", "GREY", "COLORS",
           "Reading", "readings", "describe", "table", "number"]

#: the most points a view gives any one series
POINTS = 1600
#: colour of a baseline (3.0:1 against white, lighter than every current line)
GREY = "#949494"
#: colours of the pinion and the gear (Okabe–Ito blue and vermillion, told apart in every colour
#: vision; the gear's line is also dashed)
COLORS = {"pinion": "#0072b2", "gear": "#d55e00"}
#: further series in turn: the Okabe–Ito colours, the darker first (at least 3:1 against white);
#: every second series is dashed as well (:func:`_dashed`)
_CYCLE = ("#0072b2", "#d55e00", "#009e73", "#cc79a7", "#000000", "#e69f00")


def _dashed(i: int) -> bool:
    """Series ``i`` of a cycle is dashed when odd: neighbours differ in more than colour."""
    return i % 2 == 1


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
        The labels of a ``"text"`` series (of ``"points"``: what each point is, for the text
        alternative).
    marker : str
        Marker of a ``"points"`` series: ``"circle"`` or ``"triangle-down"``.
    """

    x: np.ndarray
    y: np.ndarray
    label: str = ""
    color: str = "#0072b2"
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
                          label=m, color=COLORS[m], dashed=m == "gear") for m in ("pinion", "gear"))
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
    series = [Series(f, p, label="PSD", color="#009e73")]
    if harmonics.size:
        series += [Series(harmonics, np.zeros_like(harmonics), color="#555555", kind="vline", dashed=True, width=0.8),
                   Series(harmonics, np.full_like(harmonics, top * 10), color="#333333", kind="text",
                          text=tuple("f_m" if h == 1 else f"{h}f_m" for h in range(1, len(harmonics) + 1)))]
    if sidebands:
        peaks = [pk for pk in spec.peaks() if "×f_" in pk.label]
        if peaks:
            series.append(Series(np.array([pk.frequency for pk in peaks]), np.array([pk.density * 3 for pk in peaks]),
                                 label="sidebands (shaft orders)", color="#d55e00", kind="points", width=30,
                                 marker="triangle-down", text=tuple(pk.label for pk in peaks)))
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
                (Series(x[-points:], v[-points:], label="trajectory", color="#cc79a7", width=1.0),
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
    series += [Series(phase_, k, label=f"pair slot {j}", color=_CYCLE[j % len(_CYCLE)], dashed=_dashed(j))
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
                (Series(f, y, label="all lines", color="#009e73", width=1.0),
                 Series(levels.frequencies, levels.total, label="mesh harmonics", color="#d55e00",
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
                     color=_CYCLE[i % len(_CYCLE)], dashed=_dashed(i)) for i in range(response.pair_loads.shape[1])]
    series.append(Series(*envelope(x, response.mesh_force[keep], points // 2), label="total", color="black",
                         width=1.8))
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
                f"{name} ({unit})", (Series(sweep.speed_rpm, y, label=f"{name}, {sweep.direction}", color="#0072b2"),
                                     Series(sweep.speed_rpm, y, color="#0072b2", kind="points", width=16)))


def noise_sweep(sweep: "NoiseSweep") -> View:
    """Sound pressure levels at each mesh harmonic, and overall, against the swept parameter
    (logarithmic parameter axis in doublings).

    Parameters
    ----------
    sweep : NoiseSweep
        From :func:`gearlab.acoustics.noise_sweep`.
    """
    unit = {"torque": "N·m", "speed": "rpm", "waviness": "m"}[sweep.parameter]
    series = [Series(sweep.values, sweep.levels[:, k], label=f"{k + 1} f_m", color=_CYCLE[k % len(_CYCLE)],
                     dashed=_dashed(k))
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
                             label=f"{what}: {est}", color=colour, dashed=_dashed(k)))
        series.append(Series(np.array([est.mean]), np.zeros(1), color=colour, kind="vline"))
        if np.isfinite(est.low):
            series.append(Series(np.array([est.low, est.high]), np.zeros(2), color=colour, kind="vline", dashed=True))
    unit = _unit(coordinate.split("_")[1])
    return View(f"{coordinate} acceleration std over {samples.shape[1]} realisations (mean, 95 % interval)",
                f"{coordinate} acceleration std ({unit})", "realisations (count)", tuple(series))


def response_views(response: "Response", coordinate: str = "y", periods: float | None = 10) -> list[View]:
    """A response's standard views: the :func:`trace` of one coordinate, the :func:`spectrum` of the
    pinion's acceleration in it, and the DTE's :func:`phase` portrait.

    Parameters
    ----------
    response : Response
    coordinate : str
        ``"x"``, ``"y"`` or ``"theta"``.
    periods : float or None
        The trace's last this number of mesh periods (None: the whole run).
    """
    return [trace(response, coordinate, periods), spectrum(response.psd(f"pinion_{coordinate}")), phase(response)]


def monte_carlo_views(result: "MonteCarloResult",
                      coordinates: tuple[str, ...] = ("pinion_x", "pinion_y", "pinion_theta")) -> list[View]:
    """A Monte Carlo ensemble's standard views: the :func:`distribution` of each coordinate's
    acceleration std.

    Parameters
    ----------
    result : MonteCarloResult
    coordinates : tuple of str
        ``pinion_x`` … ``gear_theta``, one view each.
    """
    return [distribution(result, c) for c in coordinates]


# -- text alternatives ---------------------------------------------------------------------
# What a figure shows in words and as a table, read off the view itself (so every backend, the
# dashboards, the lessons, ``.plot()`` and the report say the same, and say what is drawn).

_PREFIXES = {-9: "n", -6: "µ", -3: "m", 0: "", 3: "k", 6: "M", 9: "G"}


@dataclass(frozen=True)
class Reading:
    """One number a figure shows, for its text alternative.

    Attributes
    ----------
    series : str
        What it belongs to (``"pinion"``, ``"f_m"``, ``"Poincaré"`` …).
    quantity : str
        What it is (``"peak |y|"``, ``"RMS"``, ``"PSD"`` …).
    value : float
        In ``unit``.
    unit : str
        The view's unit of the value (``"m/s²"``, ``"dB"`` …).
    at : float or None
        Where on the x axis, in ``at_unit`` (None: over the whole series).
    at_unit : str
    """

    series: str
    quantity: str
    value: float
    unit: str
    at: float | None = None
    at_unit: str = ""

    @property
    def text(self) -> str:
        """The value as the description writes it (``"8.1 km/s²"``)."""
        return number(self.value, self.unit)

    @property
    def at_text(self) -> str:
        """Where, as the description writes it (``"1.10 kHz"``), or ``""``."""
        return "" if self.at is None else number(self.at, self.at_unit, 3)


def number(value: float, unit: str, digits: int = 2) -> str:
    """``value`` in ``unit`` to ``digits`` significant figures, with an SI prefix where the unit
    takes one (``8.1 km/s²``, ``1.10 kHz``, ``3.2e4 (m/s²)²/Hz``, ``78.2 dB``).

    Parameters
    ----------
    value : float
        The number, in ``unit`` (any: m, Hz, dB …).
    unit : str
        ``""`` or ``"1"`` for a plain number.
    digits : int
        Number of significant figures.
    """
    if not math.isfinite(value):
        return f"{value} {unit}".strip()
    if unit.startswith("dB"):
        return f"{value:.1f} dB"
    prefixable = unit.split("/")[0].split("·")[0] in ("m", "rad", "N", "Hz", "s", "Pa") and "²/Hz" not in unit
    if value == 0:
        return f"0 {unit}".strip() if unit not in ("1",) else "0"
    exp = math.floor(math.log10(abs(value)))
    if prefixable:
        k = min(max(3 * math.floor(exp / 3), -9), 9)
        m = value / 10.0 ** k
        decimals = max(0, digits - 1 - math.floor(math.log10(abs(m))))
        if round(abs(m), decimals) >= 1000 and k < 9:                   # 999.7 -> 1.0 k
            k, m, decimals = k + 3, m / 1000, digits - 1
        return f"{m:.{decimals}f} {_PREFIXES[k]}{unit}"
    if -2 <= exp < 4:
        text = f"{value:.{max(0, digits - 1 - exp)}f}"
    else:
        mantissa, e = f"{value:.{digits - 1}e}".split("e")
        text = f"{mantissa}e{int(e)}"
    return text if unit in ("", "1") else f"{text} {unit}"


def _axis_unit(label: str) -> str:
    """The unit in an axis label's last parentheses: ``"PSD ((m/s²)²/Hz)"`` -> ``"(m/s²)²/Hz"``."""
    if not label.endswith(")"):
        return ""
    depth = 0
    for i in range(len(label) - 1, -1, -1):
        depth += {")": 1, "(": -1}.get(label[i], 0)
        if depth == 0:
            return label[i + 1:-1]
    return ""


def _level_near(series: Series, x: float, width: float) -> float:
    near = np.abs(np.asarray(series.x, float) - x) <= width
    return float(np.max(np.asarray(series.y, float)[near])) if near.any() else math.nan


def _uniform(x: np.ndarray) -> bool:
    d = np.diff(x)
    return d.size > 0 and bool(np.allclose(d, d[0], rtol=1e-6, atol=0))


def _orbit(points: Series, trajectory: Series | None, last: int = 32) -> tuple[int, int]:
    """(distinct Poincaré points among the last ``last``, repeat period or 0 for none): two
    points are one when within 1 % of the trajectory's extent in both coordinates."""
    px, pv = (np.asarray(a, float)[-last:] for a in (points.x, points.y))
    ref = trajectory if trajectory is not None else points
    span = [max(float(np.ptp(np.asarray(a, float))), np.finfo(float).tiny) for a in (ref.x, ref.y)]
    q = np.column_stack([px / span[0], pv / span[1]])
    centres: list[np.ndarray] = []
    for p in q:
        if not any(np.all(np.abs(p - c) <= 0.01) for c in centres):
            centres.append(p)
    k = len(centres)
    periodic = k <= 8 and len(q) > k and bool(np.all(np.abs(q[k:] - q[:-k]) <= 0.01))
    return k, (k if periodic else 0)


def readings(view: View) -> list[Reading]:
    """The numbers a view shows, in the order :func:`describe` says them.

    Lines: the peak magnitude and RMS of a signal about zero (RMS only where it is drawn at full
    resolution: a long run's min/max envelope has no RMS), a level's (dB) highest value and
    where, else the lowest and highest value and the mean; a spectrum's level at each mesh harmonic, at each sideband marked and its
    strongest level; points: each one (up to 8) or their count and range; a phase portrait's
    distinct Poincaré points.

    Parameters
    ----------
    view : View
    """
    yu, xu = _axis_unit(view.ylabel), _axis_unit(view.xlabel)
    out: list[Reading] = []
    labels = next((s for s in view.series if s.kind == "text"), None)
    curve = next((s for s in view.series if s.kind == "line"), None)
    if view.log_y and labels is not None and curve is not None:           # a spectrum
        f = np.asarray(curve.x, float)
        width = 1.5 * float(np.median(np.diff(f))) if f.size > 1 else 0.0
        for x, name in zip(labels.x, labels.text):
            out.append(Reading(name, "PSD", _level_near(curve, float(x), max(width, 0.004 * float(x))), yu,
                               float(x), xu))
        top = int(np.argmax(curve.y))
        out.append(Reading(curve.label or "curve", "highest", float(curve.y[top]), yu, float(curve.x[top]), xu))
        for s in view.series:
            if s.kind == "points":
                for x, name in zip(s.x, s.text or [s.label] * len(s.x)):
                    out.append(Reading(name, "PSD", _level_near(curve, float(x), width), yu, float(x), xu))
        return out
    trajectory = next((s for s in view.series if s.kind == "line" and s.label == "trajectory"), None)
    if trajectory is not None:
        tx, tv = np.asarray(trajectory.x, float), np.asarray(trajectory.y, float)
        out += [Reading("trajectory", "displacement lowest", float(tx.min()), xu),
                Reading("trajectory", "displacement highest", float(tx.max()), xu),
                Reading("trajectory", "velocity peak", float(np.abs(tv).max()), yu)]
    for s in view.series:
        if not s.label or s.kind not in ("line", "points") or not len(s.x) or s is trajectory:
            continue
        x, y = np.asarray(s.x, float), np.asarray(s.y, float)
        if s.label == "Poincaré":
            k, period = _orbit(s, trajectory)
            out += [Reading(s.label, "points", float(len(x)), "1"), Reading(s.label, "distinct", float(k), "1"),
                    Reading(s.label, "period", float(period), "1")]
        elif s.kind == "points" and len(x) <= 8:
            out += [Reading(s.label, "value", float(v), yu, float(a), xu) for a, v in zip(x, y)]
        elif s.kind == "points":
            out += [Reading(s.label, "points", float(len(x)), "1"), Reading(s.label, "lowest", float(y.min()), yu),
                    Reading(s.label, "highest", float(y.max()), yu)]
        elif yu.startswith("dB"):                                # a level: its highest
            top = int(np.argmax(y))
            out.append(Reading(s.label, "highest", float(y[top]), yu, float(x[top]), xu))
        elif y.min() < 0 < y.max():
            out.append(Reading(s.label, "peak |y|", float(np.abs(y).max()), yu))
            if _uniform(x):
                out.append(Reading(s.label, "RMS", float(np.sqrt(np.mean(y ** 2))), yu))
        else:
            out += [Reading(s.label, "lowest", float(y.min()), yu), Reading(s.label, "highest", float(y.max()), yu),
                    Reading(s.label, "mean", float(np.mean(y)), yu)]
    return out


def _db_below(top: float, level: float) -> str:
    return f"{10 * math.log10(top / level):.0f} dB below" if top > 0 and level > 0 else "level unknown"


def describe(view: View) -> str:
    """The text alternative of a figure: what it shows and its salient numbers, e.g.
    ``"y acceleration, last 10 mesh periods: pinion ±8.1 km/s², RMS 4.0 km/s²; gear …"``.

    Made from the view alone (see :func:`readings`), so it follows the data drawn.

    Parameters
    ----------
    view : View
    """
    rs = readings(view)

    def by(series: str, quantity: str) -> Reading | None:
        return next((r for r in rs if r.series == series and r.quantity == quantity), None)

    parts: list[str] = []
    if any(r.series == "Poincaré" for r in rs):                              # a phase portrait
        n, k, period = (int(by("Poincaré", q).value) for q in ("points", "distinct", "period"))
        lo, hi, vpk = (by("trajectory", q) for q in ("displacement lowest", "displacement highest", "velocity peak"))
        if lo is not None:
            parts.append(f"displacement {lo.text} to {hi.text}, velocity up to ±{vpk.text}")
        if period == 1:
            parts.append("one closed orbit, 1 Poincaré point (period 1)")
        elif period:
            parts.append(f"a closed orbit through {period} Poincaré points (period {period})")
        else:
            parts.append(f"no closed orbit: the last Poincaré points fall in {k} separate places "
                         f"(of {n} drawn), a random, quasi-periodic or chaotic motion")
    elif view.log_y and any(r.quantity == "PSD" and r.at is not None for r in rs) and \
            any(s.kind == "text" for s in view.series):                     # a spectrum
        harmonics = [s for s in view.series if s.kind == "text"][0].text
        levels = {r.series: r for r in rs if r.series in harmonics}
        parts += [f"{name} {r.at_text} at {r.text}" for name, r in levels.items()]
        groups: dict = {}
        for r in rs:
            if r.series in harmonics or r.quantity != "PSD":
                continue
            base, _, order = r.series.partition(" + ") if " + " in r.series else r.series.partition(" − ")
            groups.setdefault((base, order), []).append(r)
        said = []
        for (base, order), members in groups.items():
            h = levels.get(base)
            if h is None:
                continue
            offset = abs(members[0].at - h.at)
            shaft = order.split("×f_")
            which = f" ({shaft[0]}× {shaft[1]} shaft)" if len(shaft) == 2 else ""
            strongest = max(m.value for m in members)
            sign = "±" if len(members) > 1 else ("+" if members[0].at > h.at else "−")
            said.append((strongest, f"{base} {sign} {number(offset, h.at_unit, 3)}{which} "
                                    f"{_db_below(h.value, strongest)}"))
        if said:
            said.sort(key=lambda t: -t[0])
            more = f" and {len(said) - 4} more" if len(said) > 4 else ""
            parts.append("sidebands " + ", ".join(t for _, t in said[:4]) + more)
        else:
            parts.append("no sidebands at shaft orders")
        top = next(r for r in rs if r.quantity == "highest")
        parts.append(f"highest {top.text} at {top.at_text}")
    else:
        for label in dict.fromkeys(r.series for r in rs):
            mine = {r.quantity: r for r in rs if r.series == label}
            if "peak |y|" in mine:
                text = f"±{mine['peak |y|'].text}" + (f", RMS {mine['RMS'].text}" if "RMS" in mine else "")
            elif "highest" in mine and "lowest" not in mine:
                text = f"highest {mine['highest'].text} at {mine['highest'].at_text}"
            elif "lowest" in mine:
                text = f"{mine['lowest'].text} to {mine['highest'].text}" + (
                    f", mean {mine['mean'].text}" if "mean" in mine else "") + (
                    f" over {int(mine['points'].value)} points" if "points" in mine else "")
            else:
                text = ", ".join(f"{r.text} at {r.at_text}" for r in rs if r.series == label)
            parts.append(f"{label} {text}")
    return f"{view.title}: " + "; ".join(parts) + "."


def table(view: View) -> tuple[tuple[str, ...], list[tuple[str, ...]]]:
    """The numbers of :func:`describe` as a table: (header, rows of text).

    Parameters
    ----------
    view : View
    """
    rows = [(r.series, r.quantity, r.at_text, r.text) for r in readings(view)]
    return ("series", "quantity", "at", "value"), rows
