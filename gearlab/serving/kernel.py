"""What runs inside a kernel a gearlab server serves: its hardening at start (no tracebacks or
versions sent to the page, a memory cap), and in a preheated kernel the loading (at the lowest
priority) and the wait for a student's request.

The server's kernel manager (:class:`gearlab.serving.managers.CappedKernelManager`) starts
every kernel with :data:`KERNEL_ARGUMENTS`, which load this module as an IPython extension:
:func:`load_ipython_extension` hardens the kernel if it is served. Importing it changes nothing.
(Starting servers and driving browsers is the tests' and benchmarks' business:
``tests/serving.py``.)"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from gearlab.ui.base import App

__all__ = ["KERNEL_ARGUMENTS", "load_ipython_extension", "preheat", "wait_for_request", "served_dashboard",
           "served", "harden_served_kernel", "limit_served_memory"]

#: what a gearlab server adds to a kernel's command line: this module loaded at its start
KERNEL_ARGUMENTS = ("--IPKernelApp.extra_extensions=gearlab.serving.kernel",)


def load_ipython_extension(_shell: object) -> None:
    """At a kernel's start (:data:`KERNEL_ARGUMENTS`): if it is served, harden it
    (:func:`harden_served_kernel`) and cap its memory (:func:`limit_served_memory`)."""
    harden_served_kernel()
    limit_served_memory()


def wait_for_request() -> None:
    """In a preheated Voila kernel (``make serve``), wait until a student's request arrives, so
    that ``QUERY_STRING`` and the rest of the request's environment are theirs; anywhere else
    return at once.

    It reads what Voila's own helper (``voila.utils.wait_for_request``) reads, the one message
    of the server's ``voila/query/<kernel id>`` websocket, with tornado (ipykernel's own): the
    helper's module imports jupyter-server and jupyterlab-server, 4 s of a core in every kernel
    of the pool (measured), half of its preheating. Without the server's answer (it refused the
    connection) the page starts from its defaults, as with Voila's.
    """
    if not _preheated():
        return
    import asyncio
    import json
    import threading
    import warnings

    from tornado.httpclient import HTTPClientError
    from tornado.websocket import websocket_connect

    env = os.environ
    url = (f"{env.get('VOILA_WS_PROTOCOL', 'ws')}://{env.get('VOILA_APP_IP', '127.0.0.1')}:"
           f"{env.get('VOILA_APP_PORT', '8866')}{env.get('VOILA_WS_BASE_URL', env.get('VOILA_SERVER_URL', '/'))}"
           f"voila/query/{env.get('VOILA_KERNEL_ID')}")
    got = []

    async def read() -> None:
        connection = await websocket_connect(url, connect_timeout=5)
        try:
            got.append(await connection.read_message())
        finally:
            connection.close()

    def wait() -> None:                            # a loop of its own: the kernel's is running this cell
        try:
            asyncio.run(read())
        except (OSError, asyncio.TimeoutError, HTTPClientError) as exc:
            warnings.warn(f"no request from {url}: {exc}")

    waiter = threading.Thread(target=wait, name="gearlab-wait-for-request")
    waiter.start()
    waiter.join()
    if got and got[0] is not None:
        os.environ.update(json.loads(got[0]))


def preheat() -> None:
    """Load what a served page needs (the widgets of :mod:`gearlab.ui`, scipy's signal package,
    the compiled solver), some 3 s of a core, and return when it is loaded.

    A preheated kernel (``make serve``) calls it before :func:`wait_for_request`. It loads in a
    thread at the lowest priority (which counts where the system shares the cores out per
    thread); the server launches the pool's kernels a few at a time
    (:class:`gearlab.serving.managers.TurnTakingKernelManager`), so a pool refilling during a class does not
    take the cores from the students.
    """
    import importlib
    import threading

    from gearlab.ui import EXPORTS

    failed = []

    def load() -> None:
        try:
            os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), 19)   # Linux: this thread only
        except (AttributeError, OSError):
            pass
        try:
            importlib.import_module("scipy.signal")
            for module in sorted(set(EXPORTS.values())):
                importlib.import_module(f"gearlab.ui.{module}")
            import gearlab
            gearlab.warmup()
        except BaseException as exc:              # raised again in the caller
            failed.append(exc)

    loader = threading.Thread(target=load, name="gearlab-preheat")
    loader.start()
    loader.join()
    if failed:
        raise failed[0]


def served_dashboard(cls: type[App]) -> App:
    """The dashboard of class ``cls`` (``Dashboard``, ``NoiseDashboard``) for this page's student,
    with the settings of their address (``QUERY_STRING``, as
    :meth:`gearlab.ui.base.App.from_query_string` reads it).

    A preheated kernel (``make serve``) builds it and computes its first run before its student
    comes, then waits for them (:func:`wait_for_request`) and takes the address's settings: one
    more run only if they change something. Twenty students arriving at once then cost their
    kernels no widgets to build and, on the default address, no run. Anywhere else it is built
    from the address at once.
    """
    if not _preheated():
        return cls.from_query_string(os.environ.get("QUERY_STRING", ""))
    dashboard = cls()
    dashboard.wait()
    wait_for_request()
    dashboard.follow_query_string(os.environ.get("QUERY_STRING", ""))
    return dashboard


def served() -> bool:
    """Whether this process is a kernel Voila serves: a student's page (Voila sets
    ``SERVER_SOFTWARE``), or a kernel of its preheated pool (``VOILA_PREHEAT``), which has the
    page's environment only once its student comes (:func:`wait_for_request`), after its start."""
    return os.environ.get("SERVER_SOFTWARE", "").startswith("voila") or _preheated()


def _preheated() -> bool:
    """Whether this is a kernel of Voila's preheated pool (it sets ``VOILA_PREHEAT``)."""
    return os.environ.get("VOILA_PREHEAT") == "True"


def harden_served_kernel() -> bool:
    """In a kernel Voila serves (:func:`served`: a student's page or the pool's), keep what the
    page is sent to what a student needs: an exception anywhere in the kernel (a widget's
    message or callback, the comm manager, a warning, a thread) is shown as one line naming its
    type, its traceback (server paths, code) goes to the server's log only
    (:func:`gearlab._hardening.send_errors_to_server_log`); and
    ``kernel_info`` names no Python, IPython or kernel version. Anywhere else nothing changes.
    A served kernel calls it at its start (:func:`load_ipython_extension`).

    Returns
    -------
    bool
        Whether the kernel was hardened.
    """
    if not served():
        return False
    try:
        from IPython import get_ipython
    except ImportError:
        return False
    shell = get_ipython()
    kernel = getattr(shell, "kernel", None)
    if shell is None or kernel is None:
        return False

    from .._hardening import send_errors_to_server_log
    send_errors_to_server_log(shell)
    kernel.implementation_version = ""
    kernel.language_info = {**kernel.language_info, "version": ""}
    shell.banner1 = ""                 # "Python 3.x … IPython x" (and IPython's tip of the day)
    shell.enable_tip = False
    return True


def limit_served_memory() -> int | None:
    """In a kernel Voila serves (:func:`served`), cap the memory it may allocate at ``GEARLAB_KERNEL_MEMORY``
    (bytes, or with a suffix K, M or G; a class server sets 1500M, :data:`gearlab.serving.settings.KERNEL_ENV`): past it an
    allocation raises ``MemoryError`` in that kernel (shown on its page as any error) instead of the
    machine running out under every student. The limit is the process's data size (``RLIMIT_DATA``:
    heap and private mappings; a served explorer kernel uses about 480 MB of it). Anywhere else, or
    without the variable, nothing changes. A served kernel calls it at its start.

    Returns
    -------
    int or None
        The limit set, bytes.

    Raises
    ------
    ValueError
        If ``GEARLAB_KERNEL_MEMORY`` is not a size of at least 256M.
    """
    text = os.environ.get("GEARLAB_KERNEL_MEMORY", "").strip()
    if not text or not served():
        return None
    import resource

    scale = {"K": 1 << 10, "M": 1 << 20, "G": 1 << 30}.get(text[-1].upper(), 1)
    try:
        limit = int(float(text[:-1] if scale > 1 else text) * scale)
    except ValueError:
        limit = -1
    if limit < 256 << 20:
        raise ValueError(f"GEARLAB_KERNEL_MEMORY = {text!r}: it must be a size of at least 256M (bytes, or with K, M or G)")
    resource.setrlimit(resource.RLIMIT_DATA, (limit, resource.getrlimit(resource.RLIMIT_DATA)[1]))
    return limit
