"""Start Voila on a loopback port for an app notebook (tests, benchmarks, classroom serving)."""

from __future__ import annotations

import os
import pathlib
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request

__all__ = ["VOILA_FLAGS", "free_port", "start_voila", "stop"]

#: what every gearlab Voila server runs with: loopback only, no tracebacks or sources shown
VOILA_FLAGS = ("--no-browser", "--Voila.ip=127.0.0.1", "--show_tracebacks=False", "--strip_sources=True")


def free_port() -> int:
    """A TCP port free on 127.0.0.1 now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_voila(notebook, log_path, port: int | None = None, env: dict | None = None,
                timeout: float = 60.0) -> tuple[subprocess.Popen, str]:
    """Serve ``notebook`` with Voila; return the process and its base URL once it answers.

    Voila's output goes to ``log_path``; ``env`` adds environment variables (for example
    ``NUMBA_CACHE_DIR``) to the server and so to its kernels.
    """
    port = free_port() if port is None else port
    voila = pathlib.Path(sys.executable).with_name("voila")
    proc = subprocess.Popen([str(voila), str(notebook), f"--port={port}", *VOILA_FLAGS],
                            stdout=open(log_path, "w"), stderr=subprocess.STDOUT,
                            env={**os.environ, **(env or {})})
    url = f"http://127.0.0.1:{port}/"
    deadline = time.time() + timeout
    while True:
        try:
            urllib.request.urlopen(url + "voila/static/", timeout=2)
            return proc, url
        except urllib.error.HTTPError:          # any HTTP answer: the server is up
            return proc, url
        except OSError:
            if time.time() > deadline or proc.poll() is not None:
                proc.kill()
                raise RuntimeError(f"Voila did not start within {timeout:g} s; see {log_path}") from None
            time.sleep(0.3)


def stop(proc: subprocess.Popen) -> None:
    """Stop a server started by :func:`start_voila` (it may take a while to stop its kernels)."""
    proc.terminate()
    try:
        proc.wait(10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(10)
