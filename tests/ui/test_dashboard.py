"""The dashboard without a browser: controls drive the marks, bad values keep the last result."""

import time

import numpy as np
import pytest
from traitlets import TraitError
from ipywidgets.widgets.widget import _remove_buffers

import gearlab.ui.dashboard as dashmod
from gearlab.ui import TRACE_POINTS, Dashboard, Settings
from gearlab.plot import views


@pytest.fixture
def dash():
    return Dashboard(background=False, duration=0.1)


def marks(d):
    return [d.trace_panel.mark("pinion"), d.trace_panel.mark("gear"), d.psd_panel.mark("PSD"),
            d.phase_panel.mark("trajectory"), d.phase_panel.mark("Poincaré")]


def test_first_run_fills_every_panel(dash):
    for m in marks(dash):
        assert len(m.x) > 0 and len(m.x) == len(m.y)
    assert "f_m = 1100 Hz" in dash.message.value
    assert "pinion" in dash.stats.value and "rad/s²" in dash.stats.value


def test_toggling_random_error_changes_the_trace_and_the_spectrum(dash):
    before = {id(m): np.array(m.y) for m in (dash.trace_panel.mark("pinion"), dash.psd_panel.mark("PSD"))}
    dash.controls["random_error"].value = True
    assert dash.response.scenario.random_error
    for m in (dash.trace_panel.mark("pinion"), dash.psd_panel.mark("PSD")):
        assert not np.array_equal(before[id(m)], m.y)


def test_every_control_reaches_the_parameters(dash):
    dash.set(speed_rpm=3000.0, torque=1000.0, random_friction=True, mu_std=0.08, seed=5,
             noise_model="step", te_noise_std=2e-6, contact_noise_std=2e-3, mu_mean=0.05)
    r = dash.response
    assert (r.operating.speed_rpm, r.operating.torque) == (3000.0, 1000.0)
    sc = r.scenario
    assert (sc.random_friction, sc.mu_std, sc.seed, sc.noise_model, sc.te_noise_std,
            sc.contact_noise_std, sc.mu_mean) == (True, 0.08, 5, "step", 2e-6, 2e-3, 0.05)
    assert r.mesh_frequency == pytest.approx(33 * 3000 / 60)


def test_traces_never_carry_more_than_the_cap():
    d = Dashboard(background=False, duration=1.0, window="whole run")
    assert len(d.response.t) > 10 * TRACE_POINTS
    for m in marks(d):
        assert len(m.x) <= TRACE_POINTS
    # the envelope keeps the extremes of the whole run
    a = d.response.acceleration["pinion_y"]
    assert d.trace_panel.mark("pinion").y.max() == a.max() and d.trace_panel.mark("pinion").y.min() == a.min()


def test_arrays_travel_as_binary_buffers(dash):
    _, paths, buffers = _remove_buffers(dash.trace_panel.mark("pinion").get_state())
    assert ["x", "value"] in paths and ["y", "value"] in paths
    assert all(isinstance(b, memoryview) for b in buffers)


def test_values_from_the_page_are_clamped_or_refused(dash):
    dash.controls["speed_rpm"].value = -500.0          # clamped by the slider to its minimum
    assert dash.response.operating.speed_rpm == dash.controls["speed_rpm"].min
    good = dash.response
    with pytest.raises(TraitError):
        dash.controls["noise_model"].value = "rm -rf"   # not an option: refused by the widget
    with pytest.raises(TraitError):
        dash.controls["seed"].value = "not a number"
    assert dash.response is good


def test_a_refused_combination_shows_a_message_and_keeps_the_last_plots(dash):
    good, trace = dash.response, np.array(dash.trace_panel.mark("pinion").y)
    dash._show(dash._compute((Settings(speed_rpm=float("nan")), None)))
    assert "Operating.speed_rpm" in dash.message.value and "last good run" in dash.message.value
    assert dash.response is good and np.array_equal(dash.trace_panel.mark("pinion").y, trace)


def test_an_unexpected_failure_shows_no_traceback(dash, monkeypatch):
    def boom(*a, **k):
        raise RuntimeError("internal detail")
    monkeypatch.setattr(dashmod, "simulate", boom)
    dash.set(torque=100.0)
    assert "unexpected error (RuntimeError)" in dash.message.value
    assert "Traceback" not in dash.message.value and "internal detail" not in dash.message.value


def test_baseline_overlays_in_grey_and_compares(dash):
    dash._keep_baseline()
    dash.controls["random_error"].value = True
    for panel, label in ((dash.trace_panel, "pinion"), (dash.psd_panel, "PSD"), (dash.phase_panel, "trajectory")):
        base = panel.mark(label, baseline=True)
        assert len(base.y) > 0 and base.colors == [views.GREY] and base in panel.figure.marks
    assert "% vs baseline" in dash.stats.value
    dash._clear_baseline()
    with pytest.raises(KeyError):
        dash.trace_panel.mark("pinion", baseline=True)
    assert len(dash.trace_panel.figure.marks) == 2 and "% vs baseline" not in dash.stats.value


def test_reset_and_preset(dash):
    dash.set(preset="unity")
    assert dash.response.pair.pinion.teeth == 28 and dash.controls["torque"].value == 22.6
    dash.set(random_error=True)
    dash.reset.click()
    assert dash.settings == dash.defaults


def test_query_string_chooses_the_start_and_ignores_bad_values():
    d = Dashboard.from_query_string("preset=unity&random_error=true&speed_rpm=abc&evil=1", background=False)
    assert d.response.pair.pinion.teeth == 28 and d.response.scenario.random_error
    assert "ignored from the URL: speed_rpm, evil" in d.message.value


@pytest.mark.parametrize("query", ["", "preset=unity&random_error=true&speed_rpm=abc&evil=1", "torque=1500",
                                   "evil=1", "speed_rpm=3000&__restored__=1", "preset=unity&torque=45.2"])
def test_a_dashboard_built_first_then_given_the_address_ends_as_one_built_from_it(query):
    """A preheated kernel builds its dashboard before its student comes and then follows their
    address (gearlab.serving.kernel.served_dashboard): the same settings, defaults (what reset returns
    to) and page message as a dashboard built from the address; no second run for the plain one."""
    from gearlab.ui.session import RESTORED
    query = query.replace("__restored__", RESTORED)
    built = Dashboard.from_query_string(query, background=False)
    followed = Dashboard(background=False)
    runs = followed._generation
    followed.follow_query_string(query)
    assert followed.settings == built.settings and followed.defaults == built.defaults
    assert followed.message.value == built.message.value
    assert followed._generation == runs + (query != "")
    followed.reset.click()
    assert followed.settings == built.defaults
    built.close(), followed.close()


def test_one_line_with_chosen_defaults_and_clear_errors():
    d = Dashboard(preset="unity", torque=45.2, background=False)
    assert d.response.operating.torque == 45.2
    with pytest.raises(TypeError, match="unknown settings"):
        Dashboard(speeed=1)
    with pytest.raises(ValueError, match="preset 'moon'"):
        Dashboard(preset="moon")


def test_background_runner_drops_stale_results(monkeypatch):
    """A burst of ten changes runs the first and the last, not all ten."""
    runs = []
    d = Dashboard(duration=0.05)
    assert d.wait(60)
    real = dashmod.simulate
    monkeypatch.setattr(dashmod, "simulate", lambda *a, **k: (runs.append(a[1].torque), time.sleep(0.05), real(*a, **k))[2])
    for i in range(10):
        d.controls["torque"].value = 100.0 * (i + 1)
    assert d.wait(60)
    assert d.response.operating.torque == 1000.0 and runs[-1] == 1000.0 and len(runs) < 10
    d.close()


def test_background_dashboard_follows_the_latest_setting():
    d = Dashboard(duration=0.05)
    for torque in (500.0, 1000.0, 1500.0):
        d.controls["torque"].value = torque
    assert d.wait(60)
    assert d.response.operating.torque == 1500.0


def test_stiffness_choices_reach_the_run(dash):
    pe = dash.response.mesh
    phase = np.linspace(0, 1, 200, endpoint=False)
    k = pe.stiffness(phase)
    dash.set(stiffness="constant")
    assert np.allclose(dash.response.mesh.stiffness(phase), k.mean(), rtol=1e-3)
    dash.set(stiffness="sinusoidal")
    s = dash.response.mesh.stiffness(phase)
    assert s.max() == pytest.approx(k.max(), rel=1e-3) and s.min() == pytest.approx(k.min(), rel=1e-3)
    dash.set(stiffness="rectangular")
    assert set(np.round(dash.response.mesh.stiffness(phase) / 1e6)) == {round(k.min() / 1e6), round(k.max() / 1e6)}
    assert "rectangular stiffness" in dash.message.value


def test_custom_stiffness_upload(dash, tmp_path):
    import gearlab
    path = tmp_path / "k.csv"
    gearlab.save_stiffness_csv(path, dash.response.pair)
    dash._uploaded({"new": ({"name": "k.csv", "content": memoryview(path.read_bytes())},)})
    assert dash.settings.stiffness == "custom file" and "custom file stiffness" in dash.message.value
    good = dash.response
    dash._uploaded({"new": ({"name": "bad.csv", "content": memoryview(b"phase,stiffness_N_per_m\n0,-1\n")},)})
    assert "mesh stiffness file 'upload'" in dash.message.value and dash.response is good


def test_custom_choice_without_a_file_asks_for_one(dash):
    dash.set(stiffness="custom file")
    assert "choose a stiffness CSV file" in dash.message.value


@pytest.mark.parametrize("name", ["preset", "coordinate", "noise_model", "window", "stiffness"])
def test_no_selection_sent_by_a_page_is_refused(dash, name):
    """A dropdown can be sent `None` (no selection); found by the property suite: it once
    reached the drawing code. It is put back, and the panels stay as they were."""
    before, y = dash.controls[name].value, np.array(dash.psd_panel.mark("PSD").y)
    dash.controls[name].value = None
    assert dash.controls[name].value == before and np.array_equal(y, dash.psd_panel.mark("PSD").y)


def test_a_nan_sent_to_a_slider_is_refused(dash):
    y = np.array(dash.psd_panel.mark("PSD").y)
    dash.controls["speed_rpm"].value = float("nan")
    assert dash.controls["speed_rpm"].value == 2000.0 and np.array_equal(y, dash.psd_panel.mark("PSD").y)


# -- what an attack on the served pages found (issue: every finding a regression test) ----------
def test_an_address_cannot_inject_markup():
    d = Dashboard.from_query_string("%3Cimg+src%3Dx+onerror%3Dalert(1)%3E=1&x" + "y" * 100 + "=2",
                                    background=False)
    assert "<img" not in d.message.value and "&lt;img src=x onerror=alert(1)&gt;" in d.message.value
    assert "y" * 41 not in d.message.value
    d.close()


@pytest.mark.parametrize("query", ["coordinate=z", "window=all", "stiffness=moon", "preset=<b>", "speed_rpm=1e9",
                                   "duration=95", "torque=1e7", "te_noise_std=1e-3", "seed=-4", "speed_rpm=inf"])
def test_a_link_with_a_value_no_control_offers_opens_the_page_anyway(query):
    d = Dashboard.from_query_string(query, background=False)
    assert d.response is not None and "ignored from the URL" in d.message.value
    assert d.settings == Dashboard(background=False).settings
    d.close()


def test_the_noise_dashboard_survives_bad_links_too():
    from gearlab.ui import NoiseDashboard
    for query in ("member=moon", "transfer=x", "waviness=rough", "duration=50"):
        d = NoiseDashboard.from_query_string(query, background=False)
        assert d.levels is not None and "ignored from the URL" in d.message.value
        d.close()


def test_a_page_that_rewrites_a_sliders_max_cannot_send_past_the_dashboards_limit(dash):
    slider = dash.controls["duration"]
    slider.max = 95.0                                     # what a hostile page can send
    assert slider.max == 1.0                              # put back at once
    slider.value = 1.0
    dash.controls["speed_rpm"].max = 1e5
    dash.controls["speed_rpm"].value = 1e5
    top = Dashboard.controls_spec["speed_rpm"][1]["max"]
    assert top == 35000 and dash.controls["speed_rpm"].value == top and dash.response.operating.speed_rpm == top
    assert len(dash.response.t) < 60_000                  # 1 s at most, not 95 s


def test_the_separation_switch_and_the_time_out_of_contact(dash):
    dash.set(speed_rpm=5400.0)                                          # past the jump
    apart = dash.response.contact_fractions["separated"]
    assert dash.response.scenario.tooth_separation and apart > 0.3
    assert f"teeth out of contact {apart:.0%} of the time" in dash.message.value
    dash.set(tooth_separation=False)
    assert not dash.response.scenario.tooth_separation and "teeth out of contact 0% of the time" in dash.message.value


def test_backlash_and_tip_relief_reach_the_run(dash):
    dash.set(speed_rpm=5400.0, backlash=50e-6)
    assert dash.response.scenario.backlash == 50e-6 and "on the back flanks" in dash.message.value
    dash.set(speed_rpm=100.0, backlash=0.0, tip_relief="designed for this torque")
    assert dash.response.pair.pinion.tip_relief > 0 and "dynamic factor 1.0" in dash.message.value
    dash.set(tip_relief="none")
    assert dash.response.pair.pinion.tip_relief == 0 and "dynamic factor 1.6" in dash.message.value


def test_an_implausible_run_is_said_on_the_page():
    d = Dashboard(background=False, duration=0.05, preset="unity", torque=6000.0)
    assert "⚠ implausible: the DTE reaches" in d.message.value and "of the module" in d.message.value
    d.set(torque=22.6)
    assert "implausible" not in d.message.value


@pytest.mark.parametrize("app", ["explorer", "noise"])
def test_the_longest_run_the_controls_allow_fits_a_students_share_and_more_is_refused(app, monkeypatch):
    from gearlab import presets
    from gearlab.ui import NoiseDashboard, base
    import gearlab.ui.noise as noisemod
    cls, module = (Dashboard, dashmod) if app == "explorer" else (NoiseDashboard, noisemod)
    top = {name: cls.controls_spec[name][1]["max"] for name in ("speed_rpm", "duration")}
    for preset in presets.PRESETS:
        d = cls(background=False, preset=preset, **top)
        assert "⚠" not in d.message.value and d.response.dt * base.MAX_RUN_STEPS > top["duration"], preset
        d.close()
    monkeypatch.setattr(module, "MAX_RUN_STEPS", 20_000)         # as if a limit had let too much through
    d = cls(background=False, duration=0.1)
    kept = d.result
    d.set(**top)
    assert "the limit is 20,000" in d.message.value and "shorten it to" in d.message.value
    assert d.result is kept                                         # the last good run stays
    d.close()


class _Machine:
    """A fake clock and CPU times for :class:`gearlab.ui.base.SharePacing`, and a kernel whose runs
    each compute ``cpu`` s and take ``wall`` s on the clock (at least ``cpu``: the rest waiting
    for a core)."""

    def __init__(self, cpu: float, wall: float | None = None):
        self.now, self.process, self.thread = 100.0, 5.0, 1.0
        self.run_cpu, self.run_wall = cpu, cpu if wall is None else wall
        self.started = []

    def pacing(self, share: float):
        from gearlab.ui.base import SharePacing
        return SharePacing(share, clock=lambda: self.now, cpu=lambda: self.process, thread_cpu=lambda: self.thread)

    def wait(self, seconds: float) -> None:
        self.now += seconds

    def run(self, pacing) -> None:
        """Wait as the runner does (asking again after each wait), then run once."""
        while (wait := pacing.delay()) > 0:
            self.wait(wait)
        pacing.started()
        self.started.append(self.now)
        self.now += self.run_wall
        self.process += self.run_cpu
        self.thread += self.run_cpu
        pacing.ended()


def test_a_page_sending_changes_nonstop_gets_its_share_of_a_core():
    """A hammering page on a shared server (a quarter of a core, runs of 50 ms): a run every
    0.2 s, so its kernel's CPU time is a quarter of the time; a change after a pause starts at once."""
    machine = _Machine(cpu=0.05)
    pacing = machine.pacing(0.25)
    t0, cpu0 = machine.now, machine.process
    for _ in range(20):
        machine.run(pacing)
    spacing = [b - a for a, b in zip(machine.started, machine.started[1:])]
    assert spacing == pytest.approx([0.2] * 19)
    assert (machine.process - cpu0) / (machine.started[-1] + 0.2 - t0) == pytest.approx(0.25)
    machine.wait(0.5)                                             # a pause past 50 ms / 0.25
    assert pacing.delay() == 0


def test_what_the_kernel_computes_between_runs_counts_for_the_share():
    """The drawing and the messages (CPU time outside the runs) count: 50 ms of them after a run
    of 50 ms hold the next run twice as long."""
    machine = _Machine(cpu=0.05)
    pacing = machine.pacing(0.25)
    machine.run(pacing)
    machine.process += 0.05
    assert pacing.delay() == pytest.approx(0.4 - 0.05)


def test_when_the_cores_are_scarce_a_page_sending_changes_nonstop_yields_more():
    """Runs that take three times as long on the clock as on a core (50 ms computing, 100 ms
    waiting for a core) count for the share as their time on the clock: a run every 0.6 s, a
    third of the share; and never more than STRETCH times over, nor past MAX_WAIT."""
    machine = _Machine(cpu=0.05, wall=0.15)
    pacing = machine.pacing(0.25)
    for _ in range(5):
        machine.run(pacing)
    assert [b - a for a, b in zip(machine.started, machine.started[1:])] == pytest.approx([0.6] * 4)
    slow = _Machine(cpu=0.01, wall=1.0)                           # 100 times: counted 4 times over
    paced = slow.pacing(0.1)
    slow.run(paced)
    slow.now = slow.started[0]                                    # (as if asked at the run's start)
    assert paced.delay() == pytest.approx(0.01 * paced.stretch / 0.1)


def test_on_a_busy_server_a_student_changing_now_and_then_is_not_held_back():
    """The share counts CPU time: a run that takes long on the clock because the cores are
    shared (0.3 s, of which 10 ms computing) does not hold back the student's next change a
    second later, as spacing by the clock (3 s at a tenth of a core) would."""
    machine = _Machine(cpu=0.01, wall=0.3)
    pacing = machine.pacing(0.1)
    machine.run(pacing)
    machine.wait(0.7)
    assert pacing.delay() == 0


def test_a_one_off_cost_holds_the_next_change_back_at_most_max_wait():
    """A run that took 0.3 s of CPU (the solver compiling) at a tenth of a core would hold the
    next change for 3 s; it starts max_wait after that run's start, and not sooner."""
    machine = _Machine(cpu=0.3)
    pacing = machine.pacing(0.1)
    machine.run(pacing)
    machine.run(pacing)
    assert machine.started[1] - machine.started[0] == pytest.approx(pacing.max_wait)


def test_the_runner_keeps_each_dashboards_newest_request_and_asks_its_pacing_before_each_run():
    """One queue per process: a dashboard's requests that come while a run is under way make one
    run, of the newest; another dashboard's request is kept beside it. The runner sleeps what its
    pacing asks before each run (and runs back to back without one)."""
    import threading
    from gearlab.ui import base

    class Pacing:
        def __init__(self):
            self.asked, self.calls = [0.25, 0.0], []

        def delay(self):
            self.calls.append("delay")
            return self.asked.pop(0) if self.asked else 0.0

        def started(self):
            self.calls.append("started")

        def ended(self):
            self.calls.append("ended")

    class App:
        def __init__(self, gate=None):
            self.jobs, self.gate = [], gate

        def _run_job(self, generation, job):
            self.jobs.append(job)
            if self.gate is not None:
                self.gate.wait(5)

    slept, gate = [], threading.Event()
    pacing = Pacing()
    runner = base._Runner(pacing, sleep=slept.append)
    first, second = App(gate), App()
    runner.submit(first, 1, "a")
    while not first.jobs:
        time.sleep(0.001)
    for job in ("b", "c", "d"):
        runner.submit(first, 2, job)
    runner.submit(second, 1, "x")
    gate.set()
    while runner._thread is not None:
        time.sleep(0.001)
    assert first.jobs == ["a", "d"] and second.jobs == ["x"]
    assert slept == [0.25]
    assert pacing.calls[:4] == ["delay", "delay", "started", "ended"]
    assert pacing.calls.count("started") == pacing.calls.count("ended") == 3
    plain = base._Runner(sleep=slept.append)
    plain.submit(second, 2, "y")
    while plain._thread is not None:
        time.sleep(0.001)
    assert second.jobs == ["x", "y"] and slept == [0.25]


def test_a_personal_server_is_never_paced_and_a_paced_share_is_checked():
    from gearlab.ui import base
    assert (base.SharePacing.from_environment() is None) == (base.MAX_SHARE == 1)
    with pytest.raises(ValueError, match=r"share = 1: the share of a core paced is in \(0, 1\)"):
        base.SharePacing(1)


@pytest.mark.parametrize("value", ["0", "-1", "2", "half", "nan"])
def test_a_bad_share_of_a_core_is_refused_naming_the_variable(monkeypatch, value):
    from gearlab.ui import base
    monkeypatch.setenv("GEARLAB_MAX_SHARE", value)
    with pytest.raises(ValueError, match=r"GEARLAB_MAX_SHARE = .*in \(0, 1\]"):
        base._share()


def test_the_summary_says_how_the_run_started_in_words_and_keeps_the_numerics_for_a_hover(dash):
    text = dash.message.value
    assert "started on its periodic steady state</span>" in text
    assert "title='started on its periodic steady state (shooting" in text and "Floquet multiplier" in text
