"""Mesh stiffness of a spur pair by the potential-energy method, and ISO 6336 for comparison.

Each tooth is a non-uniform Timoshenko cantilever clamped at the root circle: the
involute flank down to the form circle and the trochoidal root fillet a standard rack
cuts below it (:func:`gearlab.geometry.rack_fillet`; Ma et al. 2015 integrate the same). The contact force F acts along the line of action at an
angle α1 to the normal of the tooth centre line; its components bend, shear and
compress the tooth, storing

    U_b = ∫ [F cos α1 (X_c − X) − F sin α1 h_c]² / (2 E I(X)) dX       (bending)
    U_s = ∫ 1.2 (F cos α1)² / (2 G A(X)) dX                           (shear)
    U_a = ∫ (F sin α1)² / (2 E A(X)) dX                                (axial compression)

with I = (2h)³ L / 12 and A = 2 h L. Each energy U = F² / (2 k) gives one compliance
1/k. The flexibility of the gear body under the tooth is Sainsot, Velex & Duverger
(2004, J. Mech. Des. 126), and the Hertzian contact is Yang & Lin (1987):
1/k_h = 4 (1 − ν²) / (π E L). The stiffness of one tooth pair is

    1/k_pair = 1/k_h + Σ_{pinion, gear} (1/k_b + 1/k_s + 1/k_a + 1/k_f),

and the mesh stiffness is the sum over the pairs in contact.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from ._plotting import Plottable
from .geometry import half_tooth_angle_at_base, rack_fillet, tooth_profile
from numpy.typing import ArrayLike

from .params import GearPair, ImplausibleWarning, Operating

__all__ = [
    "MeshStiffness", "Iso6336Stiffness", "cantilever_compliance", "hertz_compliance",
    "fillet_foundation_compliance", "tooth_pair_compliances", "tooth_pair_stiffness",
    "mesh_stiffness", "iso6336_stiffness", "design_tip_relief", "OutsideFitWarning", "SAINSOT_RANGE",
]

_GAUSS = np.polynomial.legendre.leggauss(48)

# Sainsot et al. (2004), Table 1: X* = A/θf² + B hfi² + C hfi/θf + D/θf + E hfi + F
_SAINSOT = np.array([
    # A            B            C            D            E        F
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],   # L*
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],   # M*
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],    # P*
    [-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904],  # Q*
])


def _gauss_nodes(a, b):
    """Gauss–Legendre nodes and weights on [a, b] (broadcast over leading axes)."""
    x, w = _GAUSS
    a, b = np.asarray(a, float)[..., None], np.asarray(b, float)[..., None]
    return a + (b - a) * (x + 1) / 2, (b - a) / 2 * w


def cantilever_compliance(X, h, w, X_c, h_c, alpha1, youngs_modulus: float,
                          poisson_ratio: float, face_width: float):
    """Bending, shear and axial compliances of a cantilever tooth, m/N.

    Parameters
    ----------
    X, h, w : ndarray, shape (..., n)
        Quadrature nodes along the centre line from the clamped section to the
        contact point (m), half thickness at each node (m), and quadrature weights (m).
    X_c, h_c : ndarray, shape (...)
        Centre-line coordinate and half thickness at the contact point, m.
    alpha1 : ndarray, shape (...)
        Angle between the contact force and the normal to the centre line, rad;
        positive when the radial component compresses the tooth.
    youngs_modulus, poisson_ratio, face_width : float
        E (Pa), ν, and the face width L (m).

    Returns
    -------
    bending, shear, axial : ndarray, shape (...)
    """
    E, L = youngs_modulus, face_width
    G = E / (2 * (1 + poisson_ratio))
    c, s = np.cos(alpha1)[..., None], np.sin(alpha1)[..., None]
    arm = c * (X_c[..., None] - X) - s * h_c[..., None]
    inertia, area = 2 * h**3 * L / 3, 2 * h * L
    bending = np.sum(w * arm**2 / (E * inertia), axis=-1)
    shear = np.sum(w * 1.2 * c**2 / (G * area), axis=-1)
    axial = np.sum(w * s**2 / (E * area), axis=-1)
    return bending, shear, axial


def hertz_compliance(youngs_modulus: float, poisson_ratio: float, face_width: float) -> float:
    """Hertzian contact compliance of a tooth pair, 4 (1 − ν²) / (π E L), m/N (Yang & Lin 1987)."""
    return 4 * (1 - poisson_ratio**2) / (math.pi * youngs_modulus * face_width)


def fillet_foundation_compliance(u_f, S_f, theta_f, h_fi, alpha1, youngs_modulus: float,
                                 face_width: float):
    """Compliance of the gear body under a tooth (Sainsot, Velex & Duverger 2004), m/N.

    1/k_f = cos² α1 / (E L) [L* (u_f/S_f)² + M* (u_f/S_f) + P* (1 + Q* tan² α1)]

    Parameters
    ----------
    u_f : ndarray
        Distance from the root circle to where the load line cuts the centre line, m.
    S_f : float
        Tooth root thickness on the root circle, 2 r_f θ_f, m.
    theta_f : float
        Half tooth angle at the root circle, rad.
    h_fi : float
        Root radius over bore radius r_f / r_int.
    alpha1 : ndarray
        Load angle, rad (as in :func:`cantilever_compliance`).
    """
    terms = np.array([1 / theta_f**2, h_fi**2, h_fi / theta_f, 1 / theta_f, h_fi, 1.0])
    Ls, Ms, Ps, Qs = _SAINSOT @ terms
    r = np.asarray(u_f) / S_f
    return np.cos(alpha1)**2 / (youngs_modulus * face_width) * (
        Ls * r**2 + Ms * r + Ps * (1 + Qs * np.tan(alpha1)**2))


class OutsideFitWarning(UserWarning):
    """A fitted formula is used outside the range of the cases it was fitted on."""


#: the range of the finite-element cases Sainsot's foundation fit was made on: h_fi = r_f / r_int
#: and the root half angle θ_f, rad
SAINSOT_RANGE = {"h_fi": (1.4, 7.0), "theta_f": (0.01, 0.12)}


def _tooth_compliances(pair: GearPair, member: str, roll):
    """Bending, shear, axial and foundation compliances of one member's tooth at contact roll u.

    The tooth is the one a standard rack cuts: the involute down to the form circle, then the
    trochoidal root fillet down to the root circle (:func:`gearlab.geometry.rack_fillet`), both
    integrated as the cantilever; the fillet's angle at the root circle is Sainsot's θ_f."""
    g = getattr(pair, member)
    rb, rf = getattr(pair.base_radius, member), getattr(pair.root_radius, member)
    a2 = half_tooth_angle_at_base(g.teeth, pair.pressure_angle)
    fillet = rack_fillet(g.teeth, pair.module, pair.pressure_angle, pair.addendum, pair.dedendum)
    u_c = np.atleast_1d(np.asarray(roll, float))
    X_c, h_c, _ = tooth_profile(u_c, rb, a2)
    alpha1 = u_c - a2
    # the involute from the form circle to the contact point, then the fillet to the root circle
    u_form = np.minimum(math.sqrt(max(fillet.form_radius / rb, 1.0) ** 2 - 1), u_c)
    uu, wu = _gauss_nodes(u_form, u_c)
    Xi, hi, dXi = tooth_profile(uu, rb, a2)
    gamma, wg = _gauss_nodes(np.full_like(u_c, pair.pressure_angle), np.full_like(u_c, math.pi / 2))
    Xf, hf, dXf = fillet.profile(gamma)
    X, h, w = (np.concatenate(v, axis=-1) for v in ((Xi, Xf), (hi, hf), (wu * dXi, wg * np.abs(dXf))))
    E, nu, L = pair.youngs_modulus, pair.poisson_ratio, pair.face_width
    b, s, a = cantilever_compliance(X, h, w, X_c, h_c, alpha1, E, nu, L)
    u_f = X_c - rf - h_c * np.tan(alpha1)
    theta_f, h_fi = fillet.root_angle, rf / g.bore_radius
    for name, value in (("h_fi", h_fi), ("theta_f", theta_f)):
        lo, hi_ = SAINSOT_RANGE[name]
        if not lo <= value <= hi_:
            warnings.warn(f"GearPair.{member}: Sainsot's gear-body compliance is fitted for {lo:g} ≤ {name} ≤ "
                          f"{hi_:g}, and this tooth has {name} = {value:.3g}; its foundation compliance is an "
                          "extrapolation", OutsideFitWarning, stacklevel=4)
    f = fillet_foundation_compliance(u_f, 2 * rf * theta_f, theta_f, h_fi, alpha1, E, L)
    return {"bending": b, "shear": s, "axial": a, "foundation": f}


def tooth_pair_compliances(pair: GearPair, s: ArrayLike) -> dict[str, np.ndarray]:
    """Every compliance of one tooth pair in contact at LOA position ``s``, m/N.

    Parameters
    ----------
    pair : GearPair
    s : array_like
        Contact position along the line of action from the pitch point, m
        (see :attr:`GearPair.path_of_contact`).

    Returns
    -------
    dict
        ``hertz`` and, for each of ``pinion`` and ``gear``, ``{member}_bending``,
        ``_shear``, ``_axial`` and ``_foundation``; arrays shaped like ``s``.
    """
    s = np.asarray(s, float)
    rho = pair.curvature_radius(s)
    out = {"hertz": np.full(s.shape, hertz_compliance(pair.youngs_modulus, pair.poisson_ratio,
                                                      pair.face_width))}
    for member in ("pinion", "gear"):
        roll = getattr(rho, member) / getattr(pair.base_radius, member)
        for name, value in _tooth_compliances(pair, member, roll).items():
            out[f"{member}_{name}"] = value.reshape(s.shape)
    return out


def tooth_pair_stiffness(pair: GearPair, s: ArrayLike) -> np.ndarray:
    """Stiffness of one tooth pair in contact at LOA position ``s`` (m from the pitch point), N/m.

    Parameters
    ----------
    pair : GearPair
    s : array_like
        Contact positions along the line of action, m (within :attr:`GearPair.path_of_contact`).
    """
    return 1.0 / sum(tooth_pair_compliances(pair, s).values())


@dataclass(frozen=True)
class MeshStiffness(Plottable):
    """One mesh period of the time-varying mesh stiffness.

    Attributes
    ----------
    phase : ndarray, shape (n,)
        Position in the mesh period, 0 ≤ phase < 1 (0 is where a new pair enters contact).
    stiffness : ndarray, shape (n,)
        Total mesh stiffness, N/m.
    pairs : ndarray, shape (n_pairs, n)
        Stiffness of each pair slot (slot j entered contact j periods ago; 0 when out of contact), N/m.
    position : ndarray, shape (n_pairs, n)
        Contact position of each slot along the LOA from the pitch point, m.
    """

    phase: np.ndarray
    stiffness: np.ndarray
    pairs: np.ndarray
    position: np.ndarray

    _views = "stiffness"

    @property
    def mean(self) -> float:
        """Mean mesh stiffness over the period, N/m."""
        return float(np.mean(self.stiffness))


def slot_positions(pair: GearPair, phase):
    """LOA position of each pair slot at mesh ``phase``, and whether it is in contact.

    Returns ``(s, active)``, both shaped ``(n_slots, len(phase))``, with
    n_slots = ceil(contact ratio).
    """
    s0, s1 = pair.path_of_contact
    slots = np.arange(math.ceil(pair.contact_ratio - 1e-12))[:, None]
    s = s0 + (np.asarray(phase, float)[None, :] + slots) * pair.base_pitch
    return s, s <= s1


def mesh_stiffness(pair: GearPair, n: int = 360) -> MeshStiffness:
    """Time-varying mesh stiffness over one mesh period by the potential-energy method.

    Parameters
    ----------
    pair : GearPair
    n : int
        Number of equally spaced positions in the period.

    Returns
    -------
    MeshStiffness

    Examples
    --------
    >>> from gearlab import presets, mesh_stiffness
    >>> k = mesh_stiffness(presets.study_pair(), n=100)
    >>> bool(k.stiffness.max() > k.stiffness.min())
    True
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 4 <= n <= 10**6:
        raise ValueError(f"mesh_stiffness n = {n!r} is out of range: must be an integer in [4, 1e6]")
    phase = np.arange(n) / n
    s, active = slot_positions(pair, phase)
    k = np.where(active, tooth_pair_stiffness(pair, np.where(active, s, 0.0)), 0.0)
    return MeshStiffness(phase=phase, stiffness=k.sum(axis=0), pairs=k, position=s)


@dataclass(frozen=True)
class Iso6336Stiffness:
    """ISO 6336-1 (method B) tooth stiffnesses per unit face width.

    Attributes
    ----------
    single : float
        Maximum single stiffness of a tooth pair c', N/m per m of face width (N/m²).
    mesh : float
        Mean mesh stiffness c_γα = c' (0.75 ε_α + 0.25), N/m².
    face_width : float
        Face width the totals refer to, m.
    """

    single: float
    mesh: float
    face_width: float

    @property
    def mesh_total(self) -> float:
        """Mean mesh stiffness of the whole face, c_γα b, N/m."""
        return self.mesh * self.face_width

    @property
    def single_total(self) -> float:
        """Single stiffness of the whole face, c' b, N/m."""
        return self.single * self.face_width


def iso6336_stiffness(pair: GearPair, operating: Operating | None = None) -> Iso6336Stiffness:
    """Single and mesh stiffness by ISO 6336-1:2006 method B (solid blanks, no profile shift).

    c'_th = 1/q' with q' = C1 + C2/z1 + C3/z2 (mm·µm/N; z1 is the *smaller* wheel, as ISO
    numbers them, whichever drives), c' = c'_th C_M C_R C_B with
    C_M = 0.8, C_R = 1 and the basic-rack factor C_B. With an ``operating`` point whose
    line load F_t/b is below 100 N/mm, c' is reduced by (F_t/b / 100)^0.25.

    Parameters
    ----------
    pair : GearPair
    operating : Operating, optional
        For the light-load correction; without it the full-load values are returned.
    """
    z1, z2 = sorted((pair.pinion.teeth, pair.gear.teeth))      # ISO's wheel 1 is the smaller one
    q = 0.04723 + 0.15551 / z1 + 0.25791 / z2                    # mm·µm/N, x1 = x2 = 0
    c_b = (1 + 0.5 * (1.2 - pair.dedendum)) * (1 - 0.02 * (20 - math.degrees(pair.pressure_angle)))
    c_single = (1 / q) * 0.8 * 1.0 * c_b                           # N/(mm·µm)
    if operating is not None:
        line_load = operating.torque / pair.pitch_radius.pinion / (pair.face_width * 1e3)  # N/mm
        if line_load < 100:
            c_single *= (line_load / 100) ** 0.25
    c_single *= 1e9                                                 # N/(mm·µm) → N/m²
    return Iso6336Stiffness(single=c_single, mesh=c_single * (0.75 * pair.contact_ratio + 0.25),
                            face_width=pair.face_width)


def design_tip_relief(pair: GearPair, torque: float, shape: str = "linear") -> GearPair:
    """``pair`` with the classical tip relief for a design load on both gears.

    The relief at each tip is the deflection of one tooth pair carrying the whole load
    N = T / r_bp at the highest point of single contact of the pinion, s_A + p_b; it starts
    there (the pinion's) and at the lowest point of single contact s_E − p_b (the gear's), so
    it runs over (ε − 1) p_b from each tip: the load then passes between pairs without a jump
    at the design load.

    Parameters
    ----------
    pair : GearPair
    torque : float
        Pinion design torque, N·m.
    shape : str
        ``"linear"`` or ``"parabolic"``.
    """
    import dataclasses

    if isinstance(torque, bool) or not isinstance(torque, (int, float)) or not (math.isfinite(torque) and torque > 0):
        raise ValueError(f"design_tip_relief torque = {torque!r} N·m is out of range: must be positive")
    s0, s1 = pair.path_of_contact
    hpstc = s0 + pair.base_pitch
    amount = torque / pair.base_radius.pinion / float(tooth_pair_stiffness(pair, np.array([hpstc]))[0])
    length = s1 - s0 - pair.base_pitch
    relief = dict(tip_relief=amount, tip_relief_length=length, tip_relief_shape=shape)
    with warnings.catch_warnings():           # the pair was checked when it was made
        warnings.simplefilter("ignore", ImplausibleWarning)
        return dataclasses.replace(pair, pinion=dataclasses.replace(pair.pinion, **relief),
                                   gear=dataclasses.replace(pair.gear, **relief))
