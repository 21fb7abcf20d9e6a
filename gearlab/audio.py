"""Hear the gear: a run's pinion acceleration, or the sound pressure it radiates, as a few seconds
of audio (44.1 kHz, 16-bit mono WAV), so a student hears the mesh tone, the sidebands of a
random error and the roughness of waviness.

The run's steady part (of its second half, whole mesh periods, so the repeats join without a
click) is resampled to 44.1 kHz (:func:`scipy.signal.resample`, by Fourier series: the block is
periodic, and lines past 22.05 kHz are dropped), repeated to the length asked for, faded in and out over 10 ms, and scaled so that its
peak is ``peak`` of full scale. That gain is stated (:attr:`Sound.gain`, full scale per unit of
the signal): two sounds are only comparable in loudness at the same gain, which
:func:`sonify` takes as ``gain=`` instead of ``peak``. Nothing here plays by itself: the
dashboards offer the WAV in a player the student starts (WCAG 1.4.2).
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass

import numpy as np

__all__ = ["RATE", "Sound", "sonify", "acceleration_sound", "pressure_sound"]

#: the audio sample rate, Hz
RATE = 44_100
_FADE = 0.010


@dataclass(frozen=True)
class Sound:
    """A signal made audible.

    Attributes
    ----------
    samples : ndarray
        Mono samples at :data:`RATE`, in full-scale units (within ±1).
    rate : int
        Sample rate, Hz.
    gain : float
        Full scale per unit of the source signal (samples = gain × signal), 1/unit.
    unit : str
        The source signal's SI unit.
    source : str
        What it is, e.g. ``"pinion_y acceleration"``.
    """

    samples: np.ndarray
    rate: int
    gain: float
    unit: str
    source: str

    @property
    def duration(self) -> float:
        """Length, s."""
        return len(self.samples) / self.rate

    def wav(self) -> bytes:
        """The sound as a 16-bit mono WAV file."""
        from scipy.io import wavfile
        buffer = io.BytesIO()
        wavfile.write(buffer, self.rate, np.round(np.clip(self.samples, -1, 1) * 32767).astype(np.int16))
        return buffer.getvalue()

    def describe(self) -> str:
        """One line saying what is heard and at what gain."""
        return (f"{self.source}, {self.duration:.1f} s at {self.rate} Hz; "
                f"gain {self.gain:.3g} full scale per {self.unit}")


def sonify(signal: np.ndarray, sample_rate: float, period: float, *, unit: str, source: str,
           seconds: float = 3.0, peak: float = 0.5, gain: float | None = None) -> Sound:
    """Make ``signal`` audible (see the module doc).

    Parameters
    ----------
    signal : ndarray
        Samples of the signal, in ``unit``.
    sample_rate : float
        Its sample rate, Hz (1000 Hz to 10 MHz).
    period : float
        Its fundamental period, s (the mesh period): what is repeated is a whole number of them.
    unit : str
        The signal's SI unit.
    source : str
        What the signal is.
    seconds : float
        Length of the sound, s (0.1 to 30).
    peak : float
        Peak of the sound, in full scale (0 to 1); ignored when ``gain`` is given.
    gain : float, optional
        Full scale per unit of the signal, 1/unit (the gain of another sound, to compare two at
        the same loudness; a peak past full scale is clipped).
    """
    x = np.asarray(signal, float)
    if not 1e3 <= sample_rate <= 1e7:
        raise ValueError(f"sample_rate = {sample_rate!r} Hz is out of range: must be in [1000, 1e7]")
    if not 0.1 <= seconds <= 30:
        raise ValueError(f"seconds = {seconds!r} is out of range: must be in [0.1, 30]")
    if not 0 < peak <= 1:
        raise ValueError(f"peak = {peak!r} is out of range: must be in (0, 1]")
    per, out = period * sample_rate, period * RATE                 # samples per period, in and out
    steady = x[len(x) // 2:]
    whole = int(math.floor(len(steady) / per)) if per > 0 else 0
    if whole < 1 or not np.all(np.isfinite(steady)):
        raise ValueError("signal must hold at least two periods of finite values")
    # the repeated block: m whole periods, m chosen (of the longer half) so that m periods are a
    # whole number of output samples to the closest, which keeps the pitch (a rate ratio's
    # rounding would shift every line)
    m = min(range(max(1, whole // 2), whole + 1), key=lambda k: abs(round(k * out) - k * out) / (k * out))
    block = steady[len(steady) - int(round(m * per)):]
    from scipy.signal import resample
    y = resample(block - block.mean(), int(round(m * out)))        # periodic: FFT resampling is exact
    n = int(round(seconds * RATE))
    y = np.tile(y, math.ceil(n / len(y)))[:n]
    fade = min(int(_FADE * RATE), n // 4)
    ramp = np.linspace(0.0, 1.0, fade)
    y[:fade] *= ramp
    y[n - fade:] *= ramp[::-1]
    top = float(np.abs(y).max())
    if gain is None:
        gain = peak / top if top > 0 else 1.0
    return Sound(np.clip(gain * y, -1.0, 1.0), RATE, float(gain), unit, source)


def acceleration_sound(response, quantity: str = "pinion_y", **options) -> Sound:
    """The acceleration of one coordinate of a run, as sound.

    Parameters
    ----------
    response : Response
    quantity : str
        ``pinion_x`` … ``gear_theta``.
    **options : dict
        ``seconds``, ``peak`` or ``gain`` of :func:`sonify`.
    """
    from .analysis import signal
    x, unit = signal(response, quantity, "acceleration")
    return sonify(x, response.sample_rate, 1 / response.mesh_frequency, unit=unit,
                  source=f"{quantity} acceleration", **options)


def pressure_sound(response, transfer_functions=None, member: str = "gear", **options) -> Sound:
    """The sound pressure a run radiates, as sound: the member's accelerations along and off the
    line of action, each filtered by the magnitude of its transfer function (zero phase, only
    where the table covers), added.

    Parameters
    ----------
    response : Response
    transfer_functions : TransferFunctions, optional
        As for :func:`gearlab.acoustics.sound_pressure_levels` (its physical estimate by default).
    member : str
        ``"gear"``, ``"pinion"`` or ``"both"``.
    **options : dict
        ``seconds``, ``peak`` or ``gain`` of :func:`sonify`.
    """
    from .acoustics import _MEMBERS, radiator_estimate
    if member not in _MEMBERS:
        raise ValueError(f"member = {member!r} is not one of {', '.join(map(repr, _MEMBERS))}")
    tf = radiator_estimate() if transfer_functions is None else transfer_functions
    n = len(response.t)
    f = np.fft.rfftfreq(n, 1 / response.sample_rate)
    inside = tf.covers(f) & (f > 0)
    loa, oloa = np.zeros_like(f), np.zeros_like(f)
    if inside.any():
        loa[inside], oloa[inside] = tf(f[inside])
    p = np.zeros(n)
    for who in _MEMBERS[member]:
        for gamma, c in ((loa, "y"), (oloa, "x")):
            a = response.acceleration[f"{who}_{c}"]
            p += np.fft.irfft(np.fft.rfft(a - a.mean()) * gamma, n)
    return sonify(p, response.sample_rate, 1 / response.mesh_frequency, unit="Pa",
                  source=f"sound pressure of the {member}", **options)
