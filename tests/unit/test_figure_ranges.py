"""A figure's axes contain its data, its legend covers none of it, and a baseline drawn under a
run shares its window (issue 28, items 7 and 10)."""

import numpy as np
import pytest

import gearlab
from gearlab import Operating, Scenario, presets
from gearlab.acoustics import sound_pressure_levels
from gearlab.plot import views


@pytest.fixture(scope="module")
def fast_random():
    """The explorer's unity pair at 9000 rpm with random error, whose trace ran past its axis."""
    pair = presets.unity_pair()
    return gearlab.simulate(pair, Operating(9000.0, presets.unity_operating().torque), Scenario(random_error=True),
                            duration=0.1)


def _data(view):
    return np.concatenate([s.y for s in view.series if s.kind in ("line", "points")])


def _legend_band(view):
    """The share of the y axis above every line and point (in decades for a log axis)."""
    lo, hi = view.ylim
    top = float(np.max(np.concatenate([s.y for s in view.series if s.kind in ("line", "points", "text")])))
    if view.log_y:
        lo, hi, top = np.log10([lo, hi, top])
    return (hi - top) / (hi - lo)


@pytest.mark.parametrize("periods", [10, None])
def test_the_trace_axis_contains_its_data(fast_random, periods):
    view = views.trace(fast_random, "y", periods)
    y = _data(view)
    assert view.ylim is not None and view.ylim[0] < y.min() and y.max() < view.ylim[1]


def test_an_interactive_panel_sets_its_axis_to_contain_the_data(fast_random):
    from gearlab.plot import Panel
    panel = Panel()
    quiet = gearlab.simulate(fast_random.pair, fast_random.operating, duration=0.1)
    for response in (quiet, fast_random):                     # a larger run after a smaller one
        view = views.trace(response, "y")
        panel.show(view)
        y = _data(view)
        assert panel.y_axis.scale.min < y.min() and y.max() < panel.y_axis.scale.max
    panel.close()


def test_legends_sit_above_the_data(fast_random):
    """Lesson 03's trace, lesson 06's sideband marks, lesson 09's SPL marks: a band at the top of
    each axis, as tall as its legend, holds no data."""
    pair, op = presets.study_pair(), presets.study_operating()
    teeth = gearlab.simulate(pair, op, Scenario(random_error=True, noise_model="per-tooth"), duration=1.0)
    spectrum = views.spectrum(gearlab.psd(teeth, "pinion_y"))
    assert "sidebands (shaft orders)" in [s.label for s in spectrum.series]
    unity = gearlab.simulate(presets.unity_pair(), presets.unity_operating(), presets.noise_scenario(), duration=0.05)
    for view, entries in ((views.trace(fast_random), 2), (spectrum, 2), (views.sound(sound_pressure_levels(unity)), 2)):
        assert _legend_band(view) >= 0.05 + 0.1 * entries - 1e-9, view.title


def test_a_baseline_of_pair_loads_shares_the_run_s_window():
    """Lesson 09: the smooth flanks start on their periodic state, the wavy run after a transient;
    both are drawn over the same whole mesh periods, in phase."""
    pair, op = presets.unity_pair(), presets.unity_operating()
    smooth = gearlab.simulate(pair, op, presets.noise_scenario(), duration=0.05)
    wavy = gearlab.simulate(pair, op, presets.noise_scenario(waviness="random", waviness_pinion=2e-6), duration=0.05)
    assert smooth.t[0] != wavy.t[0]
    a, b = views.pair_loads(wavy, periods=3), views.pair_loads(smooth, periods=3)
    assert a.xlim == b.xlim == (0.0, 3.0)
    for view in (a, b):
        total = view.series[-1]
        assert total.x.min() == pytest.approx(0.0, abs=1e-6) and total.x.max() == pytest.approx(3.0, abs=1e-6)
    # in phase: the smooth total repeats every mesh period, and the wavy one follows it
    ta, tb = a.series[-1], b.series[-1]
    common = np.linspace(0.05, 2.95, 200)
    smooth_load, wavy_load = np.interp(common, tb.x, tb.y), np.interp(common, ta.x, ta.y)
    assert np.corrcoef(smooth_load, wavy_load)[0, 1] > 0.5
