"""Analysis of a :class:`gearlab.Response`: statistics, the seeds' comparisons, spectra, phase space.

Functions take a response and return plain arrays or small frozen result objects; nothing
here integrates except the two comparison helpers, which call :func:`gearlab.simulate`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from typing import TYPE_CHECKING

import numpy as np

from ._plotting import Plottable
from .model import COORDINATES
from .params import GearPair, Operating, Scenario

if TYPE_CHECKING:
    from .simulate import Response

__all__ = ["envelope", "StdTable", "Comparison", "Spectrum", "Peak", "std_table", "compare",
           "random_error_effect", "random_friction_effect", "psd", "phase_portrait",
           "poincare_section", "signal", "QUANTITIES"]

#: what :func:`signal` can return besides the six coordinates
QUANTITIES = COORDINATES + ("dte", "mesh_force", "te")
_UNITS = {"x": "m", "y": "m", "theta": "rad"}


def _unit(quantity: str, kind: str) -> str:
    if quantity == "mesh_force":
        return "N"
    base = "m" if quantity in ("dte", "te") else _UNITS[quantity.split("_")[1]]
    return base + {"displacement": "", "velocity": "/s", "acceleration": "/s²"}[kind]


def signal(response, quantity: str, kind: str = "acceleration") -> tuple[np.ndarray, str]:
    """One series of a response and its SI unit.

    Parameters
    ----------
    quantity : str
        A coordinate (``pinion_x`` … ``gear_theta``), ``dte``, ``mesh_force`` or ``te``.
    kind : str
        ``displacement``, ``velocity`` or ``acceleration`` (coordinates and ``dte``).
    """
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity {quantity!r} is not one of {', '.join(QUANTITIES)}")
    if kind not in ("displacement", "velocity", "acceleration"):
        raise ValueError(f"kind {kind!r} is not one of displacement, velocity, acceleration")
    if quantity in ("mesh_force", "te"):
        return getattr(response, quantity), _unit(quantity, "displacement")
    if quantity == "dte":
        rb = response.pair.base_radius
        g = np.array([0.0, 1.0, rb.pinion, 0.0, -1.0, -rb.gear])
        series = {"displacement": response.displacement, "velocity": response.velocity,
                  "acceleration": response.acceleration}[kind]
        return series.array @ g, _unit("dte", kind)
    return getattr(response, kind)[quantity], _unit(quantity, kind)


def envelope(x: np.ndarray, y: np.ndarray, n_bins: int = 400) -> tuple[np.ndarray, np.ndarray]:
    """Reduce a long series to at most 2 n_bins points that keep every minimum and maximum
    a plot n_bins pixels wide can show (the min/max envelope)."""
    from ._kernels import minmax_envelope

    y = np.ascontiguousarray(y, dtype=float)
    if len(y) <= 2 * n_bins:
        return np.asarray(x, float), y
    idx = np.empty(2 * n_bins, dtype=np.int64)
    k = minmax_envelope(y, int(n_bins), idx)
    return np.asarray(x, float)[idx[:k]], y[idx[:k]]


# -- standard deviations and the seeds' comparisons --------------------------------------

@dataclass(frozen=True)
class StdTable:
    """Standard deviation of each acceleration, m/s² (rad/s² for the rotations)."""

    values: dict

    def __getitem__(self, coordinate: str) -> float:
        return self.values[coordinate]

    def to_text(self) -> str:
        """The seeds' layout: pinion and gear rows, x, y and torsional columns."""
        head = f"{'':8s}{'x (m/s²)':>12s}{'y (m/s²)':>12s}{'θ (rad/s²)':>12s}"
        rows = [f"{m:8s}" + "".join(f"{self.values[f'{m}_{c}']:12.4g}" for c in ("x", "y", "theta"))
                for m in ("pinion", "gear")]
        return "\n".join([head, *rows])


def std_table(response: Response) -> StdTable:
    """Standard deviations of the six accelerations of ``response``: over its time, from the
    integration's own moments (``Response.acceleration_std``) where the response has them, else
    over its samples.

    Parameters
    ----------
    response : Response
        The run (accelerations in m/s², rad/s² for rotations).
    """
    if response.acceleration_std is not None:
        return StdTable({c: float(v) for c, v in zip(COORDINATES, response.acceleration_std)})
    return StdTable({c: float(np.std(response.acceleration[c])) for c in COORDINATES})


@dataclass(frozen=True)
class Comparison:
    """Two std tables side by side and the percentage change from ``reference`` to ``changed``."""

    reference: StdTable
    changed: StdTable
    reference_label: str
    changed_label: str

    @property
    def percent_change(self) -> dict:
        """100 (changed − reference) / reference for each coordinate."""
        return {c: 100 * (self.changed[c] / self.reference[c] - 1) for c in COORDINATES}

    def to_text(self) -> str:
        lines = []
        for member in ("pinion", "gear"):
            lines.append(f"{member}{'':22s}{'x (m/s²)':>12s}{'y (m/s²)':>12s}{'θ (rad/s²)':>12s}")
            for label, tab in ((self.changed_label, self.changed), (self.reference_label, self.reference)):
                lines.append(f"  {label:26s}" + "".join(f"{tab[f'{member}_{c}']:12.4g}" for c in ("x", "y", "theta")))
            lines.append(f"  {'change':26s}" + "".join(f"{self.percent_change[f'{member}_{c}']:+11.1f}%"
                                                        for c in ("x", "y", "theta")))
        return "\n".join(lines)


def compare(reference: Response, changed: Response, reference_label: str = "reference",
            changed_label: str = "changed") -> Comparison:
    """Compare the acceleration statistics of two responses.

    Parameters
    ----------
    reference, changed : Response
        The run to compare against, and the changed run.
    reference_label, changed_label : str
        How the tables name them.
    """
    return Comparison(std_table(reference), std_table(changed), reference_label, changed_label)


def _effect(pair, operating, scenario, duration, reference: dict, changed: dict, labels) -> Comparison:
    """Run ``scenario`` with the ``reference`` and the ``changed`` flags (same seed) and compare."""
    from .simulate import simulate
    sc = scenario or Scenario()
    a, b = (simulate(pair, operating, replace(sc, **flags), duration=duration) for flags in (reference, changed))
    return compare(a, b, *labels)


def random_error_effect(pair: GearPair, operating: Operating, scenario: Scenario | None = None,
                        duration: float = 0.5) -> Comparison:
    """Seeds' Table 3: random transmission error on versus off, friction constant in both.

    Parameters
    ----------
    pair, operating : GearPair, Operating
    scenario : Scenario, optional
        Everything else, and the seed both runs share; ``Scenario()`` by default.
    duration : float
        Recorded length of each run, s.
    """
    return _effect(pair, operating, scenario, duration, dict(random_error=False, random_friction=False),
                   dict(random_error=True, random_friction=False), ("without random error", "with random error"))


def random_friction_effect(pair: GearPair, operating: Operating, scenario: Scenario | None = None,
                           duration: float = 0.5) -> Comparison:
    """Seeds' Table 5: random friction parameters versus constant ones, random error on in both.

    Parameters
    ----------
    pair, operating : GearPair, Operating
    scenario : Scenario, optional
        Everything else, and the seed both runs share; ``Scenario()`` by default.
    duration : float
        Recorded length of each run, s.
    """
    return _effect(pair, operating, scenario, duration, dict(random_error=True, random_friction=False),
                   dict(random_error=True, random_friction=True),
                   ("constant friction parameters", "random friction parameters"))


# -- spectra ------------------------------------------------------------------------------

@dataclass(frozen=True)
class Peak:
    """A spectral line near a mesh harmonic.

    Attributes
    ----------
    frequency : float
        Hz.
    density : float
        Power spectral density at the peak, unit²/Hz.
    harmonic : int
        The mesh harmonic h it belongs to.
    offset : float
        frequency − h f_m, Hz (0 for the harmonic itself).
    label : str
        ``"f_m"``, ``"2f_m"``, ``"f_m − 1×f_pinion"``, or ``"f_m + 57.0 Hz"`` when no shaft
        order matches.
    """

    frequency: float
    density: float
    harmonic: int
    offset: float
    label: str


@dataclass(frozen=True)
class Spectrum(Plottable):
    """A one-sided Welch power spectral density.

    Attributes
    ----------
    frequency : ndarray
        Hz.
    density : ndarray
        unit²/Hz.
    unit : str
        Unit of the series (the density is in unit²/Hz).
    quantity, kind : str
        What was analysed.
    mesh_frequency : float
        Hz.
    shaft_frequencies : tuple
        Pinion and gear rotation frequencies, Hz.
    shaft_orders : bool
        Whether the run's teeth differ from one another (per-tooth errors, random waviness
        phases), the only source of lines at shaft orders; with identical teeth a line beside a
        mesh harmonic is a subharmonic or belongs to a response that does not repeat.
    """

    frequency: np.ndarray
    density: np.ndarray
    unit: str
    quantity: str
    kind: str
    mesh_frequency: float
    shaft_frequencies: tuple
    shaft_orders: bool = True

    @property
    def resolution(self) -> float:
        """Frequency spacing, Hz."""
        return float(self.frequency[1] - self.frequency[0])

    def level_at(self, frequency: float) -> float:
        """Largest density within one bin of ``frequency``."""
        near = np.abs(self.frequency - frequency) <= 1.01 * self.resolution
        return float(self.density[near].max())

    def peaks(self, harmonics=(1, 2), window: float | None = None, prominence_db: float = 15.0,
              floor_db: float = 100.0, max_sidebands: int = 20, orders: int = 5) -> list[Peak]:
        """The mesh harmonics and the lines around them: sidebands labelled by shaft order
        (``"f_m − 6×f_pinion"``) where the teeth differ; otherwise a subharmonic by its
        fraction of f_m (``"3/2 f_m (subharmonic)"``), and any other line by its offset, as
        a line of a response that does not repeat (``"f_m − 530.4 Hz (aperiodic)"``).

        Parameters
        ----------
        harmonics : sequence of int
            Mesh harmonics to look at.
        window : float, optional
            Half-width of the band searched around each harmonic, Hz; by default
            (orders + ½) times the faster shaft frequency, so that resonances further
            away are not taken for sidebands.
        prominence_db : float
            A sideband must stand this far above its surroundings, dB. The default,
            15 dB, keeps chance peaks of a Welch estimate of broadband noise from being
            labelled (at 6 dB a second of band-limited noise gives about ten).
        floor_db : float
            Ignore anything more than this far below the harmonic, dB (the leakage of a
            deterministic run lies some 200 dB down).
        max_sidebands : int
            Keep at most this many sidebands per harmonic (the strongest).
        orders : int
            Sets the default window: up to this shaft order of the faster shaft. An offset
            is labelled with any order of either shaft that fits inside the window (so the
            slower shaft's higher orders are named too: 6 × 33.3 Hz, not "200 Hz").
        """
        from scipy.signal import find_peaks

        window = (orders + 0.5) * max(self.shaft_frequencies) if window is None else window
        level = 10 * np.log10(np.maximum(self.density, np.finfo(float).tiny))
        found = []
        tol = max(1.5 * self.resolution, 0.5)
        for h in harmonics:
            centre = h * self.mesh_frequency
            if centre + window > self.frequency[-1]:
                continue
            band = np.flatnonzero(np.abs(self.frequency - centre) <= window)
            core = band[np.abs(self.frequency[band] - centre) <= 1.01 * self.resolution]
            top = core[np.argmax(self.density[core])]
            name = "f_m" if h == 1 else f"{h}f_m"
            found.append(Peak(float(self.frequency[top]), float(self.density[top]), h, 0.0, name))
            idx, _ = find_peaks(level[band], prominence=prominence_db)
            idx = band[idx]
            idx = idx[(np.abs(self.frequency[idx] - centre) > 1.5 * self.resolution)
                      & (level[idx] > level[top] - floor_db)]
            for i in idx[np.argsort(self.density[idx])[::-1][:max_sidebands]]:
                off = float(self.frequency[i] - centre)
                found.append(Peak(float(self.frequency[i]), float(self.density[i]), h, off,
                                  self._label(name, h, off, window, tol)))
        return sorted(found, key=lambda p: p.frequency)

    def _label(self, name: str, harmonic: int, off: float, window: float, tol: float) -> str:
        """What the line ``off`` Hz from harmonic ``name`` is (see :meth:`peaks`)."""
        sign = "+" if off > 0 else "−"
        if self.shaft_orders:
            best = min(((abs(abs(off) - k * f), k, n) for f, n in zip(self.shaft_frequencies, ("pinion", "gear"))
                        for k in range(1, int(window / f) + 2)))
            if best[0] <= tol:
                return f"{name} {sign} {best[1]}×f_{best[2]}"
            return f"{name} {sign} {abs(off):.1f} Hz"
        for q in (2, 3, 4):
            p = round((harmonic + off / self.mesh_frequency) * q)
            if p % q and abs(p / q * self.mesh_frequency - harmonic * self.mesh_frequency - off) <= tol:
                return f"{p}/{q} f_m (subharmonic)"
        return f"{name} {sign} {abs(off):.1f} Hz (aperiodic)"


def psd(response: Response, quantity: str = "pinion_theta", kind: str = "acceleration",
        resolution: float | None = None) -> Spectrum:
    """Welch power spectral density of one series of a response (Hann window, 50 % overlap).

    Parameters
    ----------
    response : Response
    quantity, kind : str
        As for :func:`signal`.
    resolution : float, optional
        Frequency spacing, Hz. By default 2 Hz, or what the record length allows with
        at least four averaged segments.
    """
    x, unit = signal(response, quantity, kind)
    fs = response.sample_rate
    n = len(x)
    if resolution is None:
        nper = min(int(fs / 2.0), n // 2 if n >= 8 else n)
    else:
        if not (isinstance(resolution, (int, float)) and math.isfinite(resolution) and resolution > 0):
            raise ValueError(f"psd resolution = {resolution!r} Hz is out of range: must be positive")
        nper = min(int(round(fs / resolution)), n)
    from scipy.signal import welch

    f, p = welch(x - np.mean(x), fs=fs, nperseg=max(nper, 8), detrend=False)
    return Spectrum(f, p, unit, quantity, kind, response.mesh_frequency,
                    tuple(response.pair.shaft_frequency(response.operating)), _teeth_differ(response))


def _teeth_differ(response: Response) -> bool:
    """Whether the run's teeth differ from one another: per-tooth errors, or random waviness phases."""
    sc = response.scenario
    wavy = sc.waviness == "random" and (sc.waviness_pinion > 0 or sc.waviness_gear > 0)
    return bool(wavy or (sc.random_error and sc.noise_model == "per-tooth"))


# -- phase space --------------------------------------------------------------------------

def phase_portrait(response: Response, quantity: str = "dte") -> tuple[np.ndarray, np.ndarray]:
    """Displacement and velocity of a coordinate or of the DTE (SI units).

    Parameters
    ----------
    response : Response
    quantity : str
        A coordinate (``pinion_x`` … ``gear_theta``) or ``dte``.
    """
    if quantity in ("mesh_force", "te"):
        raise ValueError(f"phase_portrait needs a coordinate or 'dte', got {quantity!r}")
    return signal(response, quantity, "displacement")[0], signal(response, quantity, "velocity")[0]


def poincare_section(response: Response, quantity: str = "dte") -> tuple[np.ndarray, np.ndarray]:
    """The phase portrait of ``quantity`` (a coordinate or ``dte``) of ``response``, sampled
    once per mesh period (at the start of each period).

    A periodic response at the mesh frequency collapses to one point; a random one
    spreads into a cloud.

    Parameters
    ----------
    response : Response
    quantity : str
        A coordinate (``pinion_x`` … ``gear_theta``) or ``dte``; the section is in its
        units (m and m/s, or rad and rad/s).
    """
    x, v = phase_portrait(response, quantity)
    t_mesh = 1.0 / response.mesh_frequency
    k = np.arange(math.ceil(response.t[0] / t_mesh - 1e-9), math.floor(response.t[-1] / t_mesh + 1e-9) + 1)
    times = k * t_mesh
    return np.interp(times, response.t, x), np.interp(times, response.t, v)
