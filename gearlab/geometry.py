"""Involute relations of a standard spur pair.

Pure functions of numbers; :class:`gearlab.GearPair` exposes them as properties.
Contact positions ``s`` are measured along the line of action from the pitch
point, positive towards the pinion tip (recess).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["involute", "path_of_contact", "half_tooth_angle_at_base", "tooth_profile", "gear_outline",
           "contact_angles"]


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


def gear_outline(teeth: int, base_radius: float, tip_radius: float, root_radius: float, pressure_angle: float,
                 points: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """The closed outline of a whole standard gear at rotation 0 (tooth 0 centred on +x), m.

    Each flank is its involute from the base (or root) circle to the tip, a radial line below
    the base circle when the root lies inside it, with tip lands and root arcs between.

    Parameters
    ----------
    teeth : int
        Number of teeth z.
    base_radius, tip_radius, root_radius : float
        r_b, r_a, r_f, m.
    pressure_angle : float
        α, rad.
    points : int
        Points per flank.
    """
    psi_b = half_tooth_angle_at_base(teeth, pressure_angle)
    r_low = max(base_radius, root_radius)
    radii = np.linspace(r_low, tip_radius, points)
    psi = psi_b - involute(np.arccos(np.minimum(base_radius / radii, 1.0)))    # half angle at each radius
    if root_radius < base_radius:
        radii, psi = np.concatenate([[root_radius], radii]), np.concatenate([[psi_b], psi])
    xs, ys = [], []
    for k in range(teeth):
        c = 2 * math.pi * k / teeth
        angle = np.concatenate([c - psi, c + psi[::-1]])                      # up one flank, down the other
        r = np.concatenate([radii, radii[::-1]])
        gap = np.linspace(c + psi[0], c + 2 * math.pi / teeth - psi[0], 5)[1:-1]   # the root arc
        xs.append(np.concatenate([r * np.cos(angle), root_radius * np.cos(gap)]))
        ys.append(np.concatenate([r * np.sin(angle), root_radius * np.sin(gap)]))
    return np.concatenate(xs), np.concatenate(ys)


def contact_angles(teeth: tuple[int, int], base_radius: tuple[float, float], pressure_angle: float,
                   s: float) -> tuple[float, float]:
    """Rotations of the pinion and the gear (outlines of :func:`gear_outline`) that put a
    pinion tooth and a gear tooth in contact at ``s`` on the line of action, rad.

    The frame: pinion centre at the origin, gear centre on +x, the line of action from the
    pinion's base circle (below the centre line) up through the pitch point to the gear's;
    the pinion turns anticlockwise and drives. A flank of tooth 0 touches the line of action
    at roll length r_b (β + α + ψ_b) from its tangent point, β the rotation.

    Parameters
    ----------
    teeth : tuple of int
        (z_p, z_g).
    base_radius : tuple of float
        (r_bp, r_bg), m.
    pressure_angle : float
        α, rad.
    s : float
        Contact position from the pitch point, m (positive towards the pinion tip).
    """
    t = math.tan(pressure_angle)
    (zp, zg), (rbp, rbg) = teeth, base_radius
    pinion = (s + rbp * t) / rbp - half_tooth_angle_at_base(zp, pressure_angle) - pressure_angle
    gear = math.pi + (rbg * t - s) / rbg - half_tooth_angle_at_base(zg, pressure_angle) - pressure_angle
    return pinion, gear
