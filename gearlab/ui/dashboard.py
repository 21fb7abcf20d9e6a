"""The explorer dashboard: controls and four linked panels of one run (``apps/explorer.ipynb``).

The widget layer holds no physics: it turns control values into parameter objects, calls
:func:`gearlab.simulate` and the analysis functions, and puts the arrays on bqplot marks.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass

import bqplot as bq
import ipywidgets as W
import numpy as np

from .. import presets
from ..analysis import envelope, phase_portrait, poincare_section, psd, std_table
from ..meshdata import constant_stiffness, load_stiffness_csv, rectangular_stiffness, sinusoidal_stiffness
from ..params import NOISE_MODELS, Operating, Scenario
from ..simulate import simulate
from ..stiffness import mesh_stiffness
from .base import GREY as _GREY
from .base import TRACE_POINTS, App, axes, figure, preset_pair

__all__ = ["Dashboard", "Settings", "TRACE_POINTS", "STIFFNESS_CHOICES"]

#: where the mesh stiffness comes from; the shapes take the pair's own potential-energy values
STIFFNESS_CHOICES = ("potential energy", "constant", "sinusoidal", "rectangular", "custom file")

_BINS = TRACE_POINTS // 2
_COLORS = {"pinion": "#1f77b4", "gear": "#d62728"}


@dataclass(frozen=True)
class Settings:
    """Every control of the dashboard, in SI units (the defaults are the embedded demo)."""

    preset: str = "seed"
    speed_rpm: float = 2000.0
    torque: float = 2340.7
    random_error: bool = False
    random_friction: bool = False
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
        scenario = Scenario(random_error=self.random_error, random_friction=self.random_friction,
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
    "speed_rpm": (W.FloatSlider, dict(min=100, max=10000, step=50, description="speed (rpm)")),
    "torque": (W.FloatSlider, dict(min=0, max=6000, step=10, description="torque (N·m)")),
    "random_error": (W.Checkbox, dict(description="random transmission error")),
    "random_friction": (W.Checkbox, dict(description="random friction parameters")),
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
        return W.VBox([
            W.HTML("<h3 style='margin:4px 0'>gearlab explorer: vibration of a spur gear pair</h3>"),
            self.message,
            W.HBox([W.VBox([c[n] for n in ("preset", "speed_rpm", "torque", "duration", "coordinate",
                                           "window", "stiffness")] + [self.upload]),
                    W.VBox([c[n] for n in ("random_error", "te_noise_std", "noise_model", "seed")]),
                    W.VBox([c[n] for n in ("random_friction", "mu_mean", "mu_std", "contact_noise_std")])],
                   layout=W.Layout(flex_flow="row wrap")),
            W.HBox([self.keep, self.clear, self.reset]),
            W.GridBox([self.trace_fig, self.psd_fig, self.phase_fig, self.stats],
                      layout=W.Layout(grid_template_columns="repeat(auto-fit, minmax(420px, 1fr))",
                                      grid_gap="6px")),
        ])

    # -- construction --------------------------------------------------------------------
    def _build_panels(self) -> None:
        sx, sy, ax = axes("t (s)", "acceleration (m/s²)")
        self._trace = {k: bq.Lines(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy},
                                   colors=[_COLORS[k]], stroke_width=1.2, labels=[k], display_legend=True,
                                   opacities=[0.85])
                       for k in ("pinion", "gear")}
        self._trace_base = {k: bq.Lines(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy},
                                        colors=[_GREY], stroke_width=1) for k in ("pinion", "gear")}
        self._trace_y_axis = ax[1]
        self.trace_fig = figure("acceleration", [*self._trace_base.values(), *self._trace.values()], ax)
        self.trace_fig.legend_location = "top-right"

        sx, sy, ax = axes("f (Hz)", "PSD ((m/s²)²/Hz)", log_y=True)
        self._psd_x_axis, self._psd_y_axis, self._psd_scale, self._psd_x_scale = ax[0], ax[1], sy, sx
        self._psd = bq.Lines(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy}, colors=["#2ca02c"],
                             stroke_width=1.2)
        self._psd_base = bq.Lines(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy}, colors=[_GREY],
                                  stroke_width=1)
        self._harmonics = bq.Lines(x=np.zeros((2, 2)), y=np.ones((2, 2)), scales={"x": sx, "y": sy},
                                   colors=["#555555"], line_style="dashed", stroke_width=0.8)
        self._labels = bq.Label(x=np.zeros(0), y=np.zeros(0), text=[], scales={"x": sx, "y": sy},
                                font_size="11px", colors=["#333333"], align="middle")
        self._sidebands = bq.Scatter(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy},
                                     colors=["#ff7f0e"], default_size=30, marker="triangle-down")
        self.psd_fig = figure("spectrum (pinion, Welch; ▼ shaft-order sidebands)",
                               [self._psd_base, self._psd, self._harmonics, self._sidebands, self._labels], ax)

        sx, sy, ax = axes("DTE (m)", "DTE velocity (m/s)")
        self._phase = bq.Lines(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy}, colors=["#9467bd"],
                               stroke_width=0.8)
        self._phase_base = bq.Lines(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy}, colors=[_GREY],
                                    stroke_width=0.8)
        self._poincare = bq.Scatter(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy}, colors=["black"],
                                    default_size=12)
        self.phase_fig = figure("phase portrait of the DTE (•: Poincaré)",
                                 [self._phase_base, self._phase, self._poincare], ax)
        self.stats = W.HTML(layout=W.Layout(padding="8px"))

    def _run(self, settings, custom):
        pair, op, scenario, duration = settings.parameters()
        return simulate(pair, op, scenario, duration=duration, mesh=settings.mesh(pair, custom))

    @staticmethod
    def _summary(settings, response) -> str:
        return (f"{settings.preset} pair, {settings.speed_rpm:g} rpm, {settings.torque:g} N·m, "
                f"{settings.stiffness} stiffness: "
                f"f_m = {response.mesh_frequency:.0f} Hz, dt = {response.dt * 1e6:.2f} µs, "
                f"{len(response.t)} samples")

    # -- drawing -------------------------------------------------------------------------
    def _updates(self) -> list:
        """Every trait value the panels need for the current run and baseline: a list of
        (widget, {trait: value}), computed before anything is sent."""
        r, b = self.response, self.baseline
        c = self.controls["coordinate"].value
        unit = "rad/s²" if c == "theta" else "m/s²"
        none = (np.zeros(0), np.zeros(0))
        out = []
        for member in ("pinion", "gear"):
            for mark, resp in ((self._trace[member], r), (self._trace_base[member], b)):
                x, y = self._trace_data(resp, f"{member}_{c}") if resp is not None else none
                out.append((mark, {"x": x, "y": y}))
        out.append((self._trace_y_axis, {"label": f"{c} acceleration ({unit})"}))

        spec = psd(r, f"pinion_{c}")
        f_max, fm = 3.5 * r.mesh_frequency, r.mesh_frequency
        x, y = _log_envelope(spec, f_max)
        xb, yb = _log_envelope(psd(b, f"pinion_{c}"), f_max) if b is not None else none
        top = float(y.max())
        bottom = max(float(y.min()), top * 1e-10)              # ten decades, not the numerical floor
        self._peaks = [p for p in spec.peaks() if "×f_" in p.label]
        out += [(self._psd, {"x": x, "y": y}), (self._psd_base, {"x": xb, "y": yb}),
                (self._psd_scale, {"min": bottom, "max": top * 30}),
                (self._psd_x_scale, {"min": 0.0, "max": f_max}),
                (self._psd_x_axis, {"tick_values": np.arange(4) * fm}),      # ticks on the harmonics
                (self._harmonics, {"x": np.array([[fm, fm], [2 * fm, 2 * fm]]),
                                   "y": np.array([[bottom, top], [bottom, top]])}),
                (self._sidebands, {"x": np.array([p.frequency for p in self._peaks]),
                                   "y": np.array([p.density * 3 for p in self._peaks])}),
                (self._labels, {"x": np.array([fm, 2 * fm]), "y": np.array([top * 10, top * 10]),
                                "text": ["f_m", "2f_m"]}),
                (self._psd_y_axis, {"label": f"PSD (({unit})²/Hz)"})]

        for mark, resp in ((self._phase, r), (self._phase_base, b)):
            # the last TRACE_POINTS samples at full resolution: the limit cycle, or the cloud
            x, v = phase_portrait(resp, "dte") if resp is not None else none
            out.append((mark, {"x": x[-TRACE_POINTS:], "y": v[-TRACE_POINTS:]}))
        px, pv = poincare_section(r, "dte")
        out.append((self._poincare, {"x": px[-TRACE_POINTS:], "y": pv[-TRACE_POINTS:]}))
        out.append((self.stats, {"value": _stats_html(r, b) + _sideband_html(self._peaks)}))
        return out

    def _trace_data(self, response, name):
        """The last few mesh periods as computed, or the whole run as a min/max envelope."""
        t, a = response.t, response.acceleration[name]
        if self.controls["window"].value != "whole run":
            n = math.ceil(_WINDOW_PERIODS / response.mesh_frequency * response.sample_rate)
            t, a = t[-n:], a[-n:]
        return envelope(t, a, _BINS)



def _log_envelope(spec, f_max):
    """Spectrum up to f_max with at most TRACE_POINTS points, keeping the peaks."""
    keep = spec.frequency <= f_max
    f, p = spec.frequency[keep], np.maximum(spec.density[keep], np.finfo(float).tiny)
    return envelope(f, p, _BINS)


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
