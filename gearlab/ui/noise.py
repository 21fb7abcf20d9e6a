"""The noise dashboard (seed 002, ``apps/noise.ipynb``): tooth-pair model, flank waviness, and the
sound pressure level spectrum it radiates, with the load each tooth pair carries.

No physics here: the controls become a :class:`gearlab.Scenario`, and the panels draw what
:func:`gearlab.simulate` and :func:`gearlab.acoustics.sound_pressure_levels` return.
"""

from __future__ import annotations

import html
import io
import math
from dataclasses import dataclass

import bqplot as bq
import ipywidgets as W
import numpy as np

from .. import presets
from ..acoustics import load_transfer_functions, sound_pressure_levels
from ..analysis import envelope
from ..params import MODELS, PHASE_DISTRIBUTIONS, WAVINESS, Operating
from ..simulate import simulate
from .base import GREY, TRACE_POINTS, App, axes, figure, preset_pair

__all__ = ["NoiseDashboard", "NoiseSettings", "TRANSFER_CHOICES"]

TRANSFER_CHOICES = ("physical estimate", "measured file")
_HARMONICS = 5
_LOAD_PERIODS = 3
_SLOT_COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd"]


@dataclass(frozen=True)
class NoiseSettings:
    """Every control of the noise dashboard, SI units (the defaults: seed 002's Fig. 5 case)."""

    preset: str = "unity"
    speed_rpm: float = 4000.0
    torque: float = 22.6
    model: str = "tooth-pair"
    waviness: str = "random"
    waviness_pinion: float = 1e-6
    waviness_gear: float = 0.0
    waviness_per_m: float = 800.0
    waviness_distribution: str = "uniform"
    mu_mean: float = 0.109
    sliding_velocity_scale: float = 0.0
    tooth_separation: bool = True
    seed: int = 0
    duration: float = 0.2
    member: str = "gear"
    transfer: str = "physical estimate"

    def parameters(self):
        """(pair, operating, scenario, duration) for the library; raises on a bad value."""
        pair = preset_pair(self.preset)
        if not (isinstance(self.waviness_per_m, (int, float)) and math.isfinite(self.waviness_per_m)):
            raise ValueError(f"waviness 1/λ = {self.waviness_per_m!r} 1/m must be a finite number")
        scenario = presets.noise_scenario(
            model=self.model, waviness=self.waviness, waviness_pinion=self.waviness_pinion,
            waviness_gear=self.waviness_gear, waviness_wavenumber=2 * math.pi * self.waviness_per_m,
            waviness_distribution=self.waviness_distribution, mu_mean=self.mu_mean,
            sliding_velocity_scale=self.sliding_velocity_scale, tooth_separation=self.tooth_separation,
            seed=self.seed)
        return pair, Operating(self.speed_rpm, self.torque), scenario, self.duration

    def transfer_functions(self, custom: bytes | None):
        """The transfer functions to use (None: the physical estimate); ``custom`` is an upload."""
        if self.transfer not in TRANSFER_CHOICES:
            raise ValueError(f"transfer {self.transfer!r} is not one of {', '.join(TRANSFER_CHOICES)}")
        if self.transfer == "physical estimate":
            return None
        if not custom:
            raise ValueError("choose a transfer function CSV to upload first "
                             "(header frequency_Hz,loa_Pa_per_m_s2,oloa_Pa_per_m_s2)")
        return load_transfer_functions(io.StringIO(custom.decode("utf-8", errors="replace")))


def _slider(lo, hi, step, label, fmt=None):
    kw = dict(min=lo, max=hi, step=step, description=label)
    return (W.FloatSlider, {**kw, "readout_format": fmt} if fmt else kw)


_CONTROLS = {
    "preset": (W.Dropdown, dict(options=list(presets.PRESETS), description="preset")),
    "speed_rpm": _slider(100, 10000, 50, "speed (rpm)"),
    "torque": _slider(0, 6000, 0.1, "torque (N·m)"),
    "model": (W.Dropdown, dict(options=list(MODELS), description="mesh model")),
    "waviness": (W.Dropdown, dict(options=list(WAVINESS), description="flank waviness")),
    "waviness_pinion": _slider(0, 10e-6, 0.1e-6, "H pinion (m)", ".1e"),
    "waviness_gear": _slider(0, 10e-6, 0.1e-6, "H gear (m)", ".1e"),
    "waviness_per_m": _slider(50, 3000, 1, "1/λ (1/m)", ".0f"),
    "waviness_distribution": (W.Dropdown, dict(options=list(PHASE_DISTRIBUTIONS), description="random phases")),
    "mu_mean": _slider(0, 0.3, 0.005, "μ0", ".3f"),
    "sliding_velocity_scale": _slider(0, 2, 0.05, "v0 (m/s), 0: Coulomb", ".2f"),
    "tooth_separation": (W.Checkbox, dict(description="teeth may separate")),
    "seed": (W.BoundedIntText, dict(min=0, max=2**31 - 1, description="seed")),
    "duration": _slider(0.05, 1.0, 0.05, "duration (s)"),
    "member": (W.Dropdown, dict(options=["gear", "pinion", "both"], description="radiating member")),
    "transfer": (W.Dropdown, dict(options=list(TRANSFER_CHOICES), description="transfer functions")),
}


class NoiseDashboard(App):
    """Seed 002 in a page: choose the mesh model, the flank waviness and the friction, and read
    the sound pressure level spectrum (dB re 20 µPa) with its mesh harmonics, the levels
    table, and the normal load of each tooth pair.

    Parameters
    ----------
    background : bool
        Run in a worker thread (``False``: in the caller, for scripts and tests).
    **settings
        Any field of :class:`NoiseSettings` (SI units).

    Examples
    --------
    >>> from gearlab.ui import NoiseDashboard
    >>> d = NoiseDashboard(duration=0.05, background=False)
    >>> d.levels.frequencies.round().tolist()[:2]
    [1867.0, 3733.0]
    """

    settings_class = NoiseSettings
    controls_spec = _CONTROLS
    upload_spec = ("transfer", "measured file", "transfer functions CSV", ".csv")

    @property
    def response(self):
        """The run on the panels, or None before the first."""
        return self.result[0] if self.result else None

    @property
    def levels(self):
        """Its :class:`gearlab.acoustics.SoundLevels`, or None before the first run."""
        return self.result[1] if self.result else None

    def _layout(self):
        c = self.controls
        return W.VBox([
            W.HTML("<h3 style='margin:4px 0'>gearlab noise: tooth-pair friction, flank waviness "
                   "and radiated sound</h3>"),
            self.message,
            W.HBox([W.VBox([c[n] for n in ("preset", "speed_rpm", "torque", "duration", "model",
                                           "tooth_separation")]),
                    W.VBox([c[n] for n in ("waviness", "waviness_pinion", "waviness_gear", "waviness_per_m",
                                           "waviness_distribution", "seed")]),
                    W.VBox([c[n] for n in ("mu_mean", "sliding_velocity_scale", "member", "transfer")]
                           + [self.upload])],
                   layout=W.Layout(flex_flow="row wrap")),
            W.HBox([self.keep, self.clear, self.reset]),
            W.GridBox([self.spl_fig, self.load_fig, self.table],
                      layout=W.Layout(grid_template_columns="repeat(auto-fit, minmax(420px, 1fr))",
                                      grid_gap="6px")),
        ])

    def _build_panels(self) -> None:
        sx, sy, ax = axes("f (Hz)", "SPL (dB re 20 µPa)")
        ax[1].tick_format = ".0f"
        self._spl_x_axis, self._spl_x, self._spl_y = ax[0], sx, sy
        self._spl = bq.Lines(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy}, colors=["#2ca02c"],
                             stroke_width=1.0, labels=["all lines"], display_legend=True)
        self._spl_base = bq.Lines(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy}, colors=[GREY],
                                  stroke_width=1.0)
        self._mesh = bq.Scatter(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy}, colors=["#d62728"],
                                default_size=40, labels=["mesh harmonics"], display_legend=True)
        self.spl_fig = figure("sound pressure level (LOA + OLOA, energy sum)",
                              [self._spl_base, self._spl, self._mesh], ax)
        self.spl_fig.legend_location = "top-right"
        sx, sy, ax = axes("t (s)", "normal load (N)")
        ax[1].tick_format = ".3~s"
        self._loads = [bq.Lines(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy},
                                colors=[_SLOT_COLORS[i]], stroke_width=1.2) for i in range(len(_SLOT_COLORS))]
        self._total = bq.Lines(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy}, colors=["black"],
                               stroke_width=1.0, line_style="dashed", labels=["total"], display_legend=True)
        self.load_fig = figure(f"load of each tooth pair slot, last {_LOAD_PERIODS} mesh periods",
                               [*self._loads, self._total], ax)
        self.table = W.HTML(layout=W.Layout(padding="8px"))

    def _run(self, settings, custom):
        pair, op, scenario, duration = settings.parameters()
        tf = settings.transfer_functions(custom)
        response = simulate(pair, op, scenario, duration=duration)
        return response, sound_pressure_levels(response, tf, harmonics=_HARMONICS, member=settings.member)

    @staticmethod
    def _summary(settings, result) -> str:
        r, levels = result
        note = ("<b>transfer functions: a physical estimate</b> (levels for comparison, not absolute)"
                if levels.transfer_functions.is_estimate else html.escape(levels.transfer_functions.source))
        return (f"{settings.preset} pair, {settings.speed_rpm:g} rpm, {settings.torque:g} N·m, "
                f"{settings.model}, {settings.waviness} flanks: f_m = {r.mesh_frequency:.0f} Hz, "
                f"overall {levels.overall():.1f} dB; {note}")

    def _updates(self) -> list:
        (r, levels), base = self.result, self.baseline
        none = (np.zeros(0), np.zeros(0))
        out = []
        for mark, lv in ((self._spl, levels), (self._spl_base, base[1] if base else None)):
            x, y = envelope(lv.line_frequencies, lv.line_total, TRACE_POINTS // 2) if lv is not None else none
            out.append((mark, {"x": x, "y": y}))
        top = float(max(levels.line_total.max(), levels.total.max()))
        f_m = levels.mesh_frequency
        out += [(self._mesh, {"x": levels.frequencies, "y": levels.total}),
                (self._spl_y, {"min": top - 90.0, "max": top + 5.0}),      # 90 dB of range, not the floor
                (self._spl_x, {"min": 0.0, "max": (_HARMONICS + 0.5) * f_m}),
                (self._spl_x_axis, {"tick_values": levels.frequencies})]
        n = math.ceil(_LOAD_PERIODS / r.mesh_frequency * r.sample_rate)
        t = r.t[-n:]
        for i, mark in enumerate(self._loads):
            if i < r.pair_loads.shape[1]:
                x, y = envelope(t, r.pair_loads[-n:, i], TRACE_POINTS // 2)
                out.append((mark, {"x": x, "y": y, "labels": [f"slot {i}"], "display_legend": True}))
            else:
                out.append((mark, {"x": none[0], "y": none[1], "display_legend": False}))
        x, y = envelope(t, r.mesh_force[-n:], TRACE_POINTS // 2)
        out += [(self._total, {"x": x, "y": y}), (self.table, {"value": _levels_html(levels, base)})]
        return out


def _levels_html(levels, base) -> str:
    """The levels at the mesh harmonics, with the change against the baseline."""
    ref = base[1] if base else None
    head = "".join(f"<th style='padding:2px 8px'>{h}</th>" for h in ("harmonic", "f (Hz)", "LOA", "OLOA", "total"))
    rows = []
    for i, (n, f) in enumerate(zip(levels.harmonics, levels.frequencies)):
        cells = [f"{n}", f"{f:.0f}"]
        for key in ("loa", "oloa", "total"):
            v = getattr(levels, key)[i]
            cell = f"{v:.1f}"
            if ref is not None and i < len(ref.harmonics):
                cell += f"<br><span style='color:#666'>{v - getattr(ref, key)[i]:+.1f} dB</span>"
            cells.append(cell)
        rows.append("<tr>" + "".join(f"<td style='text-align:right;padding:2px 8px'>{c}</td>" for c in cells) + "</tr>")
    non_mesh = levels.line_total[levels.non_mesh()]
    strongest = f"{non_mesh.max():.1f} dB" if non_mesh.size else "none"
    title = "<b>sound pressure level at the mesh harmonics, dB re 20 µPa</b>" + (
        " (grey: change against the baseline)" if ref is not None else " — “keep as baseline” to compare")
    return (f"{title}<table style='border-collapse:collapse;margin-top:6px'><tr>{head}</tr>{''.join(rows)}</table>"
            f"<p>overall (mesh harmonics): <b>{levels.overall():.1f} dB</b>; strongest line between the "
            f"harmonics: <b>{strongest}</b></p>"
            f"<p style='color:#666;max-width:420px'>{html.escape(levels.transfer_functions.source)}</p>")
