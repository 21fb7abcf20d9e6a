"""Analysis: statistics, comparisons, spectra, phase portraits, Monte Carlo."""

import numpy as np
import pytest

from gearlab import (Scenario, compare, monte_carlo, phase_portrait, poincare_section, psd,
                     random_error_effect, random_friction_effect, simulate, std_table)
from gearlab.analysis import signal
from gearlab.model import COORDINATES


@pytest.fixture(scope="module")
def runs(study):
    pair, op = study
    return (simulate(pair, op, duration=0.3),
            simulate(pair, op, Scenario(random_error=True), duration=1.0))   # long enough for Welch ≈ var to 2 %


def test_std_table(runs):
    det, _ = runs
    tab = std_table(det)
    assert tab["gear_y"] == det.acceleration_std[COORDINATES.index("gear_y")]
    assert tab["gear_y"] == pytest.approx(np.std(det.acceleration["gear_y"]), rel=0.02)   # (point samples: O(dt))
    text = tab.to_text()
    assert "pinion" in text and "gear" in text and "rad/s²" in text


def test_comparison_percent_change(runs):
    det, rnd = runs
    c = compare(det, rnd, "without", "with")
    for k in COORDINATES:
        i = COORDINATES.index(k)
        assert c.percent_change[k] == pytest.approx(100 * (rnd.acceleration_std[i] / det.acceleration_std[i] - 1))
    assert "with" in c.to_text() and "%" in c.to_text()


def test_seed_comparisons_point_the_seeds_way(study):
    pair, op = study
    err = random_error_effect(pair, op, duration=0.3)
    assert all(v > 5 for v in err.percent_change.values())
    fr = random_friction_effect(pair, op, duration=0.3)
    # along the LOA and in rotation one realisation moves by less than its noise, either way (±0.1 %)
    assert all(v >= -0.2 for v in fr.percent_change.values())
    assert fr.percent_change["pinion_x"] > 5 and fr.percent_change["gear_x"] > 5


def test_deterministic_psd_peaks_at_fm_and_2fm(runs):
    det, _ = runs
    from scipy.signal import find_peaks
    for quantity in ("dte", "pinion_y", "gear_y"):
        s = psd(det, quantity, "displacement")
        idx, _ = find_peaks(s.density)
        top = s.frequency[idx[np.argsort(s.density[idx])[-2:]]]
        assert set(np.round(top)) == {1100.0, 2200.0}
        assert [p.label for p in s.peaks()] == ["f_m", "2f_m"]


def test_psd_integrates_to_the_variance(runs):
    _, rnd = runs
    s = psd(rnd, "pinion_y")
    assert np.sum(s.density) * s.resolution == pytest.approx(np.var(rnd.acceleration["pinion_y"]), rel=0.03)
    assert s.unit == "m/s²" and psd(rnd, "gear_theta").unit == "rad/s²"


def test_phase_portrait_velocity_is_the_derivative(study, runs):
    det, _ = runs
    # a fine step: the velocity has kinks where pairs enter contact, which central
    # differences straddle (13 % at the automatic step, 1.4 % at an eighth of it)
    fine = simulate(*study, duration=0.05, dt=det.dt / 8)
    x, v = phase_portrait(fine, "dte")
    dxdt = np.gradient(x, fine.t)
    assert np.max(np.abs(dxdt[5:-5] - v[5:-5])) < 0.03 * np.abs(v).max()


def test_poincare_deterministic_is_a_point_random_is_a_cloud(runs):
    det, rnd = runs
    for name in ("dte", "gear_theta"):
        x, v = poincare_section(det, name)
        xr, vr = poincare_section(rnd, name)
        assert len(x) > 300
        assert np.ptp(x) < 1e-4 * np.ptp(phase_portrait(det, name)[0])
        assert np.ptp(xr) > 0.1 * np.ptp(phase_portrait(rnd, name)[0])


def test_bad_quantities_are_refused(runs):
    det, _ = runs
    with pytest.raises(ValueError, match="quantity 'pinion_z'"):
        psd(det, "pinion_z")
    with pytest.raises(ValueError, match="kind 'jerk'"):
        signal(det, "dte", "jerk")
    with pytest.raises(ValueError, match="resolution"):
        psd(det, "dte", resolution=-1.0)


def test_monte_carlo_is_the_same_on_one_or_two_processes(study):
    pair, op = study
    scen = [Scenario(), Scenario(random_error=True)]
    calls = []
    one = monte_carlo(pair, op, scen, n=6, duration=0.02, workers=1, progress=lambda d, n: calls.append(d))
    two = monte_carlo(pair, op, scen, n=6, duration=0.02, workers=2)
    assert np.array_equal(one.samples, two.samples)
    assert calls == [1, 2, 3, 4, 5, 6]
    est = one.percent_change("pinion_y")
    assert est.low < est.mean < est.high and est.mean > 0
    # realisations differ, and the deterministic scenario does not
    assert np.ptp(one.samples[1, :, 1]) > 0 and np.ptp(one.samples[0, :, 1]) == 0


def test_the_acceleration_std_is_over_every_step_whatever_the_samples_kept(study, tmp_path):
    """The kernel's time-averaged moments give the std of the full-rate signal: near the samples'
    own at every step (within the O(dt) that point samples lose at the stiffness jumps), and the
    same again when only a few samples are stored."""
    pair, op = study
    sc = Scenario(random_error=True, random_friction=True, seed=4)
    full = simulate(pair, op, sc, duration=0.05)
    assert np.allclose(full.acceleration_std, np.std(full.acceleration.array, axis=0), rtol=0.02, atol=0)
    sparse = simulate(pair, op, sc, duration=0.05, sample_rate=700.0)
    assert len(sparse.t) < len(full.t) / 50
    assert np.allclose(sparse.acceleration_std, full.acceleration_std, rtol=1e-12, atol=0)
    assert std_table(sparse)["pinion_y"] == sparse.acceleration_std[COORDINATES.index("pinion_y")]
    # (the samples' own std is another, noisier number)
    assert not np.isclose(np.std(sparse.acceleration["pinion_y"]), full.acceleration_std[1], rtol=1e-3)
    sparse.save(tmp_path / "r.npz")
    from gearlab import load_response
    assert np.array_equal(load_response(tmp_path / "r.npz").acceleration_std, sparse.acceleration_std)


def test_the_ensemble_keeps_only_statistics_and_they_are_the_full_runs(study):
    pair, op = study
    sc = Scenario(random_error=True, random_friction=True, seed=9)
    mc = monte_carlo(pair, op, sc, n=3, duration=0.05, workers=1)
    for i, seed in enumerate(mc.seeds):
        table = std_table(simulate(pair, op, Scenario(random_error=True, random_friction=True, seed=seed),
                                   duration=0.05))
        assert np.allclose(mc.samples[0, i], [table[c] for c in COORDINATES], rtol=1e-12, atol=0)


def test_monte_carlo_rejects(study):
    pair, op = study
    with pytest.raises(ValueError, match="monte_carlo n"):
        monte_carlo(pair, op, Scenario(), n=1)
    with pytest.raises(TypeError, match="scenarios"):
        monte_carlo(pair, op, ["random"], n=3)


def test_a_deterministic_run_with_identical_teeth_has_no_shaft_order_sidebands():
    """Lesson 10 at 5400 rpm: the response does not repeat every mesh period, and its lines beside the
    harmonics are named as such, not as shaft orders (identical teeth make none)."""
    from gearlab import Operating, presets, simulate
    r = simulate(presets.study_pair(), Operating(5400.0, 2340.7), duration=0.1)
    peaks = psd(r, "pinion_y").peaks()
    beside = [p for p in peaks if p.offset != 0]
    assert beside and not [p for p in peaks if "×f_" in p.label]
    assert all(p.label.endswith("Hz (aperiodic)") for p in beside)


def test_a_period_two_response_has_its_lines_named_subharmonics():
    from gearlab.lessons import poincare_gallery
    spectrum = psd(poincare_gallery()["B"], "dte", "displacement")
    labels = [p.label for p in spectrum.peaks(harmonics=(1,), window=0.6 * spectrum.mesh_frequency)]
    assert "1/2 f_m (subharmonic)" in labels and "3/2 f_m (subharmonic)" in labels
    assert not [label for label in labels if "×f_" in label or "aperiodic" in label]
