"""Spectra of a :class:`gearlab.Response`: the Welch power spectral density (:func:`psd`) and its
lines labelled as mesh harmonics, sidebands at shaft orders, subharmonics (:class:`Spectrum`).
:mod:`gearlab.analysis` exports them too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from typing import TYPE_CHECKING

import numpy as np

from ._plotting import Plottable
from .signals import signal

if TYPE_CHECKING:
    from .simulate import Response

__all__ = ["Spectrum", "Peak", "psd"]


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

    _views = "spectrum"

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
