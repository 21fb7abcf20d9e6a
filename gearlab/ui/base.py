"""What every gearlab dashboard is made of: settings ↔ controls, one runner shared by every
dashboard that keeps only each one's newest request, error messages in the page, a baseline to
compare against, and :class:`gearlab.plot.Panel` figures.

A dashboard subclasses :class:`App` and says which :class:`Settings`-like dataclass and controls
it has, how to lay them out, what one run computes (by calling the library) and which views of
it the panels show.
"""

from __future__ import annotations

import collections
import html
import logging
import math
import os
import threading
import time
import warnings
from dataclasses import fields
from urllib.parse import parse_qs

import ipywidgets as W
import traitlets

from .. import presets
from ..params import ImplausibleWarning
from ..simulate import InstabilityWarning
from ..plot import Panel
from ..plot.views import POINTS as TRACE_POINTS
from ..serving.kernel import served
from .session import RESTORED, SessionGuard, settings_query
from .upload import Upload

__all__ = ["App", "TRACE_POINTS", "MAX_SHARE", "MAX_RUN_STEPS", "SharePacing", "close_widgets"]

log = logging.getLogger(__name__)


def preset_pair(name: str):
    """The pair of preset ``name``; raises ``ValueError`` for an unknown name."""
    name = presets.canonical_name(name)
    if name not in presets.PRESETS:
        raise ValueError(f"preset {name!r} is not one of {', '.join(presets.PRESETS)}")
    return presets.PRESETS[name][0]()


def preset_defaults(name: str) -> dict:
    """The operating point a preset starts at, as settings (only the name for an unknown one,
    which the run then refuses with a message)."""
    name = presets.canonical_name(name)
    if name not in presets.PRESETS:
        return {"preset": name}
    op = presets.PRESETS[name][1]()
    return {"preset": name, "speed_rpm": op.speed_rpm, "torque": op.torque}


def _kernel_loop():
    """The running IPython kernel's event loop, or None outside a kernel."""
    try:
        from IPython import get_ipython
        return getattr(getattr(get_ipython(), "kernel", None), "io_loop", None)
    except ImportError:
        return None


def _share() -> float:
    value = os.environ.get("GEARLAB_MAX_SHARE", "1")
    try:
        share = float(value)
    except ValueError:
        share = math.nan
    if not 0 < share <= 1:
        raise ValueError(f"GEARLAB_MAX_SHARE = {value!r}: the share of a core is in (0, 1]")
    return share


#: the largest share of a core one kernel (one student's page) takes while changes keep coming,
#: ``GEARLAB_MAX_SHARE``: 1 on a personal server (no pacing); a shared one sets it for its kernels
#: (a class server and the hub: 0.1, twenty students on two cores), and its runs are paced by a
#: :class:`SharePacing` of that share
MAX_SHARE = _share()
#: the most RK4 steps one dashboard run may take, a student's share of a served machine (about
#: 40 ms of a core): above the longest run the controls can ask for (1 s of the unity pair at
#: 35000 rpm, 114 333 steps; a test keeps it so), so it bites only on a run the controls'
#: limits let through by mistake. The library's own cap is far higher.
MAX_RUN_STEPS = 150_000


class SharePacing:
    """A shared server's pacing of one kernel's back-to-back runs: a run starts once the kernel's
    CPU time since the last run started (its computing, drawing and messages) is at most
    ``share`` of the time on the clock since then, however the changes are spaced; a change after
    a pause starts at once.

    CPU time, not the clock's, which grows with every kernel sharing the cores and would hold
    back every student of a busy server, not the one sending too much; but when the last run's
    computing took longer on the clock than on a core (it waited for one), the CPU time counts
    that many times over, up to ``stretch``, so that a page sending changes nonstop yields more
    when the cores are scarce. Never longer than ``max_wait`` after the last run's start: a
    one-off cost (the solver compiling, seconds of CPU) must not hold the next change for ten
    times as long.

    Parameters
    ----------
    share : float
        The share of a core, in (0, 1).
    max_wait : float
        The longest a run is held back, s from the last run's start.
    stretch : float
        The most the CPU time is scaled by when the cores are busy, dimensionless (at least 1).
    clock, cpu, thread_cpu : callable
        The time on the clock, the process's CPU time and the running thread's, s (injectable
        for tests).
    """

    def __init__(self, share: float, max_wait: float = 1.0, stretch: float = 4.0, clock=time.monotonic,
                 cpu=time.process_time, thread_cpu=time.thread_time):
        if not 0 < share < 1:
            raise ValueError(f"share = {share!r}: the share of a core paced is in (0, 1)")
        self.share, self.max_wait, self.stretch = share, max_wait, stretch
        self._clock, self._cpu_time, self._thread_cpu = clock, cpu, thread_cpu
        self._start, self._cpu, self._computing = -math.inf, 0.0, 0.0   # the last run's start
        self._scale = 1.0                                # the last run's computing: clock over CPU time

    @classmethod
    def from_environment(cls) -> SharePacing | None:
        """The pacing of :data:`MAX_SHARE` (``GEARLAB_MAX_SHARE``), or None on a personal server
        (a share of 1)."""
        return cls(MAX_SHARE) if MAX_SHARE < 1 else None

    def delay(self) -> float:
        """How long the next run must wait now, s (0: it may start)."""
        held = (self._cpu_time() - self._cpu) * self._scale / self.share
        return max(0.0, self._start + min(held, self.max_wait) - self._clock())

    def started(self) -> None:
        """Note that a run starts now (in the thread that computes it)."""
        self._start, self._cpu, self._computing = self._clock(), self._cpu_time(), self._thread_cpu()

    def ended(self) -> None:
        """Note that the run started last has ended (in the same thread)."""
        computed = self._thread_cpu() - self._computing
        if computed > 1e-3:                               # (a run that computed)
            self._scale = min(self.stretch, max(1.0, (self._clock() - self._start) / computed))


class _Runner:
    """One worker thread for every dashboard of the process, running while there is work and
    ending when there is none. Each dashboard has at most one queued request: a newer one
    replaces it, so a slider storm costs one run, not one per position. ``pacing`` (a
    :class:`SharePacing`, or None: runs back to back) may space the runs out."""

    def __init__(self, pacing: SharePacing | None = None, sleep=time.sleep):
        self._lock = threading.Lock()
        self._queue = collections.OrderedDict()          # id(app) -> (app, generation, job)
        self._thread = None
        self.pacing, self._sleep = pacing, sleep

    def submit(self, app, generation: int, job) -> None:
        with self._lock:
            self._queue.pop(id(app), None)
            self._queue[id(app)] = (app, generation, job)
            if self._thread is None:
                self._thread = threading.Thread(target=self._loop, name="gearlab-runner", daemon=True)
                self._thread.start()

    def _loop(self) -> None:
        while True:
            with self._lock:
                if not self._queue:
                    self._thread = None
                    return
            # (re-asked after each wait: the drawing and the messages go on meanwhile)
            while self.pacing is not None and (wait := self.pacing.delay()) > 0:
                self._sleep(wait)
            with self._lock:
                _, (app, generation, job) = self._queue.popitem(last=False)
            if self.pacing is not None:
                self.pacing.started()
            app._run_job(generation, job)
            if self.pacing is not None:
                self.pacing.ended()
            del app, job


RUNNER = _Runner(SharePacing.from_environment())


def close_widgets(widget) -> None:
    """Close ``widget`` and every widget it holds (children, marks, axes, scales, layouts,
    styles), so that nothing of it stays in the kernel's widget registry."""
    seen, stack = set(), [widget]
    while stack:
        w = stack.pop()
        if id(w) in seen or not isinstance(w, W.Widget):
            continue
        seen.add(id(w))
        for name in w.keys:
            value = getattr(w, name, None)
            items = value.values() if isinstance(value, dict) else value if isinstance(value, (list, tuple)) else [value]
            stack += [v for v in items if isinstance(v, W.Widget)]
        w.close()


class App(traitlets.HasTraits):
    """Base of the dashboards (see the module doc). Subclasses set:

    ``settings_class`` (a frozen dataclass of every control, SI units, with ``parameters()``
    raising ``ValueError`` on a bad value), ``controls`` ({setting: (widget factory, kwargs)}),
    ``upload`` ((setting, value, label, accepted suffix) of a file upload, or None), and
    implement ``_build_panels`` (the :class:`~gearlab.plot.Panel` s and HTML blocks),
    ``_layout``, ``_run`` (settings, upload bytes → result), ``_summary`` (the line shown above
    the panels) and ``_render`` (result, baseline → what each panel and HTML block shows).

    ``result`` is an observable trait: ``dash.observe(handler, "result")`` is called with every
    new result on the panels.
    """

    settings_class = None
    controls_spec: dict = {}
    upload_spec: tuple | None = None

    #: the run on the panels (None before the first); observable
    result = traitlets.Any(None)

    def __init__(self, *, background: bool = True, _note: str = "", **settings):
        super().__init__()
        names = [f.name for f in fields(self.settings_class)]
        unknown = set(settings) - set(names)
        if unknown:
            raise TypeError(f"{type(self).__name__} got unknown settings {sorted(unknown)}; "
                            f"choose from {names}")
        preset = settings.get("preset", self.settings_class().preset)
        self.defaults = self.settings_class(**{**preset_defaults(preset), **settings})
        self.defaults.parameters()                # refuse bad defaults (an unknown preset too) at once
        self.baseline = None
        self._note = _note                                  # shown with the first result
        self._building = True
        self.controls = {}
        for name, (factory, kwargs) in self.controls_spec.items():
            w = factory(value=getattr(self.defaults, name), style={"description_width": "150px"},
                        layout=W.Layout(width="360px"), **kwargs)
            if hasattr(w, "continuous_update"):
                w.continuous_update = False                       # expensive: update on release
            w.observe(self._changed, names="value")
            if "min" in kwargs:
                w.observe(self._limits_changed, names=["min", "max"])
            self.controls[name] = w
        self.message = W.HTML(value="<i>Preparing the solver: the first run compiles or loads it…</i>")
        self.keep = W.Button(description="keep as baseline", icon="thumb-tack",
                             tooltip="overlay this run in grey and compare against it")
        self.clear = W.Button(description="clear baseline")
        self.reset = W.Button(description="reset to defaults", icon="undo")
        self.keep.on_click(lambda _: self._keep_baseline())
        self.clear.on_click(lambda _: self._clear_baseline())
        self.reset.on_click(lambda _: self.set(**vars(self.defaults)))
        self._custom = None                                  # bytes of the uploaded file
        self.upload = None
        if self.upload_spec is not None:
            self.upload = Upload(accept=self.upload_spec[3], description=self.upload_spec[2])
            self.upload.observe(self._uploaded, names="value")
        self._build_panels()
        self._building = False
        # in a Voila page, a watchdog keeps the settings in the address and reloads the page
        # with them if the kernel dies (not in JupyterLab, whose address it must not touch)
        self.guard = SessionGuard() if served() else None
        self.widget = self._layout() if self.guard is None else W.VBox([self.guard, self._layout()])
        self._background = background
        self._loop = _kernel_loop()
        self._cv = threading.Condition(threading.RLock())
        self._generation = 0                                 # of the newest request
        self._delivered = 0                                  # of the request on the panels
        self._pending = None                                 # (generation, outcome) computed, not shown
        self._closed = False
        self._request()

    # -- settings in ---------------------------------------------------------------------
    @property
    def settings(self):
        """The current control values."""
        return self.settings_class(**{name: w.value for name, w in self.controls.items()})

    def set(self, **values) -> None:
        """Change several controls at once (one run)."""
        self._building = True
        try:
            if "preset" in values and values["preset"] != self.controls["preset"].value:
                values = {**preset_defaults(values["preset"]), **values}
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
        self._custom = bytes(files[0]["content"])               # at most MAX_UPLOAD_BYTES (Upload)
        setting, value = self.upload_spec[:2]
        self.set(**{setting: value})

    @classmethod
    def allowed(cls, name: str, value) -> bool:
        """Whether ``value`` is one a control ``name`` offers: one of a dropdown's options, a
        number inside a slider's range. The limits are the dashboard's own (its controls spec),
        not the widget's, whose ``min``, ``max`` and options a page can rewrite."""
        kwargs = cls.controls_spec[name][1]
        if "options" in kwargs:
            return value in [o[1] if isinstance(o, tuple) else o for o in kwargs["options"]]
        if isinstance(value, (int, float)) and not isinstance(value, bool) and "min" in kwargs:
            return math.isfinite(value) and kwargs["min"] <= value <= kwargs["max"]
        return value is not None

    def _refuse(self, widget, value) -> None:
        self._building = True
        try:
            widget.value = value
        finally:
            self._building = False

    def _limits_changed(self, change) -> None:
        """A page rewrote a control's ``min``/``max``: put the dashboard's limits back."""
        name = next(n for n, w in self.controls.items() if w is change["owner"])
        self._building = True
        try:
            setattr(change["owner"], change["name"], self.controls_spec[name][1][change["name"]])
        finally:
            self._building = False

    def _changed(self, change) -> None:
        if self._building:
            return
        new, widget = change["new"], change["owner"]
        name = next(n for n, w in self.controls.items() if w is widget)
        if not self.allowed(name, new):
            # "no selection", a NaN, or a value past the limits, which a page can send after
            # rewriting a slider's max: put back (a number past the range is clamped to it)
            kwargs = self.controls_spec[name][1]
            clamp = (isinstance(new, (int, float)) and not isinstance(new, bool) and math.isfinite(new)
                     and "min" in kwargs)
            self._refuse(widget, min(max(new, kwargs["min"]), kwargs["max"]) if clamp else change["old"])
            if not clamp:
                return
        if widget is self.controls.get("preset"):
            self.set(**preset_defaults(widget.value))
            return
        self._request()

    # -- running -------------------------------------------------------------------------
    def _request(self) -> None:
        if self._closed:
            return
        with self._cv:
            self._generation += 1
            generation = self._generation
        job = (self.settings, self._custom)
        if self._background:
            RUNNER.submit(self, generation, job)
        else:
            self._run_job(generation, job)

    def _run_job(self, generation: int, job) -> None:
        """Compute a request (in the runner's thread) unless a newer one superseded it, and
        hand the outcome to the kernel's event loop, where widget messages are sent from."""
        if generation != self._generation or self._closed:
            return
        outcome = self._compute(job)
        with self._cv:
            self._pending = (generation, outcome)
            self._cv.notify_all()
        if self._loop is not None and self._background:
            self._loop.add_callback(self._deliver)
        else:
            self._deliver()

    def _deliver(self) -> None:
        with self._cv:
            pending, self._pending = self._pending, None
            if pending is None or self._closed:
                return
            generation, outcome = pending
            if generation == self._generation:          # nothing newer was asked for meanwhile
                self._show(outcome)
                self._delivered = generation
            self._cv.notify_all()

    def wait(self, timeout: float = 60.0) -> bool:
        """Block until the newest request is on the panels; True if it is. Works in a
        notebook cell too: a result that is ready is shown from the waiting thread."""
        deadline = time.monotonic() + timeout
        while True:
            with self._cv:
                ready = self._cv.wait_for(lambda: self._pending is not None or self._delivered == self._generation,
                                          max(0.0, deadline - time.monotonic()))
            self._deliver()                  # a superseded result is dropped here; wait on for the newest
            if self._delivered == self._generation:
                return True
            if not ready or time.monotonic() >= deadline:
                return False

    def close(self) -> None:
        """Stop this dashboard: drop its pending runs and close every widget it made."""
        with self._cv:
            self._closed = True
            self._pending = None
        self.unobserve_all()
        for widget in [self.widget, *self.controls.values(), self.message, self.keep, self.clear, self.reset,
                       self.upload, self.guard, *self._closables()]:
            if widget is not None:
                close_widgets(widget.widget if isinstance(widget, Panel) else widget)
        self.controls = {}

    def _compute(self, job):
        settings, custom = job
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("ignore", InstabilityWarning)    # said on the page instead
                warnings.simplefilter("always", ImplausibleWarning)
                result = self._run(settings, custom)
            response = result[0] if isinstance(result, tuple) else result
            if response.unstable:
                raise ValueError("these settings make the response grow without bound (parametric "
                                 "instability: the mesh frequency near twice a natural frequency with too "
                                 "little damping), so there is nothing to plot")
            doubts = sorted({str(w.message) for w in caught if issubclass(w.category, ImplausibleWarning)})
            return settings, result, None, "".join(
                f"<br><span style='color:#9a5b00'>⚠ implausible: {html.escape(d, quote=False)}</span>" for d in doubts)
        except (ValueError, TypeError, FloatingPointError) as exc:
            return settings, None, str(exc), ""
        except Exception as exc:                              # never a traceback in the page
            log.exception("gearlab dashboard run failed")
            return settings, None, f"unexpected error ({type(exc).__name__}); the last good result is kept", ""

    def _show(self, outcome) -> None:
        settings, result, error, doubts = outcome
        if error is not None:
            self.message.value = (f"<span style='color:#b00020'>⚠ {html.escape(error, quote=False)}</span>"
                                  + (" — the plots show the last good run." if self.result else ""))
            return
        try:
            drawing = self._render(result, self.baseline)
        except Exception as exc:                      # never a traceback in the page
            log.exception("gearlab dashboard could not draw a run")
            self.message.value = (f"<span style='color:#b00020'>⚠ could not draw this run "
                                  f"({type(exc).__name__}); the last good result is kept</span>")
            return
        self.message.value = self._summary(settings, result) + doubts + self._note
        self._put(drawing)
        self.result = result
        self._note = ""
        if self.guard is not None:
            self.guard.query = settings_query(settings, self.settings_class(**preset_defaults(settings.preset)))

    def _keep_baseline(self) -> None:
        if self.result is not None:
            self.baseline = self.result
            self._draw()

    def _clear_baseline(self) -> None:
        self.baseline = None
        self._draw()

    def _closables(self) -> list:
        """The panels and blocks of the subclass (closed with the dashboard)."""
        return [v for v in vars(self).values() if isinstance(v, (Panel, W.Widget))]

    def _draw(self) -> None:
        """Put the current run (and baseline) on the panels and HTML blocks."""
        if self.result is not None:
            self._put(self._render(self.result, self.baseline))

    @staticmethod
    def _put(drawing) -> None:
        panels, blocks = drawing
        for panel, (view, base) in panels.items():
            panel.show(view, base)
        for block, value in blocks.items():
            block.value = value

    # -- display -------------------------------------------------------------------------
    def _ipython_display_(self):
        from IPython.display import display
        display(self.widget)

    @classmethod
    def from_query_string(cls, query: str, **kwargs):
        """A dashboard whose settings come from a URL query string (``?preset=unity``),
        as Voila passes it in ``QUERY_STRING``. Unknown or bad values are ignored, with a
        message on the page, rather than refused."""
        settings, note = cls._read_query(query)
        return cls(**settings, _note=note, **kwargs)

    def follow_query_string(self, query: str) -> None:
        """Take the settings of a URL query string as :meth:`from_query_string` does, on a
        dashboard already built (a preheated kernel's, built before its student came): they
        become its defaults, what *reset to defaults* returns to. One run if they change
        anything or there is something to say about the address; none otherwise."""
        settings, self._note = self._read_query(query)
        preset = settings.get("preset", self.settings_class().preset)
        self.defaults = self.settings_class(**{**preset_defaults(preset), **settings})
        if self._note or self.defaults != self.settings:
            self.set(**vars(self.defaults))

    @classmethod
    def _read_query(cls, query: str) -> tuple[dict, str]:
        """The settings a URL query string gives (those it gives well) and the note for the page."""
        known = {f.name for f in fields(cls.settings_class)}
        settings, ignored = {}, []
        parsed = parse_qs(query or "", max_num_fields=100)
        restored = parsed.pop(RESTORED, None) is not None
        for key, values in parsed.items():
            value = values[-1]
            try:
                if key not in known:
                    raise KeyError(key)
                default = getattr(cls.settings_class(), key)
                value = (value.lower() in ("1", "true", "yes") if isinstance(default, bool)
                         else presets.canonical_name(value) if key == "preset" else type(default)(value))
                if key in cls.controls_spec and not cls.allowed(key, value):
                    raise ValueError(key)
                settings[key] = value
                cls.settings_class(**settings).parameters()
            except (KeyError, ValueError, TypeError, OverflowError):
                settings.pop(key, None)
                ignored.append(key)
        note = ""
        if ignored:
            # the address is the page's to write: what is shown of it is escaped and cut short
            shown = ", ".join(html.escape(k[:40]) for k in ignored[:10]) + (" …" if len(ignored) > 10 else "")
            note += f" <span style='color:#b00020'>(ignored from the URL: {shown})</span>"
        if restored:
            note += (" <b style='color:#664d03'>(the server restarted your session: "
                     "your settings are restored)</b>")
        return settings, note
