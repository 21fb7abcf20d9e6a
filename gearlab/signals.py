"""The series of a :class:`gearlab.Response` by name with their SI units, the min/max envelope
of a long series, and phase space. Plain arrays in and out, no result classes: the figures'
views (:mod:`gearlab.plot.views`) use them. :mod:`gearlab.analysis` exports them too.
"""

from __future__ import annotations

import math

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .simulate import Response

__all__ = ["COORDINATES", "QUANTITIES", "signal", "envelope", "phase_portrait", "poincare_section"]

#: names of the six coordinates, in the kernel's order
COORDINATES = ("pinion_x", "pinion_y", "pinion_theta", "gear_x", "gear_y", "gear_theta")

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
