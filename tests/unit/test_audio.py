"""Hear the gear (gearlab.audio): the WAV decodes to 44.1 kHz audio at the stated gain whose
strongest line is the run's, and the dashboards offer it without ever playing it by themselves."""

import io

import numpy as np
import pytest
from scipy.io import wavfile

import gearlab
from gearlab import presets
from gearlab.audio import RATE, acceleration_sound, pressure_sound, sonify


@pytest.fixture(scope="module")
def study():
    return gearlab.simulate(presets.study_pair(), presets.study_operating(), duration=0.1)


def _strongest(wav: bytes) -> tuple[float, float, np.ndarray]:
    """(strongest frequency, one FFT bin, samples in full scale) of a WAV file."""
    rate, data = wavfile.read(io.BytesIO(wav))
    assert rate == RATE and data.dtype == np.int16 and data.ndim == 1
    spectrum = np.abs(np.fft.rfft(data * np.hanning(len(data))))
    f = np.fft.rfftfreq(len(data), 1 / rate)
    return float(f[np.argmax(spectrum)]), float(f[1]), data / 32767


def test_the_sound_pressure_of_the_study_pair_sounds_its_mesh_frequency(study):
    sound = pressure_sound(study)
    peak, bin_, samples = _strongest(sound.wav())
    assert abs(peak - study.mesh_frequency) <= bin_, (peak, study.mesh_frequency)
    assert len(samples) == 3 * RATE and np.abs(samples).max() == pytest.approx(0.5, abs=1e-3)
    assert "gain" in sound.describe() and sound.unit == "Pa"


@pytest.mark.parametrize("preset", ["study", "unity"])
def test_the_acceleration_keeps_its_lines_where_they_are(preset):
    """The strongest line of the sound is the strongest of the run's own steady part (a mesh
    harmonic), to one FFT bin: the resampling keeps the pitch."""
    pair, op = presets.PRESETS[preset][0](), presets.PRESETS[preset][1]()
    r = gearlab.simulate(pair, op, duration=0.1)
    sound = acceleration_sound(r, "pinion_y")
    peak, bin_, samples = _strongest(sound.wav())
    a = r.acceleration["pinion_y"][len(r.t) // 2:]
    own = np.fft.rfftfreq(len(a), 1 / r.sample_rate)[np.argmax(np.abs(np.fft.rfft(a - a.mean())))]
    harmonic = round(own / r.mesh_frequency)
    assert harmonic >= 1 and abs(peak - harmonic * r.mesh_frequency) <= bin_, (peak, own)


def test_the_gain_is_stated_and_can_be_shared():
    """A sound at another's gain is comparable in loudness: half the signal, half the level."""
    t = np.arange(5500) / 55000.0
    loud = sonify(np.sin(2 * np.pi * 1100 * t), 55000.0, 1 / 1100, unit="m/s²", source="test")
    quiet = sonify(0.5 * np.sin(2 * np.pi * 1100 * t), 55000.0, 1 / 1100, unit="m/s²", source="test",
                   gain=loud.gain)
    assert loud.gain == pytest.approx(0.5, rel=1e-3) and np.abs(quiet.samples).max() == pytest.approx(0.25, rel=1e-3)


@pytest.mark.parametrize("bad, match", [(dict(seconds=0.0), "seconds"), (dict(peak=2.0), "peak"),
                                        (dict(sample_rate=10.0), "sample_rate")])
def test_bad_arguments_are_refused_by_name(bad, match):
    args = dict(signal=np.ones(1000), sample_rate=55000.0, period=1 / 1100, unit="m/s²", source="x")
    with pytest.raises(ValueError, match=match):
        sonify(**{**args, **bad})


def test_the_dashboards_offer_the_sound_and_never_play_it_by_themselves():
    from gearlab.ui import Dashboard, NoiseDashboard
    for cls, expect in ((Dashboard, "pinion_y acceleration"), (NoiseDashboard, "sound pressure of the gear")):
        d = cls(duration=0.05, background=False)
        assert d.listen.player.value == b"" and d.listen.player.autoplay is False
        d.listen.button.click()
        assert d.listen.player.value[:4] == b"RIFF" and d.listen.player.autoplay is False
        assert expect in d.listen.note.value and "gain" in d.listen.note.value
        d.set(seed=1) if cls is NoiseDashboard else d.set(speed_rpm=3000.0)
        assert d.listen.player.layout.display == "none"                 # a new run: asked again
        d.close()
