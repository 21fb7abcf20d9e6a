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

import ipywidgets as W

from .. import presets
from ..acoustics import load_transfer_functions, sound_pressure_levels
from ..params import MODELS, PHASE_DISTRIBUTIONS, WAVINESS, Operating
from ..simulate import simulate
from ..plot import Panel, views
from ..audio import pressure_sound
from .a11y import Listen, PageFixes
from .base import MAX_RUN_STEPS, App, preset_pair

__all__ = ["NoiseDashboard", "NoiseSettings", "TRANSFER_CHOICES"]

TRANSFER_CHOICES = ("physical estimate", "measured file")
_HARMONICS = 5
_LOAD_PERIODS = 3


@dataclass(frozen=True)
class NoiseSettings:
    """Every control of the noise dashboard, SI units (the defaults: seed 002's Fig. 5 case)."""

    preset: str = "unity"
    speed_rpm: float = 4000.0
    torque: float = 22.6
    mesh_model: str = "tooth-pair"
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
            mesh_model=self.mesh_model, waviness=self.waviness, waviness_pinion=self.waviness_pinion,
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
    "mesh_model": (W.Dropdown, dict(options=list(MODELS), description="mesh model")),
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
        self.message.add_class("gearlab-status")
        page = W.VBox([
            self.fixes,
            W.HTML("<h3 style='margin:4px 0'>gearlab noise: tooth-pair friction, flank waviness "
                   "and radiated sound</h3>"),
            self.message,
            W.HBox([W.VBox([c[n] for n in ("preset", "speed_rpm", "torque", "duration", "mesh_model",
                                           "tooth_separation")]),
                    W.VBox([c[n] for n in ("waviness", "waviness_pinion", "waviness_gear", "waviness_per_m",
                                           "waviness_distribution", "seed")]),
                    W.VBox([c[n] for n in ("mu_mean", "sliding_velocity_scale", "member", "transfer")]
                           + [self.upload])],
                   layout=W.Layout(flex_flow="row wrap")),
            W.HBox([self.keep, self.clear, self.reset]),
            self.listen.widget,
            W.GridBox([self.spl_panel.widget, self.load_panel.widget, self.table],
                      layout=W.Layout(grid_template_columns="repeat(auto-fit, minmax(420px, 1fr))",
                                      grid_gap="6px")),
        ])
        page.add_class("gearlab-app")
        return page

    def _build_panels(self) -> None:
        self.spl_panel = Panel("sound pressure level")
        self.load_panel = Panel("tooth pair loads")
        self.table = W.HTML(layout=W.Layout(padding="8px"))
        self.fixes = PageFixes()
        self.listen = Listen("predicted sound pressure", self._sound)
        self.observe(lambda _: self.listen.forget(), names="result")

    def _sound(self):
        """The sound pressure of the run on the panels, as sound (None before a run)."""
        if self.result is None:
            return None
        return pressure_sound(self.response, self.levels.transfer_functions, self.levels.member)

    def _run(self, settings, custom):
        pair, op, scenario, duration = settings.parameters()
        tf = settings.transfer_functions(custom)
        response = simulate(pair, op, scenario, duration=duration, max_steps=MAX_RUN_STEPS)
        return response, sound_pressure_levels(response, tf, harmonics=_HARMONICS, member=settings.member)

    @staticmethod
    def _summary(settings, result) -> str:
        r, levels = result
        note = ("<b>transfer functions: a physical estimate</b> (levels for comparison, not absolute)"
                if levels.transfer_functions.is_estimate else html.escape(levels.transfer_functions.source))
        return (f"{settings.preset} pair, {settings.speed_rpm:g} rpm, {settings.torque:g} N·m, "
                f"{settings.mesh_model}, {settings.waviness} flanks: f_m = {r.mesh_frequency:.0f} Hz, "
                f"overall {levels.overall():.1f} dB; {note}")

    def _render(self, result, base):
        """What the panels (view, baseline view) and the levels table show."""
        r, levels = result
        return ({self.spl_panel: (views.sound(levels), views.sound(base[1]) if base else None),
                 self.load_panel: (views.pair_loads(r, _LOAD_PERIODS), None)},
                {self.table: _levels_html(levels, base)})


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
