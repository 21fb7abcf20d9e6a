"""Assemble what the kernel needs from the parameter objects, and the linear analysis.

The mesh is handed to the kernel as a *mesh table*: the mesh period is cut at every
phase where the contact changes (a pair enters or leaves, or a pair crosses the
pitch point and its friction reverses), and on each piece the stiffness of every
pair slot is a Chebyshev series in the phase. Inside a piece everything is smooth;
the kernel ends RK4 sub-steps on the cuts, so the integration keeps fourth order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ._plotting import Plottable
from . import _kernels as K
from .params import GearPair, Operating, Scenario
from .signals import COORDINATES
from .stiffness import slot_positions, tooth_pair_stiffness

__all__ = ["COORDINATES", "MeshTable", "mesh_table", "Modes", "modes", "stability_limit",
           "RK4_STABILITY", "waviness_wavenumber"]

#: RK4 reaches this |ω dt| on the imaginary axis: 2√2
RK4_STABILITY = 2 * math.sqrt(2)

#: |ω_max dt| the automatic step aims for. For the seed pair this gives 45 steps per mesh
#: period and, against a reference at ω_max dt = 0.05, errors of 0.2 % in the accelerations
#: and 0.02 % in the DTE (they fall as dt⁴; see benchmarks/bench_core.py)
AUTO_OMEGA_DT = 0.5

#: a run stops as growing without bound when |DTE| passes this many times the larger of the
#: static deflection, the transmission error and 1 µm (far past anything physical, far short
#: of overflow)
GROWTH_LIMIT = 1000.0


@dataclass(frozen=True)
class MeshTable(Plottable):
    """Periodic piecewise-Chebyshev description of the mesh over one period.

    Attributes
    ----------
    breakpoints : ndarray, shape (P + 1,)
        Phases 0 = b_0 < … < b_P = 1 where the contact changes.
    coefficients : ndarray, shape (P, S, D + 1)
        Chebyshev coefficients of each pair slot's stiffness on each piece, N/m.
    signs : ndarray, shape (P, S)
        Direction of friction on the pinion (+1 recess, −1 approach) of each slot
        on each piece; 0 where the slot is out of contact.
    """

    breakpoints: np.ndarray
    coefficients: np.ndarray
    signs: np.ndarray

    _views = "stiffness"

    def slot_stiffness(self, phase) -> np.ndarray:
        """Stiffness of each pair slot at the given phases (taken modulo 1), N/m, shape (n, S)."""
        f = np.mod(np.atleast_1d(np.asarray(phase, float)), 1.0)
        piece = np.clip(np.searchsorted(self.breakpoints, f, side="right") - 1,
                        0, len(self.breakpoints) - 2)
        a, b = self.breakpoints[piece], self.breakpoints[piece + 1]
        x = (2 * f - a - b) / (b - a)
        c = np.moveaxis(self.coefficients[piece], -1, 0)     # (D+1, n, S)
        return np.polynomial.chebyshev.chebval(x[:, None], c, tensor=False)

    def stiffness(self, phase) -> np.ndarray:
        """Total mesh stiffness at the given phases (taken modulo 1), N/m."""
        return self.slot_stiffness(phase).sum(axis=-1)

    @property
    def extremes(self) -> tuple[float, float]:
        """Smallest and largest total stiffness over the period, N/m."""
        k = self.stiffness(np.linspace(0, 1, 2001)[:-1])
        return float(k.min()), float(k.max())


def _contact_breakpoints(pair: GearPair) -> np.ndarray:
    """Phases where a pair enters or leaves contact or crosses the pitch point."""
    s0, _ = pair.path_of_contact
    eps = pair.contact_ratio
    n_slots = math.ceil(eps - 1e-12)
    cuts = [0.0, 1.0, eps % 1.0]
    cuts += [(-s0 / pair.base_pitch - j) % 1.0 for j in range(n_slots)]
    cuts = np.unique(np.round(cuts, 14))
    return cuts[np.concatenate(([True], np.diff(cuts) > 1e-9))]


def mesh_table(pair: GearPair, slot_stiffness: Callable | None = None, *,
               total: Callable | None = None, degree: int | None = None) -> MeshTable:
    """Build the kernel's mesh table.

    Parameters
    ----------
    pair : GearPair
    slot_stiffness : callable, optional
        ``f(s)`` giving the stiffness (N/m) of one tooth pair at LOA positions ``s``
        (m from the pitch point); the potential-energy stiffness by default.
    total : callable, optional
        Instead of ``slot_stiffness``: ``k(phase)``, the total mesh stiffness (N/m) at
        mesh phases in [0, 1). It is shared equally among the pairs in contact, which
        is how friction sees it.
    degree : int, optional
        Degree of the Chebyshev series on each piece, an integer (6 per pair, 16 for a total shape).

    Examples
    --------
    A constant mesh stiffness of 1 GN/m:

    >>> from gearlab import presets
    >>> t = mesh_table(presets.study_pair(), total=lambda phase: 1e9 + 0 * phase)
    >>> float(t.stiffness(0.3)[0])
    1000000000.0
    """
    if slot_stiffness is not None and total is not None:
        raise TypeError("mesh_table takes slot_stiffness or total, not both")
    if slot_stiffness is None and total is None:
        slot_stiffness = lambda s: tooth_pair_stiffness(pair, s)  # noqa: E731
    degree = (6 if total is None else 16) if degree is None else degree
    bp = _contact_breakpoints(pair)
    x = np.cos(np.pi * (np.arange(degree + 1) + 0.5) / (degree + 1))   # Chebyshev nodes
    n_slots = math.ceil(pair.contact_ratio - 1e-12)
    coef = np.zeros((len(bp) - 1, n_slots, degree + 1))
    signs = np.zeros((len(bp) - 1, n_slots))
    for p, (a, b) in enumerate(zip(bp[:-1], bp[1:])):
        s_mid, active = slot_positions(pair, [(a + b) / 2])
        phase = a + (b - a) * (x + 1) / 2
        s_nodes, _ = slot_positions(pair, phase)
        on = np.flatnonzero(active[:, 0])
        for j in on:
            k = slot_stiffness(s_nodes[j]) if total is None else total(phase) / len(on)
            k = np.asarray(k, float)
            if k.shape != x.shape or not np.all(np.isfinite(k)) or np.any(k <= 0):
                raise ValueError("mesh stiffness must be positive and finite everywhere in contact; "
                                 f"got {k.min() if k.size else k!r} N/m on phases [{a:.4f}, {b:.4f}]")
            coef[p, j] = np.polynomial.chebyshev.chebfit(x, k, degree)
            signs[p, j] = 1.0 if s_mid[j, 0] > 0 else -1.0
    return MeshTable(breakpoints=bp, coefficients=coef, signs=signs)


def equivalent_mass(pair: GearPair) -> float:
    """Torsional equivalent mass m_e along the LOA, 1/m_e = r_bp²/I_p + r_bg²/I_g, kg."""
    rb = pair.base_radius
    return 1.0 / (rb.pinion**2 / pair.pinion.inertia + rb.gear**2 / pair.gear.inertia)


def mesh_damping(pair: GearPair, k_mean: float) -> float:
    """Mesh viscous damping c_m = 2 ζ sqrt(k_mean m_e), N·s/m."""
    return 2 * pair.mesh_damping_ratio * math.sqrt(k_mean * equivalent_mass(pair))


def _matrices(pair: GearPair, k_mesh: float, c_mesh: float):
    """Mass, damping and stiffness matrices of the frictionless linear model."""
    rb = pair.base_radius
    p, g = pair.pinion, pair.gear
    m = np.diag([p.mass, p.mass, p.inertia, g.mass, g.mass, g.inertia])
    gvec = np.array([0.0, 1.0, rb.pinion, 0.0, -1.0, -rb.gear])      # δ = g · q
    kk = np.diag([p.stiffness_x, p.stiffness_y, 0, g.stiffness_x, g.stiffness_y, 0])
    cc = np.diag([p.damping_x, p.damping_y, 0, g.damping_x, g.damping_y, 0])
    return m, cc + c_mesh * np.outer(gvec, gvec), kk + k_mesh * np.outer(gvec, gvec)


@dataclass(frozen=True)
class Modes:
    """Linear modes of the frictionless model at one mesh stiffness.

    Attributes
    ----------
    eigenvalues : ndarray, complex
        Eigenvalues λ of the first-order system (one of each conjugate pair, the
        rigid-body rotation excluded), 1/s.
    shapes : ndarray, shape (6, n)
        Displacement part of each mode shape.
    mass_diagonal : ndarray, shape (6,)
        Masses and inertias of the six coordinates (kg, kg·m²).
    """

    eigenvalues: np.ndarray
    shapes: np.ndarray
    mass_diagonal: np.ndarray

    @property
    def frequencies(self) -> np.ndarray:
        """Undamped natural frequencies |λ| / 2π, Hz, ascending."""
        return np.abs(self.eigenvalues) / (2 * np.pi)

    def describe(self, i: int) -> str:
        """A readable name for mode ``i``: its frequency and where its kinetic energy is."""
        return f"{self.frequencies[i]:.0f} Hz mode ({_dominant(self.shapes[:, i], self.mass_diagonal)})"


def _dominant(shape, mdiag) -> str:
    energy = mdiag * np.abs(shape) ** 2
    energy = energy / energy.sum()
    order = np.argsort(energy)[::-1]
    return ", ".join(f"{COORDINATES[i]} {100 * energy[i]:.0f} %" for i in order[:3] if energy[i] > 0.05)


def modes(pair: GearPair, k_mesh: float, c_mesh: float = 0.0) -> Modes:
    """Modes of the linear, frictionless model at one mesh stiffness.

    Parameters
    ----------
    pair : GearPair
    k_mesh : float
        Mesh stiffness, N/m.
    c_mesh : float
        Mesh damping, N·s/m (0: the undamped modes).
    """
    m, c, k = _matrices(pair, k_mesh, c_mesh)
    minv = np.diag(1 / np.diag(m))
    a = np.block([[np.zeros((6, 6)), np.eye(6)], [-minv @ k, -minv @ c]])
    lam, vec = np.linalg.eig(a)
    keep = (lam.imag >= 0) & (np.abs(lam) > 1e-6 * np.abs(lam).max())
    lam, vec = lam[keep], vec[:6, keep]
    order = np.argsort(np.abs(lam))
    return Modes(eigenvalues=lam[order], shapes=vec[:, order], mass_diagonal=np.diag(m))


def _rk4_amplification(z):
    return np.abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24)


def rk4_step_limit(lam: complex) -> float:
    """Largest step h for which RK4 is stable for dy/dt = λ y, s."""
    scale = abs(lam)
    h = np.linspace(0, 4.0 / scale, 2001)[1:]
    bad = np.flatnonzero(_rk4_amplification(lam * h) > 1 + 1e-12)
    if bad.size == 0:
        return float(h[-1])
    lo, hi = (h[bad[0] - 1] if bad[0] > 0 else 0.0), h[bad[0]]
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if _rk4_amplification(lam * mid) <= 1 + 1e-12 else (lo, mid)
    return float(lo)


def stability_limit(md: Modes) -> tuple[float, str]:
    """RK4 step-size limit of a linear model (its modes at the stiffest instant), and the mode setting it.

    Returns
    -------
    dt_max : float
        Largest stable step, s.
    mode : str
        Description of the mode that sets it.
    """
    limits = np.array([rk4_step_limit(l) for l in md.eigenvalues])
    i = int(np.argmin(limits))
    return float(limits[i]), md.describe(i)


def pack_parameters(values: dict) -> np.ndarray:
    """The parameter vector P of :mod:`gearlab._kernels` from ``{slot name: value}``, which
    must name every slot of :data:`gearlab._kernels.PARAMETERS` exactly once."""
    names = [row[0] for row in K.PARAMETERS]
    missing, unknown = set(names) - set(values), set(values) - set(names)
    if missing or unknown:
        raise ValueError(f"kernel parameters: missing {sorted(missing)}, unknown {sorted(unknown)}")
    return np.array([float(values[name]) for name in names])


def kernel_parameters(pair: GearPair, operating: Operating, scenario: Scenario,
                      k_mean: float) -> np.ndarray:
    """Pack the parameter vector P of :mod:`gearlab._kernels` (see :data:`~gearlab._kernels.PARAMETERS`)."""
    rb = pair.base_radius
    rho = pair.curvature_radius(0.0)
    p, g = pair.pinion, pair.gear
    f_m = pair.mesh_frequency(operating)
    r = rb.pinion / rb.gear                    # rigid rotation: θ_g = r θ_p
    s0, s1 = pair.path_of_contact
    wavy = scenario.waviness != "smooth"
    # nominal sliding velocity of a pair at s from the pitch point: (Ω_p + Ω_g) s
    omega_p = operating.speed_rpm * math.pi / 30
    return pack_parameters({
        "INV_M_P": 1 / p.mass, "INV_M_G": 1 / g.mass, "INV_I_P": 1 / p.inertia, "INV_I_G": 1 / g.inertia,
        "RB_P": rb.pinion, "RB_G": rb.gear,
        "W_P": p.inertia / (p.inertia + g.inertia * r * r), "W_G": g.inertia * r / (p.inertia + g.inertia * r * r),
        "KX_P": p.stiffness_x, "KY_P": p.stiffness_y, "KX_G": g.stiffness_x, "KY_G": g.stiffness_y,
        "CX_P": p.damping_x, "CY_P": p.damping_y, "CX_G": g.damping_x, "CY_G": g.damping_y,
        "C_MESH": mesh_damping(pair, k_mean),
        "T_P": operating.torque, "T_G": operating.torque * rb.gear / rb.pinion,
        "RHO_P0": rho.pinion, "RHO_G0": rho.gear,
        "T_MESH": 1.0 / f_m, "INV_T_MESH": f_m, "S_START": s0, "P_BASE": pair.base_pitch,
        "E_MEAN": scenario.te_mean, "E_AMP": scenario.te_amplitude, "OMEGA_M": 2 * math.pi * f_m,
        "E_PHASE": scenario.te_phase, "MU0": scenario.mu_mean,
        "SEPARATION": scenario.tooth_separation, "TOOTH_PAIR": scenario.mesh_model == "tooth-pair",
        # (capped: a v0 of a few pm/s or less is Coulomb friction, and must not overflow to inf)
        "FRICTION_RATE": (min(omega_p * (1 + rb.pinion / rb.gear) / scenario.sliding_velocity_scale, 1e15)
                          if scenario.sliding_velocity_scale > 0 else 0.0),
        "H_P": scenario.waviness_pinion if wavy else 0.0, "H_G": scenario.waviness_gear if wavy else 0.0,
        "KAPPA": waviness_wavenumber(pair, scenario) if wavy else 0.0,
        "Z_P": p.teeth, "Z_G": g.teeth,
        "TOOTH_ERRORS": scenario.random_error and scenario.noise_model == "per-tooth",
        "S_MID": (s0 + s1) / 2, "INV_PATH": 1 / (s1 - s0),
        "Q_LIMIT": GROWTH_LIMIT * max(operating.torque / rb.pinion / k_mean,
                                      abs(scenario.te_mean) + scenario.te_amplitude, 1e-6),
        "BACKLASH": scenario.backlash, "S_END": s1,
        "RELIEF_P": p.tip_relief, "RELIEF_LEN_P": p.tip_relief_length or 1.0,
        "RELIEF_POW_P": 1.0 if p.tip_relief_shape == "linear" else 2.0,
        "RELIEF_G": g.tip_relief, "RELIEF_LEN_G": g.tip_relief_length or 1.0,
        "RELIEF_POW_G": 1.0 if g.tip_relief_shape == "linear" else 2.0,
    })


def waviness_wavenumber(pair: GearPair, scenario: Scenario) -> float:
    """Wave number of the flank waviness a run uses, rad/m.

    ``Scenario.waviness_wavenumber``, except for ``"sinusoidal"`` waviness, where it is
    rounded to a whole number n ≥ 1 of waves per base pitch, κ = 2π n / p_b: the contact
    moves one base pitch along each flank per mesh period, so the waviness then repeats
    every mesh period. (Seed 002's 2π·857 rad/m is n = 8 on the unity pair.)

    >>> from gearlab import Scenario, presets
    >>> k = waviness_wavenumber(presets.unity_pair(), Scenario(waviness="sinusoidal",
    ...                         waviness_wavenumber=2 * math.pi * 857))
    >>> round(k / (2 * math.pi))
    854
    """
    kappa = scenario.waviness_wavenumber
    if scenario.waviness == "sinusoidal":
        kappa = 2 * math.pi * max(1, round(kappa * pair.base_pitch / (2 * math.pi))) / pair.base_pitch
    return kappa


def static_state(pair: GearPair, operating: Operating, scenario: Scenario,
                 k_start: float) -> np.ndarray:
    """Frictionless static equilibrium at the starting mesh stiffness, as a 12-state.

    The mesh carries N = T_p / r_bp; the supports deflect by N / k_y; the torsional
    angles take up the rest of the deflection N / k with no rigid-body rotation.
    """
    rb = pair.base_radius
    p, g = pair.pinion, pair.gear
    n = operating.torque / rb.pinion
    y = np.zeros(12)
    y[1], y[4] = -n / p.stiffness_y, n / g.stiffness_y
    e0 = scenario.te_mean + scenario.te_amplitude * math.sin(scenario.te_phase)
    rel = n / k_start - e0 - (y[1] - y[4])                 # r_bp θ_p − r_bg θ_g
    r = rb.pinion / rb.gear
    theta_g = -rel / (rb.pinion * r * g.inertia / p.inertia + rb.gear)
    y[2], y[5] = -g.inertia * r * theta_g / p.inertia, theta_g
    return y
