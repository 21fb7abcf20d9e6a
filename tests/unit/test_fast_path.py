"""The kernel's tabulated path against its reference path, and the periodic start.

The tabulated path (mesh geometry computed once per mesh period) must give the reference
path's results (geometry worked out at every stage) to rounding, for every option the model
has; the periodic start must be the state a long transient settles on, and must say so when
there is none to start on.
"""

import dataclasses
import math

import numpy as np
import pytest
from scipy import stats

import gearlab
from gearlab import Operating, Scenario, presets, simulate
from gearlab.model import COORDINATES
from gearlab.montecarlo import _estimate

STUDY, UNITY = presets.study_pair(), presets.PRESETS["unity"][0]()
RELIEVED = gearlab.design_tip_relief(STUDY, 500.0)

OPTIONS = {
    "linear": (STUDY, 2000.0, Scenario(tooth_separation=False)),
    "default": (STUDY, 2000.0, Scenario()),
    "separating at 5000 rpm": (STUDY, 5000.0, Scenario()),
    "random error and friction": (STUDY, 2000.0, Scenario(random_error=True, random_friction=True, seed=3)),
    "per-step noise": (STUDY, 2000.0, Scenario(random_error=True, random_friction=True, noise_model="step", seed=4)),
    "tooth pairs, per-tooth errors, random waviness, tanh friction":
        (STUDY, 3000.0, Scenario(mesh_model="tooth-pair", random_error=True, noise_model="per-tooth",
                                 waviness="random", sliding_velocity_scale=0.5, seed=5)),
    "periodic waviness on both gears": (UNITY, 1500.0, Scenario(mesh_model="tooth-pair", waviness="periodic",
                                                               waviness_gear=0.5e-6)),
    "backlash, rattling": (STUDY, 6300.0, Scenario(backlash=2e-6, te_amplitude=20e-6)),
    "tip relief": (RELIEVED, 4000.0, Scenario(mesh_model="tooth-pair")),
}


@pytest.mark.parametrize("case", sorted(OPTIONS))
def test_the_tabulated_path_is_the_reference_path_to_rounding(case):
    """To rounding: within 1e-8 of each quantity's largest value over 800 steps, or, where the
    model itself amplifies rounding, within 100 times what a one-ulp change of the torque makes
    of the reference run (random error and friction part the teeth 7 % of the time there, and
    two runs a rounding apart separate tenfold every ~100 steps: 1e-14 to 1e-9 over 800)."""
    pair, rpm, scenario = OPTIONS[case]
    op = Operating(rpm, 500.0)
    fast = simulate(pair, op, scenario, duration=0.01, transient=0.005)
    reference = simulate(pair, op, scenario, duration=0.01, transient=0.005, tabulate=False)
    nudged = simulate(pair, Operating(rpm, np.nextafter(500.0, np.inf)), scenario, duration=0.01, transient=0.005,
                      tabulate=False)
    for name in ("displacement", "velocity", "acceleration"):
        a, b = getattr(fast, name).array, getattr(reference, name).array
        rounding = np.abs(getattr(nudged, name).array - b).max()
        assert np.abs(a - b).max() <= max(1e-8 * np.abs(b).max(), 100 * rounding), name
    scale = np.abs(reference.mesh_force).max()
    for name in ("mesh_force", "pair_loads"):
        a, b = getattr(fast, name), getattr(reference, name)
        rounding = np.abs(getattr(nudged, name) - b).max()
        assert np.abs(a - b).max() <= max(1e-8 * scale, 100 * rounding), name


def test_a_step_that_does_not_divide_the_mesh_period_takes_the_reference_path():
    op = presets.study_operating()
    dt = 1.9e-5                                              # not a divisor of T_m = 1/1100 s
    fast = simulate(STUDY, op, duration=0.005, dt=dt)
    reference = simulate(STUDY, op, duration=0.005, dt=dt, tabulate=False)
    assert np.array_equal(fast.displacement.array, reference.displacement.array)
    assert "does not divide the mesh period" in fast.start


def _last_period(response, periods, back=0):
    """The last whole mesh period of samples of a response (``back`` periods earlier)."""
    start = ((len(response.t) - 1) // periods - 1 - back) * periods   # t[0] is a period start
    return response.displacement.array[start:start + periods]


@pytest.mark.parametrize("pair,rpm,scenario", [
    (STUDY, 2000.0, Scenario(tooth_separation=False)),
    (STUDY, 2000.0, Scenario()),
    (UNITY, 1500.0, Scenario(mesh_model="tooth-pair", waviness="periodic")),
    (STUDY, 4000.0, Scenario(te_amplitude=20e-6)),                 # 26 % of the time apart
], ids=["linear", "default", "periodic waviness", "teeth separating"])
def test_the_periodic_start_is_where_a_long_transient_ends(pair, rpm, scenario):
    op = Operating(rpm, 500.0)
    r = simulate(pair, op, scenario, duration=0.01)
    assert r.transient == 0.0 and r.t[0] == 0.0 and r.start.startswith("on its periodic steady state")
    n = round(r.sample_rate / r.mesh_frequency)
    last = _last_period(simulate(pair, op, scenario, duration=0.02, transient=2.0), n)
    first = r.displacement.array[:n]
    assert np.abs(first - last).max() <= 1e-6 * np.abs(last).max()
    if scenario.tooth_separation and scenario.te_amplitude > 10e-6:
        assert r.contact_fractions["separated"] > 0.1             # the nonlinear case is nonlinear


def test_the_rigid_rotation_is_left_as_the_start_had_it():
    """Θ = I_p θ_p + I_g r θ_g is conserved by the equations; the shooting does not move it."""
    r = simulate(STUDY, presets.study_operating(), duration=0.005)
    rb = STUDY.base_radius
    theta = r.displacement.array[:, [2, 5]] @ [STUDY.pinion.inertia, STUDY.gear.inertia * rb.pinion / rb.gear]
    assert np.abs(theta).max() < 1e-12 * np.abs(r.displacement.array[:, 2]).max()


@pytest.mark.parametrize("changes,reason", [
    (dict(random_error=True, noise_model="per-tooth"), "per-tooth errors"),
    (dict(mesh_model="tooth-pair", waviness="random"), "random waviness"),
], ids=["per-tooth errors", "random waviness"])
def test_an_excitation_that_does_not_repeat_every_mesh_period_falls_back_and_says_why(changes, reason):
    r = simulate(STUDY, presets.study_operating(), Scenario(**changes), duration=0.005)
    assert r.transient > 0 and r.t[0] == pytest.approx(r.transient)
    assert "transient" in r.start and reason in r.start


@pytest.mark.parametrize("rpm,says", [(3000.0, "no periodic orbit"), (4500.0, "unstable")])
def test_a_response_without_a_stable_periodic_orbit_falls_back_to_a_transient(rpm, says):
    """A 20 µm TE makes the seed pair's teeth separate and its response not repeat (over the last
    ten mesh periods of a long run, each differs from the one before by up to two thirds of the
    swing, by a fifth or more in the median): the shooting must not claim an orbit."""
    op, sc = Operating(rpm, 500.0), Scenario(te_amplitude=20e-6)
    r = simulate(STUDY, op, sc, duration=0.01)
    assert "transient" in r.start and says in r.start
    long = simulate(STUDY, op, sc, duration=0.05, transient=1.0)
    n = round(long.sample_rate / long.mesh_frequency)
    periods = [_last_period(long, n, back=k) for k in range(11)]
    changes = [np.abs(a - b)[:, 1].max() for a, b in zip(periods, periods[1:])]
    assert np.median(changes) > 0.1 * np.ptp(long.displacement["pinion_y"])


def test_a_random_run_settles_its_noise_after_the_periodic_start_and_keeps_its_statistics():
    """Same seeds: the standard deviations from the periodic start agree with those after the full
    transient of before within three standard errors of their difference (the records are different
    stretches of each seed's noise, so the two ensembles are nearly independent; 'each mean inside
    the other's 95 % interval' would fail by chance for one coordinate in six or so)."""
    sc = Scenario(random_error=True, random_friction=True)
    op = presets.study_operating()
    new = gearlab.monte_carlo(STUDY, op, sc, n=24, duration=0.1, workers=1)
    old = np.array([[gearlab.std_table(simulate(STUDY, op, dataclasses.replace(sc, seed=seed), duration=0.1,
                                                 transient=0.0927))[c] for c in COORDINATES]
                    for seed in new.seeds])
    r = simulate(STUDY, op, sc, duration=0.005)
    assert r.start.startswith("on its periodic steady state") and "settle" in r.start and r.transient > 0
    for i, coordinate in enumerate(COORDINATES):
        a, b = new.std(coordinate), _estimate(old[:, i])
        se = [(e.high - e.low) / (2 * stats.t.ppf(0.975, len(new.seeds) - 1)) for e in (a, b)]
        assert abs(a.mean - b.mean) < 3 * math.hypot(*se), coordinate


def test_a_saved_response_keeps_how_it_started(tmp_path):
    r = simulate(STUDY, presets.study_operating(), duration=0.005)
    r.save(tmp_path / "r.npz")
    assert gearlab.load_response(tmp_path / "r.npz").start == r.start


def test_a_continued_sweep_of_the_linear_model_is_the_independent_runs():
    """Continuation starts each point's Newton from the previous point's final state; with one
    periodic orbit per speed it must land on the same orbit as a run from rest."""
    sc, speeds = Scenario(tooth_separation=False), [3000.0, 3200.0]
    up = gearlab.speed_sweep(STUDY, 500.0, speeds, sc, duration=0.01, direction="up")
    alone = gearlab.speed_sweep(STUDY, 500.0, speeds, sc, duration=0.01, workers=1)
    assert up.rms_dte == pytest.approx(alone.rms_dte, rel=1e-9)
