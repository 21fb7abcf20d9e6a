"""What the lessons state, computed with the library (issue: every corrected statement is tested)."""

import math

import numpy as np
import pytest

import gearlab
from gearlab import Operating, Scenario, presets
from gearlab.acoustics import sound_pressure_levels
from gearlab.lessons import GALLERY, _noise_stds, poincare_gallery, solution


@pytest.fixture(scope="module")
def study():
    return presets.study_pair(), presets.study_operating()


def test_the_response_peaks_at_the_mean_stiffness_mode_and_jumps_earlier_with_separation(study):
    """Lessons 07 and 10: the sweep with the teeth in contact peaks a little below the speed of the
    mode at the mean stiffness; with separation the jump comes far lower."""
    pair, op = study
    speeds = np.arange(6400, 7801, 100)
    linear = gearlab.speed_sweep(pair, op.torque, speeds, Scenario(tooth_separation=False), duration=0.05)
    peak = linear.peak()[1]
    assert 6900 <= peak <= 7100 and peak == pytest.approx(solution("resonance-speed"), rel=0.035)
    separated = gearlab.speed_sweep(pair, op.torque, np.arange(4500, 8001, 100), duration=0.05, direction="up")
    jump = separated.speed_rpm[np.argmax(np.diff(separated.rms_dte)) + 1]
    assert 5100 <= jump <= 5500 and separated.peak()[1] == jump


def test_the_magnitude_argument_uses_the_fluctuating_deflection(study):
    """Lesson 08: ω² × the fluctuating DTE amplitude (≈ 14 µm) is several hundred m/s², the order
    of the model's accelerations; the seeds' few mm/s² are five orders of magnitude below."""
    r = gearlab.simulate(*study, duration=0.2)
    w = 2 * math.pi * r.mesh_frequency
    amplitude = r.dte.std() * math.sqrt(2)
    assert 10e-6 < amplitude < 18e-6
    estimate = w**2 * amplitude
    assert 300 < estimate < 1000 and 0.5 < estimate / r.acceleration["pinion_y"].std() < 3


def test_random_waviness_lines_rise_six_db_per_doubling_in_the_linear_model():
    """Lesson 09: between the harmonics, +6 dB per doubling of random waviness with the teeth in contact."""
    pair, op = presets.unity_pair(), presets.unity_operating()
    levels = []
    for h in (1e-6, 2e-6, 4e-6):
        r = gearlab.simulate(pair, op, presets.noise_scenario(waviness="random", waviness_pinion=h,
                                                              tooth_separation=False), duration=0.1)
        lv = sound_pressure_levels(r)
        levels.append(lv.line_total[lv.non_mesh()].max())
    assert np.diff(levels) == pytest.approx([6.02, 6.02], abs=0.5)


def test_shaft_orders_past_five_are_named(study):
    """Lesson 06 (its prediction's explanation): the line 200 Hz below f_m is the pinion's 6th order."""
    r = gearlab.simulate(*study, Scenario(random_error=True, noise_model="per-tooth"), duration=1.0)
    labels = {round(p.offset): p.label for p in gearlab.psd(r, "dte", "displacement").peaks(harmonics=(1,))}
    assert labels.get(-200) == "f_m − 6×f_pinion" and labels.get(200) == "f_m + 6×f_pinion"
    assert not [label for label in labels.values() if label.endswith(" Hz")]        # every line named


def test_the_default_random_error_separates_the_teeth_part_of_the_time(study):
    """Lesson 04."""
    r = gearlab.simulate(*study, Scenario(random_error=True), duration=0.3)
    assert 0.01 < np.mean(r.mesh_force == 0) < 0.9


def test_variances_add_in_the_linear_model():
    """Exercise 4.1: √(a² + 4(b² − a²)) predicts the std at twice the noise, teeth in contact."""
    a, b, c = _noise_stds()
    assert math.sqrt(a * a + 4 * (b * b - a * a)) == pytest.approx(c, rel=0.02)


def test_the_poincare_gallery_shows_its_four_kinds():
    counts = {}
    for name, r in poincare_gallery().items():
        x, _ = gearlab.poincare_section(r, "dte")
        x = x[len(x) // 2:]
        counts[GALLERY[name]] = len(np.unique(np.round((x - x.mean()) / abs(x.mean()), 6)))
    assert counts["period-1"] == 1 and counts["period-2"] == 2 and counts["repeats each revolution"] == 28
    assert counts["random"] == len(x) or counts["random"] > 40


def test_the_stability_limit_of_the_damped_mode_is_longer(study):
    """Lesson 03 / exercise 3.2: the damped limit the page prints exceeds the undamped 2√2/ω."""
    r = gearlab.simulate(*study, duration=0.01)
    assert 2 * math.sqrt(2) / (2 * math.pi * 4294) < r.stability_limit < 1.1 * 2 * math.sqrt(2) / (2 * math.pi * 4294)


def test_the_seed_inertia_is_implausible_for_a_gear_body_but_not_impossible(study):
    """Lesson 01: both radii of gyration are below the tip radius (the thin ring's bound), the
    pinion's above its pitch radius and the gear's within 1 % of its own; a solid disc to the tip
    has a little over half of each inertia."""
    pair, _ = study
    for name in ("pinion", "gear"):
        g, r_pitch, r_tip = getattr(pair, name), getattr(pair.pitch_radius, name), getattr(pair.tip_radius, name)
        k = math.sqrt(g.inertia / g.mass)
        assert k < r_tip and k > 0.99 * r_pitch
        assert 0.5 < g.mass * r_tip**2 / 2 / g.inertia < 0.6
    assert math.sqrt(pair.pinion.inertia / pair.pinion.mass) > pair.pitch_radius.pinion


def test_the_first_tongue_edges_and_growth_rate_as_lesson_11_says():
    """Unstable at f_m/f_n = 1.9 and 2.1, bounded at 1.7 and 2.3 (ε = 0.3, ζ = 0.005); the growth
    rate at the centre is 70–100 % of the one-degree-of-freedom ω_n (ε/4 − ζ)."""
    import dataclasses
    import warnings
    from gearlab import InstabilityWarning, modes, sinusoidal_stiffness
    pair = dataclasses.replace(presets.study_pair(), mesh_damping_ratio=0.005)
    k0 = gearlab.mesh_stiffness(pair).mean
    f_n = max(modes(pair, k0).frequencies)
    grows = {}
    for ratio in (1.7, 1.9, 2.0, 2.1, 2.3):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", InstabilityWarning)
            r = gearlab.simulate(pair, Operating(ratio * f_n * 60 / 33, 2340.7),
                                 Scenario(te_amplitude=1e-6, mu_mean=0.0, tooth_separation=False), duration=0.05,
                                 transient=0.0, mesh=sinusoidal_stiffness(pair, k0, 0.3))
        grows[ratio] = r.unstable
        if ratio == 2.0:
            per = round(r.sample_rate / r.mesh_frequency)
            swing = np.array([np.ptp(r.dte[i:i + per]) for i in range(0, len(r.t) - per, per)])
            t = np.arange(len(swing)) * per / r.sample_rate
            rate = np.polyfit(t[len(t) // 2:], np.log(swing[len(t) // 2:]), 1)[0]
    assert grows == {1.7: False, 1.9: True, 2.0: True, 2.1: True, 2.3: False}
    assert 0.7 < rate / (2 * math.pi * f_n * (0.3 / 4 - 0.005)) < 1.0


def test_the_response_nearly_doubles_with_the_torque_because_the_error_does_not_grow_with_it(study):
    """Lesson 03's prediction: ×1.9–2.0 with the seeds' 5 µm transmission error, exactly ×2 without it."""
    from gearlab.lessons import _torque_ratios
    low, high = _torque_ratios()
    assert 1.85 < low <= high < 2.0
    pair, _ = study
    runs = [gearlab.simulate(pair, Operating(2000.0, t), Scenario(te_amplitude=0.0), duration=0.1)
            for t in (1170.35, 2340.7)]
    assert runs[1].acceleration["pinion_y"].std() / runs[0].acceleration["pinion_y"].std() == pytest.approx(2, rel=1e-6)


@pytest.mark.parametrize("rpm", [3000.0, 4500.0, 5400.0])
def test_a_start_says_in_words_what_it_means_and_keeps_the_numerics_in_parentheses(study, rpm):
    """What a page shows of Response.start (its text outside parentheses) has no solver internals."""
    import re
    pair, op = study
    r = gearlab.simulate(pair, Operating(rpm, op.torque), duration=0.02)
    shown = re.sub(r" [(][^)]*[)]", "", r.start)
    assert not re.search(r"Newton|Floquet|shooting|period map", shown), shown
