"""Issue 28, item 5: at high speed the explorer's figures have a few samples per mesh period, and the page says so."""

import pytest

from gearlab.ui import Dashboard


@pytest.fixture(scope="module")
def dash():
    return Dashboard(background=False, duration=0.02)


def test_a_slow_run_has_a_waveform_and_no_note(dash):
    dash.set(speed_rpm=2000.0)
    assert dash.response.samples_per_mesh_period >= 10
    assert "samples per mesh period" not in dash.message.value


def test_at_28000_rpm_the_page_says_how_many_samples_a_mesh_period_has_and_why(dash):
    dash.set(speed_rpm=28000.0)
    r = dash.response
    n = r.samples_per_mesh_period
    assert n < 10 and n == pytest.approx(1 / (r.dt * r.mesh_frequency))
    text = dash.message.value
    assert f"Only {n:.3g} samples per mesh period" in text and "⚠" not in text    # (⚠ marks a refusal)
    assert "fastest vibration" in text and f"stops at {n / 2:.3g} × f_m" in text
    dash.set(speed_rpm=2000.0)                       # and the note goes with the speed
    assert "samples per mesh period" not in dash.message.value
