"""The page watchdog: it answers pings, and the settings it keeps in the address come back intact."""

import dataclasses

import pytest

from gearlab.ui import Dashboard, NoiseDashboard, NoiseSettings, Settings
from gearlab.ui.base import preset_defaults
from gearlab.ui.session import RESTORED, SessionGuard, settings_query


def test_the_guard_answers_each_ping_with_its_own_stamp():
    guard = SessionGuard()
    sent = []
    guard.send = lambda content, buffers=None: sent.append(content)
    guard._answer(guard, {"ping": 123}, [])
    guard._answer(guard, {"something": "else"}, [])
    assert sent == [{"pong": 123}]


@pytest.mark.parametrize("cls,settings", [
    (Dashboard, Settings(preset="unity", speed_rpm=3000.0, torque=45.2, random_error=True, seed=7,
                         noise_model="per-tooth", coordinate="x")),
    (NoiseDashboard, NoiseSettings(waviness="sinusoidal", waviness_pinion=2.5e-6, tooth_separation=False,
                                   member="both", speed_rpm=3500.0)),
])
def test_settings_in_the_address_restore_the_same_dashboard(cls, settings):
    defaults = cls.settings_class(**preset_defaults(settings.preset))
    query = settings_query(settings, defaults)
    assert "preset=" in query
    dash = cls.from_query_string(query + f"&{RESTORED}=1", background=False, duration=settings.duration)
    assert dash.settings == dataclasses.replace(settings, duration=settings.duration)
    assert "settings are restored" in dash.message.value and "ignored" not in dash.message.value


def test_no_guard_outside_voila(monkeypatch):
    monkeypatch.delenv("SERVER_SOFTWARE", raising=False)
    assert Dashboard(background=False, duration=0.02).guard is None
    monkeypatch.setenv("SERVER_SOFTWARE", "voila/0.5.13")
    d = Dashboard(background=False, duration=0.02, speed_rpm=2500.0)
    assert d.guard is not None and d.widget.children[0] is d.guard
    assert "speed_rpm=2500.0" in d.guard.query
