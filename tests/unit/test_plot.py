"""The plotting layer: every result type draws itself as a static matplotlib figure with SI
units on every axis, and as interactive bqplot panels holding current and baseline marks."""

import matplotlib
import numpy as np
import pytest

import gearlab
from gearlab import Scenario, presets
from gearlab.acoustics import noise_sweep, sound_pressure_levels
from gearlab.plot import Panel, plot, views, views_of
from gearlab.sweep import speed_sweep

matplotlib.use("Agg")
UNIT = r"\((?:[^()]|\([^()]*\))+\)"        # "(m/s²)", "((m/s²)²/Hz)", "(1)"


@pytest.fixture(scope="module")
def results():
    pair, op = presets.study_pair(), presets.study_operating()
    unity, uop = presets.unity_pair(), presets.unity_operating()
    r = gearlab.simulate(pair, op, Scenario(random_error=True, noise_model="per-tooth"), duration=0.25)
    w = gearlab.simulate(unity, uop, presets.noise_scenario(waviness="random"), duration=0.05)
    return {
        "Response": r,
        "Spectrum": gearlab.psd(r, "pinion_y"),
        "SoundLevels": sound_pressure_levels(w),
        "NoiseSweep": noise_sweep(unity, uop, presets.noise_scenario(), "torque", [22.6, 45.2], workers=1),
        "SpeedSweep": speed_sweep(pair, op.torque, [1000, 2000, 3000], workers=1, duration=0.02),
        "MonteCarloResult": gearlab.monte_carlo(pair, op, [Scenario(), Scenario(random_error=True)], n=4,
                                                duration=0.02, workers=1),
        "MeshTable": r.mesh,
        "MeshStiffness": gearlab.mesh_stiffness(pair),
    }


KINDS = ["Response", "Spectrum", "SoundLevels", "NoiseSweep", "SpeedSweep", "MonteCarloResult", "MeshTable",
         "MeshStiffness"]


@pytest.mark.parametrize("kind", KINDS)
def test_every_result_draws_a_static_figure_with_units_on_every_axis(results, kind):
    import re
    fig = results[kind].figure()
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert axes
    for ax in axes:
        for label in (ax.get_xlabel(), ax.get_ylabel()):
            assert re.search(UNIT + "$", label), f"{kind}: axis label {label!r} has no unit"
        assert ax.get_title() and (ax.lines or ax.collections)
        drawn = [line.get_ydata() for line in ax.lines if len(line.get_xdata()) > 2]
        assert all(np.all(np.isfinite(y)) for y in drawn)


def test_the_static_spectrum_marks_the_mesh_harmonics_and_sidebands(results):
    spec = results["Spectrum"]
    ax = spec.figure().axes[0]
    assert ax.get_yscale() == "log"
    vertical = sorted({round(line.get_xdata()[0], 6) for line in ax.lines if len(line.get_xdata()) == 2
                       and line.get_xdata()[0] == line.get_xdata()[1]})
    assert vertical[:2] == pytest.approx([spec.mesh_frequency, 2 * spec.mesh_frequency])
    assert "sidebands (shaft orders)" in [t.get_text() for t in ax.get_legend().get_texts()]


def test_a_spectrum_ends_at_its_nyquist_frequency_and_marks_only_the_harmonics_below_it():
    """At 35 000 rpm (the explorer's top speed) the output's Nyquist frequency lies between f_m
    and 2 f_m: 2 f_m and 3 f_m are not marked over an empty axis."""
    r = gearlab.simulate(presets.study_pair(), gearlab.Operating(35_000.0, 2340.7), duration=0.02)
    spec = gearlab.psd(r, "pinion_y")
    nyquist = spec.frequency[-1]
    assert spec.mesh_frequency < nyquist < 2 * spec.mesh_frequency
    view = views.spectrum(spec)
    assert view.xlim[1] == pytest.approx(nyquist)
    marked = [x for s in view.series if s.kind == "vline" for x in s.x]
    assert marked == pytest.approx([spec.mesh_frequency])


def test_a_spectrum_shows_three_and_a_half_mesh_harmonics_where_it_reaches_them(results):
    spec = results["Spectrum"]
    assert spec.frequency[-1] > 3.5 * spec.mesh_frequency
    assert views.spectrum(spec).xlim[1] == pytest.approx(3.5 * spec.mesh_frequency)


def test_a_baseline_is_drawn_in_grey_underneath(results):
    r = results["Response"]
    quiet = gearlab.simulate(r.pair, r.operating, duration=0.1)
    ax = r.figure(baseline=quiet).axes[0]
    colours = [matplotlib.colors.to_hex(line.get_color()) for line in ax.lines]
    assert colours[:2] == [views.GREY, views.GREY] and views.COLORS["pinion"] in colours[2:]


def test_views_keep_the_extremes_and_the_point_cap():
    r = gearlab.simulate(presets.study_pair(), presets.study_operating(), duration=0.5)
    v = views.trace(r, "y", periods=None)
    a = r.acceleration["pinion_y"]
    pinion = v.series[0]
    assert len(pinion.x) <= views.POINTS and pinion.y.max() == a.max() and pinion.y.min() == a.min()
    with pytest.raises(ValueError, match="coordinate 'z' is not one of x, y, theta"):
        views.trace(r, "z")


def test_interactive_panels_hold_current_and_baseline_marks(results):
    r = results["Response"]
    grid = plot(r, backend="bqplot", baseline=gearlab.simulate(r.pair, r.operating, duration=0.1))
    trace, spectrum, phase = grid.panels
    assert trace.x_axis.label == "t (s)" and trace.y_axis.label == "y acceleration (m/s²)"
    assert spectrum.y_axis.label == "PSD ((m/s²)²/Hz)" and spectrum._log
    ticks = np.log10(spectrum.y_axis.tick_values)            # whole decades, few enough to read
    assert np.allclose(ticks, np.round(ticks)) and 2 <= len(ticks) <= 7
    assert trace.mark("pinion").colors == [views.COLORS["pinion"]]
    assert trace.mark("pinion", baseline=True).colors == [views.GREY]
    assert len(phase.mark("Poincaré").x) > 2
    # the phase portrait's orbit fills every corner, and its title explains the dots: no legend box
    assert not any(m.display_legend for m in phase.figure.marks)
    assert trace.mark("pinion").display_legend and spectrum.mark("PSD").display_legend
    grid.close()


def test_a_static_phase_portrait_has_no_legend_over_its_orbit(results):
    import matplotlib.pyplot as plt
    from gearlab.plot._matplotlib import draw
    fig, ax = plt.subplots()
    draw(views.phase(results["Response"]), ax)
    assert ax.get_legend() is None and ax.lines
    plt.close(fig)


def test_a_panel_reuses_its_marks_and_drops_what_a_new_view_lacks():
    p = Panel()
    three = views.View("a", "t (s)", "y (m)", tuple(views.Series([0, 1], [i, i], label=f"s{i}") for i in range(3)))
    p.show(three)
    first = list(p.figure.marks)
    p.show(views.View("b", "t (s)", "y (m)", three.series[:1]))
    assert p.figure.marks == first[:1] and p.figure.title == "b"
    with pytest.raises(KeyError):
        p.mark("s2")


def test_plot_refuses_what_it_cannot_draw(results):
    with pytest.raises(TypeError, match="cannot draw a dict"):
        views_of({})
    with pytest.raises(ValueError, match="backend 'svg' is not one of bqplot, matplotlib"):
        results["Spectrum"].plot(backend="svg")


@pytest.mark.parametrize("hi, tick, shown", [(15675.0, 10450.0, "10450"), (6000.0, 5225.0, "5225"),
                                             (0.5, 0.25, "0.25")])
def test_axis_ticks_up_to_99999_are_written_out_in_full(hi, tick, shown):
    """The explorer's spectrum at 9500 rpm marked 2f_m as "1.045e+4". (d3's "~" trims zeros;
    Python's "g" is d3's otherwise.)"""
    from gearlab.plot._bqplot import _tick_format
    assert format(tick, _tick_format(0.0, hi).replace("~", "")) == shown


@pytest.mark.parametrize("lo, hi", [(-168e-6, 58.1e-6), (0.2045, 0.2069), (0.0, 15675.0), (-1.0, 1.0),
                                    (1e-9, 7e-9), (-7.0, -3.0), (2.0, 2.0 + 1e-7)])
def test_an_axis_is_ticked_at_round_values_with_zero_where_the_range_crosses_it(lo, hi):
    """The explorer's phase portrait was ticked "-168µ, -112µ, -55.1µ, 1.52µ, 58.1µ" (bqplot
    spreads ``num_ticks`` evenly over the range): now steps of 1, 2 or 5 times a power of ten,
    each tick a whole number of steps, 2 to 6 of them inside the range."""
    p = Panel()
    p.show(views.View("phase", "DTE (m)", "v (m/s)", (views.Series([lo, hi], [0.0, 1.0]),)))
    ticks = np.asarray(p.x_axis.tick_values)
    step = ticks[1] - ticks[0]
    mantissa = step / 10.0 ** np.floor(np.log10(step))
    assert 2 <= len(ticks) <= 6 and lo - 1e-12 * abs(hi) <= ticks[0] and ticks[-1] <= hi + 1e-12 * abs(hi)
    assert any(np.isclose(mantissa, m) for m in (1, 2, 5))
    assert np.allclose(ticks / step, np.round(ticks / step), atol=1e-6) and np.allclose(np.diff(ticks), step)
    assert (0.0 in ticks) == (lo <= 0 <= hi)
