"""Text alternatives of the figures (gearlab.plot.views.describe / table): for known runs the
text states the numbers the figure shows, to display rounding, and follows the data."""

import math

import numpy as np
import pytest

import gearlab
from gearlab import Scenario, presets
from gearlab.plot import Panel, views
from gearlab.plot.views import describe, number, readings, table


@pytest.fixture(scope="module")
def runs():
    pair, op = presets.study_pair(), presets.study_operating()
    return {"steady": gearlab.simulate(pair, op, duration=0.2),
            "per-tooth": gearlab.simulate(pair, op, Scenario(random_error=True, noise_model="per-tooth"),
                                          duration=0.25)}


@pytest.mark.parametrize("value, unit, digits, text", [
    (8100.0, "m/s²", 2, "8.1 km/s²"), (4.04e3, "m/s²", 2, "4.0 km/s²"), (1100.0, "Hz", 3, "1.10 kHz"),
    (33.33, "Hz", 3, "33.3 Hz"), (3.2e4, "(m/s²)²/Hz", 2, "3.2e4 (m/s²)²/Hz"), (-1.68e-4, "m", 2, "-168 µm"),
    (999.7, "m/s²", 2, "1.0 km/s²"), (78.25, "dB re 20 µPa", 2, "78.2 dB"), (0.0, "N", 2, "0 N")])
def test_numbers_are_written_as_the_description_says_them(value, unit, digits, text):
    assert number(value, unit, digits) == text


@pytest.mark.parametrize("name", ["steady", "per-tooth"])
def test_a_trace_states_its_peak_and_rms(runs, name):
    r = runs[name]
    text = describe(views.trace(r, "y", 10))
    n = math.ceil(10 / r.mesh_frequency * r.sample_rate)
    assert text.startswith("y acceleration, last 10 mesh periods: ")
    for member in ("pinion", "gear"):
        a = r.acceleration[f"{member}_y"][-n:]
        said = f"{member} ±{number(np.abs(a).max(), 'm/s²')}, RMS {number(np.sqrt(np.mean(a ** 2)), 'm/s²')}"
        assert said in text, (said, text)


def test_a_whole_run_drawn_as_an_envelope_states_no_rms(runs):
    view = views.trace(runs["steady"], "y", None, points=200)          # 4400 samples reduced to 200
    assert "RMS" not in describe(view) and "±" in describe(view)


def test_a_spectrum_states_the_mesh_harmonics_and_the_shaft_sidebands(runs):
    r = runs["per-tooth"]
    spec = gearlab.psd(r, "pinion_y")
    text = describe(views.spectrum(spec))
    fm = spec.mesh_frequency
    assert f"f_m {number(fm, 'Hz', 3)} at {number(spec.level_at(fm), '(m/s²)²/Hz')}" in text, text
    peaks = spec.peaks()
    groups = {}
    for p in peaks:
        if "×f_" in p.label:
            base, order = p.label.replace(" − ", " + ").split(" + ")
            groups.setdefault((base, order), []).append(p)
    (base, order), pair_ = max(((k, v) for k, v in groups.items() if len(v) == 2),
                               key=lambda kv: max(p.density for p in kv[1]))
    harmonic = next(p for p in peaks if p.label == base)
    below = 10 * math.log10(spec.level_at(harmonic.frequency) / max(p.density for p in pair_))
    k, shaft = order.split("×f_")
    offset = number(harmonic.frequency - pair_[0].frequency, "Hz", 3)
    assert f"{base} ± {offset} ({k}× {shaft} shaft) {below:.0f} dB below" in text, text
    assert "× pinion shaft" in text                  # a per-tooth error's pinion orders


def test_a_phase_portrait_tells_a_closed_orbit_from_a_scatter(runs):
    assert "one closed orbit, 1 Poincaré point (period 1)" in describe(views.phase(runs["steady"]))
    text = describe(views.phase(runs["per-tooth"]))
    assert "no closed orbit" in text and "period 1" not in text


def test_a_period_two_orbit_is_told_as_such():
    t = np.linspace(0, 4 * np.pi, 400)
    px, pv = np.tile([1.0, -0.5], 20), np.tile([0.2, -0.3], 20)
    view = views.View("p", "x (m)", "v (m/s)", (views.Series(np.cos(t), np.sin(t), label="trajectory"),
                                              views.Series(px, pv, label="Poincaré", kind="points")))
    assert "a closed orbit through 2 Poincaré points (period 2)" in describe(view)


def test_the_description_follows_the_data_and_the_table_holds_its_numbers(runs):
    steady, noisy = (views.trace(runs[k]) for k in ("steady", "per-tooth"))
    assert describe(steady) != describe(noisy)
    head, rows = table(noisy)
    assert head == ("series", "quantity", "at", "value")
    assert [(r.series, r.quantity, r.text) for r in readings(noisy)] == [(a, b, d) for a, b, _, d in rows]
    assert all(value in describe(noisy) for *_, value in rows)


def test_a_panel_names_its_figure_and_redescribes_it_at_every_redraw(runs):
    p = Panel("acceleration")
    assert p.text.label == "acceleration" and p.figure in p.widget.children and p.text in p.widget.children
    for name in ("steady", "per-tooth"):
        view = views.trace(runs[name])
        p.show(view)
        assert p.text.label == view.title and p.text.description == describe(view)
        assert "<table>" in p.text.table and number(readings(view)[0].value, "m/s²") in p.text.table
    p.close()


def test_the_explorer_describes_the_run_it_shows():
    from gearlab.ui import Dashboard
    d = Dashboard(duration=0.05, background=False)
    before = d.trace_panel.text.description
    assert before == describe(d.trace_panel.view) and "pinion ±" in before
    d.set(speed_rpm=4000.0)
    after = d.trace_panel.text.description
    assert after != before and after == describe(views.trace(d.response, "y", 10))
    assert d.psd_panel.text.description.startswith("pinion y acceleration spectrum")
    d.close()


def test_the_report_carries_the_descriptions(runs):
    from gearlab.report import report_html
    page = report_html(runs["steady"])
    assert 'role="img"' in page and "one closed orbit, 1 Poincaré point (period 1)" in page
