"""The explorer dashboard: controls and four linked panels of one run (``apps/explorer.ipynb``).

The widget layer holds no physics: it turns control values into parameter objects, calls
:func:`gearlab.simulate` and the analysis functions, and puts the arrays on bqplot marks.
"""

from __future__ import annotations

import html
import re

import io
from dataclasses import dataclass

import ipywidgets as W

from .. import presets
from ..analysis import psd, std_table
from ..meshdata import constant_stiffness, load_stiffness_csv, rectangular_stiffness, sinusoidal_stiffness
from ..params import NOISE_MODELS, Operating, Scenario
from ..simulate import simulate
from ..stiffness import design_tip_relief, mesh_stiffness
from ..plot import Panel, views
from .base import MAX_RUN_STEPS, TRACE_POINTS, App, close_widgets, preset_pair
from ..audio import acceleration_sound
from .a11y import Listen, PageFixes
from .meshview import MeshView

__all__ = ["Dashboard", "Settings", "TRACE_POINTS", "STIFFNESS_CHOICES", "TIP_RELIEF"]

#: tip relief: none, or the classical one for this torque or for the preset's design torque
TIP_RELIEF = ("none", "designed for this torque", "designed for the preset's torque")

#: where the mesh stiffness comes from; the shapes take the pair's own potential-energy values
STIFFNESS_CHOICES = ("potential energy", "constant", "sinusoidal", "rectangular", "custom file")


@dataclass(frozen=True)
class Settings:
    """Every control of the dashboard, in SI units (the defaults are the embedded demo)."""

    preset: str = "study"
    speed_rpm: float = 2000.0
    torque: float = 2340.7
    random_error: bool = False
    random_friction: bool = False
    tooth_separation: bool = True
    backlash: float = 0.0
    tip_relief: str = "none"
    te_noise_std: float = 5e-6
    noise_model: str = "band-limited"
    mu_mean: float = 0.109
    mu_std: float = 0.05
    contact_noise_std: float = 1e-3
    seed: int = 0
    duration: float = 0.2
    coordinate: str = "y"
    window: str = "10 mesh periods"
    stiffness: str = "potential energy"

    def parameters(self):
        """(pair, operating, scenario, duration) for the library; raises on a bad value."""
        pair = preset_pair(self.preset)
        if self.tip_relief not in TIP_RELIEF:
            raise ValueError(f"tip relief {self.tip_relief!r} is not one of {', '.join(TIP_RELIEF)}")
        if self.tip_relief != "none" and self.torque > 0:
            pair = design_tip_relief(pair, self.torque if self.tip_relief == "designed for this torque"
                                     else presets.PRESETS[self.preset][1]().torque)
        scenario = Scenario(random_error=self.random_error, random_friction=self.random_friction,
                            tooth_separation=self.tooth_separation, backlash=self.backlash,
                            te_noise_std=self.te_noise_std, noise_model=self.noise_model,
                            mu_mean=self.mu_mean, mu_std=self.mu_std,
                            contact_noise_std=self.contact_noise_std, seed=self.seed)
        return pair, Operating(self.speed_rpm, self.torque), scenario, self.duration

    def mesh(self, pair, custom: bytes | None):
        """The mesh stiffness to run with (None: potential energy). The shapes keep the
        potential-energy stiffness's mean (constant), mean and swing (sinusoidal), or
        single- and double-contact values (rectangular); ``custom`` is an uploaded CSV."""
        if self.stiffness not in STIFFNESS_CHOICES:
            raise ValueError(f"stiffness {self.stiffness!r} is not one of {', '.join(STIFFNESS_CHOICES)}")
        if self.stiffness == "potential energy":
            return None
        if self.stiffness == "custom file":
            if not custom:
                raise ValueError("choose a stiffness CSV file to upload first "
                                 "(header phase,stiffness_N_per_m or position_m,stiffness_N_per_m)")
            return load_stiffness_csv(io.StringIO(custom.decode("utf-8", errors="replace")), pair)
        k = mesh_stiffness(pair).stiffness
        lo, hi = float(k.min()), float(k.max())
        if self.stiffness == "constant":
            return constant_stiffness(pair, float(k.mean()))
        if self.stiffness == "sinusoidal":
            return sinusoidal_stiffness(pair, (hi + lo) / 2, (hi - lo) / (hi + lo))
        return rectangular_stiffness(pair, lo, hi)


# (widget factory, keyword arguments) for each setting; ranges clamp what the page may send
_CONTROLS = {
    "preset": (W.Dropdown, dict(options=list(presets.PRESETS), description="preset")),
    # up to 35000 rpm: past the first parametric tongue (f_m ≈ 2 f_n) of both presets, near
    # 14300 rpm for the study pair and 30700 rpm for the unity pair
    "speed_rpm": (W.FloatSlider, dict(min=100, max=35000, step=50, description="speed (rpm)")),
    "torque": (W.FloatSlider, dict(min=0, max=6000, step=10, description="torque (N·m)")),
    "random_error": (W.Checkbox, dict(description="random transmission error")),
    "random_friction": (W.Checkbox, dict(description="random friction parameters")),
    "tooth_separation": (W.Checkbox, dict(description="teeth may separate")),
    "backlash": (W.FloatSlider, dict(min=0, max=200e-6, step=5e-6, readout_format=".1e",
                                     description="backlash (m), 0: none")),
    "tip_relief": (W.Dropdown, dict(options=list(TIP_RELIEF), description="tip relief")),
    "te_noise_std": (W.FloatSlider, dict(min=0, max=20e-6, step=0.5e-6, readout_format=".1e",
                                         description="TE noise σ (m)")),
    "noise_model": (W.Dropdown, dict(options=list(NOISE_MODELS), description="noise model")),
    "mu_mean": (W.FloatSlider, dict(min=0, max=0.3, step=0.005, readout_format=".3f", description="μ0")),
    "mu_std": (W.FloatSlider, dict(min=0, max=0.15, step=0.005, readout_format=".3f", description="σ_μ")),
    "contact_noise_std": (W.FloatSlider, dict(min=0, max=5e-3, step=1e-4, readout_format=".1e",
                                              description="σ_s (m)")),
    "seed": (W.BoundedIntText, dict(min=0, max=2**31 - 1, description="seed")),
    "duration": (W.FloatSlider, dict(min=0.02, max=1.0, step=0.02, description="duration (s)")),
    "coordinate": (W.Dropdown, dict(options=[("x (off the line of action)", "x"),
                                             ("y (along the line of action)", "y"), ("θ (torsion)", "theta")],
                                    description="coordinate")),
    "window": (W.Dropdown, dict(options=["10 mesh periods", "whole run"], description="trace shows")),
    "stiffness": (W.Dropdown, dict(options=list(STIFFNESS_CHOICES), description="mesh stiffness")),
}
_WINDOW_PERIODS = 10


class Dashboard(App):
    """The gearlab explorer: pick a pair and an operating point, toggle the random sources,
    and read the acceleration traces, spectrum, phase portrait and statistics of one run.

    Parameters
    ----------
    background : bool
        Run simulations in a worker thread (the page stays responsive and stale results
        are dropped). ``False`` runs them in the caller, for scripts and tests.
    **settings
        Any field of :class:`Settings` (SI units), e.g. ``Dashboard(preset="unity",
        random_error=True)``.

    Examples
    --------
    >>> from gearlab.ui import Dashboard
    >>> d = Dashboard(random_error=True, duration=0.05, background=False)
    >>> d.response.scenario.random_error
    True
    """

    settings_class = Settings
    controls_spec = _CONTROLS
    upload_spec = ("stiffness", "custom file", "stiffness CSV", ".csv")

    @property
    def response(self):
        """The run on the panels (a :class:`gearlab.Response`), or None before the first."""
        return self.result

    def _layout(self):
        c = self.controls
        self.message.add_class("gearlab-status")
        page = W.VBox([
            self.fixes,
            W.HTML("<h3 style='margin:4px 0'>gearlab explorer: vibration of a spur gear pair</h3>"),
            self.message,
            W.HBox([W.VBox([c[n] for n in ("preset", "speed_rpm", "torque", "duration", "coordinate",
                                           "window", "stiffness", "tooth_separation", "backlash",
                                           "tip_relief")] + [self.upload]),
                    W.VBox([c[n] for n in ("random_error", "te_noise_std", "noise_model", "seed")]),
                    W.VBox([c[n] for n in ("random_friction", "mu_mean", "mu_std", "contact_noise_std")])],
                   layout=W.Layout(flex_flow="row wrap")),
            W.HBox([self.keep, self.clear, self.reset]),
            self.listen.widget,
            W.GridBox([self.trace_panel.widget, self.psd_panel.widget, self.phase_panel.widget, self.stats],
                      layout=W.Layout(grid_template_columns="repeat(auto-fit, minmax(420px, 1fr))",
                                      grid_gap="6px")),
            self.mesh_toggle,
            self.mesh_box,
        ])
        page.add_class("gearlab-app")
        return page

    # -- construction --------------------------------------------------------------------
    def _build_panels(self) -> None:
        self.trace_panel = Panel("acceleration")
        self.psd_panel = Panel("spectrum")
        self.phase_panel = Panel("phase portrait")
        self.stats = W.HTML(layout=W.Layout(padding="8px"))
        self.fixes = PageFixes()
        self.listen = Listen("pinion acceleration", self._sound)
        self.observe(lambda _: self.listen.forget(), names="result")
        # the gears themselves, drawn when the student opens the panel (and redrawn with each run);
        # a real button opens it (an Accordion's title takes no focus: no keyboard could open it)
        self.mesh_toggle = W.ToggleButton(description="the gears in mesh (animated)", icon="chevron-right",
                                          tooltip="show or hide the animated picture of the mesh",
                                          layout=W.Layout(width="auto", align_self="flex-start"))
        self.mesh_toggle.add_class("gearlab-disclosure")
        self.mesh_box = W.Box(layout=W.Layout(display="none"))
        self.mesh_toggle.observe(lambda _: self._show_mesh(), names="value")
        self.observe(lambda _: self._show_mesh(), names="result")

    def _sound(self):
        """The pinion's acceleration in the coordinate shown, as sound (None before a run)."""
        if self.response is None:
            return None
        return acceleration_sound(self.response, f"pinion_{self.controls['coordinate'].value}")

    def _show_mesh(self) -> None:
        shown = self.mesh_toggle.value
        self.mesh_toggle.icon = "chevron-down" if shown else "chevron-right"
        self.mesh_box.layout.display = None if shown else "none"
        if not shown or self.response is None:
            return
        old = self.mesh_box.children
        r = self.response
        self.mesh_box.children = [MeshView(r.pair, r.operating, r)]
        for w in old:
            close_widgets(w)

    def _run(self, settings, custom):
        pair, op, scenario, duration = settings.parameters()
        return simulate(pair, op, scenario, duration=duration, mesh=settings.mesh(pair, custom),
                        max_steps=MAX_RUN_STEPS)

    @staticmethod
    def _summary(settings, response) -> str:
        f = response.contact_fractions
        factor = f", dynamic factor {response.dynamic_factor:.2f}" if settings.torque > 0 else ""
        back = f", on the back flanks {f['back']:.0%}" if settings.backlash > 0 else ""
        return (f"{settings.preset} pair, {settings.speed_rpm:g} rpm, {settings.torque:g} N·m, "
                f"{settings.stiffness} stiffness: "
                f"f_m = {response.mesh_frequency:.0f} Hz, dt = {response.dt * 1e6:.2f} µs, "
                f"{len(response.t)} samples; <b>teeth out of contact {f['separated']:.0%} of the time{back}</b>"
                f"{factor}; <span title='started {html.escape(response.start, quote=True)}'>started "
                f"{html.escape(re.sub(r' [(][^)]*[)]', '', response.start))}</span>{_sampling_note(response)}")

    # -- drawing -------------------------------------------------------------------------
    def _render(self, r, b):
        """What the panels (view, baseline view) and the statistics block show."""
        c = self.controls["coordinate"].value
        periods = None if self.controls["window"].value == "whole run" else _WINDOW_PERIODS

        def views_of(response):
            spec = psd(response, f"pinion_{c}")
            return spec, (views.trace(response, c, periods), views.spectrum(spec), views.phase(response))

        spec, now = views_of(r)
        base = views_of(b)[1] if b is not None else (None, None, None)
        panels = dict(zip((self.trace_panel, self.psd_panel, self.phase_panel), zip(now, base)))
        peaks = [p for p in spec.peaks() if "×f_" in p.label]
        return panels, {self.stats: _stats_html(r, b) + _sideband_html(peaks)}


#: fewer samples per mesh period than this and the summary says what the figures can show
FEW_SAMPLES = 10


def _sampling_note(response) -> str:
    """A sentence for the summary when the figures have too few samples per mesh period to show a waveform."""
    n = response.samples_per_mesh_period
    if n >= FEW_SAMPLES:
        return ""
    return (f"<br><b>Only {n:.3g} samples per mesh period</b> at this speed: a sample is kept at every "
            "time step, and the step is set by the fastest vibration of the gears, not by the speed. That is "
            "enough to compute the motion accurately but too few to draw it: the trace joins its dots with "
            "straight lines (a zigzag, not the real curve), the phase portrait is a polygon, and the spectrum "
            f"stops at {n / 2:.3g} × f_m. The standard deviations are averaged over every instant, not over "
            "the dots, so they stay right.")


def _sideband_html(peaks) -> str:
    if not peaks:
        return ("<p style='margin-top:10px'><b>sidebands</b>: none matching shaft orders "
                "(per-tooth errors put them at f_m ± k f_pinion, f_m ± k f_gear)</p>")
    items = ", ".join(f"{p.label} ({p.frequency:.0f} Hz)" for p in peaks[:12])
    return f"<p style='margin-top:10px;max-width:420px'><b>sidebands at shaft orders</b>: {items}</p>"


def _stats_html(r, b) -> str:
    tab = std_table(r)
    base = std_table(b) if b is not None else None
    head = ("<tr style='border-bottom:1px solid #999'><th></th><th style='padding:2px 8px'>x (m/s²)</th>"
            "<th style='padding:2px 8px'>y (m/s²)</th><th style='padding:2px 8px'>θ (rad/s²)</th></tr>")
    rows = []
    for member in ("pinion", "gear"):
        cells = []
        for c in ("x", "y", "theta"):
            key = f"{member}_{c}"
            cell = f"{tab[key]:.4g}"
            if base is not None:
                change = 100 * (tab[key] / base[key] - 1) if base[key] else float("nan")
                cell += f"<br><span style='color:#666'>{change:+.1f} % vs baseline</span>"
            cells.append(f"<td style='text-align:right;padding:2px 8px'>{cell}</td>")
        rows.append(f"<tr><th style='text-align:left'>{member}</th>{''.join(cells)}</tr>")
    title = "<b>standard deviation of the accelerations</b>" + (
        " (grey: the baseline run)" if base is not None else " — press “keep as baseline” to compare")
    return f"{title}<table style='border-collapse:collapse;margin-top:6px'>{head}{''.join(rows)}</table>"
