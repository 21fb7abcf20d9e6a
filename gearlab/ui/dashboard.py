"""The explorer dashboard: controls, four linked panels, and a runner that drops stale results.

The widget layer holds no physics: it turns control values into parameter objects, calls
:func:`gearlab.simulate` and the analysis functions, and puts the arrays on bqplot marks.
"""

from __future__ import annotations

import html
import io
import logging
import math
import threading
from dataclasses import dataclass, fields
from urllib.parse import parse_qs

import bqplot as bq
import ipywidgets as W
import numpy as np

from .. import presets
from ..analysis import envelope, phase_portrait, poincare_section, psd, std_table
from ..meshdata import constant_stiffness, load_stiffness_csv, rectangular_stiffness, sinusoidal_stiffness
from ..params import NOISE_MODELS, Operating, Scenario
from ..simulate import simulate
from ..stiffness import mesh_stiffness

__all__ = ["Dashboard", "Settings", "TRACE_POINTS", "STIFFNESS_CHOICES"]

#: where the mesh stiffness comes from; the shapes take the pair's own potential-energy values
STIFFNESS_CHOICES = ("potential energy", "constant", "sinusoidal", "rectangular", "custom file")

log = logging.getLogger(__name__)

#: the most points any line carries to the browser
TRACE_POINTS = 1600
_BINS = TRACE_POINTS // 2
_COLORS = {"pinion": "#1f77b4", "gear": "#d62728"}
_GREY = "#b0b0b0"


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
        if self.preset not in presets.PRESETS:
            raise ValueError(f"preset {self.preset!r} is not one of {', '.join(presets.PRESETS)}")
        pair = presets.PRESETS[self.preset][0]()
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


def _preset_defaults(name: str) -> dict:
    op = presets.PRESETS[name][1]()
    return {"preset": name, "speed_rpm": op.speed_rpm, "torque": op.torque}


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


def _kernel_loop():
    """The running IPython kernel's event loop, or None outside a kernel."""
    try:
        from IPython import get_ipython
        return getattr(getattr(get_ipython(), "kernel", None), "io_loop", None)
    except ImportError:
        return None


class _Latest:
    """Run the newest submitted job in a worker thread; results of superseded jobs are dropped.

    Inside a kernel the result is applied on the kernel's own event loop (where widget
    messages are normally sent from); elsewhere in the worker thread.
    """

    def __init__(self, work, apply):
        self._work, self._apply = work, apply
        self._loop_of_kernel = _kernel_loop()
        self._cv = threading.Condition()
        self._job = None
        self._busy = 0                                  # jobs taken but not yet finished
        self._generation = 0
        threading.Thread(target=self._loop, daemon=True).start()

    def submit(self, job) -> None:
        with self._cv:
            self._generation += 1
            self._job = (self._generation, job)
            self._cv.notify_all()

    def wait(self, timeout: float = 60.0) -> bool:
        with self._cv:
            return self._cv.wait_for(lambda: self._job is None and self._busy == 0, timeout)

    def _loop(self) -> None:
        while True:
            with self._cv:
                self._cv.wait_for(lambda: self._job is not None)
                generation, job = self._job
                self._job = None
                self._busy += 1
            result = self._work(job)
            if self._loop_of_kernel is not None:
                self._loop_of_kernel.add_callback(self._finish, generation, result)
            else:
                self._finish(generation, result)

    def _finish(self, generation, result) -> None:
        with self._cv:
            if generation == self._generation:          # nothing newer was asked for meanwhile
                self._apply(result)
            self._busy -= 1
            self._cv.notify_all()


def _axes(fig_title, xlabel, ylabel, log_y=False):
    sx, sy = bq.LinearScale(), (bq.LogScale() if log_y else bq.LinearScale())
    ax = [bq.Axis(scale=sx, label=xlabel, num_ticks=5,
                  tick_format=".3~s" if xlabel.startswith("f") else (".4~f" if xlabel.startswith("t") else ".1~e")),
          bq.Axis(scale=sy, label=ylabel, orientation="vertical", tick_format=".2~e", label_offset="55px")]
    return sx, sy, ax


def _figure(title, marks, axes):
    return bq.Figure(title=title, marks=marks, axes=axes, animation_duration=0,
                     fig_margin=dict(top=40, bottom=45, left=75, right=15),
                     layout=W.Layout(width="100%", height="300px", min_width="320px"))


class Dashboard:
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

    def __init__(self, *, background: bool = True, **settings):
        unknown = set(settings) - {f.name for f in fields(Settings)}
        if unknown:
            raise TypeError(f"Dashboard got unknown settings {sorted(unknown)}; "
                            f"choose from {[f.name for f in fields(Settings)]}")
        preset = settings.get("preset", "seed")
        if preset not in presets.PRESETS:
            raise ValueError(f"preset {preset!r} is not one of {', '.join(presets.PRESETS)}")
        self.defaults = Settings(**{**_preset_defaults(preset), **settings})
        Settings(**{**vars(self.defaults)}).parameters()        # refuse bad defaults at once
        self.response = None
        self.baseline = None
        self._building = True
        self.controls = {}
        for name, (factory, kwargs) in _CONTROLS.items():
            w = factory(value=getattr(self.defaults, name), style={"description_width": "150px"},
                        layout=W.Layout(width="360px"), **kwargs)
            if hasattr(w, "continuous_update"):
                w.continuous_update = False                       # expensive: update on release
            w.observe(self._changed, names="value")
            self.controls[name] = w
        self.message = W.HTML(value="<i>Preparing the solver: the first run compiles or loads it…</i>")
        self.keep = W.Button(description="keep as baseline", icon="thumb-tack",
                             tooltip="overlay this run in grey on every panel")
        self.clear = W.Button(description="clear baseline")
        self.reset = W.Button(description="reset to defaults", icon="undo")
        self.upload = W.FileUpload(accept=".csv", multiple=False, description="stiffness CSV")
        self.upload.observe(self._uploaded, names="value")
        self._custom = None                                  # bytes of the uploaded stiffness table
        self.keep.on_click(lambda _: self._keep_baseline())
        self.clear.on_click(lambda _: self._clear_baseline())
        self.reset.on_click(lambda _: self.set(**vars(self.defaults)))
        self._build_panels()
        self._building = False
        self.widget = W.VBox([
            W.HTML("<h3 style='margin:4px 0'>gearlab explorer: vibration of a spur gear pair</h3>"),
            self.message,
            W.HBox([W.VBox([self.controls[n] for n in ("preset", "speed_rpm", "torque", "duration", "coordinate",
                                                       "window", "stiffness")] + [self.upload]),
                    W.VBox([self.controls[n] for n in ("random_error", "te_noise_std", "noise_model", "seed")]),
                    W.VBox([self.controls[n] for n in ("random_friction", "mu_mean", "mu_std", "contact_noise_std")])],
                   layout=W.Layout(flex_flow="row wrap")),
            W.HBox([self.keep, self.clear, self.reset]),
            W.GridBox([self.trace_fig, self.psd_fig, self.phase_fig, self.stats],
                      layout=W.Layout(grid_template_columns="repeat(auto-fit, minmax(420px, 1fr))",
                                      grid_gap="6px")),
        ])
        self._runner = _Latest(self._compute, self._show) if background else None
        self._request()

    # -- construction --------------------------------------------------------------------
    def _build_panels(self) -> None:
        sx, sy, ax = _axes("", "t (s)", "acceleration (m/s²)")
        self._trace = {k: bq.Lines(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy},
                                   colors=[_COLORS[k]], stroke_width=1.2, labels=[k], display_legend=True,
                                   opacities=[0.85])
                       for k in ("pinion", "gear")}
        self._trace_base = {k: bq.Lines(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy},
                                        colors=[_GREY], stroke_width=1) for k in ("pinion", "gear")}
        self._trace_y_axis = ax[1]
        self.trace_fig = _figure("acceleration", [*self._trace_base.values(), *self._trace.values()], ax)
        self.trace_fig.legend_location = "top-right"

        sx, sy, ax = _axes("", "f (Hz)", "PSD ((m/s²)²/Hz)", log_y=True)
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
        self.psd_fig = _figure("spectrum (pinion, Welch; ▼ shaft-order sidebands)",
                               [self._psd_base, self._psd, self._harmonics, self._sidebands, self._labels], ax)

        sx, sy, ax = _axes("", "DTE (m)", "DTE velocity (m/s)")
        self._phase = bq.Lines(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy}, colors=["#9467bd"],
                               stroke_width=0.8)
        self._phase_base = bq.Lines(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy}, colors=[_GREY],
                                    stroke_width=0.8)
        self._poincare = bq.Scatter(x=np.zeros(0), y=np.zeros(0), scales={"x": sx, "y": sy}, colors=["black"],
                                    default_size=12)
        self.phase_fig = _figure("phase portrait of the DTE (•: Poincaré)",
                                 [self._phase_base, self._phase, self._poincare], ax)
        self.stats = W.HTML(layout=W.Layout(padding="8px"))

    # -- settings in, parameters out -----------------------------------------------------
    @property
    def settings(self) -> Settings:
        """The current control values."""
        return Settings(**{name: w.value for name, w in self.controls.items()})

    def set(self, **values) -> None:
        """Change several controls at once (one run)."""
        self._building = True
        try:
            if "preset" in values and values["preset"] != self.controls["preset"].value:
                values = {**_preset_defaults(values["preset"]), **values}
            for name, v in values.items():
                if name not in self.controls:
                    raise TypeError(f"unknown setting {name!r}")
                self.controls[name].value = v
        finally:
            self._building = False
        self._request()

    def _uploaded(self, change) -> None:
        files = change["new"]
        if not files:
            return
        self._custom = bytes(files[0]["content"])[:10_000_000]   # a stiffness table is small
        self.set(stiffness="custom file")

    def _changed(self, change) -> None:
        if self._building:
            return
        if change["owner"] is self.controls["preset"]:
            self.set(**_preset_defaults(change["new"]))
            return
        self._request()

    # -- running -----------------------------------------------------------------------------
    def _request(self) -> None:
        job = (self.settings, self._custom)
        if self._runner is None:
            self._show(self._compute(job))
        else:
            self._runner.submit(job)

    def wait(self, timeout: float = 60.0) -> bool:
        """Block until the latest requested run is on the panels (background mode)."""
        return True if self._runner is None else self._runner.wait(timeout)

    def _compute(self, job):
        settings, custom = job
        try:
            pair, op, scenario, duration = settings.parameters()
            mesh = settings.mesh(pair, custom)
            return settings, simulate(pair, op, scenario, duration=duration, mesh=mesh), None
        except (ValueError, TypeError, FloatingPointError) as exc:
            return settings, None, str(exc)
        except Exception as exc:                              # never a traceback in the page
            log.exception("gearlab dashboard run failed")
            return settings, None, f"unexpected error ({type(exc).__name__}); the last good result is kept"

    def _show(self, result) -> None:
        settings, response, error = result
        if error is not None:
            self.message.value = (f"<span style='color:#b00020'>⚠ {html.escape(error, quote=False)}</span>"
                                  + (" — the plots show the last good run." if self.response else ""))
            return
        self.response = response
        self.message.value = (f"{settings.preset} pair, {settings.speed_rpm:g} rpm, {settings.torque:g} N·m, "
                              f"{settings.stiffness} stiffness: "
                              f"f_m = {response.mesh_frequency:.0f} Hz, dt = {response.dt * 1e6:.2f} µs, "
                              f"{len(response.t)} samples")
        self._draw()

    def _keep_baseline(self) -> None:
        if self.response is not None:
            self.baseline = self.response
            self._draw()

    def _clear_baseline(self) -> None:
        self.baseline = None
        self._draw()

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

    def _draw(self) -> None:
        """Put the current run (and baseline) on the panels, all in one burst of messages."""
        if self.response is None:
            return
        for widget, values in self._updates():
            with widget.hold_sync():
                for name, value in values.items():
                    setattr(widget, name, value)

    def _trace_data(self, response, name):
        """The last few mesh periods as computed, or the whole run as a min/max envelope."""
        t, a = response.t, response.acceleration[name]
        if self.controls["window"].value != "whole run":
            n = math.ceil(_WINDOW_PERIODS / response.mesh_frequency * response.sample_rate)
            t, a = t[-n:], a[-n:]
        return envelope(t, a, _BINS)

    # -- display -------------------------------------------------------------------------
    def _ipython_display_(self):
        from IPython.display import display
        display(self.widget)

    @classmethod
    def from_query_string(cls, query: str, **kwargs) -> "Dashboard":
        """A dashboard whose settings come from a URL query string (``?preset=unity``),
        as Voila passes it in ``QUERY_STRING``. Unknown or bad values are ignored, with a
        message on the page, rather than refused."""
        known = {f.name: f.type for f in fields(Settings)}
        settings, ignored = {}, []
        for key, values in parse_qs(query or "").items():
            value = values[-1]
            try:
                if key not in known:
                    raise KeyError(key)
                default = getattr(Settings(), key)
                settings[key] = (value.lower() in ("1", "true", "yes") if isinstance(default, bool)
                                 else type(default)(value))
                Settings(**settings).parameters()
            except (KeyError, ValueError, TypeError):
                settings.pop(key, None)
                ignored.append(key)
        dash = cls(**settings, **kwargs)
        if ignored:
            dash.wait()
            dash.message.value += f" <span style='color:#b00020'>(ignored from the URL: {', '.join(ignored)})</span>"
        return dash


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
