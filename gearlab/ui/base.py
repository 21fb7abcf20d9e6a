"""What every gearlab dashboard is made of: settings ↔ controls, a runner that keeps only the
newest result, error messages in the page, a baseline to compare against, and bqplot panels.

A dashboard subclasses :class:`App` and says which :class:`Settings`-like dataclass and controls
it has, how to lay them out, what one run computes (by calling the library) and how to draw it.
"""

from __future__ import annotations

import html
import logging
import math
import os
import threading
from dataclasses import fields
from urllib.parse import parse_qs

import bqplot as bq
import ipywidgets as W

from .. import presets
from .session import RESTORED, SessionGuard, settings_query

__all__ = ["App"]

log = logging.getLogger(__name__)

#: the most points any line carries to the browser
TRACE_POINTS = 1600
GREY = "#b0b0b0"


def preset_pair(name: str):
    """The pair of preset ``name``; raises ``ValueError`` for an unknown name."""
    if name not in presets.PRESETS:
        raise ValueError(f"preset {name!r} is not one of {', '.join(presets.PRESETS)}")
    return presets.PRESETS[name][0]()


def preset_defaults(name: str) -> dict:
    """The operating point a preset starts at, as settings (only the name for an unknown one,
    which the run then refuses with a message)."""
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


def axes(xlabel, ylabel, log_y=False):
    sx, sy = bq.LinearScale(), (bq.LogScale() if log_y else bq.LinearScale())
    ax = [bq.Axis(scale=sx, label=xlabel, num_ticks=5,
                  tick_format=".3~s" if xlabel.startswith("f") else (".4~f" if xlabel.startswith("t") else ".1~e")),
          bq.Axis(scale=sy, label=ylabel, orientation="vertical", tick_format=".2~e", label_offset="55px")]
    return sx, sy, ax


def figure(title, marks, axes):
    return bq.Figure(title=title, marks=marks, axes=axes, animation_duration=0,
                     fig_margin=dict(top=40, bottom=45, left=75, right=15),
                     layout=W.Layout(width="100%", height="300px", min_width="320px"))



class App:
    """Base of the dashboards (see the module doc). Subclasses set:

    ``settings_class`` (a frozen dataclass of every control, SI units, with ``parameters()``
    raising ``ValueError`` on a bad value), ``controls`` ({setting: (widget factory, kwargs)}),
    ``upload`` ((setting, value, label, accepted suffix) of a file upload, or None), and
    implement ``_build_panels``, ``_layout``, ``_run`` (settings, upload bytes → result),
    ``_summary`` (the line shown above the panels) and ``_updates`` (the trait values to send).
    """

    settings_class = None
    controls_spec: dict = {}
    upload_spec: tuple | None = None

    def __init__(self, *, background: bool = True, _note: str = "", **settings):
        names = [f.name for f in fields(self.settings_class)]
        unknown = set(settings) - set(names)
        if unknown:
            raise TypeError(f"{type(self).__name__} got unknown settings {sorted(unknown)}; "
                            f"choose from {names}")
        preset = settings.get("preset", self.settings_class().preset)
        self.defaults = self.settings_class(**{**preset_defaults(preset), **settings})
        self.defaults.parameters()                # refuse bad defaults (an unknown preset too) at once
        self.result = None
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
            self.upload = W.FileUpload(accept=self.upload_spec[3], multiple=False,
                                       description=self.upload_spec[2])
            self.upload.observe(self._uploaded, names="value")
        self._build_panels()
        self._building = False
        # in a Voila page, a watchdog keeps the settings in the address and reloads the page
        # with them if the kernel dies (not in JupyterLab, whose address it must not touch)
        self.guard = SessionGuard() if os.environ.get("SERVER_SOFTWARE", "").startswith("voila") else None
        self.widget = self._layout() if self.guard is None else W.VBox([self.guard, self._layout()])
        self._runner = _Latest(self._compute, self._show) if background else None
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
        self._custom = bytes(files[0]["content"])[:10_000_000]   # a table is small
        setting, value = self.upload_spec[:2]
        self.set(**{setting: value})

    def _changed(self, change) -> None:
        if self._building:
            return
        new = change["new"]
        if new is None or (isinstance(new, float) and not math.isfinite(new)):
            # "no selection" or a NaN, which a page can send (a slider lets NaN through): refused
            self._building = True
            try:
                change["owner"].value = change["old"]
            finally:
                self._building = False
            return
        if change["owner"] is self.controls.get("preset"):
            self.set(**preset_defaults(change["new"]))
            return
        self._request()

    # -- running -------------------------------------------------------------------------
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
            return settings, self._run(settings, custom), None
        except (ValueError, TypeError, FloatingPointError) as exc:
            return settings, None, str(exc)
        except Exception as exc:                              # never a traceback in the page
            log.exception("gearlab dashboard run failed")
            return settings, None, f"unexpected error ({type(exc).__name__}); the last good result is kept"

    def _show(self, outcome) -> None:
        settings, result, error = outcome
        if error is not None:
            self.message.value = (f"<span style='color:#b00020'>⚠ {html.escape(error, quote=False)}</span>"
                                  + (" — the plots show the last good run." if self.result else ""))
            return
        previous, self.result = self.result, result
        self.message.value = self._summary(settings, result) + self._note
        try:
            self._draw()
        except Exception as exc:                      # never a traceback in the page
            log.exception("gearlab dashboard could not draw a run")
            self.result = previous
            self.message.value = (f"<span style='color:#b00020'>⚠ could not draw this run "
                                  f"({type(exc).__name__}); the last good result is kept</span>")
            return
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

    def _draw(self) -> None:
        """Put the current run (and baseline) on the panels, all in one burst of messages."""
        if self.result is None:
            return
        for widget, values in self._updates():
            with widget.hold_sync():
                for name, value in values.items():
                    setattr(widget, name, value)

    # -- display -------------------------------------------------------------------------
    def _ipython_display_(self):
        from IPython.display import display
        display(self.widget)

    @classmethod
    def from_query_string(cls, query: str, **kwargs):
        """A dashboard whose settings come from a URL query string (``?preset=unity``),
        as Voila passes it in ``QUERY_STRING``. Unknown or bad values are ignored, with a
        message on the page, rather than refused."""
        known = {f.name for f in fields(cls.settings_class)}
        settings, ignored = {}, []
        parsed = parse_qs(query or "")
        restored = parsed.pop(RESTORED, None) is not None
        for key, values in parsed.items():
            value = values[-1]
            try:
                if key not in known:
                    raise KeyError(key)
                default = getattr(cls.settings_class(), key)
                settings[key] = (value.lower() in ("1", "true", "yes") if isinstance(default, bool)
                                 else type(default)(value))
                cls.settings_class(**settings).parameters()
            except (KeyError, ValueError, TypeError):
                settings.pop(key, None)
                ignored.append(key)
        note = ""
        if ignored:
            note += f" <span style='color:#b00020'>(ignored from the URL: {', '.join(ignored)})</span>"
        if restored:
            note += (" <b style='color:#664d03'>(the server restarted your session: "
                     "your settings are restored)</b>")
        return cls(**settings, _note=note, **kwargs)
