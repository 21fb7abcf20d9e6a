"""Random transmission error and friction: reproducibility, step independence, physics direction."""

import dataclasses
import math

import numpy as np
import pytest

from gearlab import Scenario, iso1328_tolerances, mesh_table, monte_carlo, psd, simulate
from gearlab import excitation
from gearlab._kernels import ziggurat_normals
from gearlab.excitation import _per_tooth_te, random_excitation, tooth_errors
from gearlab.montecarlo import spawn_seeds

MODELS = ("band-limited", "step", "per-tooth")


@pytest.mark.parametrize("model", MODELS)
def test_same_seed_same_result_other_seed_other_realisation(study, model):
    pair, op = study
    sc = Scenario(random_error=True, random_friction=True, noise_model=model, seed=7)
    a, b = simulate(pair, op, sc, duration=0.01), simulate(pair, op, sc, duration=0.01)
    assert np.array_equal(a.acceleration.array, b.acceleration.array)
    c = simulate(pair, op, dataclasses.replace(sc, seed=8), duration=0.01)
    assert not np.array_equal(a.acceleration.array, c.acceleration.array)


def test_spawned_seeds_are_distinct_and_their_noises_uncorrelated(study):
    pair, op = study
    seeds = spawn_seeds(1, 20)
    assert len(set(seeds)) == 20 and spawn_seeds(1, 20) == seeds
    table = mesh_table(pair)
    x = [random_excitation(pair, op, Scenario(random_error=True, noise_bandwidth=2e4, seed=s),
                           table, 1e-5, 20000)[:, 0] for s in seeds[:2]]
    assert abs(np.corrcoef(x)[0, 1]) < 0.05


def test_band_limited_noise_has_its_stated_std_and_correlation_time(study):
    pair, op = study
    bw = 1000.0
    for h in (1e-5, 2.5e-6):
        x = random_excitation(pair, op, Scenario(random_error=True, noise_bandwidth=bw, te_noise_std=1e-6),
                              mesh_table(pair), 2 * h, 1_000_000)[:, 0] / 1e-6
        assert np.std(x) == pytest.approx(1.0, abs=0.02)
        lag = round(1 / (2 * math.pi * bw) / h)                  # one correlation time
        assert np.corrcoef(x[:-lag], x[lag:])[0, 1] == pytest.approx(math.exp(-1), abs=0.02)


def test_band_limited_response_statistics_do_not_depend_on_dt(study):
    pair, op = study
    sc = Scenario(random_error=True)
    a = simulate(pair, op, sc, duration=0.5)
    b = simulate(pair, op, sc, duration=0.5, dt=a.dt / 2)
    ratio = b.acceleration["pinion_y"].std() / a.acceleration["pinion_y"].std()
    assert abs(ratio - 1) < 0.05                                  # measured 0.7 %


def test_step_noise_response_depends_on_dt(study):
    """The seeds' per-step white noise: halving dt halves its spectral density."""
    pair, op = study
    sc = Scenario(random_error=True, noise_model="step")
    a = simulate(pair, op, sc, duration=0.5)
    b = simulate(pair, op, sc, duration=0.5, dt=a.dt / 2)
    ratio = b.acceleration["pinion_y"].std() / a.acceleration["pinion_y"].std()
    assert ratio < 0.92                                           # measured 0.87


def test_te_noise_size(study):
    pair, op = study
    det = simulate(pair, op, duration=0.2)
    r = simulate(pair, op, Scenario(random_error=True, te_noise_std=3e-6), duration=0.2)
    assert np.std(r.te - det.te) == pytest.approx(3e-6, rel=0.05)


def test_random_error_raises_every_acceleration_and_random_friction_raises_further(study):
    """Seeds' Tables 3 and 5, in direction."""
    pair, op = study
    det = simulate(pair, op, duration=0.5)
    err = simulate(pair, op, Scenario(random_error=True), duration=0.5)
    both = simulate(pair, op, Scenario(random_error=True, random_friction=True), duration=0.5)
    for c in det.acceleration:
        assert err.acceleration[c].std() > 1.05 * det.acceleration[c].std(), c
        # along the LOA and in rotation random friction moves one realisation's std by less than its
        # noise, either way (measured within ±0.1 % over seeds 0-5, with either bit generator)
        assert both.acceleration[c].std() >= (1 - 2e-3) * err.acceleration[c].std(), c
    for c in ("pinion_x", "gear_x"):                              # friction acts off the LOA
        assert both.acceleration[c].std() > 1.05 * err.acceleration[c].std()


def test_friction_coefficient_is_never_negative(study):
    pair, op = study
    r = simulate(pair, op, Scenario(random_friction=True, mu_std=0.2), duration=0.05)
    assert r.mu.min() == 0.0 and np.mean(r.mu == 0) > 0.1         # clipped, not negative
    r = simulate(pair, op, Scenario(random_friction=True), duration=0.2)
    assert r.mu.min() >= 0 and r.mu.std() == pytest.approx(0.05, rel=0.1)
    assert np.all(simulate(pair, op, duration=0.01).mu == 0.109)


def test_contact_noise_acts_only_through_friction_arms(study):
    pair, op = study
    base = dict(random_friction=True, mu_std=0.0, mu_mean=0.0)
    a = simulate(pair, op, Scenario(contact_noise_std=0.0, **base), duration=0.01)
    b = simulate(pair, op, Scenario(contact_noise_std=2e-3, **base), duration=0.01)
    assert np.array_equal(a.acceleration.array, b.acceleration.array)
    c = simulate(pair, op, Scenario(random_friction=True, mu_std=0.0, contact_noise_std=2e-3), duration=0.01)
    assert not np.array_equal(a.acceleration.array, c.acceleration.array)


def test_friction_noise_can_follow_the_te_noise(study):
    pair, op = study
    det = simulate(pair, op, duration=0.1)
    r = simulate(pair, op, Scenario(random_error=True, random_friction=True, friction_correlation=1.0,
                                    mu_std=0.01), duration=0.1)
    assert np.corrcoef(r.mu, r.te - det.te)[0, 1] > 0.999


def test_toggling_friction_randomness_keeps_the_te_realisation(study):
    pair, op = study
    a = simulate(pair, op, Scenario(random_error=True), duration=0.02)
    b = simulate(pair, op, Scenario(random_error=True, random_friction=True), duration=0.02)
    assert np.array_equal(a.te, b.te)


def test_iso1328_grade6_seed_pinion_by_hand():
    m, d = 7.0, 231.0
    tol = iso1328_tolerances(0.007, 0.231, 6)
    assert tol.single_pitch == pytest.approx(math.sqrt(2) * (0.3 * (m + 0.4 * math.sqrt(d)) + 4) * 1e-6)
    assert tol.single_pitch == pytest.approx(11.2e-6, abs=0.1e-6)
    assert 16e-6 < tol.profile_total < 18e-6
    assert iso1328_tolerances(0.007, 0.231, 7).single_pitch == pytest.approx(math.sqrt(2) * tol.single_pitch)
    with pytest.raises(ValueError, match="grade"):
        iso1328_tolerances(0.007, 0.231, 13)


def test_tooth_errors_lie_within_their_grade_and_close_around_the_gear(study):
    pair, _ = study
    e = tooth_errors(pair, 6, np.random.default_rng(3))
    tol = iso1328_tolerances(pair.module, 2 * pair.pitch_radius.pinion, 6)
    pitches = np.diff(np.r_[e.pinion_position, e.pinion_position[0]])
    assert np.all(np.abs(pitches) <= 2 * tol.single_pitch + 1e-12)
    assert np.all(np.abs(e.pinion_slope) <= tol.profile_slope)
    assert abs(e.pinion_position.mean()) < 1e-15 and len(e.gear_position) == 26


def test_per_tooth_te_repeats_when_the_same_teeth_meet_again(study):
    pair, op = study
    errors = tooth_errors(pair, 6, np.random.default_rng(0))
    t_m = 1 / pair.mesh_frequency(op)
    t = np.linspace(0, 5 * t_m, 200) + 0.3 * t_m
    hunt = math.lcm(pair.pinion.teeth, pair.gear.teeth) * t_m
    table = mesh_table(pair)
    e0, e1 = (_per_tooth_te(pair, op, table, t + s, errors) for s in (0.0, hunt))
    assert np.allclose(e0, e1, atol=1e-12)
    assert not np.allclose(e0, _per_tooth_te(pair, op, table, t + pair.pinion.teeth * t_m, errors))


def _shaft_sidebands(response, quantity, kind):
    return {p.label.split(" ", 1)[1] for p in psd(response, quantity, kind).peaks(harmonics=(1,))
            if "f_pinion" in p.label or "f_gear" in p.label}


def test_per_tooth_errors_put_shaft_order_sidebands_about_the_mesh_frequency(study):
    pair, op = study
    det = simulate(pair, op, duration=1.0)
    teeth = simulate(pair, op, Scenario(random_error=True, noise_model="per-tooth"), duration=1.0)
    first = {"− 1×f_pinion", "− 1×f_gear", "+ 1×f_pinion", "+ 1×f_gear"}   # 1100 ± 33.3, ± 42.3 Hz
    for quantity, kind in (("dte", "displacement"), ("pinion_theta", "acceleration")):
        assert _shaft_sidebands(det, quantity, kind) == set()
        assert first <= _shaft_sidebands(teeth, quantity, kind)


@pytest.mark.parametrize("kwargs,field", [
    ({"noise_model": "pink"}, "noise_model"), ({"seed": -1}, "seed"), ({"seed": 1.5}, "seed"),
    ({"friction_correlation": 2.0}, "friction_correlation"), ({"noise_bandwidth": 0.0}, "noise_bandwidth"),
    ({"random_error": "yes"}, "random_error"), ({"mu_std": -0.01}, "mu_std"),
    ({"contact_noise_std": 1.0}, "contact_noise_std"), ({"te_noise_std": float("nan")}, "te_noise_std"),
    ({"accuracy_grade": 0}, "accuracy_grade"),
])
def test_scenario_rejects(kwargs, field):
    with pytest.raises((ValueError, TypeError), match=rf"Scenario\.{field}"):
        Scenario(**kwargs)


def test_an_ensembles_realisation_is_simulates_run_of_its_seed_to_the_bit(study):
    """monte_carlo keeps only each realisation's six acceleration stds, without its samples: they
    are those of simulate's response for that realisation's seed, bit for bit, for every noise model."""
    pair, op = study
    scenarios = [Scenario(random_error=True, random_friction=True, seed=2),
                 Scenario(random_error=True, noise_model="step", seed=2),
                 Scenario(random_error=True, noise_model="per-tooth", seed=2)]
    mc = monte_carlo(pair, op, scenarios, n=2, duration=0.03, workers=1)
    for k, scenario in enumerate(scenarios):
        for i, seed in enumerate(mc.seeds):
            r = simulate(pair, op, dataclasses.replace(scenario, seed=seed), duration=0.03)
            assert np.array_equal(mc.samples[k, i], r.acceleration_std), (scenario.noise_model, seed)


def test_an_ensembles_statistics_are_those_of_numpys_normals_within_monte_carlo_noise(study, monkeypatch):
    """The processes in time draw their normals by the compiled ziggurat from the PCG64 streams'
    words; before, by numpy's ``standard_normal`` from the same streams. Two independent ensembles,
    one each way, give the same statistics within Monte Carlo noise: the mean and the spread over
    the realisations of each acceleration std within four standard errors of the difference (about
    0.5 % of the mean: a 2 % change fails it; measured |z| < 1 for the six)."""
    pair, op = study
    scenario = Scenario(random_error=True, random_friction=True, seed=11)
    n = 60
    fast = monte_carlo(pair, op, scenario, n=n, duration=0.1, workers=1).samples[0]
    monkeypatch.setattr(excitation, "_normals", lambda rng, size, out=None: rng.standard_normal(size, out=out))
    numpy_ = monte_carlo(pair, op, dataclasses.replace(scenario, seed=12), n=n, duration=0.1, workers=1).samples[0]
    assert not np.any(np.isin(fast, numpy_))                      # two different ensembles
    z_mean = (fast.mean(axis=0) - numpy_.mean(axis=0)) / np.sqrt((fast.var(axis=0, ddof=1)
                                                                  + numpy_.var(axis=0, ddof=1)) / n)
    sd_fast, sd_numpy = fast.std(axis=0, ddof=1), numpy_.std(axis=0, ddof=1)   # a std's standard error: sd / sqrt(2 (n − 1))
    z_spread = (sd_fast - sd_numpy) / np.sqrt((sd_fast ** 2 + sd_numpy ** 2) / (2 * (n - 1)))
    assert np.all(np.abs(z_mean) < 4), z_mean
    assert np.all(np.abs(z_spread) < 4), z_spread


def test_the_compiled_ziggurat_draws_standard_normals_whatever_the_words_chunks():
    """Two million draws: mean, variance, the tail past the ziggurat's last layer and the whole
    distribution (Kolmogorov–Smirnov) those of N(0, 1) within their sampling noise; and a draw split
    where the words run out continues as one (the unfinished normal begun again)."""
    from scipy import stats

    n = 2_000_000
    x = excitation._normals(np.random.default_rng(0), n)
    assert abs(x.mean()) < 5 / math.sqrt(n) and abs(x.var() - 1) < 5 * math.sqrt(2 / n)
    tail = 2 * stats.norm.sf(excitation.ZIGGURAT_R)              # 2.6e-4: the exponential tail's samples
    assert abs(np.mean(np.abs(x) > excitation.ZIGGURAT_R) - tail) < 5 * math.sqrt(tail / n)
    assert stats.kstest(x, "norm").pvalue > 1e-3
    words = np.random.default_rng(1).bit_generator.random_raw(3000)
    tables = excitation._ziggurat()
    whole, split = np.empty(2000), np.empty(2000)
    assert ziggurat_normals(words, *tables, whole)[0] == 2000
    filled, used = ziggurat_normals(words[:1000], *tables, split)
    assert filled < 1000
    assert ziggurat_normals(words[used:], *tables, split[filled:])[0] == 2000 - filled
    assert np.array_equal(whole, split)
