"""Every exercise is answerable from its page: the answer a student computes from the numbers
the question prints, at the precision it prints them, is accepted (issue 28, item 1)."""

import math
import re

import numpy as np
import pytest

from gearlab.answers import parse_answer
from gearlab.lessons import EXERCISES, GALLERY, check, listening_pair, poincare_gallery

NUMBER = r"([-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?)"


def printed(name, label, unit=""):
    """The value the question of exercise ``name`` prints after ``label`` (``"r_bp = "``), in ``unit``."""
    text = EXERCISES[name].text
    match = re.search(re.escape(label) + NUMBER + r"\s*([^\s,;)]*)", text)
    assert match, f"{name}: the question prints no {label!r}: {text}"
    written = match.group(2).rstrip(".?")
    return parse_answer(f"{match.group(1)} {written}" if unit else match.group(1), unit)


def _contact_ratio():
    m, od = printed("contact-ratio-unity", "module ", "m"), printed("contact-ratio-unity", "outside diameter ", "m")
    alpha, r = math.radians(printed("contact-ratio-unity", "mm, ")), 28 * m / 2
    rb = r * math.cos(alpha)
    return (2 * math.sqrt((od / 2) ** 2 - rb**2) - 2 * r * math.sin(alpha)) / (math.pi * m * math.cos(alpha))


def _mean_stiffness():
    name = "mean-stiffness-estimate"
    ks, kd, eps = printed(name, "k_s = ", "N/m"), printed(name, "k_d = ", "N/m"), printed(name, "ε = ")
    return ks * (2 - eps) + kd * (eps - 1)


def _torsional():
    name = "torsional-frequency"
    inv_me = (printed(name, "r_bp = ", "m") ** 2 / printed(name, "I_p = ")
              + printed(name, "r_bg = ", "m") ** 2 / printed(name, "I_g = "))
    return math.sqrt(printed(name, "k = ", "N/m") * inv_me) / (2 * math.pi)


def _doubled():
    a, b = printed("sigma-doubled", "study pair is ", "m/s²"), printed("sigma-doubled", "and ", "m/s²")
    return math.sqrt(a * a + 4 * (b * b - a * a))


def _sigma_for_rise():
    name = "sigma-for-seed-rise"
    a, b = printed(name, "from ", "m/s²"), printed(name, "to ", "m/s²")
    rise = 1 + printed(name, "seeds' ") / 100
    return 5e-6 * math.sqrt((rise**2 - 1) / ((b / a) ** 2 - 1))


def _sideband_owner():
    line, f_m = printed("sideband-spacing", "line at ", "Hz"), printed("sideband-spacing", "beside the ", "Hz")
    f_p = printed("sideband-spacing", "pair at ", "rpm") / 60
    spacing = line - f_m
    return min(("pinion", f_p), ("gear", f_p * 33 / 26), key=lambda o: abs(spacing - o[1]))[0]


def _section_kind():
    x = __import__("gearlab").poincare_section(poincare_gallery()["C"], "dte")[0]
    x = x[len(x) // 2:]
    distinct = len(set(round(v, 6) for v in (x - x.mean()) / abs(x.mean())))
    return {1: "period-1", 2: "period-2", 28: "repeats each revolution"}.get(distinct, "random")


def _off_the_mesh_harmonics(run):
    """The share of the power of a run's sound, as the page's player gets it (the decoded WAV),
    more than 5 Hz from every mesh harmonic: what the ear hears as roughness under the mesh tone."""
    import io

    from scipy.io import wavfile

    from gearlab.audio import acceleration_sound
    rate, x = wavfile.read(io.BytesIO(acceleration_sound(run, "pinion_y").wav()))
    f = np.fft.rfftfreq(len(x), 1 / rate)
    power = np.abs(np.fft.rfft(x.astype(float))) ** 2
    harmonic = np.abs(f / run.mesh_frequency - np.round(f / run.mesh_frequency)) * run.mesh_frequency <= 5
    return power[~harmonic & (f > 0)].sum() / power.sum()


def _rough_run():
    shares = {name: _off_the_mesh_harmonics(run) for name, run in listening_pair().items()}
    rough, clean = sorted(shares, key=shares.get, reverse=True)
    assert shares[rough] > 10 * shares[clean], shares          # told apart by ear, not by a hair
    return rough


def _level():
    name = "level-one-ms2"
    gamma = printed(name, "ρ0 = ") * printed(name, "S = ") / (2 * math.pi * printed(name, "r = ", "m"))
    return 20 * math.log10(gamma * printed(name, "line of ") / 20e-6)


#: each exercise's answer as a student computes it from what its question prints
FROM_THE_PAGE = {
    "contact-ratio-unity": _contact_ratio,
    "mesh-frequency-3000": lambda: 33 * printed("mesh-frequency-3000", "pinion at ", "rpm") / 60,
    "double-contact-fraction": lambda: printed("mean-stiffness-estimate", "ε = ") - 1,   # the same page, 2.2
    "mean-stiffness-estimate": _mean_stiffness,
    "torsional-frequency": _torsional,
    "rk4-limit": lambda: 2 * math.sqrt(2) / (2 * math.pi * printed("rk4-limit", "mode at ", "Hz")),
    "sigma-doubled": _doubled,
    "step-dependent-model": lambda: "step",                     # conceptual: nothing to compute
    "mu-clipped-fraction": lambda: 0.5 * math.erfc(printed("mu-clipped-fraction", "μ0 = ")
                                                   / printed("mu-clipped-fraction", "σ_μ = ") / math.sqrt(2)),
    "pitch-point-arm": lambda: printed("pitch-point-arm", "r_bp = ", "m") * math.tan(math.radians(20)),
    "lower-gear-sideband": lambda: 33 * printed("lower-gear-sideband", "pair, ", "rpm") / 60 * (1 - 1 / 26),
    "sideband-spacing": _sideband_owner,
    "classify-poincare": _section_kind,
    "resonance-speed": lambda: 60 * printed("resonance-speed", "mode is at ", "Hz") / 33,
    "ci-half-width": lambda: printed("ci-half-width", "24: ") * printed("ci-half-width", "std is ") / 5,
    "sigma-for-seed-rise": _sigma_for_rise,
    "waves-per-pitch": lambda: round(857 * printed("waves-per-pitch", "p_b = ", "m")),
    "level-one-ms2": _level,
    "listen-random-waviness": _rough_run,
    "superharmonic-speed": lambda: 60 * printed("superharmonic-speed", "mean stiffness, ", "Hz") / 66,
    "tip-relief-amount": lambda: 2340.7 / printed("tip-relief-amount", "r_bp = ", "m")
    / printed("tip-relief-amount", "k_pair = ", "N/m"),
    "tongue-speed": lambda: 60 * 2 * printed("tongue-speed", "f_n = ", "Hz") / 33,
    "smallest-unstable-swing": lambda: 4 * printed("smallest-unstable-swing", "ζ = "),
}


def test_every_exercise_is_computed_from_its_page():
    assert sorted(FROM_THE_PAGE) == sorted(EXERCISES)


@pytest.mark.parametrize("name", sorted(EXERCISES))
def test_the_answer_from_the_printed_numbers_is_accepted(name):
    answer = FROM_THE_PAGE[name]()
    feedback = check(name, answer if isinstance(answer, str) else f"{answer:.4g}")
    assert feedback.ok, f"{name}: {answer!r} from the page: {feedback.message}"


def test_section_c_is_the_unity_pair_and_the_page_says_so():
    assert GALLERY["C"] == "repeats each revolution"
    assert "28/28" in EXERCISES["classify-poincare"].text


@pytest.mark.parametrize("name", sorted(EXERCISES))
def test_no_hint_or_worked_solution_is_python(name):
    ex = EXERCISES[name]
    for text in (ex.hint, ex.why, ex.worked() if ex.worked else ""):
        assert not re.search(r"gearlab\.|\w\.\w+\(|\)\.\w", text), f"{name}: {text}"
