"""Involute relations of a standard spur pair.

Pure functions of numbers; :class:`gearlab.GearPair` exposes them as properties.
Contact positions ``s`` are measured along the line of action from the pitch
point, positive towards the pinion tip (recess).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["involute", "path_of_contact", "half_tooth_angle_at_base", "tooth_profile"]


def involute(angle):
    """Involute function inv α = tan α − α (α in rad)."""
    return np.tan(angle) - angle


def path_of_contact(base_radius, tip_radius, pressure_angle: float) -> tuple[float, float]:
    """Start and end of the path of contact, m from the pitch point (standard centre distance).

    Contact starts where the gear tip circle cuts the line of action and ends where
    the pinion tip circle does: s_start = r_bg tan α − sqrt(r_ag² − r_bg²) and
    s_end = sqrt(r_ap² − r_bp²) − r_bp tan α.
    """
    (rbp, rbg), (rap, rag) = base_radius, tip_radius
    t = math.tan(pressure_angle)
    return rbg * t - math.sqrt(rag**2 - rbg**2), math.sqrt(rap**2 - rbp**2) - rbp * t


def half_tooth_angle_at_base(teeth: int, pressure_angle: float) -> float:
    """Angle α2 between the tooth centre line and the start of the involute on the base circle, rad.

    α2 = π / (2 z) + inv α for a standard tooth (thickness π m / 2 on the pitch circle).
    """
    return math.pi / (2 * teeth) + float(involute(pressure_angle))


def tooth_profile(roll, base_radius: float, alpha2: float):
    """Points of the involute flank in the tooth's own frame.

    Parameters
    ----------
    roll : array_like
        Roll parameter u = tan α_r ≥ 0 of the flank point (α_r its pressure angle).
    base_radius : float
        Base radius r_b, m.
    alpha2 : float
        Half tooth angle at the base circle, rad (:func:`half_tooth_angle_at_base`).

    Returns
    -------
    X, h, dX_du : ndarray
        Distance from the gear centre along the tooth centre line (m), half tooth
        thickness (m) and dX/du (m) at each point.
    """
    u = np.asarray(roll, dtype=float)
    r = base_radius * np.sqrt(1 + u * u)
    psi = alpha2 - (u - np.arctan(u))          # polar angle of the point from the centre line
    dr_du = base_radius * u / np.sqrt(1 + u * u)
    dpsi_du = -u * u / (1 + u * u)
    return r * np.cos(psi), r * np.sin(psi), dr_du * np.cos(psi) - r * np.sin(psi) * dpsi_du
