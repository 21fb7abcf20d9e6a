"""The noise dashboard without a browser: the controls reach the scenario, the panels follow,
a bad transfer-function upload keeps the last plots."""

import numpy as np
import pytest

from gearlab.ui import TRACE_POINTS, NoiseDashboard


@pytest.fixture
def dash():
    return NoiseDashboard(background=False, duration=0.1)


def test_first_run_fills_every_panel_and_says_the_levels_are_an_estimate(dash):
    spl, mesh = dash.spl_panel.mark("all lines"), dash.spl_panel.mark("mesh harmonics")
    assert len(spl.x) > 100 and len(mesh.x) == 5
    loads = [dash.load_panel.mark(f"slot {i}") for i in range(dash.response.pair_loads.shape[1])]
    assert all(len(m.x) <= TRACE_POINTS for m in (spl, *loads, dash.load_panel.mark("total")))
    assert "physical estimate" in dash.message.value and "f_m = 1867 Hz" in dash.message.value
    assert "dB re 20 µPa" in dash.table.value
    assert np.array_equal(dash.spl_panel.mark("mesh harmonics").y, dash.levels.total)


def test_every_control_reaches_the_scenario(dash):
    dash.set(mesh_model="single-mesh", waviness="periodic", waviness_pinion=2e-6, waviness_gear=1e-6,
             waviness_per_m=650.0, waviness_distribution="rayleigh", mu_mean=0.05,
             sliding_velocity_scale=0.5, tooth_separation=False, seed=4, member="both")
    sc = dash.response.scenario
    assert (sc.mesh_model, sc.waviness, sc.waviness_pinion, sc.waviness_gear, sc.waviness_distribution,
            sc.mu_mean, sc.sliding_velocity_scale, sc.tooth_separation, sc.seed) == \
        ("single-mesh", "periodic", 2e-6, 1e-6, "rayleigh", 0.05, 0.5, False, 4)
    assert sc.waviness_wavenumber == pytest.approx(2 * np.pi * 650)
    assert dash.levels.member == "both"


def test_smooth_flanks_clear_the_lines_between_harmonics(dash):
    random_between = dash.levels.line_total[dash.levels.non_mesh()].max()
    dash.set(waviness="smooth")
    assert dash.levels.line_total[dash.levels.non_mesh()].max() < random_between - 60


def test_baseline_shows_level_changes(dash):
    dash._keep_baseline()
    dash.set(torque=45.2)
    assert "+6.0 dB" in dash.table.value and len(dash.spl_panel.mark("all lines", baseline=True).x) > 0


def test_a_bad_upload_shows_its_error_and_keeps_the_last_plots(dash):
    before = np.array(dash.spl_panel.mark("all lines").y)
    dash._uploaded({"new": [{"content": b"frequency_Hz,loa_Pa_per_m_s2,oloa_Pa_per_m_s2\n1,0.1,0.1\n1,0.1,0.1\n"}]})
    assert "⚠" in dash.message.value and "increase strictly" in dash.message.value
    assert np.array_equal(before, dash.spl_panel.mark("all lines").y)
    good = b"frequency_Hz,loa_Pa_per_m_s2,oloa_Pa_per_m_s2\n10,1.0,1.0\n20000,1.0,1.0\n"
    dash._uploaded({"new": [{"content": good}]})
    assert "#b00020" not in dash.message.value and "upload" in dash.message.value     # no error: taken
    # |Γ| = 1 against the estimate's 0.063: every level up by 20 log10(1 / 0.063) = 24 dB, past 150 dB,
    # which the page calls implausible
    assert "⚠ implausible: a mesh harmonic reaches 15" in dash.message.value
    assert dash.levels.transfer_functions.source == "measured: upload"


def test_levels_too_narrow_a_table_cannot_cover_are_refused_in_the_page(dash):
    narrow = b"frequency_Hz,loa_Pa_per_m_s2,oloa_Pa_per_m_s2\n100,1.0,1.0\n3000,1.0,1.0\n"
    dash._uploaded({"new": [{"content": narrow}]})
    assert "⚠" in dash.message.value and "is outside" in dash.message.value
