"""What the served notebooks need: the flags every gearlab Voila server runs with, and the
wait for a student's request in a preheated kernel. (Starting servers and driving browsers
is the tests' and benchmarks' business: ``tests/serving.py``.)"""

from __future__ import annotations

import os

__all__ = ["VOILA_FLAGS", "wait_for_request"]

#: what every gearlab Voila server runs with: loopback only, no tracebacks or sources shown, and a
#: kernel whose page has gone (closed, navigated away) shut down after 30 min idle, as
#: ``apps/voila.json`` does for ``make serve`` (a page still open keeps its kernel)
VOILA_FLAGS = ("--no-browser", "--Voila.ip=127.0.0.1", "--show_tracebacks=False", "--strip_sources=True",
               "--MappingKernelManager.cull_idle_timeout=1800", "--MappingKernelManager.cull_interval=120",
               "--MappingKernelManager.cull_connected=False")


def wait_for_request() -> None:
    """In a preheated Voila kernel (``make serve``), wait until a student's request arrives, so
    that ``QUERY_STRING`` is theirs; anywhere else return at once.

    Voila's own helper is imported only when preheating: importing it costs seconds, which a
    student opening an ordinary page should not wait for.
    """
    if os.environ.get("VOILA_PREHEAT") == "True":
        from voila.utils import wait_for_request as voila_wait
        voila_wait()
