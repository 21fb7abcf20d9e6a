"""Keep a student's page alive across a kernel death.

:class:`SessionGuard` is a small widget (anywidget; it draws nothing until it is needed) that

* mirrors the dashboard's settings into the page's address (``?speed_rpm=3000&…``), so that
  reloading the page restores them: dashboards read their start from the query string;
* pings the kernel every few seconds; when the kernel stops answering (it died and the server
  restarted it empty, or the server went away), it says so on the page and reloads it with the
  settings, which gives the student a fresh kernel. The reloaded page says the session was
  restored. Stopped answering means over ``timeout_ms`` *and* as many pings as fit in it: a page
  that its own script held for longer (a long layout, an accessibility checker's scan) keeps its
  kernel.

The ping comes from the page, so a tab that is closed stops pinging and its kernel can be culled.
"""

from __future__ import annotations

from urllib.parse import urlencode

import anywidget
import traitlets

__all__ = ["SessionGuard", "RESTORED", "settings_query"]

#: the query parameter the guard adds when it reloads a page
RESTORED = "gearlab_restored"

_ESM = """
function render({ model, el }) {
  const banner = document.createElement("div");
  banner.style.cssText = "display:none;padding:8px 12px;margin:4px 0;border-radius:4px;" +
                         "background:#fff3cd;color:#664d03;border:1px solid #ffecb5;font-weight:bold";
  el.appendChild(banner);
  const address = () => {
    const q = model.get("query");
    history.replaceState(null, "", location.pathname + (q ? "?" + q : ""));
  };
  model.on("change:query", address);
  address();
  let answered = Date.now(), unanswered = 0;
  model.on("msg:custom", (msg) => { if (msg && msg.pong) { answered = Date.now(); unanswered = 0; } });
  const timer = setInterval(() => {
    try { model.send({ ping: Date.now() }); } catch (e) { /* the connection is gone */ }
    // lost: no answer for timeout_ms and to as many pings as fit in it (a page whose own script
    // held it for a while, its timer and the answers waiting, has not lost its kernel)
    unanswered += 1;
    if (Date.now() - answered > model.get("timeout_ms")
        && unanswered > model.get("timeout_ms") / model.get("interval_ms")) {
      clearInterval(timer);
      banner.textContent = "⚠ The server lost this session (its kernel stopped). " +
                           "Reloading with your settings…";
      banner.style.display = "block";
      const q = model.get("query");
      setTimeout(() => location.replace(location.pathname + "?" + (q ? q + "&" : "") +
                                        "%(restored)s=1"), 1500);
    }
  }, model.get("interval_ms"));
  return () => clearInterval(timer);
}
export default { render };
""".replace("%(restored)s", RESTORED)


class SessionGuard(anywidget.AnyWidget):
    """The page-side watchdog of a dashboard (see the module doc).

    Attributes
    ----------
    query : str
        The settings as a URL query string, kept in the page's address.
    interval_ms, timeout_ms : int
        How often the page pings the kernel, and how long without an answer means it is gone, ms.
    """

    _esm = _ESM
    query = traitlets.Unicode("").tag(sync=True)
    interval_ms = traitlets.Int(2000).tag(sync=True)
    timeout_ms = traitlets.Int(10000).tag(sync=True)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.on_msg(self._answer)

    def _answer(self, _widget, content, _buffers) -> None:
        if isinstance(content, dict) and "ping" in content:
            self.send({"pong": content["ping"]})


def settings_query(settings, defaults) -> str:
    """The preset and the fields of ``settings`` that differ from ``defaults``, as a query
    string the dashboards' ``from_query_string`` reads back."""
    changed = {}
    for name, value in vars(settings).items():
        if name == "preset" or value != getattr(defaults, name):
            changed[name] = ("true" if value else "false") if isinstance(value, bool) else value
    return urlencode(changed)
