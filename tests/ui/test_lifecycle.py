"""Dashboards end cleanly: the shared runner leaves no thread behind, a closed dashboard is
garbage, and the newest result is an observable trait."""

import gc
import threading
import weakref

from ipywidgets.widgets.widget import _instances

from gearlab.ui import Dashboard, NoiseDashboard
from gearlab.ui.base import App


def _live_apps() -> int:
    gc.collect()
    return sum(isinstance(o, App) for o in gc.get_objects())


def test_fifty_dashboards_created_and_closed_leave_nothing_alive():
    for cls in (Dashboard, NoiseDashboard):         # compile and import before counting
        d = cls(duration=0.02)
        assert d.wait(120)
        d.close()
    del d
    threads, apps, widgets = threading.active_count(), _live_apps(), len(_instances)
    refs = []
    for i in range(50):
        d = (Dashboard if i % 2 else NoiseDashboard)(duration=0.02)
        d.controls["torque"].value = 100.0 + i         # a second request while the first may run
        assert d.wait(120)
        refs.append(weakref.ref(d))
        d.close()
        del d
    for _ in range(100):                               # the runner ends when it has no work
        if threading.active_count() <= threads:
            break
        threading.Event().wait(0.05)
    assert threading.active_count() == threads
    assert _live_apps() == apps and not any(r() for r in refs)
    assert len(_instances) == widgets


def test_result_is_observable_and_wait_shows_the_newest():
    d = Dashboard(duration=0.02)
    seen = []
    d.observe(lambda change: seen.append(change["new"].operating.torque), names="result")
    d.set(torque=1234.0)
    assert d.wait(120) and seen and seen[-1] == 1234.0
    d.close()


def test_a_closed_dashboard_ignores_what_arrives_later():
    d = Dashboard(duration=0.02, background=False)
    shown = d.result
    d.close()
    d._request()
    assert d.result is shown and d.controls == {}


def test_wait_returns_the_newest_even_when_an_older_result_arrives_first():
    """A request superseded while it ran must not end the wait: it waits on for the newest."""
    d = Dashboard(duration=0.02)
    assert d.wait(120)
    d.set(torque=1000.0)
    threading.Event().wait(0.01)              # let the runner start on it
    d.set(torque=1234.0)
    assert d.wait(120) and d.response.operating.torque == 1234.0
    d.close()
