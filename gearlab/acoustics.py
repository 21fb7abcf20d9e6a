"""Radiated sound from the gear accelerations, through pressure-to-acceleration transfer functions
(seed 002), and sweeps of the level against torque, speed and waviness.

The partial sound pressure of one direction is p(f) = |Γ(f)| a(f), with a(f) the RMS
acceleration of the spectral line at f along the line of action (LOA, seed 002's X; gearlab's
``*_y``) or off it (OLOA, seed 002's Y; gearlab's ``*_x``), and the level is
L = 20 log10(p / 20 µPa). Only magnitudes are known, so partial pressures add in energy:
L_total = 10 log10(10^(L_LOA/10) + 10^(L_OLOA/10)).

Seed 002 used transfer functions measured on its gearbox; their table did not survive in its
text, so gearlab does not ship numbers that pretend to be measurements. Load yours with
:func:`load_transfer_functions` (CSV: ``frequency_Hz,loa_Pa_per_m_s2,oloa_Pa_per_m_s2``). Without
them, :func:`radiator_estimate` is used and every result says so: a flat, order-of-magnitude
physical estimate (a compact baffled radiator), good for trends (level changes in dB), not
for absolute levels.
"""

from __future__ import annotations

import dataclasses
import math
import os
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Sequence, TextIO

import numpy as np

from . import _atomic
from ._plotting import Plottable
from .meshdata import read_csv_table
from .params import GearPair, ImplausibleWarning, Operating, Scenario

#: a sound pressure level above this, dB re 20 µPa, is warned about as implausible for a gearbox
IMPLAUSIBLE_LEVEL = 140.0

if TYPE_CHECKING:
    from .simulate import Response

__all__ = ["P_REF", "AIR_DENSITY", "SOUND_SPEED", "TransferFunctions", "radiator_estimate", "piston_resistance", "load_transfer_functions",
           "save_transfer_functions", "SoundLevels", "sound_pressure_levels", "NoiseSweep", "noise_sweep"]

#: reference sound pressure, Pa
P_REF = 20e-6

#: density of air at 20 °C and 101.3 kPa, kg/m³
AIR_DENSITY = 1.204
#: speed of sound in air at 20 °C, m/s
SOUND_SPEED = 343.2

#: levels are reported down to this floor, dB re 20 µPa (a line with no energy sits on it)
LEVEL_FLOOR_DB = -100.0

_HEADER = ("frequency_Hz", "loa_Pa_per_m_s2", "oloa_Pa_per_m_s2")


@dataclass(frozen=True)
class TransferFunctions:
    """Magnitudes of the partial pressure-to-acceleration transfer functions Γ, Pa/(m/s²).

    Attributes
    ----------
    frequency : ndarray
        Frequencies, Hz, strictly increasing.
    loa, oloa : ndarray
        |Γ| for the acceleration along the line of action (seed 002's Γx) and off it (Γy),
        Pa/(m/s²), positive.
    source : str
        Where they come from (a file name, or the estimate and its assumptions).
    """

    frequency: np.ndarray
    loa: np.ndarray
    oloa: np.ndarray
    source: str

    def __post_init__(self) -> None:
        f, a, b = (np.asarray(v, float) for v in (self.frequency, self.loa, self.oloa))
        if f.ndim != 1 or f.shape != a.shape or f.shape != b.shape or len(f) < 2:
            raise ValueError(f"transfer functions ({self.source}): frequency, loa and oloa must be "
                             f"1-D of one length >= 2, got shapes {f.shape}, {a.shape}, {b.shape}")
        for name, v in (("frequency_Hz", f), ("loa_Pa_per_m_s2", a), ("oloa_Pa_per_m_s2", b)):
            bad = np.flatnonzero(~(np.isfinite(v) & (v > 0)))
            if bad.size:
                raise ValueError(f"transfer functions ({self.source}): {name} must be positive and "
                                 f"finite; row {bad[0] + 1} is {v[bad[0]]:g}")
        step = np.flatnonzero(np.diff(f) <= 0)
        if step.size:
            raise ValueError(f"transfer functions ({self.source}): frequency_Hz must increase "
                             f"strictly; row {step[0] + 2} ({f[step[0] + 1]:g}) does not exceed "
                             f"row {step[0] + 1} ({f[step[0]]:g})")
        for name, v in (("frequency", f), ("loa", a), ("oloa", b)):
            v.setflags(write=False)
            object.__setattr__(self, name, v)

    @property
    def is_estimate(self) -> bool:
        """Whether these are gearlab's physical estimate rather than user data."""
        return self.source.startswith("estimate")

    def covers(self, frequency) -> np.ndarray:
        """Whether each frequency (Hz) lies within the table."""
        f = np.asarray(frequency, float)
        return (f >= self.frequency[0] * (1 - 1e-12)) & (f <= self.frequency[-1] * (1 + 1e-12))

    def __call__(self, frequency) -> tuple[np.ndarray, np.ndarray]:
        """|Γ_LOA|, |Γ_OLOA| at the given frequencies (Hz), interpolated linearly in log-log.

        Raises ``ValueError`` outside the table: levels are not extrapolated.
        """
        f = np.atleast_1d(np.asarray(frequency, float))
        outside = ~self.covers(f)
        if outside.any():
            raise ValueError(f"transfer functions ({self.source}) cover {self.frequency[0]:g} to "
                             f"{self.frequency[-1]:g} Hz; {f[outside][0]:.6g} Hz is outside: supply a "
                             "wider table, fewer harmonics or another speed")
        lf, lx = np.log(f), np.log(self.frequency)
        return (np.exp(np.interp(lf, lx, np.log(self.loa))), np.exp(np.interp(lf, lx, np.log(self.oloa))))


def piston_resistance(ka: "float | np.ndarray") -> np.ndarray:
    """Normalised radiation resistance of a baffled circular piston, R(ka) = 1 − J₁(2ka)/(ka).

    Its radiated power is W = ρ0 c S v_rms² R(ka): R ≈ (ka)²/2 for a compact piston (ka ≪ 1),
    R → 1 far above ka = 1.

    Parameters
    ----------
    ka : array_like
        Wave number times piston radius, dimensionless.
    """
    from scipy.special import j1

    x = np.asarray(ka, float)
    small = x < 1e-3
    safe = np.where(small, 1.0, x)
    return np.where(small, x * x / 2, 1 - j1(2 * safe) / safe)


def radiator_estimate(area: float = 0.05, distance: float = 0.152, transmissibility: float = 1.0,
                      f_max: float = 1e5) -> TransferFunctions:
    """A physical estimate of Γ valid across the band: a baffled circular piston.

    A piston of area S = π a² on an infinite baffle, vibrating with normal acceleration a_n
    (velocity v = a_n / ω), radiates W = ρ0 c S v_rms² R(ka) (:func:`piston_resistance`). Spread
    over the half space in front of the baffle, that power gives at distance r the mean-square
    pressure p² = ρ0 c W / (2π r²), so

        |Γ(f)| = p / a_n = τ ρ0 c √(S R(ka) / (2π)) / (r ω).

    At low frequency (ka ≪ 1) this is the compact radiator ρ0 S / (2π r), flat in frequency;
    above ka ≈ 1 (≈ 430 Hz for S = 0.05 m²) the radiated power saturates at ρ0 c S v² and |Γ|
    falls as 1/f. Assumptions: one rigid piston (no housing modes), τ the housing-to-gear
    acceleration ratio, and the *power-averaged* pressure at r — near the plate (r ≈ a here)
    the on-axis pressure fluctuates about it, so treat absolute levels as estimates within
    several dB. The defaults, S = 0.05 m², r = 0.152 m (seed 002's microphone), τ = 1, are
    assumptions, not measurements.

    Parameters
    ----------
    area : float
        Radiating area S, m².
    distance : float
        Distance r from the radiator, m.
    transmissibility : float
        Housing-to-gear acceleration ratio τ, dimensionless.
    f_max : float
        Highest frequency the estimate is tabulated to, Hz.
    """
    for name, v, hi in (("area", area, 100.0), ("distance", distance, 1e3),
                        ("transmissibility", transmissibility, 1e3), ("f_max", f_max, 1e7)):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not (0 < v <= hi):
            raise ValueError(f"radiator_estimate {name} = {v!r} is out of range: must be in (0, {hi:g}]")
    f = np.geomspace(1.0, float(f_max), 400)
    omega = 2 * math.pi * f
    ka = omega / SOUND_SPEED * math.sqrt(area / math.pi)
    gamma = (transmissibility * AIR_DENSITY * SOUND_SPEED * np.sqrt(area * piston_resistance(ka) / (2 * math.pi))
             / (distance * omega))
    corner = SOUND_SPEED / (2 * math.pi * math.sqrt(area / math.pi))
    return TransferFunctions(f, gamma, gamma.copy(),
                             source=(f"estimate: baffled piston, S = {area:g} m², r = {distance:g} m, "
                                     f"τ = {transmissibility:g} (|Γ| = {gamma[0]:.3g} Pa/(m/s²) below ka = 1 "
                                     f"at {corner:.0f} Hz, falling as 1/f above)"))


def load_transfer_functions(path: str | os.PathLike | TextIO) -> TransferFunctions:
    """Read measured transfer-function magnitudes from a CSV file.

    The header is ``frequency_Hz,loa_Pa_per_m_s2,oloa_Pa_per_m_s2``; then one row per
    frequency, at least two, frequencies strictly increasing, magnitudes positive, in
    Pa per m/s². Lines starting with ``#`` are comments.

    Parameters
    ----------
    path : str, path-like or text stream
        A file name or an open text file.
    """
    _, f, a, b = read_csv_table(path, [_HEADER], "transfer function file")
    name = getattr(path, "name", None) or (os.fspath(path) if not hasattr(path, "read") else "upload")
    return TransferFunctions(f, a, b, source=f"measured: {name}")


def save_transfer_functions(path: str | os.PathLike, tf: TransferFunctions) -> None:
    """Write transfer functions as a CSV :func:`load_transfer_functions` reads, their source in
    a comment (atomically).

    Parameters
    ----------
    path : str or path-like
        The file to write.
    tf : TransferFunctions
        Magnitudes in Pa per m/s² against frequency in Hz.
    """
    def write(fh):
        fh.write(f"# {tf.source}\n{','.join(_HEADER)}\n")
        for row in zip(tf.frequency, tf.loa, tf.oloa):
            fh.write(",".join(f"{v:.9g}" for v in row) + "\n")
    _atomic.write_text(path, write)


def _db(pressure) -> np.ndarray:
    return np.maximum(20 * np.log10(np.maximum(pressure, 1e-300) / P_REF), LEVEL_FLOOR_DB)


def _energy_sum(*levels) -> np.ndarray:
    return 10 * np.log10(sum(10 ** (np.asarray(lv) / 10) for lv in levels))


@dataclass(frozen=True)
class SoundLevels(Plottable):
    """Sound pressure levels of one run, dB re 20 µPa.

    Attributes
    ----------
    harmonics : ndarray of int
        Mesh harmonic orders 1 … n.
    frequencies : ndarray
        Their frequencies, Hz.
    loa, oloa, total : ndarray
        Levels at the mesh harmonics from the LOA and OLOA accelerations, and their energy sum.
    line_frequencies : ndarray
        Every spectral line up to half a harmonic past the last one (resolution: one over
        the analysed record, a whole number of mesh periods, or of tooth-meeting cycles
        when the run is long enough), Hz; ``line_loa``, ``line_oloa``, ``line_total`` their levels.
    member : str
        Whose accelerations: ``"gear"``, ``"pinion"`` or ``"both"``.
    transfer_functions : TransferFunctions
        What turned acceleration into pressure (``.source`` says whether it is an estimate).
    """

    harmonics: np.ndarray
    frequencies: np.ndarray
    loa: np.ndarray
    oloa: np.ndarray
    total: np.ndarray
    line_frequencies: np.ndarray
    line_loa: np.ndarray
    line_oloa: np.ndarray
    line_total: np.ndarray
    member: str
    transfer_functions: TransferFunctions

    _views = "sound"

    @property
    def mesh_frequency(self) -> float:
        """Mesh frequency, Hz."""
        return float(self.frequencies[0])

    def non_mesh(self) -> np.ndarray:
        """Mask of the lines that are not mesh harmonics (nor DC)."""
        order = self.line_frequencies / self.mesh_frequency
        return np.abs(order - np.round(order)) > 1e-6

    def overall(self) -> float:
        """Energy sum of the total levels at the mesh harmonics, dB re 20 µPa."""
        return float(_energy_sum(*self.total))

    def to_text(self) -> str:
        """A table of the levels at the mesh harmonics."""
        lines = [f"sound pressure level, dB re 20 µPa ({self.member} accelerations; "
                 f"{self.transfer_functions.source})",
                 f"  {'harmonic':>8} {'f, Hz':>9} {'LOA':>7} {'OLOA':>7} {'total':>7}"]
        for n, f, a, b, c in zip(self.harmonics, self.frequencies, self.loa, self.oloa, self.total):
            lines.append(f"  {n:>8d} {f:9.1f} {a:7.1f} {b:7.1f} {c:7.1f}")
        return "\n".join(lines)


_MEMBERS = {"gear": ("gear",), "pinion": ("pinion",), "both": ("pinion", "gear")}


def _record_length(response, samples: int) -> int:
    """Samples in the longest record of whole repeat cycles: tooth-meeting cycles (every pinion
    tooth has met every gear tooth) when the run holds one, else whole mesh periods."""
    pair = response.pair
    per_mesh = 1.0 / (response.mesh_frequency * (response.t[1] - response.t[0]))
    periods = math.floor(samples / per_mesh + 1e-6)
    cycle = math.lcm(pair.pinion.teeth, pair.gear.teeth)
    if periods >= cycle:
        periods -= periods % cycle
    if periods < 1:
        raise ValueError(f"sound_pressure_levels needs at least one mesh period of response; "
                         f"the run holds {samples / per_mesh:.2f}")
    return round(periods * per_mesh)


def sound_pressure_levels(response: "Response", transfer_functions: TransferFunctions | None = None, *,
                          harmonics: int = 5, member: str = "gear") -> SoundLevels:
    """Sound pressure levels at the mesh harmonics (and every line between) of one run.

    Parameters
    ----------
    response : Response
        A run of :func:`gearlab.simulate`.
    transfer_functions : TransferFunctions, optional
        Measured |Γ| (see :func:`load_transfer_functions`); :func:`radiator_estimate` by default.
    harmonics : int
        How many mesh harmonics to report, 1 to 50.
    member : str
        Whose accelerations radiate: ``"gear"`` (seed 002's figures), ``"pinion"``, or ``"both"``
        (their partial pressures added in energy, through the same Γ).

    Returns
    -------
    SoundLevels

    Raises
    ------
    ValueError
        For a bad argument, a run shorter than one mesh period, or a harmonic outside the
        transfer functions' frequency range.

    Examples
    --------
    >>> import gearlab
    >>> from gearlab import presets
    >>> r = gearlab.simulate(presets.unity_pair(), presets.unity_operating(), duration=0.02)
    >>> levels = sound_pressure_levels(r)
    >>> levels.frequencies.round().tolist()
    [1867.0, 3733.0, 5600.0, 7467.0, 9333.0]
    """
    if isinstance(harmonics, bool) or not isinstance(harmonics, (int, np.integer)) or not 1 <= harmonics <= 50:
        raise ValueError(f"sound_pressure_levels harmonics = {harmonics!r} is out of range: "
                         "must be an integer in [1, 50]")
    if member not in _MEMBERS:
        raise ValueError(f"sound_pressure_levels member = {member!r} is not one of "
                         f"{', '.join(map(repr, _MEMBERS))}")
    tf = radiator_estimate() if transfer_functions is None else transfer_functions
    if not isinstance(tf, TransferFunctions):
        raise TypeError("sound_pressure_levels transfer_functions must be gearlab.acoustics."
                        f"TransferFunctions, got {type(tf).__name__}")
    f_m = response.mesh_frequency
    orders = np.arange(1, harmonics + 1)
    n = _record_length(response, len(response.t))
    h = response.t[1] - response.t[0]
    bins = np.round(orders * f_m * n * h).astype(int)     # the harmonics' lines
    fit = int(np.count_nonzero(bins <= n // 2))           # the last line is the Nyquist frequency's
    if fit < harmonics:
        raise ValueError(f"sound_pressure_levels harmonics = {harmonics}: harmonic {fit + 1} of the mesh frequency is "
                         f"{(fit + 1) * f_m:.0f} Hz, above the run's Nyquist frequency {0.5 / h:.0f} Hz; "
                         + (f"ask for at most {fit} (--harmonics) or " if fit else "")
                         + "record the run at a higher sample_rate (the [run] table of a configuration)")
    gamma_h = tf(orders * f_m)                    # raises if a harmonic is outside the table
    freqs = np.fft.rfftfreq(n, h)
    keep = (freqs > 0) & (freqs <= (harmonics + 0.5) * f_m) & tf.covers(freqs)
    line_f = freqs[keep]
    rms_sq = {"loa": 0.0, "oloa": 0.0}
    for who in _MEMBERS[member]:
        for direction, coordinate in (("loa", f"{who}_y"), ("oloa", f"{who}_x")):
            a = response.acceleration[coordinate][:n]
            spectrum = np.abs(np.fft.rfft(a - a.mean())) * math.sqrt(2) / n   # RMS of each line
            rms_sq[direction] = rms_sq[direction] + spectrum ** 2
    gamma_lines = tf(line_f) if line_f.size else (np.empty(0), np.empty(0))
    levels = {}
    for d, g_h, g_l in (("loa", gamma_h[0], gamma_lines[0]), ("oloa", gamma_h[1], gamma_lines[1])):
        amp = np.sqrt(rms_sq[d])
        levels[d] = _db(g_h * amp[bins])
        levels["line_" + d] = _db(g_l * amp[keep])
    total = _energy_sum(levels["loa"], levels["oloa"])
    if total.size and total.max() > IMPLAUSIBLE_LEVEL:
        warnings.warn(f"a mesh harmonic reaches {total.max():.1f} dB re 20 µPa, above any gearbox's "
                      f"({IMPLAUSIBLE_LEVEL:g} dB is a jet engine at 30 m); check the run it comes from",
                      ImplausibleWarning, stacklevel=2)
    return SoundLevels(harmonics=orders, frequencies=orders * f_m, loa=levels["loa"], oloa=levels["oloa"],
                       total=total, line_frequencies=line_f,
                       line_loa=levels["line_loa"], line_oloa=levels["line_oloa"],
                       line_total=_energy_sum(levels["line_loa"], levels["line_oloa"]),
                       member=member, transfer_functions=tf)


#: what a noise sweep can vary: name → (unit, how a value changes the run)
_SWEEPS = {
    "torque": ("N·m", lambda op, sc, v: (Operating(op.speed_rpm, v), sc)),
    "speed": ("rpm", lambda op, sc, v: (Operating(v, op.torque), sc)),
    "waviness": ("m", lambda op, sc, v: (op, dataclasses.replace(sc, waviness_pinion=v))),
}


@dataclass(frozen=True)
class NoiseSweep(Plottable):
    """Sound pressure levels at the mesh harmonics against one parameter.

    Attributes
    ----------
    parameter : str
        ``"torque"`` (N·m), ``"speed"`` (rpm) or ``"waviness"`` (pinion amplitude H_p, m).
    values : ndarray
        The parameter's values.
    frequencies : ndarray, shape (n, harmonics)
        Mesh harmonic frequencies of each run, Hz.
    levels : ndarray, shape (n, harmonics)
        Total levels there, dB re 20 µPa.
    source : str
        The transfer functions' source.
    """

    parameter: str
    values: np.ndarray
    frequencies: np.ndarray
    levels: np.ndarray
    source: str

    _views = "noise_sweep"

    @property
    def overall(self) -> np.ndarray:
        """Energy sum over the harmonics of each run, dB re 20 µPa."""
        return _energy_sum(*self.levels.T)

    def per_doubling(self, overall: bool = False):
        """Level change per doubling of the parameter, dB: the least-squares slope of level
        against log2(value), at each harmonic (or of the overall level)."""
        x = np.log2(self.values)
        return float(np.polyfit(x, self.overall, 1)[0]) if overall else np.polyfit(x, self.levels, 1)[0]

    def to_text(self) -> str:
        """A table: one row per value, one column per harmonic, and the slope per doubling."""
        unit = _SWEEPS[self.parameter][0]
        head = "".join(f"{f'{k + 1} f_m':>8}" for k in range(self.levels.shape[1])) + f"{'overall':>9}"
        lines = [f"sound pressure level, dB re 20 µPa, against {self.parameter} ({self.source})",
                 f"  {self.parameter + ', ' + unit:>14}{head}"]
        for v, row, total in zip(self.values, self.levels, self.overall):
            lines.append(f"  {v:14.4g}" + "".join(f"{x:8.1f}" for x in row) + f"{total:9.1f}")
        lines.append(f"  {'dB/doubling':>14}" + "".join(f"{x:8.1f}" for x in self.per_doubling())
                     + f"{self.per_doubling(overall=True):9.1f}")
        return "\n".join(lines)


def _noise_point(args):
    from .simulate import simulate
    pair, operating, scenario, duration, tf, harmonics, member = args
    levels = sound_pressure_levels(simulate(pair, operating, scenario, duration=duration), tf,
                                   harmonics=harmonics, member=member)
    return levels.frequencies, levels.total


def noise_sweep(pair: GearPair, operating: Operating, scenario: Scenario, parameter: str,
                values: Sequence[float], *, duration: float = 0.05,
                transfer_functions: TransferFunctions | None = None, harmonics: int = 5,
                member: str = "gear", workers: int | None = None,
                progress: bool | Callable[[int, int], None] = False, scheduler: object = None) -> NoiseSweep:
    """Sound pressure levels at the mesh harmonics for each value of one parameter.

    Parameters
    ----------
    pair, operating, scenario : GearPair, Operating, Scenario
        The run the sweep starts from.
    parameter : str
        ``"torque"`` (pinion torque, N·m), ``"speed"`` (pinion speed, rpm) or ``"waviness"``
        (pinion waviness amplitude H_p, m; the scenario's ``waviness`` must not be smooth).
    values : sequence of float
        At least two positive values, in the parameter's unit (N·m, rpm or m).
    duration : float
        Recorded length of each run, s.
    transfer_functions : TransferFunctions, optional
        As for :func:`sound_pressure_levels` (default: the labelled physical estimate).
    harmonics : int
        Mesh harmonics reported.
    member : str
        ``"gear"``, ``"pinion"`` or ``"both"``: whose accelerations radiate.
    workers : int, optional
        Processes (all cores by default).
    progress : bool or callable
        Show a progress bar, or call ``progress(done, total)``.
    scheduler : None, "local", str or distributed.Client
        Run on Dask instead (see :mod:`gearlab.parallel`).

    Examples
    --------
    >>> from gearlab import presets
    >>> s = noise_sweep(presets.unity_pair(), presets.unity_operating(), presets.noise_scenario(),
    ...                 "torque", [22.6, 45.2], duration=0.02, workers=1)
    >>> round(float(s.per_doubling()[0]), 1)
    6.0
    """
    from .parallel import run_jobs

    if parameter not in _SWEEPS:
        raise ValueError(f"noise_sweep parameter = {parameter!r} is not one of {', '.join(map(repr, _SWEEPS))}")
    if parameter == "waviness" and scenario.waviness == "smooth":
        raise ValueError("noise_sweep over 'waviness' needs a scenario with waviness "
                         "('periodic', 'sinusoidal' or 'random'), not 'smooth'")
    try:
        vals = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"noise_sweep values must be numbers, got {values!r}") from None
    if vals.ndim != 1 or len(vals) < 2 or not np.all(np.isfinite(vals) & (vals > 0)):
        raise ValueError(f"noise_sweep values must be at least two positive numbers "
                         f"({_SWEEPS[parameter][0]}), got {values!r}")
    change = _SWEEPS[parameter][1]
    jobs = [(pair, *change(operating, scenario, float(v)), duration, transfer_functions, harmonics, member)
            for v in vals]
    results = dict(run_jobs(_noise_point, jobs, workers, progress, scheduler=scheduler))
    tf = radiator_estimate() if transfer_functions is None else transfer_functions
    return NoiseSweep(parameter=parameter, values=vals,
                      frequencies=np.array([results[i][0] for i in range(len(vals))]),
                      levels=np.array([results[i][1] for i in range(len(vals))]), source=tf.source)
