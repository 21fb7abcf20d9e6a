"""Parameter objects: frozen dataclasses in SI units, validated on construction.

Every numeric field declares its unit and valid range once, in its ``metadata``;
:func:`_validate` checks them all, so an error always names the class, the field,
the value it got and the range it accepts::

    ValueError: Gear.mass = -1.0 kg is out of range: must be in (0, 1e+05] kg

Angles are in radians, lengths in metres, stiffnesses in N/m, damping in N·s/m,
speeds in rev/min (the one customary unit, named in the field ``speed_rpm``).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import MISSING, dataclass, field, fields
from functools import cached_property
from typing import NamedTuple

import numpy as np

from . import geometry
from ._deprecated import renamed_fields, warn

__all__ = ["Gear", "GearPair", "Operating", "PerGear", "Scenario", "ImplausibleWarning", "MODELS", "NOISE_MODELS",
           "WAVINESS", "PHASE_DISTRIBUTIONS"]


class ImplausibleWarning(UserWarning):
    """A parameter is valid but physically implausible (the run goes ahead; check the source)."""


class PerGear(NamedTuple):
    """One value per gear of the pair: ``.pinion`` and ``.gear`` (e.g. ``pair.base_radius``)."""

    pinion: float
    gear: float


def spec(lo: float, hi: float, unit: str = "", *, default=MISSING, lo_open: bool = False,
         hi_open: bool = False, integer: bool = False):
    """A dataclass field with its valid range and unit recorded in metadata."""
    return field(default=default, metadata={"range": (lo, hi, lo_open, hi_open),
                                            "unit": unit, "integer": integer})


def choice(options: tuple[str, ...], default: str):
    """A string field that takes one of ``options``, recorded in metadata."""
    return field(default=default, metadata={"choices": options})


def _fmt_range(lo, hi, lo_open, hi_open, unit):
    u = f" {unit}" if unit else ""
    return f"{'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}{u}"


def _validate(obj) -> None:
    """Check every field of ``obj`` that carries a ``range`` in its metadata."""
    cls = type(obj).__name__
    for f in fields(obj):
        value = getattr(obj, f.name)
        if "choices" in f.metadata:
            if not isinstance(value, str) or value not in f.metadata["choices"]:
                raise ValueError(f"{cls}.{f.name} = {value!r} is not one of "
                                 f"{', '.join(map(repr, f.metadata['choices']))}")
            continue
        if "range" not in f.metadata:
            continue
        lo, hi, lo_open, hi_open = f.metadata["range"]
        unit = f.metadata["unit"]
        where = f"{cls}.{f.name}"
        if f.metadata["integer"]:
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise TypeError(f"{where} must be an integer, got {value!r} "
                                f"({type(value).__name__})")
        elif isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise TypeError(f"{where} must be a real number in {unit or 'SI units'}, got "
                            f"{value!r} ({type(value).__name__})")
        # integers are compared as integers: float() would round a seed near 2**63 past its bound
        v = int(value) if f.metadata["integer"] else float(value)
        ok = ((f.metadata["integer"] or math.isfinite(v))
              and (v > lo if lo_open else v >= lo)
              and (v < hi if hi_open else v <= hi))
        if not ok:
            raise ValueError(f"{where} = {value!r}{' ' + unit if unit else ''} is out of range: "
                             f"must be in {_fmt_range(lo, hi, lo_open, hi_open, unit)}")


@dataclass(frozen=True)
class Gear:
    """One member of the pair: teeth, inertia properties and its bearing support.

    Parameters
    ----------
    teeth : int
        Number of teeth, 12 to 400 (below about 17 a 20° standard tooth undercuts).
    mass : float
        Mass, kg.
    inertia : float
        Polar mass moment of inertia about the axis, kg·m².
    bore_radius : float
        Radius of the bore (rim inner radius) used by the fillet-foundation term of
        the mesh stiffness, m. Must lie below the root circle.
    stiffness_x, stiffness_y : float
        Bearing/shaft support stiffness off (x) and along (y) the line of action, N/m.
    damping_x, damping_y : float
        Support viscous damping off and along the line of action, N·s/m.
    tip_relief : float
        Profile modification: material removed at the tooth tip, measured along the line of
        action, m (0: an unmodified involute). See :func:`gearlab.design_tip_relief`.
    tip_relief_length : float
        Length of the path of contact, from this gear's tip inwards, over which the relief
        applies, m (it grows from 0 at its start to ``tip_relief`` at the tip).
    tip_relief_shape : str
        ``"linear"`` or ``"parabolic"`` growth of the relief along that length.
    """

    teeth: int = spec(12, 400, integer=True)
    mass: float = spec(0, 1e5, "kg", lo_open=True)
    inertia: float = spec(0, 1e5, "kg·m²", lo_open=True)
    bore_radius: float = spec(0, 10, "m", lo_open=True)
    stiffness_x: float = spec(0, 1e13, "N/m", lo_open=True)
    stiffness_y: float = spec(0, 1e13, "N/m", lo_open=True)
    damping_x: float = spec(0, 1e9, "N·s/m", default=0.0)
    damping_y: float = spec(0, 1e9, "N·s/m", default=0.0)
    tip_relief: float = spec(0, 1e-3, "m", default=0.0)
    tip_relief_length: float = spec(0, 0.1, "m", default=0.0)
    tip_relief_shape: str = choice(("linear", "parabolic"), "linear")

    def __post_init__(self) -> None:
        _validate(self)


@dataclass(frozen=True)
class GearPair:
    """A standard external spur gear pair (zero profile shift, standard centre distance).

    The model frame is fixed to the line of action (LOA): ``y`` along it, in the
    direction the pinion pushes the gear; ``x`` perpendicular to it, off the line of
    action, in the direction of the sliding friction on the pinion during recess.

    Parameters
    ----------
    pinion, gear : Gear
        The driving and the driven member.
    module : float
        Module, m (7 mm is ``0.007``).
    pressure_angle : float
        Pressure angle of the basic rack, rad (20° is ``math.radians(20)``).
    face_width : float
        Face width, m.
    addendum, dedendum : float
        Addendum and dedendum coefficients (multiples of the module) of both members.
    mesh_damping_ratio : float
        Viscous damping ratio ζ of the mesh, referred to the mean mesh stiffness and
        the torsional equivalent mass: c_m = 2 ζ sqrt(k_mean m_e).
    youngs_modulus : float
        Young's modulus of both members, Pa.
    poisson_ratio : float
        Poisson's ratio of both members.
    """

    pinion: Gear
    gear: Gear
    module: float = spec(1e-4, 0.1, "m")
    pressure_angle: float = spec(math.radians(10), math.radians(35), "rad")
    face_width: float = spec(0, 2, "m", lo_open=True)
    addendum: float = spec(0.5, 1.5, default=1.0)
    dedendum: float = spec(0.8, 2.0, default=1.25)
    mesh_damping_ratio: float = spec(0, 1, default=0.05)
    youngs_modulus: float = spec(1e9, 1e12, "Pa", default=206e9)
    poisson_ratio: float = spec(0, 0.5, hi_open=True, default=0.3)

    def __post_init__(self) -> None:
        for name in ("pinion", "gear"):
            if not isinstance(getattr(self, name), Gear):
                raise TypeError(f"GearPair.{name} must be a gearlab.Gear, got "
                                f"{type(getattr(self, name)).__name__}")
        _validate(self)
        for name in ("pinion", "gear"):
            g, rf = getattr(self, name), getattr(self.root_radius, name)
            if g.bore_radius >= rf:
                raise ValueError(f"GearPair.{name}.bore_radius = {g.bore_radius:g} m is out of "
                                 f"range: must be in (0, {rf:g}) m, below the root radius")
        eps = self.contact_ratio
        if not eps >= 1.0:
            raise ValueError(f"GearPair has contact ratio {eps:.3f}: must be at least 1 "
                             "(raise the addendum or the tooth counts)")
        s0, s1 = self.path_of_contact
        for name in ("pinion", "gear"):
            g = getattr(self, name)
            if g.tip_relief > 0 and not 0 < g.tip_relief_length <= s1 - s0:
                raise ValueError(f"GearPair.{name}.tip_relief_length = {g.tip_relief_length:g} m is out of range: "
                                 f"must be in (0, {s1 - s0:.4g}] m (the path of contact) when tip_relief > 0")
        for name in ("pinion", "gear"):
            g, ra = getattr(self, name), getattr(self.tip_radius, name)
            disc = g.mass * ra**2 / 2
            if g.inertia > 1.01 * disc:
                warnings.warn(f"GearPair.{name}.inertia = {g.inertia:.5g} kg·m² is more than a solid disc of "
                              f"its mass ({g.mass:g} kg) out to its tip radius ({ra * 1e3:.1f} mm) has, "
                              f"{disc:.4g} kg·m²: its radius of gyration would be "
                              f"{math.sqrt(g.inertia / g.mass) * 1e3:.1f} mm, implausible for a gear body (only "
                              f"mass far out in the teeth, up to a thin ring at the tip, gives more)",
                              ImplausibleWarning, stacklevel=3)

    # -- geometry (all derived from the fields; see gearlab.geometry) -------------
    @property
    def pitch_radius(self) -> PerGear:
        """Pitch (reference) radii r = m z / 2, m."""
        return PerGear(self.module * self.pinion.teeth / 2, self.module * self.gear.teeth / 2)

    @property
    def base_radius(self) -> PerGear:
        """Base-circle radii r_b = r cos α, m. The normal mesh force acts at this arm."""
        return PerGear(*(r * math.cos(self.pressure_angle) for r in self.pitch_radius))

    @property
    def tip_radius(self) -> PerGear:
        """Tip (outside) radii r + h_a m, m."""
        return PerGear(*(r + self.addendum * self.module for r in self.pitch_radius))

    @property
    def root_radius(self) -> PerGear:
        """Root radii r − h_f m, m."""
        return PerGear(*(r - self.dedendum * self.module for r in self.pitch_radius))

    @property
    def centre_distance(self) -> float:
        """Standard centre distance, m."""
        return sum(self.pitch_radius)

    @property
    def base_pitch(self) -> float:
        """Base pitch p_b = π m cos α, m: the LOA distance between successive pairs."""
        return math.pi * self.module * math.cos(self.pressure_angle)

    @property
    def ratio(self) -> float:
        """Gear ratio z_gear / z_pinion."""
        return self.gear.teeth / self.pinion.teeth

    @cached_property
    def path_of_contact(self) -> tuple[float, float]:
        """Start and end of contact along the LOA, m, measured from the pitch point.

        Contact starts (negative value) where the gear tip meets the pinion flank and
        ends (positive) at the pinion tip.
        """
        return geometry.path_of_contact(self.base_radius, self.tip_radius, self.pressure_angle)

    @property
    def contact_ratio(self) -> float:
        """Transverse contact ratio ε = (length of path of contact) / p_b."""
        s0, s1 = self.path_of_contact
        return (s1 - s0) / self.base_pitch

    def curvature_radius(self, s) -> PerGear:
        """Radius of curvature of each flank at contact position ``s`` (m from the pitch point).

        ρ_p = r_bp tan α + s and ρ_g = r_bg tan α − s, m. These are the moment arms
        of the sliding-friction force about each centre.
        """
        rb = self.base_radius
        t = math.tan(self.pressure_angle)
        s = np.asarray(s, dtype=float)
        return PerGear(rb.pinion * t + s, rb.gear * t - s)

    def shaft_frequency(self, operating: Operating) -> PerGear:
        """Rotation frequencies of pinion and gear, Hz."""
        fp = operating.speed_rpm / 60.0
        return PerGear(fp, fp / self.ratio)

    def mesh_frequency(self, operating: Operating) -> float:
        """Mesh frequency f_m = z_p n_p / 60, Hz."""
        return self.pinion.teeth * operating.speed_rpm / 60.0

    def sliding_velocity(self, s, operating: Operating):
        """Sliding velocity of the pinion flank relative to the gear flank, m/s.

        v_s = ω_p ρ_p − ω_g ρ_g = (ω_p + ω_g) s: negative in approach (s < 0), zero at
        the pitch point, positive in recess. Friction on the pinion points along +x
        when v_s > 0.
        """
        fp, fg = self.shaft_frequency(operating)
        return 2 * math.pi * (fp + fg) * np.asarray(s, dtype=float)


@dataclass(frozen=True)
class Operating:
    """The operating point.

    Parameters
    ----------
    speed_rpm : float
        Pinion speed, rev/min.
    torque : float
        Pinion (input) torque, N·m. The gear carries the balancing load torque
        ``torque * ratio``.
    """

    speed_rpm: float = spec(0, 1e5, "rpm", lo_open=True)
    torque: float = spec(0, 1e7, "N·m")

    def __post_init__(self) -> None:
        _validate(self)


NOISE_MODELS = ("band-limited", "step", "per-tooth")
MODELS = ("single-mesh", "tooth-pair")
WAVINESS = ("smooth", "periodic", "sinusoidal", "random")
PHASE_DISTRIBUTIONS = ("uniform", "exponential", "chi-square", "poisson", "rayleigh")


@renamed_fields(model="mesh_model")
@dataclass(frozen=True)
class Scenario:
    """What excites the pair, and how the mesh contact behaves.

    Parameters
    ----------
    te_mean : float
        Mean composite transmission error e_m, m.
    te_amplitude : float
        Amplitude E of the harmonic transmission error e(t) = e_m + E sin(ω_m t + φ), m.
        The default, 5 µm, is of the order of half the ISO 1328 grade-6 profile form
        tolerance of the seed pair.
    te_phase : float
        Phase φ of the harmonic error, rad.
    mu_mean : float
        Mean Coulomb coefficient of sliding friction μ0 (seed value 0.109). 0 turns friction off.
    backlash : float
        Circumferential backlash along the line of action, m; 0 (the default) has no back
        flanks, as before: separated teeth then drift freely. With b > 0 and tooth separation,
        the back flanks meet when the mesh deflection falls below −b, with the same stiffness
        and damping as the drive side (a simplification: see docs/physics.md).
    tooth_separation : bool
        When true the mesh force cannot pull: the teeth lose contact when the mesh
        deflection reaches zero (Kahraman & Singh 1990). When false the mesh is linear.
    random_error : bool
        Add a random part ξ_e(t) to the transmission error, by ``noise_model``.
    random_friction : bool
        Make the friction coefficient μ(t) = max(μ0 + σ_μ ξ_μ(t), 0) and the contact
        position s(t) = s0(t) + σ_s ξ_s(t) random; otherwise they sit at their means.
    te_noise_std : float
        Standard deviation σ_e of the random TE for the ``"band-limited"`` and ``"step"``
        models, m. (The seeds' "variance 5e-4" carries no unit; read as mm² it is 22 µm.)
    noise_model : str
        ``"band-limited"`` (default): ξ(t) a stationary Gaussian (Ornstein–Uhlenbeck)
        process with corner frequency ``noise_bandwidth``; its statistics do not depend
        on the step. ``"step"``: a fresh Gaussian value every RK4 step, as the seeds
        print it; its spectrum, and the response, **change with dt**. ``"per-tooth"``:
        every tooth of each gear gets its own pitch and profile-slope deviation drawn
        within its ISO 1328-1 grade (``accuracy_grade``), repeating every revolution,
        which puts shaft-order sidebands about the mesh harmonics (``te_noise_std`` is
        not used; friction noise is then band-limited).
    noise_bandwidth : float
        Corner frequency of the band-limited processes, Hz.
    mu_std : float
        Standard deviation σ_μ of the friction coefficient (seed value 0.05).
    contact_noise_std : float
        Standard deviation σ_s of the contact position, which moves the friction moment
        arms, m.
    friction_correlation : float
        Correlation coefficient between the friction noises ξ_μ, ξ_s and the TE noise ξ_e
        (the seeds tie surface roughness to the error); 0 makes them independent.
    accuracy_grade : int
        ISO 1328-1 accuracy grade of both gears for ``"per-tooth"`` errors (seed: 6).
    seed : int
        Seed of every random draw: the same seed and parameters give the same result
        bit for bit.
    mesh_model : str
        ``"single-mesh"`` (seeds 000/001, the default): the pairs in contact act as one
        mesh spring with one deflection; they share its load in proportion to their
        stiffness and lose contact together. ``"tooth-pair"`` (seed 002): each pair in
        contact is its own spring k_i(t) with its own deflection (its own waviness), its
        own normal load N_i and damping, and loses contact on its own.
    sliding_velocity_scale : float
        Friction along the mesh: μ_i = μ(t) tanh(|v_s,i| / v_0) with v_s,i the nominal
        sliding velocity of pair i, which vanishes at the pitch point (regularised
        Coulomb friction), m/s. 0 (the default) keeps μ_i = μ(t) constant along the
        path, reversing abruptly at the pitch point.
    waviness : str
        Tooth-flank waviness h(ρ) = H sin(κ ρ + φ) about the perfect involute, ρ the
        involute (roll) coordinate of the contact on that flank: ``"smooth"`` (none, the
        default), ``"periodic"`` (every tooth the same phase ``waviness_phase``),
        ``"sinusoidal"`` (κ rounded to a whole number of waves per base pitch, so the
        waviness repeats every mesh period) or ``"random"`` (each tooth's phase drawn
        from ``waviness_distribution``).
    waviness_pinion, waviness_gear : float
        Waviness amplitudes H_p, H_g of the pinion and gear flanks, m (seed 002: H_p = 1 µm).
    waviness_wavenumber : float
        Wave number κ = 2π/λ, rad/m (seed 002: 2π·650, 2π·800 and, sinusoidal, 2π·857).
    waviness_phase : float
        Phase φ of ``"periodic"`` and ``"sinusoidal"`` waviness, rad.
    waviness_distribution : str
        Distribution of the ``"random"`` per-tooth phases: ``"uniform"`` on [0, 2π), or
        ``"exponential"``, ``"chi-square"`` (one degree of freedom), ``"poisson"``
        (whole radians) or ``"rayleigh"``, each scaled to a mean of π rad and taken
        modulo 2π.
    """

    te_mean: float = spec(-1e-3, 1e-3, "m", default=0.0)
    te_amplitude: float = spec(0, 1e-3, "m", default=5e-6)
    te_phase: float = spec(-10 * math.pi, 10 * math.pi, "rad", default=0.0)
    mu_mean: float = spec(0, 1, default=0.109)
    tooth_separation: bool = True
    backlash: float = spec(0, 1e-2, "m", default=0.0)
    random_error: bool = False
    random_friction: bool = False
    te_noise_std: float = spec(0, 1e-3, "m", default=5e-6)
    noise_model: str = choice(NOISE_MODELS, "band-limited")
    noise_bandwidth: float = spec(1, 1e6, "Hz", default=5000.0)
    mu_std: float = spec(0, 1, default=0.05)
    contact_noise_std: float = spec(0, 0.01, "m", default=1e-3)
    friction_correlation: float = spec(-1, 1, default=0.0)
    accuracy_grade: int = spec(1, 12, integer=True, default=6)
    seed: int = spec(0, 2**63 - 1, integer=True, default=0)
    mesh_model: str = choice(MODELS, "single-mesh")
    sliding_velocity_scale: float = spec(0, 100, "m/s", default=0.0)
    waviness: str = choice(WAVINESS, "smooth")
    waviness_pinion: float = spec(0, 1e-4, "m", default=1e-6)
    waviness_gear: float = spec(0, 1e-4, "m", default=0.0)
    waviness_wavenumber: float = spec(1, 1e7, "rad/m", default=2 * math.pi * 800)
    waviness_phase: float = spec(-10 * math.pi, 10 * math.pi, "rad", default=0.0)
    waviness_distribution: str = choice(PHASE_DISTRIBUTIONS, "uniform")

    def __post_init__(self) -> None:
        _validate(self)
        for name in ("tooth_separation", "random_error", "random_friction"):
            if not isinstance(getattr(self, name), (bool, np.bool_)):
                raise TypeError(f"Scenario.{name} must be True or False, got {getattr(self, name)!r}")

    @property
    def is_random(self) -> bool:
        """Whether any random process is switched on."""
        return self.random_error or self.random_friction


def __getattr__(name):
    if name == "PinionGear":
        warn("gearlab.PinionGear", "gearlab.PerGear")
        return PerGear
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
