"""Involute relations of a standard spur pair.

Pure functions of numbers; :class:`gearlab.GearPair` exposes them as properties.
Contact positions ``s`` are measured along the line of action from the pitch
point, positive towards the pinion tip (recess).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["involute", "path_of_contact", "half_tooth_angle_at_base", "tooth_profile", "RackFillet",
           "rack_fillet", "gear_outline", "contact_angles"]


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


@dataclass(frozen=True)
class RackFillet:
    """The root fillet a standard rack cuts (the trochoid its rounded tip traces), in the
    tooth's own frame.

    The rack has the module m, pressure angle α and addendum h_f m (the gear's dedendum), and a
    tip round of radius ρ = c* m / (1 − sin α), c* = h_f − h_a the clearance, or the full round
    (π m / 4 − h_f m tan α) cos α / (1 − sin α) where that is smaller. The round's centre lies
    v_c = h_f m − ρ below the pitch line and u_c = π m / 4 + v_c tan α + ρ / cos α from the
    tooth's centre line along it. As the gear turns by φ and the rack moves by r φ, the point
    of the round whose normal makes the angle γ with the pitch line (γ from α, where the round
    meets the rack's straight flank, to π/2, its lowest point) touches the gear when
    φ = (v_c / tan γ + u_c) / r, at

        h = r sin φ − (v_c / sin γ + ρ) cos(γ − φ),   X = r cos φ − (v_c / sin γ + ρ) sin(γ − φ)

    (half thickness and distance from the gear centre along the centre line). At γ = π/2 the
    fillet meets the root circle at the angle θ_f = u_c / r from the centre line; at γ = α it
    meets the involute, on the form circle.

    Attributes
    ----------
    radius : float
        ρ, the rack's tip radius, m.
    root_angle : float
        θ_f, the half angle of the tooth at the root circle, rad.
    form_radius : float
        Radius where the fillet meets the involute, m (the base radius where the rack would
        undercut the involute, and then the fillet is not tangent to it).
    undercut : bool
        Whether the rack's straight flank reaches below the base circle (few teeth).
    """

    radius: float
    root_angle: float
    form_radius: float
    undercut: bool
    pitch_radius: float
    centre: tuple

    def profile(self, gamma) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """X (m), h (m) and dX/dγ (m) of the fillet points at the angles γ (rad, in [α, π/2])."""
        g = np.asarray(gamma, dtype=float)
        (u_c, v_c), r, rho = self.centre, self.pitch_radius, self.radius
        phi = (v_c / np.tan(g) + u_c) / r
        d = v_c / np.sin(g) + rho
        X = r * np.cos(phi) - d * np.sin(g - phi)
        h = r * np.sin(phi) - d * np.cos(g - phi)
        dphi = -v_c / (r * np.sin(g) ** 2)
        dd = -v_c * np.cos(g) / np.sin(g) ** 2
        dX = -r * np.sin(phi) * dphi - dd * np.sin(g - phi) - d * np.cos(g - phi) * (1 - dphi)
        return X, h, dX


def rack_fillet(teeth: int, module: float, pressure_angle: float, addendum: float, dedendum: float) -> RackFillet:
    """The root fillet of a standard gear cut by a rack (see :class:`RackFillet`).

    Parameters
    ----------
    teeth : int
        z.
    module : float
        m, m.
    pressure_angle : float
        α, rad.
    addendum, dedendum : float
        h_a and h_f, multiples of the module (the clearance c* = h_f − h_a rounds the rack's tip).
    """
    m, a = module, pressure_angle
    r = teeth * m / 2
    full_round = (math.pi * m / 4 - dedendum * m * math.tan(a)) * math.cos(a) / (1 - math.sin(a))
    rho = max(0.0, min(max(dedendum - addendum, 0.0) * m / (1 - math.sin(a)), full_round))
    v_c = dedendum * m - rho
    u_c = math.pi * m / 4 + v_c * math.tan(a) + rho / math.cos(a)
    # the lowest point of the rack's straight flank is generated on the line of action at
    # v_t / sin α from the pitch point, v_t = v_c + ρ sin α its depth
    rb = r * math.cos(a)
    along = r * math.sin(a) - (v_c + rho * math.sin(a)) / math.sin(a)
    return RackFillet(radius=rho, root_angle=u_c / r, form_radius=math.hypot(rb, max(along, 0.0)),
                      undercut=along < 0, pitch_radius=r, centre=(u_c, v_c))


def gear_outline(teeth: int, base_radius: float, tip_radius: float, root_radius: float, pressure_angle: float,
                 points: int = 8, fillet: RackFillet | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The closed outline of a whole standard gear at rotation 0 (tooth 0 centred on +x), m.

    Each flank is its involute to the tip from the form circle, below it the root fillet a rack
    cuts (``fillet``, :func:`rack_fillet`) or, without one, a radial line down to the root
    circle; with tip lands and root arcs between.

    Parameters
    ----------
    teeth : int
        Number of teeth z.
    base_radius, tip_radius, root_radius : float
        r_b, r_a, r_f, m.
    pressure_angle : float
        α, rad.
    points : int
        Points per flank (each of involute and fillet).
    fillet : RackFillet, optional
        The tooth's root fillet.
    """
    psi_b = half_tooth_angle_at_base(teeth, pressure_angle)
    r_low = max(base_radius, root_radius, fillet.form_radius if fillet else 0.0)
    radii = np.linspace(r_low, tip_radius, points)
    psi = psi_b - involute(np.arccos(np.minimum(base_radius / radii, 1.0)))    # half angle at each radius
    if fillet is not None:
        X, h, _ = fillet.profile(np.linspace(math.pi / 2, pressure_angle, points)[:-1])   # root to form circle
        radii, psi = np.concatenate([np.hypot(X, h), radii]), np.concatenate([np.arctan2(h, X), psi])
    elif root_radius < base_radius:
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
