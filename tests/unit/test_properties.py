"""Property-based tests: any values of any type either run or raise the documented error;
a run is never a hang, a crash or a non-finite answer.

Bounded by default (tests/conftest.py); ``HYPOTHESIS_PROFILE=long make test`` runs 500 examples
of each. A 200-example run found that the largest valid seeds were refused (fixed).
"""

import dataclasses
import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from gearlab import Gear, Operating, Scenario, presets, simulate
from gearlab.params import NOISE_MODELS

ANYTHING = st.one_of(st.none(), st.booleans(), st.integers(-10**12, 10**12), st.text(max_size=5),
                     st.floats(allow_nan=True, allow_infinity=True), st.lists(st.integers(), max_size=2))
DOCUMENTED = (ValueError, TypeError)
@given(field=st.sampled_from([f.name for f in dataclasses.fields(Gear)]), value=ANYTHING)
def test_any_gear_field_value_is_accepted_or_refused_clearly(field, value):
    good = dataclasses.asdict(presets.seed_pair().pinion)
    try:
        Gear(**{**good, field: value})
    except DOCUMENTED as exc:
        assert f"Gear.{field}" in str(exc)


@given(field=st.sampled_from([f.name for f in dataclasses.fields(Scenario)]), value=ANYTHING)
def test_any_scenario_field_value_is_accepted_or_refused_clearly(field, value):
    try:
        Scenario(**{field: value})
    except DOCUMENTED as exc:
        assert f"Scenario.{field}" in str(exc)


@given(speed=st.floats(50.0, 1e4), torque=st.floats(0.0, 1e4), random_error=st.booleans(),
       random_friction=st.booleans(), model=st.sampled_from(NOISE_MODELS), te=st.floats(0, 1e-4),
       amplitude=st.floats(0, 1e-4), mu=st.floats(0, 1), mu_std=st.floats(0, 1),
       separation=st.booleans(), seed=st.integers(0, 2**63 - 1), preset=st.sampled_from(["seed", "unity"]))
def test_any_valid_run_is_finite_or_refused(speed, torque, random_error, random_friction, model, te,
                                           amplitude, mu, mu_std, separation, seed, preset):
    """Speeds from 50 rpm: below that the 20-mesh-period transient alone is tens of seconds
    of simulated time, valid but too slow for the default suite."""
    pair = presets.PRESETS[preset][0]()
    sc = Scenario(random_error=random_error, random_friction=random_friction, noise_model=model,
                  te_noise_std=te, te_amplitude=amplitude, mu_mean=mu, mu_std=mu_std,
                  tooth_separation=separation, seed=seed)
    # a few mesh periods, whatever the speed
    duration = min(0.02, 20 * 60 / (speed * pair.pinion.teeth))
    try:
        r = simulate(pair, Operating(speed, torque), sc, duration=duration)
    except (ValueError, FloatingPointError) as exc:
        assert str(exc)
        return
    assert np.all(np.isfinite(r.acceleration.array)) and np.all(np.isfinite(r.mesh_force))
    assert r.mesh_force.min() >= 0 or not separation


@given(duration=ANYTHING, dt=ANYTHING)
def test_simulate_arguments_of_any_type(duration, dt):
    try:
        simulate(presets.seed_pair(), presets.seed_operating(), duration=duration, dt=dt)
    except DOCUMENTED as exc:
        assert "simulate" in str(exc)
