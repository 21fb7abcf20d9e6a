"""The acceleration statistics converge like the trajectory (issue 28, item 6).

The accelerations jump at every contact change and stiffness jump; the std of point samples
then converges only at first order in dt. The kernel integrates a and a² over every sub-step
(which ends on the jumps) instead, so ``Response.acceleration_std``, ``std_table`` and the
ensembles' tables converge at the integration's fourth order.
"""

from dataclasses import replace

import numpy as np
import pytest

from gearlab import Operating, Scenario, monte_carlo, presets, simulate
from gearlab.meshdata import constant_stiffness
from gearlab.simulate import acceleration_std

STUDY = presets.study_pair()


@pytest.mark.parametrize("mesh_model", ["single-mesh", "tooth-pair"])
def test_the_acceleration_std_converges_at_fourth_order_with_the_teeth_separating(mesh_model):
    """Study pair at 5450 rpm, teeth apart more than half the time: against dt/16, the std at the
    automatic step is within 0.1 % in every coordinate, and along the line of action (y, θ) its
    error falls at order ≥ 3 as dt halves. The samples' std is more than 1 % off at the automatic step."""
    op = Operating(5450.0, 2340.7)
    sc = Scenario(mesh_model=mesh_model)
    periods = 20 / STUDY.mesh_frequency(op)
    d0 = simulate(STUDY, op, sc, duration=periods).dt
    runs = {k: simulate(STUDY, op, sc, duration=periods, dt=d0 / k, transient=0.1) for k in (1, 2, 4, 16)}
    ref = runs[16].acceleration_std
    assert np.mean(runs[16].mesh_force == 0) > 0.5
    error = {k: np.abs(runs[k].acceleration_std / ref - 1) for k in (1, 2, 4)}
    assert np.all(error[1] < 1e-3), error[1]
    along = [1, 2, 4, 5]                                   # y_p, θ_p, y_g, θ_g
    assert np.all(np.log2(error[1][along] / error[2][along]) >= 3), error
    assert np.all(np.log2(error[2][along] / error[4][along]) >= 3), error
    # why: the point samples of the same run lose O(dt) at every jump
    sampled = np.std(runs[1].acceleration.array, axis=0)
    assert np.all(np.abs(sampled[along] / ref[along] - 1) > 0.01)


def test_on_a_smooth_linear_case_it_is_the_samples_std():
    """Constant stiffness, no friction, teeth in contact: nothing jumps, and the time average agrees
    with the std of the samples over whole mesh periods to the integration's own error, which falls
    as dt⁴."""
    op = presets.study_operating()
    sc = Scenario(mu_mean=0.0, tooth_separation=False)
    mesh = constant_stiffness(STUDY, 1.4e9)
    periods = 20 / STUDY.mesh_frequency(op)
    d0 = simulate(STUDY, op, sc, duration=periods, mesh=mesh).dt
    for k, tolerance in ((1, 2e-3), (4, 2e-5)):
        r = simulate(STUDY, op, sc, duration=periods, dt=d0 / k, mesh=mesh)
        sampled = np.std(r.acceleration.array[:-1], axis=0)     # whole periods: the last sample is the first's
        moving = sampled > 1e-6 * sampled.max()                  # (no friction: nothing drives x)
        assert np.all(moving[[1, 2, 4, 5]])
        assert np.allclose(r.acceleration_std[moving], sampled[moving], rtol=tolerance, atol=0), k
        assert np.all(r.acceleration_std[~moving] <= 1e-6 * sampled.max())


def test_the_ensemble_and_the_lean_path_keep_the_time_averaged_std():
    """``simulate.acceleration_std`` (what a realisation of an ensemble keeps, bit for bit) and
    ``monte_carlo`` give the response's own time-averaged std, with the teeth separating."""
    op = Operating(5450.0, 2340.7)
    sc = Scenario(random_error=True, seed=3)
    r = simulate(STUDY, op, sc, duration=0.01)
    assert np.mean(r.mesh_force == 0) > 0.1
    assert np.array_equal(acceleration_std(STUDY, op, sc, 0.01), r.acceleration_std)
    mc = monte_carlo(STUDY, op, sc, n=2, duration=0.01, workers=1)
    own = simulate(STUDY, op, replace(sc, seed=mc.seeds[0]), duration=0.01).acceleration_std
    assert np.allclose(mc.samples[0, 0], own, rtol=1e-12, atol=0)
