"""Answer checking for the lesson notebooks in ``lessons/``.

Every exercise has a name, a question, and a solution *computed by gearlab itself* (not
typed in), with the tolerance a careful answer meets. In a lesson::

    from gearlab.lessons import check
    check("contact-ratio-unity", 1.57)

says whether the answer is right, and if not, what is off. Instructors see every worked
answer with :func:`solution` (or ``python -m gearlab.lessons``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Callable

from . import presets
from .params import Operating

__all__ = ["Exercise", "Feedback", "EXERCISES", "check", "solution"]


@dataclass(frozen=True)
class Exercise:
    """One exercise: its question, how to compute the answer, and how close is right."""

    question: str
    answer: Callable[[], object]
    rel_tol: float = 0.01
    abs_tol: float = 0.0
    hint: str = ""
    unit: str = ""


@dataclass(frozen=True)
class Feedback:
    """The verdict on one answer; shows itself as a sentence in a notebook."""

    ok: bool
    message: str

    def _repr_markdown_(self) -> str:
        return ("✅ " if self.ok else "❌ ") + self.message

    def __repr__(self) -> str:
        return ("right: " if self.ok else "not yet: ") + self.message

    def __bool__(self) -> bool:
        return self.ok


def _seed():
    return presets.study_pair(), presets.study_operating()


def _mean_stiffness() -> float:
    from .stiffness import mesh_stiffness
    return mesh_stiffness(presets.study_pair()).mean


def _torsional_hz(k: float) -> float:
    from .model import equivalent_mass
    return math.sqrt(k / equivalent_mass(presets.study_pair())) / (2 * math.pi)


def _t_half_width(n: int, s: float) -> float:
    from scipy.stats import t
    return float(t.ppf(0.975, n - 1) * s / math.sqrt(n))


def _mesh_mode_hz() -> float:
    from .model import modes
    from .stiffness import mesh_stiffness
    pair = presets.study_pair()
    return float(modes(pair, mesh_stiffness(pair).stiffness.max()).frequencies.max())


@lru_cache(maxsize=None)
def _random_error_percent() -> float:
    from .analysis import random_error_effect
    return random_error_effect(*_seed(), duration=0.5).percent_change["pinion_y"]


def _clipped_fraction() -> float:
    from scipy.stats import norm
    return float(norm.cdf(-0.109 / 0.05))


def _waves_per_base_pitch() -> int:
    from .model import waviness_wavenumber
    from .params import Scenario
    pair = presets.unity_pair()
    kappa = waviness_wavenumber(pair, Scenario(waviness="sinusoidal", waviness_wavenumber=2 * math.pi * 857))
    return round(kappa * pair.base_pitch / (2 * math.pi))


def _level_of_one_ms2() -> float:
    from .acoustics import P_REF, radiator_estimate
    return 20 * math.log10(float(radiator_estimate().loa[0]) * 1.0 / P_REF)


EXERCISES: dict[str, Exercise] = {
    # 01 the spur pair
    "contact-ratio-unity": Exercise(
        "Transverse contact ratio of the 28/28 unity pair (outside diameter 94.95 mm).",
        lambda: presets.unity_pair().contact_ratio, rel_tol=0.005,
        hint="ε = (length of the path of contact) / (base pitch π m cos α)."),
    "mesh-frequency-3000": Exercise(
        "Mesh frequency of the seed pair with the pinion at 3000 rpm, in Hz.",
        lambda: presets.study_pair().mesh_frequency(Operating(3000.0, 2340.7)),
        rel_tol=0.001, unit="Hz", hint="f_m = z_pinion × (rev/min) / 60."),
    # 02 mesh stiffness
    "double-contact-fraction": Exercise(
        "Fraction of each mesh period the seed pair spends with two pairs in contact.",
        lambda: presets.study_pair().contact_ratio - 1, abs_tol=0.005,
        hint="With 1 < ε < 2, two pairs share the load for ε − 1 of every period."),
    "mean-stiffness-seed": Exercise(
        "Mean mesh stiffness of the seed pair by the potential-energy method, in N/m.",
        _mean_stiffness, rel_tol=0.02, unit="N/m",
        hint="gearlab.mesh_stiffness(pair).mean; it should be of the order of ISO's c_γα b."),
    # 03 the time step
    "torsional-frequency": Exercise(
        "Torsional natural frequency sqrt(k/m_e)/2π of the seed pair for k = 1.2e9 N/m, in Hz.",
        lambda: _torsional_hz(1.2e9),
        rel_tol=0.005, unit="Hz", hint="1/m_e = r_bp²/I_p + r_bg²/I_g, with the base radii."),
    "rk4-limit": Exercise(
        "Largest stable RK4 step for an undamped mode at 3878 Hz, in s.",
        lambda: 2 * math.sqrt(2) / (2 * math.pi * 3878), rel_tol=0.005, unit="s",
        hint="On the imaginary axis RK4 is stable for |ω dt| ≤ 2√2."),
    # 04 random transmission error
    "random-error-percent": Exercise(
        "Percentage rise of the pinion's y-acceleration std when band-limited random error "
        "(default Scenario) is switched on, for the seed pair over 0.5 s.",
        _random_error_percent, abs_tol=5.0, unit="%",
        hint="gearlab.random_error_effect(pair, op).percent_change['pinion_y']."),
    "step-dependent-model": Exercise(
        "Which noise model makes the response change when dt is halved: 'band-limited', 'step' or 'per-tooth'?",
        lambda: "step", hint="A fresh value every step has a spectral density proportional to dt."),
    # 05 random friction
    "mu-clipped-fraction": Exercise(
        "Fraction of the time μ0 + σ_μ ξ would be negative for μ0 = 0.109, σ_μ = 0.05 (Gaussian ξ).",
        _clipped_fraction, rel_tol=0.03, hint="Φ(−μ0/σ_μ), the normal distribution's tail."),
    "pitch-point-arm": Exercise(
        "Moment arm of the friction force about the pinion centre at the pitch point, in m.",
        lambda: float(presets.study_pair().curvature_radius(0.0).pinion), rel_tol=0.002, unit="m",
        hint="The flank's radius of curvature, r_bp tan α — not the base radius."),
    # 06 spectra
    "lower-gear-sideband": Exercise(
        "Frequency of the first lower sideband due to the gear's rotation around f_m (seed pair, 2000 rpm), in Hz.",
        lambda: presets.study_pair().mesh_frequency(presets.study_operating())
        - presets.study_pair().shaft_frequency(presets.study_operating()).gear,
        rel_tol=0.001, unit="Hz", hint="f_m − f_gear, with f_gear = f_pinion × 33/26."),
    "sideband-owner": Exercise(
        "A line at 1133.3 Hz next to the 1100 Hz mesh line: is it the 'pinion' or the 'gear' shaft order?",
        lambda: "pinion", hint="1133.3 − 1100 = 33.3 Hz = 2000/60."),
    # 07 phase space
    "poincare-points": Exercise(
        "How many distinct points does the once-per-mesh-period Poincaré section of a periodic "
        "(deterministic, settled) response have?",
        lambda: 1, abs_tol=0, hint="The state repeats every mesh period."),
    "resonance-speed": Exercise(
        "Pinion speed (rpm) at which the seed pair's mesh frequency meets its highest natural "
        "frequency (the mesh mode at the stiffest instant).",
        lambda: _mesh_mode_hz() * 60 / 33, rel_tol=0.02, unit="rpm",
        hint="n = 60 f_mode / z_pinion; gearlab.modes(pair, k_max).frequencies.max()."),
    # 08 Monte Carlo
    "ci-half-width": Exercise(
        "95 % confidence half-width of a mean from n = 25 samples with sample std 10 (Student t).",
        lambda: _t_half_width(25, 10.0), rel_tol=0.005,
        hint="t_{0.975, n−1} s / √n."),
    "seed-percent": Exercise(
        "The percentage rise of the pinion's y-acceleration std with random error that the seeds "
        "report (Table 3).", lambda: 65.2, abs_tol=0.5, unit="%",
        hint="(15.13 − 9.16) / 9.16 in the seeds' own units."),
    # 09 waviness and sound
    "waves-per-pitch": Exercise(
        "How many whole waves of seed 002's sinusoidal waviness (κ = 2π·857 rad/m) fit in one base "
        "pitch of the unity pair?", _waves_per_base_pitch, abs_tol=0, rel_tol=0,
        hint="p_b = π m cos α; count κ p_b / 2π and round to a whole number."),
    "level-one-ms2": Exercise(
        "Sound pressure level (dB re 20 µPa) of a line whose RMS acceleration is 1 m/s², through "
        "gearlab's default transfer-function estimate.", _level_of_one_ms2, abs_tol=0.1, unit="dB",
        hint="L = 20 log10(|Γ| a_rms / 20 µPa), |Γ| = ρ0 S / (2π r) ≈ 0.063 Pa/(m/s²)."),
}


def solution(name: str):
    """The worked answer to exercise ``name`` (for instructors)."""
    if name not in EXERCISES:
        raise KeyError(f"no exercise {name!r}; the exercises are: {', '.join(EXERCISES)}")
    return EXERCISES[name].answer()


def check(name: str, answer) -> Feedback:
    """Compare ``answer`` with the exercise's worked solution; say what is off if wrong."""
    if name not in EXERCISES:
        return Feedback(False, f"there is no exercise called {name!r}")
    ex = EXERCISES[name]
    right = ex.answer()
    if isinstance(right, str):
        ok = isinstance(answer, str) and answer.strip().lower() == right
        return Feedback(ok, f"{answer!r} is right." if ok else f"{answer!r} is not it. Hint: {ex.hint}")
    try:
        value = float(answer)
    except (TypeError, ValueError):
        return Feedback(False, f"the answer should be a number{' in ' + ex.unit if ex.unit else ''}, "
                               f"got {answer!r}")
    if math.isclose(value, right, rel_tol=ex.rel_tol, abs_tol=ex.abs_tol):
        return Feedback(True, f"{value:.4g}{' ' + ex.unit if ex.unit else ''} is right.")
    if right and any(math.isclose(value, right * f, rel_tol=ex.rel_tol) for f in (1e3, 1e-3, 1e6, 1e-6, 1e9, 1e-9)):
        return Feedback(False, f"{value:.4g} is off by a power of 1000: check your units"
                               f"{' (' + ex.unit + ')' if ex.unit else ''}.")
    direction = "too large" if value > right else "too small"
    return Feedback(False, f"{value:.4g} is {direction}. Hint: {ex.hint}")


if __name__ == "__main__":
    for key, ex in EXERCISES.items():
        print(f"{key}: {ex.question}\n    answer: {solution(key)!r} {ex.unit}")
