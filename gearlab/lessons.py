"""The course's questions: exercises with answers computed by gearlab, and predictions.

Every exercise has a name, a question, a solution *computed by gearlab itself* (not typed in)
with the tolerance a careful answer meets, a one-line *why* shown with a right answer, a
worked solution, and the usual slips it is diagnosed with (the engine that reads and judges an
answer is :mod:`gearlab.answers`).

In a lesson page the questions are widgets (:func:`gearlab.ui.exercise`,
:func:`gearlab.ui.predict`); in a script::

    from gearlab.lessons import check
    check("mesh-frequency-3000", "1.65 kHz")

Instructors see every worked answer with :func:`solution` (or ``python -m gearlab.lessons``).
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass
from functools import lru_cache
from typing import Callable, Mapping

from . import presets, variants
from .answers import Exercise, Feedback, Prediction, judge, parse_answer, si
from .params import GearPair, ImplausibleWarning, Operating, Scenario

__all__ = ["Exercise", "Prediction", "Feedback", "EXERCISES", "PREDICTIONS", "VARIED", "Varied", "check",
           "solution", "exercise_for", "course_choices", "parse_answer", "si", "poincare_gallery", "GALLERY",
           "listening_pair", "LISTENING"]

_TWO_PI = 2 * math.pi


# -- computed answers -----------------------------------------------------------------------

def _study():
    return presets.study_pair(), presets.study_operating()


@lru_cache(maxsize=None)
def _mesh_stiffness(pinion_teeth: int = 33):
    """The mesh stiffness of the study pair (with ``pinion_teeth``), and the warnings of a
    stiffness model used outside its fit."""
    from .stiffness import OutsideFitWarning, mesh_stiffness
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", OutsideFitWarning)
        k = mesh_stiffness(_study_with(pinion_teeth))
    return k, tuple(str(w.message) for w in caught if issubclass(w.category, OutsideFitWarning))


def _stiffness_values(pinion_teeth: int = 33) -> tuple[float, float, float, float]:
    """Single-contact, double-contact and mean stiffness of the study pair (N/m), and ε."""
    k = _mesh_stiffness(pinion_teeth)[0]
    return float(k.stiffness.min()), float(k.stiffness.max()), k.mean, _study_with(pinion_teeth).contact_ratio


def _rectangle_mean(pinion_teeth: int = 33) -> float:
    ks, kd, _, eps = _stiffness_values(pinion_teeth)
    return ks * (2 - eps) + kd * (eps - 1)


def _torsional_hz(k: float) -> float:
    from .model import equivalent_mass
    return math.sqrt(k / equivalent_mass(presets.study_pair())) / _TWO_PI


def _t_quantile(dof: float) -> float:
    from scipy.stats import t
    return float(t.ppf(0.975, dof))


def _t_half_width(n: int, s: float) -> float:
    return _t_quantile(n - 1) * s / math.sqrt(n)


def _t_table() -> str:
    """The quantiles t_{0.975, ν} an exercise needs, as the page prints them."""
    return ", ".join(f"{dof}: {_t_quantile(dof):.3f}" for dof in (9, 11, 24, 47)) + ", ∞: 1.960"


def _pair_stiffness_at_hpstc() -> float:
    """One tooth pair's stiffness at the study pair's highest point of single contact, N/m."""
    import numpy as np

    from .stiffness import tooth_pair_stiffness
    pair = presets.study_pair()
    return float(tooth_pair_stiffness(pair, np.array([pair.path_of_contact[0] + pair.base_pitch]))[0])


def _rbp() -> str:
    return si(presets.study_pair().base_radius.pinion, "m", 4)


def _mode_text(pinion_teeth: int = 33) -> str:
    return si(_mesh_mode_hz("mean", pinion_teeth), "Hz", 4)


@lru_cache(maxsize=None)
def _mesh_mode_hz(stiffness: str, pinion_teeth: int = 33) -> float:
    """Highest natural frequency of the study pair (with ``pinion_teeth``) at its mean or its
    largest stiffness, Hz."""
    from .model import modes
    ks, kd, mean, _ = _stiffness_values(pinion_teeth)
    return float(modes(_study_with(pinion_teeth), mean if stiffness == "mean" else kd).frequencies.max())


@lru_cache(maxsize=None)
def _noise_stds() -> tuple[float, float, float]:
    """Pinion y-acceleration std of the study pair (teeth kept in contact) without random
    error, with σ_e = 5 µm and with 10 µm band-limited noise, m/s²."""
    from .simulate import simulate
    pair, op = _study()
    out = []
    for on, sigma in ((False, 5e-6), (True, 5e-6), (True, 10e-6)):
        sc = Scenario(random_error=on, te_noise_std=sigma, tooth_separation=False, seed=1)
        out.append(float(simulate(pair, op, sc, duration=0.5).acceleration["pinion_y"].std()))
    return tuple(out)


def _linear_doubling(sigma: float = 10e-6) -> float:
    """The pinion y std a linear response gives for σ_e = ``sigma`` (m), from the runs at 0 and 5 µm."""
    a, b, _ = _noise_stds()
    return math.sqrt(a * a + (sigma / 5e-6) ** 2 * (b * b - a * a))


def _sigma_for(percent: float) -> float:
    """σ_e (m) that a linear response needs for a rise of ``percent`` in the pinion y std."""
    a, b, _ = _noise_stds()
    return 5e-6 * math.sqrt(((1 + percent / 100) ** 2 - 1) / ((b / a) ** 2 - 1))


def _waves_per_base_pitch(cycles: float = 857) -> int:
    """Whole waves per base pitch of the unity pair that gearlab makes of κ = 2π ``cycles`` rad/m."""
    from .model import waviness_wavenumber
    pair = presets.unity_pair()
    kappa = waviness_wavenumber(pair, Scenario(waviness="sinusoidal", waviness_wavenumber=_TWO_PI * cycles))
    return round(kappa * pair.base_pitch / _TWO_PI)


def _gamma_100_hz() -> float:
    """|Γ| of gearlab's default transfer-function estimate at 100 Hz, Pa/(m/s²)."""
    from .acoustics import radiator_estimate
    return float(radiator_estimate()(100.0)[0][0])


@lru_cache(maxsize=None)
def _gamma() -> float:
    return _gamma_100_hz()


def _level_of(acceleration: float) -> float:
    """The level of a line of ``acceleration`` (m/s² RMS) at 100 Hz through the default estimate, dB."""
    from .acoustics import P_REF
    return 20 * math.log10(_gamma() * acceleration / P_REF)


@lru_cache(maxsize=None)
def _stability_limits() -> tuple[float, float]:
    """(undamped 2√2/ω, damped limit) of the study pair's highest mode, s."""
    from .simulate import simulate
    r = simulate(*_study(), duration=0.01)
    return 2 * math.sqrt(2) / (_TWO_PI * 4294), r.stability_limit


#: the kinds of motion of :func:`poincare_gallery`, by section label
GALLERY = {"A": "random", "B": "period-2", "C": "repeats each revolution", "D": "period-1"}


@lru_cache(maxsize=None)
def poincare_gallery() -> dict:
    """Four runs whose Poincaré sections show the four kinds of motion of :data:`GALLERY`
    (lesson 07): band-limited random error; period-2 motion of a ±30 % sinusoidal stiffness
    with 2 % damping at 14300 rpm, inside the first parametric tongue (f_m ≈ 2 f_n), held by
    tooth separation; per-tooth errors of the 28/28 unity pair, teeth in contact (the state
    repeats every revolution: 28 points); and the settled deterministic study pair.

    Returns
    -------
    dict
        Section label → Response.
    """
    import dataclasses

    from .meshdata import sinusoidal_stiffness
    from .simulate import simulate
    from .stiffness import mesh_stiffness
    pair, op = _study()
    soft = dataclasses.replace(pair, mesh_damping_ratio=0.02)
    unity = presets.unity_pair()
    return {
        "A": simulate(pair, op, Scenario(random_error=True, seed=2), duration=0.1),
        "B": simulate(soft, Operating(14300.0, op.torque), Scenario(te_amplitude=0.0, mu_mean=0.0), duration=0.05,
                      mesh=sinusoidal_stiffness(soft, mesh_stiffness(soft).mean, 0.3)),
        "C": simulate(unity, presets.unity_operating(), Scenario(random_error=True, noise_model="per-tooth",
                                                                 tooth_separation=False, seed=4), duration=0.1),
        "D": simulate(pair, op, duration=0.1),
    }


#: the two runs of lesson 09's "listen and compare" step: which flanks each has
LISTENING = {"Run A": "random waviness", "Run B": "smooth flanks"}


@lru_cache(maxsize=None)
def listening_pair() -> dict:
    """The two runs lesson 09 plays (:data:`LISTENING`): the unity pair at its operating point,
    seed 002's noise scenario, with smooth flanks and with 2 µm of random waviness on the pinion
    (each tooth its own phase).

    Returns
    -------
    dict
        ``"Run A"``, ``"Run B"`` → Response.
    """
    from .simulate import simulate
    pair, op = presets.unity_pair(), presets.unity_operating()
    flanks = {"random waviness": presets.noise_scenario(waviness="random", waviness_pinion=2e-6),
              "smooth flanks": presets.noise_scenario()}
    return {name: simulate(pair, op, flanks[kind], duration=0.1) for name, kind in LISTENING.items()}


def _design_relief(torque: float = 2340.7) -> float:
    from .stiffness import design_tip_relief
    return design_tip_relief(presets.study_pair(), torque).pinion.tip_relief


def _static_deflection(torque: float = 2340.7) -> float:
    return torque / presets.study_pair().base_radius.pinion / _stiffness_values()[2]


def _q(template: str, *values: Callable[[], str]):
    return lambda: template.format(*(v() for v in values))


# -- the exercises that vary: each built from its parameters (the defaults are the course's own) --------

@lru_cache(maxsize=None)
def _study_with(pinion_teeth: int = 33, gear_teeth: int = 26) -> GearPair:
    """The study pair with other tooth counts (its module, pressure angle and tooth form)."""
    pair = presets.study_pair()
    if (pinion_teeth, gear_teeth) == (33, 26):
        return pair
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ImplausibleWarning)
        return dataclasses.replace(pair, pinion=dataclasses.replace(pair.pinion, teeth=pinion_teeth),
                                   gear=dataclasses.replace(pair.gear, teeth=gear_teeth))


@lru_cache(maxsize=None)
def _unity_with(teeth: int = 28) -> GearPair:
    """Seed 002's unity pair with ``teeth`` on both members (its module, addendum and dedendum)."""
    pair = presets.unity_pair()
    if teeth == 28:
        return pair
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ImplausibleWarning)
        member = dataclasses.replace(pair.pinion, teeth=teeth)
        return dataclasses.replace(pair, pinion=member, gear=member)


def _geometry_problems(make: Callable[[], GearPair]) -> list[str]:
    """The physical checks of a pair: it can be made, its contact ratio is above 1.2, and
    neither member's teeth are undercut by a standard rack (z >= 2 h_a / sin² α)."""
    try:
        pair = make()
    except ValueError as exc:
        return [str(exc)]
    problems = [] if pair.contact_ratio > 1.2 else [f"contact ratio {pair.contact_ratio:.3f} is not above 1.2"]
    z_min = 2 * pair.addendum / math.sin(pair.pressure_angle) ** 2
    return problems + [f"the {name}'s {g.teeth} teeth undercut (fewer than {z_min:.1f})"
                       for name, g in (("pinion", pair.pinion), ("gear", pair.gear)) if g.teeth < z_min]


def _study_named(pinion_teeth: int, gear_teeth: int = 26) -> str:
    if (pinion_teeth, gear_teeth) == (33, 26):
        return "the study pair"
    return f"a {pinion_teeth}/{gear_teeth} pair with the study pair's teeth (module 7 mm, 20°, standard addendum)"


def _contact_ratio_unity(teeth: int = 28) -> Exercise:
    pair = _unity_with(teeth)
    r, rb, ra, m = pair.pitch_radius.pinion, pair.base_radius.pinion, pair.tip_radius.pinion, pair.module
    path, pb, eps = 2 * math.sqrt(ra**2 - rb**2) - 2 * r * math.sin(pair.pressure_angle), pair.base_pitch, pair.contact_ratio
    named = "the 28/28 unity pair of seed 002" if teeth == 28 else f"a {teeth}/{teeth} pair cut like seed 002's unity pair"
    return Exercise(
        f"Compute the transverse contact ratio of {named} (module {si(m, 'm', 4)}, 20°, "
        f"outside diameter {2 * ra * 1e3:.2f} mm) from its radii and base pitch.",
        lambda: pair.contact_ratio, rel_tol=0.005,
        hint="ε = (length of the path of contact) / (base pitch π m cos α).",
        why=f"about {eps:.2f} pairs are in contact on average: one pair {100 * (2 - eps):.0f} % of the time, "
            f"two pairs {100 * (eps - 1):.0f} %.",
        worked=lambda: f"r = m z/2 = {r * 1e3:.2f} mm, r_b = r cos α = {rb * 1e3:.2f} mm, r_a = {ra * 1e3:.3f} mm; "
                       f"path of contact 2√(r_a² − r_b²) − 2 r sin α = {path * 1e3:.2f} mm; p_b = π m cos α = "
                       f"{pb * 1e3:.3f} mm; ε = {path * 1e3:.2f}/{pb * 1e3:.3f}.")


def _mesh_frequency(teeth: int = 33, speed: float = 3000.0) -> Exercise:
    named = "the study pair (33-tooth pinion)" if teeth == 33 else f"a pair whose pinion has {teeth} teeth,"
    return Exercise(
        f"What is the mesh frequency of {named} with the pinion at {speed:g} rpm?",
        lambda: _study_with(teeth).mesh_frequency(Operating(speed, 2340.7)),
        rel_tol=0.001, unit="Hz", hint="f_m = z_pinion × (rev/min) / 60.",
        why="a tooth pair enters contact each time the pinion turns by one tooth: z_p n_p / 60 per second.",
        worked=lambda: f"f_m = {teeth} × {speed:g} / 60.",
        slips=(("the pinion's rotation frequency n/60 — each turn brings z_p teeth into mesh",
                lambda: speed / 60),))


def _double_contact_fraction(pinion_teeth: int = 33, gear_teeth: int = 26) -> Exercise:
    eps = _study_with(pinion_teeth, gear_teeth).contact_ratio
    return Exercise(
        f"What fraction of each mesh period does {_study_named(pinion_teeth, gear_teeth)} spend with two tooth "
        "pairs in contact?",
        lambda: eps - 1, abs_tol=0.005,
        hint="With 1 < ε < 2, two pairs share the load for ε − 1 of every period.",
        why="a new pair enters every base pitch; the old one leaves ε − 1 base pitches later.",
        worked=lambda: f"ε = {eps:.4f}, so ε − 1 of the period.",
        slips=(("2 − ε, the share of single contact", lambda: 2 - eps),))


def _torsional_frequency(stiffness: float = 1.2e9) -> Exercise:
    return Exercise(
        _q("Compute the torsional natural frequency √(k/m_e)/2π of the study pair for k = {} (base radii "
           "r_bp = {}, r_bg = {}; inertias I_p = {} kg·m², I_g = {} kg·m²).", lambda: si(stiffness, "N/m", 4), _rbp,
           lambda: si(presets.study_pair().base_radius.gear, "m", 4),
           lambda: f"{presets.study_pair().pinion.inertia:.4g}", lambda: f"{presets.study_pair().gear.inertia:.4g}"),
        lambda: _torsional_hz(stiffness), rel_tol=0.005, unit="Hz",
        hint="1/m_e = r_bp²/I_p + r_bg²/I_g, with the base radii.",
        why="the two inertias act through their base radii as one equivalent mass on the mesh spring.",
        worked=lambda: "1/m_e = r_bp²/I_p + r_bg²/I_g with the base radii and inertias of the question; "
                       "f = √(k/m_e)/2π.",
        slips=(("ω in rad/s instead of f in Hz", lambda: _torsional_hz(stiffness) * _TWO_PI),))


def _within_mesh_stiffness(stiffness: float) -> list[str]:
    ks, kd, _, _ = _stiffness_values()
    return [] if ks <= stiffness <= kd else [f"k = {stiffness:g} N/m is outside the study pair's mesh stiffness "
                                             f"({ks:.3g} to {kd:.3g} N/m)"]


def _rk4_limit(frequency: float = 4294.0) -> Exercise:
    return Exercise(
        f"What is the largest stable RK4 step for an undamped mode at {frequency:g} Hz?",
        lambda: 2 * math.sqrt(2) / (_TWO_PI * frequency), rel_tol=0.005, unit="s",
        hint="On the imaginary axis RK4 is stable for |ω dt| ≤ 2√2, with ω = 2π f.",
        why="RK4's stability region meets the imaginary axis at ±2√2 i; damping moves the eigenvalue left, "
            "which lets a damped mode take a slightly longer step.",
        worked=lambda: f"dt = 2√2 / (2π · {frequency:g} Hz).",
        slips=(("the damped limit the cell above prints — the question asks for the undamped mode",
                lambda: _stability_limits()[1]),
               ("2√2 divided by f in Hz, not by ω = 2π f", lambda: 2 * math.sqrt(2) / frequency)))


def _apart_from_the_printed_limit(frequency: float) -> list[str]:
    mine, printed = 2 * math.sqrt(2) / (_TWO_PI * frequency), _stability_limits()[1]
    return [] if abs(mine - printed) > 0.01 * mine else [
        f"the mode at {frequency:g} Hz has nearly the damped limit the page prints ({printed:.4g} s)"]


def _pitch_point_arm(pinion_teeth: int = 33) -> Exercise:
    pair = _study_with(pinion_teeth)
    rbp = si(pair.base_radius.pinion, "m", 4)
    named = "study pair" if pinion_teeth == 33 else f"a pinion of {pinion_teeth} teeth cut like the study pair's"
    return Exercise(
        f"What is the moment arm of the friction force about the pinion centre at the pitch point ({named}: "
        f"base radius r_bp = {rbp}, pressure angle α = 20°)?",
        lambda: float(pair.curvature_radius(0.0).pinion), rel_tol=0.002, unit="m",
        hint="Friction acts along the flank's tangent: its arm is the radius of curvature r_bp tan α, not r_bp.",
        why="the arm is the distance from the centre to the friction force's line, r_bp tan α = r_p sin α.",
        worked=lambda: f"r_bp tan α = {rbp} × tan 20°.",
        slips=(("the base radius — friction acts across the line of action, not along it",
                lambda: float(pair.base_radius.pinion)),
               ("the gear's arm — the question asks for the pinion",
                lambda: float(pair.curvature_radius(0.0).gear))))


def _lower_gear_sideband(speed: float = 2000.0) -> Exercise:
    pair, op = presets.study_pair(), Operating(speed, 2340.7)
    f_m, f_g = pair.mesh_frequency(op), pair.shaft_frequency(op).gear
    return Exercise(
        "At what frequency is the first lower sideband due to the gear's rotation around f_m "
        f"(study pair, {speed:g} rpm)?",
        lambda: f_m - f_g, rel_tol=0.001, unit="Hz", hint="f_m − f_gear, with f_gear = f_pinion × 33/26.",
        why="an error on one gear tooth returns once per gear revolution and modulates the mesh excitation.",
        worked=lambda: f"f_gear = ({speed:g}/60) × 33/26 = {f_g:.1f} Hz below f_m = {f_m:.0f} Hz.",
        slips=(("the pinion's sideband — the question asks for the gear's", lambda: f_m - speed / 60),))


def _ci_half_width(samples: int = 25, std: float = 10.0) -> Exercise:
    t, root = _t_quantile(samples - 1), math.sqrt(samples)
    return Exercise(
        lambda: (f"What is the 95 % confidence half-width of a mean of n = {samples} samples whose sample std is "
                 f"{std:g} (Student t)? The quantiles t_{{0.975, ν}} for ν degrees of freedom: {_t_table()}."),
        lambda: _t_half_width(samples, std), rel_tol=0.005,
        hint="t_{0.975, n−1} s / √n.",
        why="the mean of n samples scatters as s/√n; Student's t widens it for an estimated s.",
        worked=lambda: f"t(0.975, {samples - 1}) = {t:.3f}; {t:.3f} × {std:g} / {root:.4g}.",
        slips=(("1.96 (the normal quantile) instead of Student's t for n − 1 degrees of freedom",
                lambda: 1.96 * std / root),
               ("s/√n without the quantile", lambda: std / root)))


def _normal_cdf(x: float) -> float:
    return 0.5 * math.erfc(-x / math.sqrt(2))


def _mu_clipped_fraction(mean: float = 0.109, std: float = 0.05) -> Exercise:
    z = mean / std
    return Exercise(
        f"For μ0 = {mean:g} and σ_μ = {std:g} (Gaussian ξ), what fraction of the time would μ0 + σ_μ ξ be negative?",
        lambda: _normal_cdf(-z), rel_tol=0.03, hint="Φ(−μ0/σ_μ), the normal distribution's lower tail.",
        why=f"μ0 is {z:.2f} standard deviations above zero; {100 * _normal_cdf(-z):.2f} % of a Gaussian lies below that.",
        worked=lambda: f"Φ(−{mean:g}/{std:g}) = Φ(−{z:.2f}).",
        slips=(("Φ(μ0/σ_μ), the upper tail — a negative μ is the lower one", lambda: _normal_cdf(z)),))


def _resonance_speed(pinion_teeth: int = 33) -> Exercise:
    z = pinion_teeth
    named = "The study pair's" if z == 33 else f"A pair like the study pair but with a {z}-tooth pinion: its"
    return Exercise(
        lambda: f"{named} mesh mode is at {_mode_text(z)} with its mean mesh stiffness and at "
                f"{si(_mesh_mode_hz('max', z), 'Hz', 4)} with its largest (double contact). At what pinion speed does "
                f"the mesh frequency ({z}-tooth pinion) meet the mode at the <i>mean</i> stiffness?",
        lambda: _mesh_mode_hz("mean", z) * 60 / z, rel_tol=0.02, unit="rpm",
        hint="n = 60 f_mode / z_pinion, with the mode at the mean stiffness.",
        why="the response peaks where f_m meets the mode of the mean stiffness (a sweep with the teeth kept in "
            "contact peaks a little lower); with separation the softening jump comes far lower (lesson 10).",
        worked=lambda: f"f_mode(k̄) = {_mode_text(z)} so n = 60 f / {z}.",
        slips=(("the mode at the stiffest instant (double contact), not at the mean stiffness",
                lambda: _mesh_mode_hz("max", z) * 60 / z),))


def _superharmonic_speed(pinion_teeth: int = 33) -> Exercise:
    z = pinion_teeth
    named = "the study pair's" if z == 33 else f"a pair like the study pair with a {z}-tooth pinion: its"
    return Exercise(
        lambda: f"At what pinion speed does {named} <i>second</i> mesh harmonic, 2 f_m, meet its mesh mode at "
                f"the mean stiffness, {_mode_text(z)} (the superharmonic resonance)?",
        lambda: _mesh_mode_hz("mean", z) * 60 / (2 * z), rel_tol=0.02, unit="rpm",
        hint=f"2 f_m = f_mode, with f_m = {z} n / 60.",
        why="the excitation has harmonics at k f_m; the k-th meets the mode at 1/k of the primary resonance speed.",
        worked=lambda: f"n = 60 f_mode / (2 × {z}) with f_mode = {_mode_text(z)}.",
        slips=(("the primary resonance (f_m = f_mode), not the superharmonic one",
                lambda: _mesh_mode_hz("mean", z) * 60 / z),))


def _tongue_speed(pinion_teeth: int = 33) -> Exercise:
    z = pinion_teeth
    named = "the study pair" if z == 33 else "a pair like the study pair"
    return Exercise(
        lambda: f"At what pinion speed does {named} sit at the centre of its first parametric instability tongue "
                f"(f_m = 2 f_n, with f_n = {_mode_text(z)} its mesh mode at the mean stiffness; {z}-tooth pinion)?",
        lambda: 2 * _mesh_mode_hz("mean", z) * 60 / z, rel_tol=0.02, unit="rpm",
        hint="The first Mathieu tongue is centred on ω_m = 2 ω_n.",
        why="a stiffness varying at twice the natural frequency pumps energy in once per half cycle of the "
            "vibration, as a child pumps a swing.",
        worked=lambda: f"n = 60 × 2 f_n / {z} with f_n = {_mode_text(z)}.",
        slips=(("the primary resonance f_m = f_n — parametric instability needs twice the natural frequency",
                lambda: _mesh_mode_hz("mean", z) * 60 / z),))


def _mean_stiffness_estimate(pinion_teeth: int = 33) -> Exercise:
    z = pinion_teeth
    named = "The study pair's" if z == 33 else f"A pair like the study pair but with a {z}-tooth pinion: its"
    values = lambda: _stiffness_values(z)                                         # noqa: E731
    return Exercise(
        lambda: (f"{named} mesh stiffness is about k_s = {si(values()[0], 'N/m')} in single and k_d = "
                 f"{si(values()[1], 'N/m')} in double contact, and its contact ratio is ε = {values()[3]:.3f}. "
                 "Estimate the mean mesh stiffness from these three numbers."),
        lambda: _rectangle_mean(z), rel_tol=0.01, unit="N/m",
        hint="Double contact lasts ε − 1 of the period and single contact 2 − ε: weight each value by its share.",
        why="k̄ ≈ k_s (2 − ε) + k_d (ε − 1); the potential-energy mean differs from it by under 1 %, because "
            "k also varies within each zone.",
        worked=lambda: "k̄ ≈ k_s (2 − ε) + k_d (ε − 1) = {} (the potential-energy mean is {}).".format(
            si(_rectangle_mean(z), "N/m", 4), si(values()[2], "N/m", 4)),
        slips=(("the single- and double-contact shares swapped",
                lambda: values()[0] * (values()[3] - 1) + values()[1] * (2 - values()[3])),
               ("a plain average of k_s and k_d, which ignores how long each lasts",
                lambda: (values()[0] + values()[1]) / 2)))


def _mean_stiffness_problems(pinion_teeth: int) -> list[str]:
    """As :func:`_pinion_problems`, and what the exercise says: the shares told apart (ε not near
    1.5) and the rectangle estimate within 1 % of the potential-energy mean."""
    problems = _pinion_problems(pinion_teeth)
    if problems:
        return problems
    ks, kd, mean, eps = _stiffness_values(pinion_teeth)
    return ([] if abs(eps - 1.5) > 0.02 else ["ε is too near 1.5 to tell the shares apart"]) + (
        [] if abs(_rectangle_mean(pinion_teeth) - mean) < 0.01 * mean
        else ["the rectangle estimate is not within 1 % of the mean, as the exercise says"])


def _level_one_ms2(acceleration: float = 1.0) -> Exercise:
    return Exercise(
        f"What level (dB re 20 µPa) does a line of {acceleration:g} m/s² RMS acceleration at 100 Hz give through "
        "gearlab's default transfer-function estimate? (At 100 Hz the radiator is compact: |Γ| = ρ0 S / (2π r), "
        "with ρ0 = 1.204 kg/m³, S = 0.05 m², r = 0.152 m.)",
        lambda: _level_of(acceleration), abs_tol=0.1, unit="dB",
        hint="L = 20 log10(|Γ| a_rms / 20 µPa), with |Γ| = ρ0 S / (2π r).",
        why="a pressure is an amplitude: its level is 20 log10 of the ratio (10 log10 is for powers).",
        worked=lambda: "|Γ| = {:.4g} Pa/(m/s²); L = 20 log10(|Γ| × {:g} / 20e-6).".format(_gamma(), acceleration))


def _tip_relief_amount(torque: float = 2340.7) -> Exercise:
    return Exercise(
        _q(f"What tip relief does the classical rule give the study pair for {'its' if torque == 2340.7 else 'a'} "
           f"{torque:g} N·m design torque (the "
           "deflection of one tooth pair carrying the whole load at the highest point of single contact)? There one "
           "tooth pair's stiffness is k_pair = {}; r_bp = {}.", lambda: si(_pair_stiffness_at_hpstc(), "N/m", 4), _rbp),
        lambda: _design_relief(torque), rel_tol=0.02, unit="m",
        hint="C = (T / r_bp) / k_pair: the load of the whole mesh on one pair's stiffness.",
        why="at the design load the relieved pair then takes up the load exactly as the other releases it.",
        worked=lambda: f"C = {torque:g} N·m / ({_rbp()} × {si(_pair_stiffness_at_hpstc(), 'N/m', 4)}).",
        slips=(("the mean mesh deflection T / (r_bp k̄) — the rule uses a single pair's stiffness",
                lambda: _static_deflection(torque)),))


def _relief_problems(torque: float) -> list[str]:
    """The relief can be cut: the rule's amount within a gear's tip-relief range."""
    try:
        _design_relief(torque)
    except ValueError as exc:
        return [str(exc)]
    return []


def _linear_rise(percent: float) -> float:
    a, b, _ = _noise_stds()
    return 5e-6 * percent / (100 * (b / a - 1))


def _sigma_for_rise(percent: float = 65.2) -> Exercise:
    target = "the seeds' +65 % (their Table 3)" if percent == 65.2 else f"a rise of +{percent:g} %"
    ratio = f"{1 + percent / 100:.4g}"
    return Exercise(
        _q("Keeping the teeth in contact, σ_e = 5 µm raises the pinion's y-acceleration std of the study pair from "
           f"{{}} to {{}}. What σ_e would give {target}, if the response is linear?",
           lambda: si(_noise_stds()[0], "m/s²", 4), lambda: si(_noise_stds()[1], "m/s²", 4)),
        lambda: _sigma_for(percent), rel_tol=0.03, unit="m",
        hint=f"std² = a² + (σ/σ0)² (b² − a²): solve for σ when std = {ratio} a.",
        why=f"variances add: the random part must supply ({ratio}² − 1) a² of variance.",
        worked=lambda: f"σ = 5 µm × √(({ratio}² − 1)/((b/a)² − 1)) = {si(_sigma_for(percent), 'm')}.",
        slips=(("a linear scaling of the std rise — it is the variance that grows as σ²",
                lambda: _linear_rise(percent)),))


def _rise_problems(percent: float) -> list[str]:
    """The linear estimate and its slip told apart (they meet at large rises)."""
    right, slip = _sigma_for(percent), _linear_rise(percent)
    return [] if abs(slip - right) > 0.05 * right else [f"at +{percent:g} % the linear scaling gives nearly the answer"]


def _sigma_doubled(sigma: float = 10e-6) -> Exercise:
    times = sigma / 5e-6
    # the model's own run is the one at 10 µm; another σ_e is checked against the formula alone
    check = lambda: f" (the model gives {si(_noise_stds()[2], 'm/s²', 4)})" if sigma == 10e-6 else ""   # noqa: E731
    return Exercise(
        _q("With the teeth kept in contact (a linear model), the pinion's y-acceleration std of the study pair is "
           f"{{}} without random error and {{}} with band-limited noise of σ_e = 5 µm. Predict it for "
           f"σ_e = {sigma * 1e6:g} µm.", lambda: si(_noise_stds()[0], "m/s²", 4), lambda: si(_noise_stds()[1], "m/s²", 4)),
        lambda: _linear_doubling(sigma), rel_tol=0.03, unit="m/s²",
        hint="Independent parts of a linear response add in variance, not in std: std² = a² + c σ².",
        why="the random part's variance grows as σ², so doubling σ quadruples it; the deterministic part stays.",
        worked=lambda: f"std({sigma * 1e6:g} µm) = √(a² + {times ** 2:.4g} (b² − a²)){check()}.",
        slips=(("the whole std scaled with σ — the deterministic part does not grow with σ",
                lambda: times * _noise_stds()[1]),
               ("the variance scaled with σ — the noise's variance grows as σ²",
                lambda: math.sqrt(_noise_stds()[0] ** 2 + times * (_noise_stds()[1] ** 2 - _noise_stds()[0] ** 2)))))


def _apart_from_its_slips(sigma: float) -> list[str]:
    """The answer and each slip told apart, beyond the answer's tolerance (the whole std scaled
    comes within 3 % of the answer below σ_e = 10 µm)."""
    ex = _sigma_doubled(sigma)
    right = ex.answer()
    return [f"at σ_e = {sigma:g} m the slip “{slip}” is within the answer's tolerance"
            for slip, value in ex.slips if math.isclose(value(), right, rel_tol=1.05 * ex.rel_tol)]


def _sideband_spacing(speed: float = 2000.0, owner: str = "pinion") -> Exercise:
    pair, op = presets.study_pair(), Operating(speed, 2340.7)
    f_m, shaft = pair.mesh_frequency(op), pair.shaft_frequency(op)
    spacing = shaft.pinion if owner == "pinion" else shaft.gear
    line = f_m + spacing
    rotation = f"{speed:g}/60" if owner == "pinion" else f"({speed:g}/60) × 33/26"
    return Exercise(
        f"A spectrum of the study pair at {speed:g} rpm shows a line at {line:.1f} Hz beside the {f_m:g} Hz mesh line. "
        "Whose shaft order is it?",
        lambda: owner, choices=("pinion", "gear", "neither"),
        hint="Compare the spacing with f_pinion = n/60 and f_gear = f_pinion × 33/26.",
        why=f"{line:.1f} − {f_m:g} = {spacing:.1f} Hz = {rotation}, the {owner}'s rotation frequency.")


def _waves_per_pitch(cycles: int = 857) -> Exercise:
    pb = presets.unity_pair().base_pitch
    made = ("Seed 002 makes its sinusoidal waviness complete whole cycles per mesh period with κ = 2π·857 rad/m."
            if cycles == 857 else
            f"A sinusoidal waviness is made to complete whole cycles per mesh period from κ = 2π·{cycles} rad/m.")
    return Exercise(
        f"{made} How many whole waves is that in one base pitch of the unity pair (p_b = {si(pb, 'm', 4)})?",
        lambda: _waves_per_base_pitch(cycles), abs_tol=0, rel_tol=0,
        hint="p_b = π m cos α; count κ p_b / 2π and round to a whole number.",
        why="the contact moves one base pitch along each flank per mesh period, so whole waves per pitch "
            "make the waviness repeat every mesh period.",
        worked=lambda: f"p_b = π × 3.175 mm × cos 20° = {pb * 1e3:.3f} mm; {cycles} /m × {pb * 1e3:.3f} mm = "
                       f"{cycles * pb:.2f}.")


def _clear_rounding(cycles: int) -> list[str]:
    """κ p_b / 2π not near a half: the whole number is plain from the printed p_b."""
    waves = cycles * presets.unity_pair().base_pitch
    return [] if abs(waves - math.floor(waves) - 0.5) > 0.1 else [f"{waves:.2f} waves: too near a half to round"]


def _pinion_problems(pinion_teeth: int) -> list[str]:
    """A pinion count the mesh-mode questions can take: a sound pair whose stiffness model is used
    within its fit, and whose modes at the mean and the largest stiffness are told apart."""
    problems = _geometry_problems(lambda: _study_with(pinion_teeth))
    if problems:
        return problems
    outside = list(_mesh_stiffness(pinion_teeth)[1])
    mean, top = _mesh_mode_hz("mean", pinion_teeth), _mesh_mode_hz("max", pinion_teeth)
    return outside + ([] if top > 1.05 * mean else ["the modes at the mean and the largest stiffness are too close"])


def _smallest_unstable_swing(damping: float = 0.005) -> Exercise:
    return Exercise(
        f"With damping ratio ζ = {damping:g}, how large must the stiffness swing ε of k = k̄ (1 + ε cos ω_m t) be for "
        "the centre of the first tongue to grow (single degree of freedom, small ε)?",
        lambda: 4 * damping, rel_tol=0.02,
        hint="At the tongue centre the growth rate is ω_n (ε/4 − ζ).",
        why="the parametric pumping, ε ω_n / 4, must beat the damping's decay rate ζ ω_n.",
        worked=lambda: "ε/4 > ζ, so ε > 4 ζ.",
        slips=(("2ζ — the pumping rate is ε/4, not ε/2, of ω_n", lambda: 2 * damping),
               ("ζ itself", lambda: damping)))


EXERCISES: dict[str, Exercise] = {
    # 01 the spur pair
    "contact-ratio-unity": _contact_ratio_unity(),
    "mesh-frequency-3000": _mesh_frequency(),
    # 02 mesh stiffness
    "double-contact-fraction": _double_contact_fraction(),
    "mean-stiffness-estimate": _mean_stiffness_estimate(),
    # 03 the time step
    "torsional-frequency": _torsional_frequency(),
    "rk4-limit": _rk4_limit(),
    # 04 random transmission error
    "sigma-doubled": _sigma_doubled(),
    "step-dependent-model": Exercise(
        "Which noise model makes the response change when dt is halved?",
        lambda: "step", choices=("step", "band-limited", "per-tooth"),
        hint="Which model draws a fresh value every step?",
        why="a fresh value each step is white noise of spectral density σ² dt: it halves with the step."),
    # 05 random friction
    "mu-clipped-fraction": _mu_clipped_fraction(),
    "pitch-point-arm": _pitch_point_arm(),
    # 06 spectra
    "lower-gear-sideband": _lower_gear_sideband(),
    "sideband-spacing": _sideband_spacing(),
    # 07 phase space
    "classify-poincare": Exercise(
        "Section C above is the once-per-mesh-period Poincaré section of one of the four runs (its title counts its "
        "distinct points). Unlike the others it is a run of seed 002's 28/28 unity pair, not of the 33/26 study "
        "pair. Which kind of motion is it?",
        lambda: GALLERY["C"], choices=("period-1", "period-2", "repeats each revolution", "random"),
        hint="Compare the number of distinct points with the number of periods: one point, two, z of them "
             "visited in turn, or as many as there are periods (nothing ever repeats).",
        why="with per-tooth errors the state repeats once per revolution of the gear (28 mesh periods for a "
            "28/28 pair): the section is a ring of 28 points, visited in turn."),
    "resonance-speed": _resonance_speed(),
    # 08 Monte Carlo
    "ci-half-width": _ci_half_width(),
    "sigma-for-seed-rise": _sigma_for_rise(),
    # 09 waviness and sound
    "waves-per-pitch": _waves_per_pitch(),
    "level-one-ms2": _level_one_ms2(),
    "listen-random-waviness": Exercise(
        "Play Run A and Run B above: the unity pair at 4000 rpm, once with smooth flanks and once with random "
        "waviness (2 µm on the pinion, each tooth its own phase). Each is scaled to the same peak, so loudness is no "
        "clue. Which run has the random waviness?",
        lambda: next(name for name, kind in LISTENING.items() if kind == "random waviness"),
        choices=tuple(LISTENING),
        hint="Both carry the mesh tone, a whistle at f_m = 1.87 kHz and its harmonics. Listen to what is around "
             "it: is the whistle clean and steady, or rough and grainy?",
        why="random waviness puts a line at every shaft order (k × 66.7 Hz, f_m / 28 apart) between the mesh "
            "harmonics; lines that close beat against each other, so the whistle turns rough, a broadband buzz "
            "under the tone. Smooth flanks give only the mesh tone and its harmonics: a clean whistle.",
        worked=lambda: "Run A sounds rough and grainy under the mesh whistle (the shaft-order lines of random "
                       "waviness, 66.7 Hz apart); Run B is the clean mesh tone of smooth flanks."),
    # 10 speed sweeps, resonance and separation
    "superharmonic-speed": _superharmonic_speed(),
    "tip-relief-amount": _tip_relief_amount(),
    # 11 parametric instability
    "tongue-speed": _tongue_speed(),
    "smallest-unstable-swing": _smallest_unstable_swing(),
}



@dataclass(frozen=True)
class Varied:
    """How an exercise varies: it is ``build(**variant)``, its variants drawn from ``space``
    (:mod:`gearlab.variants`)."""

    build: Callable[..., Exercise]
    space: variants.Space


def _grid(lo: float, hi: float, step: float) -> tuple[float, ...]:
    return tuple(round(lo + i * step, 12) for i in range(int(round((hi - lo) / step)) + 1))


#: the exercises that vary from student to student, with the values each parameter may take
#: (teeth, rpm, N/m, Hz, counts or ratios) and the physical checks every variant passes
VARIED: dict[str, Varied] = {
    "contact-ratio-unity": Varied(_contact_ratio_unity, variants.Space(
        {"teeth": tuple(range(18, 41))}, {"teeth": 28},
        lambda teeth: _geometry_problems(lambda: _unity_with(teeth)))),
    "mesh-frequency-3000": Varied(_mesh_frequency, variants.Space(
        {"teeth": tuple(range(18, 46)), "speed": _grid(1000.0, 6000.0, 50.0)}, {"teeth": 33, "speed": 3000.0},
        lambda teeth, speed: _geometry_problems(lambda: _study_with(teeth)))),
    "double-contact-fraction": Varied(_double_contact_fraction, variants.Space(
        {"pinion_teeth": tuple(range(18, 46)), "gear_teeth": tuple(range(18, 46))},
        {"pinion_teeth": 33, "gear_teeth": 26},
        # ε near 1.5 would make the single-contact share (the slip) pass for the answer
        lambda pinion_teeth, gear_teeth: _geometry_problems(lambda: _study_with(pinion_teeth, gear_teeth)) or (
            [] if abs(_study_with(pinion_teeth, gear_teeth).contact_ratio - 1.5) > 0.02
            else ["ε is too near 1.5: ε − 1 and 2 − ε cannot be told apart"]))),
    "torsional-frequency": Varied(_torsional_frequency, variants.Space(
        {"stiffness": _grid(0.95e9, 1.65e9, 0.01e9)}, {"stiffness": 1.2e9}, _within_mesh_stiffness)),
    "rk4-limit": Varied(_rk4_limit, variants.Space(
        {"frequency": _grid(2000.0, 8000.0, 1.0)}, {"frequency": 4294.0}, _apart_from_the_printed_limit)),
    "mu-clipped-fraction": Varied(_mu_clipped_fraction, variants.Space(
        {"mean": _grid(0.06, 0.15, 0.001), "std": _grid(0.03, 0.07, 0.001)}, {"mean": 0.109, "std": 0.05},
        # a friction coefficient negative between 0.1 % and 10 % of the time: the question's regime
        lambda mean, std: [] if 1.3 <= mean / std <= 3.1 else [f"μ0/σ_μ = {mean / std:.2f} is outside [1.3, 3.1]"])),
    "pitch-point-arm": Varied(_pitch_point_arm, variants.Space(
        {"pinion_teeth": tuple(range(18, 46))}, {"pinion_teeth": 33},
        # a pinion near the gear's 26 teeth would have the gear's arm (the slip)
        lambda pinion_teeth: _geometry_problems(lambda: _study_with(pinion_teeth)) or (
            [] if abs(pinion_teeth - 26) >= 3 else ["the pinion's and the gear's arms are too close to tell"]))),
    "lower-gear-sideband": Varied(_lower_gear_sideband, variants.Space(
        {"speed": _grid(1000.0, 5000.0, 50.0)}, {"speed": 2000.0})),
    "ci-half-width": Varied(_ci_half_width, variants.Space(
        {"samples": (10, 12, 25, 48), "std": _grid(4.0, 20.0, 0.5)}, {"samples": 25, "std": 10.0})),
    "resonance-speed": Varied(_resonance_speed, variants.Space(
        {"pinion_teeth": tuple(range(26, 46))}, {"pinion_teeth": 33}, _pinion_problems)),
    "superharmonic-speed": Varied(_superharmonic_speed, variants.Space(
        {"pinion_teeth": tuple(range(26, 46))}, {"pinion_teeth": 33}, _pinion_problems)),
    "tongue-speed": Varied(_tongue_speed, variants.Space(
        {"pinion_teeth": tuple(range(26, 46))}, {"pinion_teeth": 33}, _pinion_problems)),
    "mean-stiffness-estimate": Varied(_mean_stiffness_estimate, variants.Space(
        {"pinion_teeth": tuple(range(26, 46))}, {"pinion_teeth": 33}, _mean_stiffness_problems)),
    "level-one-ms2": Varied(_level_one_ms2, variants.Space(
        {"acceleration": _grid(0.1, 10.0, 0.1)}, {"acceleration": 1.0})),
    "tip-relief-amount": Varied(_tip_relief_amount, variants.Space(
        {"torque": tuple(sorted(_grid(1000.0, 4000.0, 10.0) + (2340.7,)))}, {"torque": 2340.7}, _relief_problems)),
    "sigma-for-seed-rise": Varied(_sigma_for_rise, variants.Space(
        {"percent": tuple(sorted(_grid(20.0, 150.0, 1.0) + (65.2,)))}, {"percent": 65.2}, _rise_problems)),
    "sigma-doubled": Varied(_sigma_doubled, variants.Space(
        {"sigma": _grid(10e-6, 20e-6, 0.5e-6)}, {"sigma": 10e-6}, _apart_from_its_slips)),
    "sideband-spacing": Varied(_sideband_spacing, variants.Space(
        {"speed": _grid(1000.0, 4000.0, 50.0), "owner": ("pinion", "gear")}, {"speed": 2000.0, "owner": "pinion"})),
    "waves-per-pitch": Varied(_waves_per_pitch, variants.Space(
        {"cycles": tuple(range(400, 2001))}, {"cycles": 857}, _clear_rounding)),
    "smallest-unstable-swing": Varied(_smallest_unstable_swing, variants.Space(
        {"damping": _grid(0.002, 0.02, 0.0005)}, {"damping": 0.005},
        # the small-ε estimate needs a small swing
        lambda damping: [] if 4 * damping <= 0.1 else [f"ε = {4 * damping:g} is not small"])),
}


def course_choices(environ: Mapping[str, str] | None = None) -> variants.Course:
    """The instructor's choices (:func:`gearlab.variants.course`), each variant the course fixes
    checked against its exercise in :data:`VARIED`.

    Parameters
    ----------
    environ : mapping of str to str, optional
        The environment; ``os.environ`` by default.
    """
    return variants.course(environ, {name: varied.space for name, varied in VARIED.items()})


def exercise_for(name: str, student: str | None = None,
                 course: variants.Course | None = None) -> tuple[Exercise, str]:
    """Exercise ``name`` as ``student`` gets it, and its variant as the class log keeps it.

    Parameters
    ----------
    name : str
        A key of :data:`EXERCISES`.
    student : str, optional
        Who (:func:`gearlab.classroom.identify`); without one, the course's own numbers.
    course : gearlab.variants.Course, optional
        The instructor's choices; by default :func:`course_choices`.

    Returns
    -------
    exercise : Exercise
    variant : str
        ``"speed=2500 teeth=29"``, or ``""`` where the exercise does not vary.
    """
    if name not in EXERCISES:
        raise KeyError(f"no exercise {name!r}; the exercises are: {', '.join(EXERCISES)}")
    course = course_choices() if course is None else course
    if name not in VARIED or not course.enabled or student is None:
        return EXERCISES[name], ""
    varied, fixed = VARIED[name], course.fixed.get(name)
    chosen = (dict(varied.space.base) if fixed == "base" else dict(fixed) if fixed
              else variants.draw(varied.space, name, student, course.salt))
    return _built(name, tuple(sorted(chosen.items()))), variants.label(chosen)


@lru_cache(maxsize=4096)
def _built(name: str, variant: tuple) -> Exercise:
    return VARIED[name].build(**dict(variant))


def _pairs_explanation() -> str:
    eps = presets.study_pair().contact_ratio
    return (f"<b>One or two, in turn</b>: the contact ratio is ε = {eps:.3f}, so two pairs share the load for "
            f"{eps - 1:.0%} of each mesh period and one pair carries it alone for the rest. Watch the green "
            "(two pairs) and orange (one pair) stretches of the line of action.")


def _stiffness_step_explanation() -> str:
    ks, kd, _, _ = _stiffness_values()
    return (f"It <b>drops at once</b>: the mesh stiffness is the sum of the stiffnesses of the pairs in contact, so "
            f"when one pair leaves it falls in a step, from about {si(kd, 'N/m')} to {si(ks, 'N/m')}. Each pair's "
            "own stiffness changes smoothly along its path; the steps come from pairs entering and leaving.")


@lru_cache(maxsize=None)
def _torque_ratios() -> tuple[float, float]:
    """Smallest and largest ratio of the acceleration std at 2340.7 and 1170.35 N·m (study pair,
    2000 rpm, x, y and θ of the pinion)."""
    from .simulate import simulate
    pair = presets.study_pair()
    low, high = (simulate(pair, Operating(2000.0, torque), duration=0.1).acceleration
                 for torque in (1170.35, 2340.7))
    ratios = [high[c].std() / low[c].std() for c in ("pinion_x", "pinion_y", "pinion_theta")]
    return min(ratios), max(ratios)


def _torque_explanation() -> str:
    low, high = _torque_ratios()
    return ("It <b>nearly doubles</b> while the teeth stay in contact: here by ×{:.2f}–{:.2f}. The model is linear, "
            "and the load-driven excitations — the stiffness variation acting on the static deflection, and "
            "friction — are proportional to the load; but the seeds' transmission error E sin ω_m t (5 µm) is a "
            "displacement set by the tooth shapes, which does not grow with the load, so its part of the response "
            "stays put (without it the response doubles exactly). Try 1170 and 2340 N·m with “keep as "
            "baseline”.").format(low, high)


def _peak_speed_explanation() -> str:
    f = _mesh_mode_hz("mean")
    return (f"f_m = f_mode at n = 60 × {f:.0f} / 33 ≈ {60 * f / 33:.0f} rpm; the sweep peaks a little lower, "
            "because damping and the stiffness variation shift it. With the teeth allowed to separate the mesh "
            "softens and the response jumps far lower going up (the sweeps further down show where).")


#: the predictions asked before the main interactive of every lesson
PREDICTIONS: dict[str, Prediction] = {
    "01-pairs-in-contact": Prediction(
        "Before you watch the mesh turn: how many tooth pairs carry the study pair's load?",
        ("always one", "one or two, in turn", "always two", "two or three, in turn"),
        _pairs_explanation, expected=lambda: "one or two, in turn"),
    "02-stiffness-step": Prediction(
        "When the second tooth pair leaves contact, what does the mesh stiffness do?",
        ("it drops at once", "it falls gradually over the period", "it rises", "it stays the same"),
        _stiffness_step_explanation, expected=lambda: "it drops at once"),
    "03-torque-doubling": Prediction(
        "Before you move the torque slider: if the torque doubles, what happens to the vibration "
        "(the acceleration std)?",
        ("it doubles", "it grows by √2", "it stays the same", "it halves"),
        _torque_explanation, expected=lambda: "it doubles"),
    "04-halving-dt": Prediction(
        "When the time step dt is halved, what happens to the y-acceleration std with the <b>step</b> noise "
        "model (a fresh random value every step), and with <b>band-limited</b> noise?",
        ("step: falls, band-limited: unchanged", "both unchanged", "step: unchanged, band-limited: falls",
         "both fall"),
        "Step noise has a spectral density σ² dt: halving dt halves the noise power the gears feel, so its "
        "effect falls. Band-limited noise is the same physical process at any step. The cell below measures "
        "both. (The default random error also makes the teeth lose contact part of the time — see the "
        "separated fraction it prints.)",
        expected=lambda: "step: falls, band-limited: unchanged"),
    "05-friction-direction": Prediction(
        "Random friction parameters on: which acceleration direction rises most?",
        ("x (off the line of action)", "y (along the line of action)", "θ (torsion)"),
        "<b>x</b>: friction acts along the flank's tangent, which is perpendicular to the line of action; "
        "only it drives x. y and θ feel friction only through its small moments.",
        expected=lambda: "x (off the line of action)"),
    "06-sideband-spacing": Prediction(
        "With per-tooth errors on the 33/26 study pair at 2000 rpm, how far from f_m (in Hz) do you expect the "
        "nearest sideband of the <b>pinion</b>'s teeth?",
        (), "The pinion turns at 2000/60 = 33.3 Hz, so its errors repeat every 30 ms and put lines at "
            "f_m ± 33.3 Hz (and the gear's at ± 42.3 Hz). Find them in the spectrum below, named by shaft order: "
            "the line 200 Hz below f_m is the pinion's 6th order, 6 × 33.3 Hz.",
        expected=lambda: 2000 / 60, unit="Hz", rel_tol=0.05),
    "07-poincare": Prediction(
        "Deterministic, settled run: is its Poincaré section (the state once per mesh period) one point, "
        "a few points, or a cloud? And with random error on?",
        ("one point; a cloud with random error", "a cloud; a cloud", "one point; one point",
         "a closed curve; a cloud"),
        "A periodic response repeats every mesh period, so the section is <b>one point</b>; random error "
        "never repeats, so it spreads into a <b>cloud</b>. Toggle random error in the explorer to see it.",
        expected=lambda: "one point; a cloud with random error"),
    "08-ensemble-width": Prediction(
        "Twelve realisations give a confidence interval for the random-error rise. With 48 realisations, how "
        "much narrower is it?",
        ("half as wide", "a quarter as wide", "the same", "√2 narrower"),
        "The interval scales as 1/√n: four times the realisations, <b>half</b> the width.",
        expected=lambda: "half as wide"),
    "10-peak-speed": Prediction(
        "Sweep the speed with the teeth kept in contact: near which pinion speed (rpm) will the RMS DTE peak? "
        "(The mesh mode at the mean stiffness is about 3.94 kHz; the pinion has 33 teeth.)",
        (), _peak_speed_explanation,
        expected=lambda: _mesh_mode_hz("mean") * 60 / 33, unit="rpm", rel_tol=0.05),
    "11-bounded": Prediction(
        "The mesh stiffness swings ±30 % at f_m = 2 f_n, damping ratio 0.5 %, the teeth kept in contact. "
        "Does the vibration settle, or grow?",
        ("it grows without bound", "it settles to a steady vibration", "it dies away"),
        "It <b>grows</b>: inside the first tongue the parametric pumping (ε ω_n / 4) beats the damping "
        "(ζ ω_n). gearlab stops such a run and says so rather than plot numbers of 1e78. The scan below finds "
        "the tongue's edges where the estimate 2(1 ± ε/4) puts them (unstable at 1.9 and 2.1, bounded at 1.7 "
        "and 2.3), and a growth rate somewhat below the one-degree-of-freedom estimate: the mesh mode also "
        "moves the bearings, so only part of its stiffness is the mesh's, and only that part is modulated.",
        expected=lambda: "it grows without bound"),
    "09-waviness-lines": Prediction(
        "Random waviness phases (each tooth its own): where do new spectral lines appear?",
        ("between the mesh harmonics, at shaft orders", "only at the mesh harmonics", "nowhere: only a broadband floor"),
        "Each tooth's waviness returns once per revolution, so lines appear at every <b>shaft order</b> "
        "k f_m / 28 between the harmonics (seed 002, Fig. 5).",
        expected=lambda: "between the mesh harmonics, at shaft orders"),
}


def solution(name: str, student: str | None = None):
    """The worked answer to exercise ``name`` (for instructors).

    Parameters
    ----------
    name : str
        A key of :data:`EXERCISES`.
    student : str, optional
        The answer to this student's variant (:func:`exercise_for`) where the course varies.
    """
    return exercise_for(name, student)[0].answer()


def check(name: str, answer: object, student: str | None = None) -> Feedback:
    """Compare ``answer`` with exercise ``name``'s worked solution; say what is off if wrong.

    Parameters
    ----------
    name : str
        A key of :data:`EXERCISES`.
    answer : str or float
        A number (in the exercise's unit), a text with its unit (``"1.65 kHz"``), or for a
        categorical exercise one of its choices.
    student : str, optional
        Judge against this student's variant (:func:`exercise_for`) where the course varies.
    """
    if name not in EXERCISES:
        return Feedback(False, f"there is no exercise called {name!r}")
    return judge(exercise_for(name, student)[0], answer)


if __name__ == "__main__":
    for key, ex in EXERCISES.items():
        print(f"{key}: {ex.text}\n    {ex.worked_solution()}")
