"""Mesh stiffness and transmission error given as data or as teaching shapes.

* Shapes: :func:`constant_stiffness`, :func:`sinusoidal_stiffness` (k0 (1 + ε cos ω_m t),
  the Mathieu equation's), :func:`rectangular_stiffness` (the ISO 6336 picture: one value in
  single contact, another in double contact).
* Data: :func:`stiffness_from_arrays` and :func:`load_stiffness_csv` take one mesh period of
  total stiffness (``phase``, ``stiffness_N_per_m``) or one tooth pair along its path of
  contact (``position_m``, ``stiffness_N_per_m``); :func:`save_stiffness_csv` writes the
  potential-energy stiffness the same way. A per-pair table is interpolated by a cubic
  spline; a total table by a cubic spline within each contact zone (between the phases
  where the pair's geometry changes the number of pairs in contact or reverses friction),
  so that its jumps stay sharp where the geometry puts them.
* :class:`TransmissionErrorTable`: a measured static TE over one mesh period or one
  revolution of either gear, passed to ``simulate(..., te=...)``.

Every table is checked: at least 4 rows, finite numbers, positions strictly increasing and
covering the period (or the path of contact), stiffness positive, and, if the last phase is
1, the same value there as at 0. Errors name the row.
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass
from typing import TextIO

import numpy as np
from numpy.typing import ArrayLike

from . import _atomic
from .model import MeshTable, _contact_breakpoints, mesh_table
from .params import GearPair, Operating
from .stiffness import mesh_stiffness, tooth_pair_stiffness

__all__ = ["constant_stiffness", "sinusoidal_stiffness", "rectangular_stiffness",
           "stiffness_from_arrays", "load_stiffness_csv", "save_stiffness_csv",
           "TransmissionErrorTable", "load_te_csv"]


def _positive_number(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
            or not math.isfinite(value) or value <= 0:
        raise ValueError(f"{name} = {value!r} N/m is out of range: must be positive and finite")
    return float(value)


def constant_stiffness(pair: GearPair, stiffness: float) -> MeshTable:
    """A mesh stiffness that does not vary (shared equally among the pairs in contact).

    Parameters
    ----------
    pair : GearPair
    stiffness : float
        The mesh stiffness, N/m.
    """
    k = _positive_number("constant_stiffness stiffness", stiffness)
    return mesh_table(pair, total=lambda phase: np.full_like(phase, k), degree=0)


def sinusoidal_stiffness(pair: GearPair, mean: float, amplitude_ratio: float) -> MeshTable:
    """k(t) = k0 (1 + ε cos ω_m t) for ``pair``.

    Parameters
    ----------
    pair : GearPair
    mean : float
        k0, N/m.
    amplitude_ratio : float
        ε, dimensionless, in [0, 1).
    """
    k0 = _positive_number("sinusoidal_stiffness mean", mean)
    if isinstance(amplitude_ratio, bool) or not isinstance(amplitude_ratio, (int, float)) \
            or not 0 <= amplitude_ratio < 1:
        raise ValueError(f"sinusoidal_stiffness amplitude_ratio = {amplitude_ratio!r} is out of range: "
                         "must be in [0, 1)")
    return mesh_table(pair, total=lambda phase: k0 * (1 + amplitude_ratio * np.cos(2 * np.pi * phase)),
                      degree=24)


def rectangular_stiffness(pair: GearPair, single: float, double: float) -> MeshTable:
    """The rectangular wave whose duty the contact ratio sets (phase 0 to ε − 1 is double
    contact).

    Parameters
    ----------
    pair : GearPair
        Its contact ratio must lie between 1 and 2.
    single : float
        Stiffness while one pair is in contact, N/m.
    double : float
        Stiffness while two pairs are, N/m.
    """
    ks = _positive_number("rectangular_stiffness single", single)
    kd = _positive_number("rectangular_stiffness double", double)
    if not 1 < pair.contact_ratio < 2:
        raise ValueError(f"rectangular_stiffness needs a contact ratio between 1 and 2, "
                         f"got {pair.contact_ratio:.3f}")
    duty = pair.contact_ratio - 1
    # mesh_table asks for one contact zone at a time, so its mean phase tells which zone it is
    return mesh_table(pair, total=lambda phase: np.where(np.mean(phase) < duty, kd, ks) + 0.0 * phase,
                      degree=0)


def _check_table(x, y, xname: str, yname: str, lo: float, hi: float, periodic: bool, where: str):
    """Validate a two-column table; return it as float arrays."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if x.ndim != 1 or x.shape != y.shape:
        raise ValueError(f"{where}: {xname} and {yname} must be 1-D and of equal length, "
                         f"got shapes {x.shape} and {y.shape}")
    if len(x) < 4:
        raise ValueError(f"{where}: needs at least 4 rows, got {len(x)}")
    for name, v in ((xname, x), (yname, y)):
        bad = np.flatnonzero(~np.isfinite(v))
        if bad.size:
            raise ValueError(f"{where}: {name} is not finite in row {bad[0] + 1} ({v[bad[0]]:g})")
    step = np.flatnonzero(np.diff(x) <= 0)
    if step.size:
        raise ValueError(f"{where}: {xname} must increase strictly; row {step[0] + 2} "
                         f"({x[step[0] + 1]:g}) does not exceed row {step[0] + 1} ({x[step[0]]:g})")
    span = hi - lo
    if periodic:   # one period: start at lo, end by hi, no hole wider than twice the largest spacing
        covered = (abs(x[0] - lo) <= 1e-9 * span and x[-1] <= hi + 1e-9 * span
                   and hi - x[-1] <= 2 * np.max(np.diff(x)))
    else:          # a path: reach both of its ends
        covered = x[0] <= lo + 1e-3 * span and x[-1] >= hi - 1e-3 * span
    if not covered:
        raise ValueError(f"{where}: {xname} must cover [{lo:g}, {hi:g}], got {x[0]:g} to {x[-1]:g}")
    if periodic and abs(x[-1] - hi) < 1e-9 * span and not math.isclose(
            y[-1], y[0], rel_tol=1e-6, abs_tol=1e-9 * np.max(np.abs(y))):
        raise ValueError(f"{where}: the table is periodic, so {yname} at {xname} = {hi:g} "
                         f"({y[-1]:g}) must equal its value at {lo:g} ({y[0]:g})")
    return x, y


def _periodic_interp(x, y, period: float = 1.0):
    """Linear interpolation of a table over one period, repeated."""
    if abs(x[-1] - period) < 1e-12:
        x, y = x[:-1], y[:-1]
    xx, yy = np.r_[x - period, x, x + period], np.r_[y, y, y]
    return lambda q: np.interp(np.mod(q, period), xx, yy)


def _zonewise_spline(pair: GearPair, x, k):
    """k(phase) from a total-stiffness table: a cubic spline through the table points of
    each contact zone, extended to the zone's ends. A point on a zone boundary belongs to
    the zone after it (the table is read as right-continuous, as sampling gives it)."""
    if abs(x[-1] - 1.0) < 1e-12:
        x, k = x[:-1], k[:-1]
    xx, kk = np.r_[x - 1, x, x + 1], np.r_[k, k, k]          # periodic images
    bp = _contact_breakpoints(pair)

    def total(phase):
        zone = np.searchsorted(bp, np.mean(phase), side="right") - 1
        inside = (xx >= bp[zone] - 1e-12) & (xx < bp[zone + 1] - 1e-12)
        xi, ki = xx[inside], kk[inside]
        if len(xi) >= 4:
            from scipy.interpolate import CubicSpline
            return CubicSpline(xi, ki)(phase)
        if len(xi) >= 2:
            return np.polyval(np.polyfit(xi, ki, 1), phase)
        return np.interp(phase, xx, kk)                       # a zone narrower than the spacing
    return total


def stiffness_from_arrays(pair: GearPair, position: ArrayLike, stiffness: ArrayLike, *,
                          per_pair: bool = False) -> MeshTable:
    """A mesh stiffness from a table.

    Parameters
    ----------
    pair : GearPair
    position : array_like
        Phase in the mesh period, 0 … 1 (total stiffness), or with ``per_pair`` the
        contact position along the LOA from the pitch point, m, covering
        :attr:`GearPair.path_of_contact`.
    stiffness : array_like
        N/m, positive.
    per_pair : bool
        Whether the table is one tooth pair's stiffness along its path (the mesh is
        then the sum over the pairs in contact) or the total over a mesh period.
    """
    what = "per-pair stiffness table" if per_pair else "mesh stiffness table"
    if per_pair:
        s0, s1 = pair.path_of_contact
        x, k = _check_table(position, stiffness, "position_m", "stiffness_N_per_m", s0, s1, False, what)
    else:
        x, k = _check_table(position, stiffness, "phase", "stiffness_N_per_m", 0.0, 1.0, True, what)
    bad = np.flatnonzero(k <= 0)
    if bad.size:
        raise ValueError(f"{what}: stiffness_N_per_m must be positive; row {bad[0] + 1} is {k[bad[0]]:g}")
    if per_pair:
        from scipy.interpolate import CubicSpline
        return mesh_table(pair, CubicSpline(x, k), degree=10)
    return mesh_table(pair, total=_zonewise_spline(pair, x, k), degree=16)


def _source_name(path) -> str:
    """How to name a table's source in an error: its file name, or 'upload'."""
    return getattr(path, "name", None) or (os.fspath(path) if not hasattr(path, "read") else "upload")


#: the most characters a table file may hold
MAX_TABLE_CHARS = 50_000_000


def read_csv_table(path, headers: list[tuple[str, ...]], what: str):
    """Read a numeric CSV whose header is one of ``headers``; return (header, columns...).

    ``path`` is a file name or an open text file (for an upload in the dashboard); lines
    starting with ``#`` are comments. Errors name the file, the row and what is wrong.
    """
    name = _source_name(path)
    try:
        with (open(path, newline="", encoding="utf-8-sig") if not hasattr(path, "read") else path) as fh:
            text = fh.read(MAX_TABLE_CHARS + 1)          # bounded: a device or a huge file is refused
        if len(text) > MAX_TABLE_CHARS:
            raise ValueError(f"{what} {name!r}: larger than {MAX_TABLE_CHARS // 10**6} MB; a table is much smaller")
        lines = [line for line in text.lstrip("\ufeff").splitlines() if not line.lstrip().startswith("#")]
        rows = [r for r in csv.reader(lines) if r]
    except OSError as exc:
        raise ValueError(f"{what} {name!r}: cannot read it ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise ValueError(f"{what} {name!r}: not a text CSV file") from None
    except csv.Error as exc:
        raise ValueError(f"{what} {name!r}: not a CSV table ({exc})") from None
    if not rows:
        raise ValueError(f"{what} {name!r}: empty file")
    header = tuple(h.strip() for h in rows[0])
    if header not in headers:
        expected = " or ".join(f"'{','.join(h)}'" for h in headers)
        raise ValueError(f"{what} {name!r}: header must be {expected}, got {','.join(header)!r}")
    data = []
    for i, row in enumerate(rows[1:], start=1):          # rows counted as data rows, from 1
        if len(row) != len(header):
            raise ValueError(f"{what} {name!r}: row {i} has {len(row)} columns, expected {len(header)}")
        try:
            data.append([float(v) for v in row])
        except ValueError:
            raise ValueError(f"{what} {name!r}: row {i} is not numeric: {','.join(row)!r}") from None
    arr = np.array(data, float).reshape(-1, len(header))
    return (header, *arr.T)


def load_stiffness_csv(path: str | os.PathLike | TextIO, pair: GearPair) -> MeshTable:
    """Read a mesh stiffness table (see the module doc): header ``phase,stiffness_N_per_m``
    for the total over one mesh period, or ``position_m,stiffness_N_per_m`` for one tooth pair.

    Parameters
    ----------
    path : str, path-like or text stream
        A file name or an open text file.
    pair : GearPair
        The pair the table belongs to (its path of contact and mesh period).
    """
    headers = [("phase", "stiffness_N_per_m"), ("position_m", "stiffness_N_per_m")]
    header, x, y = read_csv_table(path, headers, "mesh stiffness file")
    try:
        return stiffness_from_arrays(pair, x, y, per_pair=(header[0] == "position_m"))
    except ValueError as exc:
        raise ValueError(f"mesh stiffness file {_source_name(path)!r}: {exc}") from None


def save_stiffness_csv(path: str | os.PathLike, pair: GearPair, n: int = 400, *, per_pair: bool = True) -> None:
    """Write the potential-energy stiffness of ``pair`` as a table :func:`load_stiffness_csv` reads.

    Parameters
    ----------
    path : str or path-like
        The CSV file to write (atomically).
    pair : GearPair
    n : int
        Rows in the table.
    per_pair : bool
        One tooth pair along its path of contact (default; keeps the load sharing between
        pairs, positions in m), or else the total over one mesh period (phases, dimensionless).
    """
    if per_pair:
        s = np.linspace(*pair.path_of_contact, n)
        rows, head = zip(s, tooth_pair_stiffness(pair, s)), "position_m"
    else:
        k = mesh_stiffness(pair, n)
        rows, head = zip(np.r_[k.phase, 1.0], np.r_[k.stiffness, k.stiffness[0]]), "phase"

    def write(fh):
        fh.write(f"# gearlab potential-energy mesh stiffness, {n} rows\n")
        w = csv.writer(fh)
        w.writerow([head, "stiffness_N_per_m"])
        w.writerows((repr(float(a)), repr(float(b))) for a, b in rows)
    _atomic.write_text(path, write)


@dataclass(frozen=True)
class TransmissionErrorTable:
    """A measured static transmission error, added to the harmonic TE of the scenario.

    Attributes
    ----------
    period : str
        ``"mesh"`` (one mesh period), ``"pinion"`` or ``"gear"`` (one revolution).
    position : ndarray
        Fraction of the period, 0 … 1, strictly increasing.
    value : ndarray
        TE along the line of action, m (positive adds to the mesh compression).
    """

    period: str
    position: np.ndarray
    value: np.ndarray

    def __post_init__(self):
        if self.period not in ("mesh", "pinion", "gear"):
            raise ValueError(f"TransmissionErrorTable.period = {self.period!r} is not one of "
                             "'mesh', 'pinion', 'gear'")
        x, y = _check_table(self.position, self.value, "position", "te_m", 0.0, 1.0, True,
                            "transmission error table")
        if np.max(np.abs(y)) > 1e-3:
            raise ValueError("transmission error table: te_m exceeds 1 mm; it is in metres")
        object.__setattr__(self, "position", x)
        object.__setattr__(self, "value", y)

    def __call__(self, t, pair: GearPair, operating: Operating) -> np.ndarray:
        """TE at times t (s), m."""
        shaft = pair.shaft_frequency(operating)
        f = {"mesh": pair.mesh_frequency(operating), "pinion": shaft.pinion, "gear": shaft.gear}[self.period]
        return _periodic_interp(self.position, self.value)(np.asarray(t) * f)


def load_te_csv(path: str | os.PathLike | TextIO, period: str = "mesh") -> TransmissionErrorTable:
    """Read a transmission error table, header ``position,te_m``.

    Parameters
    ----------
    path : str, path-like or text stream
        A file name or an open text file; ``position`` is a fraction of the period
        (dimensionless) and ``te_m`` the transmission error, m.
    period : str
        What repeats: ``"mesh"``, ``"pinion"`` or ``"gear"`` (one revolution).
    """
    _, x, y = read_csv_table(path, [("position", "te_m")], "transmission error file")
    try:
        return TransmissionErrorTable(period, x, y)
    except ValueError as exc:
        raise ValueError(f"transmission error file {_source_name(path)!r}: {exc}") from None
