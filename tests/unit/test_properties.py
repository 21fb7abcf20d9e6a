"""Property-based tests: any values of any type, through the API, the command line and the
widget-facing parameter path, either run or raise the documented error; a run is never a hang,
a crash or a non-finite answer.

Bounded by default (tests/conftest.py); ``HYPOTHESIS_PROFILE=long make test`` runs 500 examples
of each. A 200-example run found that the largest valid seeds were refused (fixed).
"""

import contextlib
import dataclasses
import functools
import io
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from traitlets import TraitError

from gearlab import Gear, Operating, Scenario, presets, simulate
from gearlab.cli import main as cli
from gearlab.params import MODELS, NOISE_MODELS, PHASE_DISTRIBUTIONS, WAVINESS
from gearlab.plot import Panel
from gearlab.ui import Dashboard, NoiseDashboard, NoiseSettings, Settings

ANYTHING = st.one_of(st.none(), st.booleans(), st.integers(-10**12, 10**12), st.text(max_size=5),
                     st.floats(allow_nan=True, allow_infinity=True), st.lists(st.integers(), max_size=2))
DOCUMENTED = (ValueError, TypeError)
@given(field=st.sampled_from([f.name for f in dataclasses.fields(Gear)]), value=ANYTHING)
def test_any_gear_field_value_is_accepted_or_refused_clearly(field, value):
    good = dataclasses.asdict(presets.study_pair().pinion)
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
       separation=st.booleans(), seed=st.integers(0, 2**63 - 1), preset=st.sampled_from(["study", "unity"]),
       mesh_model=st.sampled_from(MODELS), waviness=st.sampled_from(WAVINESS),
       phases=st.sampled_from(PHASE_DISTRIBUTIONS), h=st.floats(0, 1e-4), kappa=st.floats(1, 1e7),
       v0=st.floats(0, 100))
def test_any_valid_run_is_finite_or_refused(speed, torque, random_error, random_friction, model, te,
                                           amplitude, mu, mu_std, separation, seed, preset, mesh_model,
                                           waviness, phases, h, kappa, v0):
    """Speeds from 50 rpm: below that the 20-mesh-period transient alone is tens of seconds
    of simulated time, valid but too slow for the default suite."""
    pair = presets.PRESETS[preset][0]()
    sc = Scenario(random_error=random_error, random_friction=random_friction, noise_model=model,
                  te_noise_std=te, te_amplitude=amplitude, mu_mean=mu, mu_std=mu_std,
                  tooth_separation=separation, seed=seed, mesh_model=mesh_model, waviness=waviness,
                  waviness_distribution=phases, waviness_pinion=h, waviness_gear=h / 2,
                  waviness_wavenumber=kappa, sliding_velocity_scale=v0)
    # a few mesh periods, whatever the speed
    duration = min(0.02, 20 * 60 / (speed * pair.pinion.teeth))
    try:
        r = simulate(pair, Operating(speed, torque), sc, duration=duration)
    except ValueError as exc:                 # refused up front, naming the parameter
        assert str(exc)
        return                                # (a FloatingPointError, a run that blew up, fails the test)
    assert np.all(np.isfinite(r.acceleration.array)) and np.all(np.isfinite(r.mesh_force))
    assert r.mesh_force.min() >= 0 or not separation
    assert np.all(np.isfinite(r.pair_loads)) and (r.pair_loads.min() >= 0 or not separation)


@given(duration=ANYTHING, dt=ANYTHING)
def test_simulate_arguments_of_any_type(duration, dt):
    try:
        simulate(presets.study_pair(), presets.study_operating(), duration=duration, dt=dt)
    except DOCUMENTED as exc:
        assert "simulate" in str(exc)


# -- the command line -------------------------------------------------------------------------
TEXT_VALUES = st.one_of(st.sampled_from(["nan", "inf", "-inf", "-1", "0", "1e300", "1e-300", "", "abc", "3",
                                         "true", "0x10", "1_000", "--", "🙂"]),
                        st.floats(allow_nan=True, allow_infinity=True).map(repr), st.text(max_size=6))
FLAGS = ["--speed", "--torque", "--dt", "--preset", "--seed", "--te-noise-std", "--noise-model", "--mu-mean",
         "--mu-std", "--accuracy-grade", "--mesh-model", "--waviness", "--waviness-pinion", "--waviness-wavenumber",
         "--waviness-distribution", "--sliding-velocity-scale", "--noise-bandwidth", "--stiffness", "--te"]


@given(args=st.lists(st.tuples(st.sampled_from(FLAGS), TEXT_VALUES), max_size=4),
       command=st.sampled_from(["simulate", "noise"]))
def test_any_command_line_runs_or_exits_2_with_one_line(args, command):
    """Whatever flags and values: exit 0, or exit 2 with one line on stderr; never a traceback."""
    argv = [command, *[x for pair in args for x in pair], "--duration", "0.01"]
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli(argv)
        except SystemExit as exc:             # argparse's own refusal of a flag or a choice
            code = exc.code
    assert code in (0, 2), (argv, err.getvalue())
    if code == 2:                             # ours: one line; argparse's: usage and one error line
        assert "Traceback" not in err.getvalue() and "error:" in err.getvalue()


# -- the widget-facing parameter path -------------------------------------------------------
@functools.cache
def _dashboards():
    return Dashboard(background=False, duration=0.05), NoiseDashboard(background=False, duration=0.05)


def _finite_marks(dash):
    panels = [p for p in vars(dash).values() if isinstance(p, Panel)]
    assert panels
    for panel in panels:
        for m in panel.figure.marks:
            for trait in ("x", "y"):
                v = np.asarray(getattr(m, trait))
                if v.size and np.issubdtype(v.dtype, np.number):
                    assert np.all(np.isfinite(v)), (panel.view.title, trait)


@given(which=st.sampled_from([0, 1]), data=st.data())
def test_any_value_a_page_could_send_is_clamped_refused_or_run(which, data):
    """A value of any type on any control: the widget refuses it (TraitError, the state stays),
    or clamps it and the dashboard runs; it never raises otherwise, and never draws NaN."""
    dash = _dashboards()[which]
    name = data.draw(st.sampled_from(sorted(dash.controls)))
    value = data.draw(st.one_of(ANYTHING, st.floats(-1e12, 1e12)))
    before = dash.controls[name].value
    try:
        dash.controls[name].value = value
    except (TraitError, TypeError, ValueError):
        assert dash.controls[name].value == before or (isinstance(before, float) and math.isnan(before))
    message = dash.message.value
    assert "⚠" in message or message.startswith(f"{dash.settings.preset} pair"), message
    _finite_marks(dash)
    dash.set(**vars(dash.defaults))              # back to a good state for the next example


@given(cls=st.sampled_from([Settings, NoiseSettings]), data=st.data())
def test_any_settings_give_parameters_or_a_clear_error(cls, data):
    names = [f.name for f in dataclasses.fields(cls)]
    changes = data.draw(st.dictionaries(st.sampled_from(names), ANYTHING, max_size=3))
    try:
        settings = cls(**changes)
        pair, op, scenario, duration = settings.parameters()
    except (ValueError, TypeError) as exc:
        assert str(exc)
    else:
        assert isinstance(scenario, Scenario)


@pytest.mark.parametrize("speed,torque,changes", [
    (1e5, 2340.7, {}),                                      # the fastest valid speed
    (2000.0, 0.0, {}),                                      # no load at all
    (2000.0, 1e-6, {"tooth_separation": True}),             # a tiny load: the teeth rattle
    (2000.0, 2340.7, {"random_error": True, "te_noise_std": 1e-3}),          # huge noise
    (2000.0, 2340.7, {"random_friction": True, "mu_std": 1.0, "mu_mean": 1.0}),
    (2000.0, 2340.7, {"mesh_model": "tooth-pair", "waviness": "random", "waviness_pinion": 1e-4}),
    (1.0, 2340.7, {}),                                      # so slow the transient is long
])
def test_extreme_but_valid_values_give_a_result_or_a_clear_refusal(speed, torque, changes):
    try:
        r = simulate(presets.study_pair(), Operating(speed, torque), Scenario(**changes), duration=0.01)
    except ValueError as exc:
        assert "simulate" in str(exc) and ("limit" in str(exc) or "range" in str(exc))
        return
    assert np.all(np.isfinite(r.acceleration.array)) and np.all(np.isfinite(r.dte))
