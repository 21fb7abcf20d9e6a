"""A Voila server on a free loopback port, and Debian's Chromium driven by Playwright."""

import pathlib
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request

import pytest

from helpers import OUTPUT as _OUT

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUTPUT = _OUT / "browser"
CHROMIUM = "/usr/bin/chromium"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run"]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="session")
def voila():
    """(base URL, path of Voila's log) of a server running the explorer as `make app` does."""
    port = free_port()
    OUTPUT.mkdir(parents=True, exist_ok=True)
    log = OUTPUT / "voila.log"
    voila_bin = pathlib.Path(sys.executable).with_name("voila")
    proc = subprocess.Popen([str(voila_bin), str(ROOT / "apps" / "explorer.ipynb"), f"--port={port}",
                             "--no-browser", "--Voila.ip=127.0.0.1", "--show_tracebacks=False",
                             "--strip_sources=True"], stdout=open(log, "w"), stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}/"
    deadline = time.time() + 60
    while True:
        try:
            urllib.request.urlopen(url + "voila/static/", timeout=2)
            break
        except urllib.error.HTTPError:          # any HTTP answer: the server is up
            break
        except OSError:
            if time.time() > deadline or proc.poll() is not None:
                proc.terminate()
                raise RuntimeError(f"Voila did not start; see {log}")
            time.sleep(0.3)
    yield url, log
    proc.terminate()
    try:
        proc.wait(10)
    except subprocess.TimeoutExpired:        # Voila is still shutting its kernels down
        proc.kill()
        proc.wait(10)


@pytest.fixture(scope="session")
def browser():
    from playwright.sync_api import sync_playwright
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        yield b
        b.close()
