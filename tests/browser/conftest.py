"""A Voila server on a free loopback port, and Debian's Chromium driven by Playwright."""

import pathlib

import pytest

from serving import CHROMIUM, CHROMIUM_FLAGS, start_voila, stop
from helpers import OUTPUT as _OUT

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUTPUT = _OUT / "browser"


@pytest.fixture(scope="session")
def voila():
    """(base URL, path of Voila's log) of a server running the explorer as `make app` does."""
    OUTPUT.mkdir(parents=True, exist_ok=True)
    log = OUTPUT / "voila.log"
    proc, url = start_voila(ROOT / "apps" / "explorer.ipynb", log)
    yield url, log
    stop(proc)


@pytest.fixture(scope="session")
def lessons_server():
    """Base URL of a server running every lesson, as `make lessons` does."""
    OUTPUT.mkdir(parents=True, exist_ok=True)
    proc, url = start_voila(ROOT / "lessons", OUTPUT / "voila-lessons.log")
    yield url
    stop(proc)


@pytest.fixture(scope="session")
def browser():
    from playwright.sync_api import sync_playwright
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)
        yield b
        b.close()


@pytest.fixture(autouse=True)
def _pages_closed(request):
    """Every page a test opens is closed by it: one left open goes on rendering (a class view
    polling, a page reconnecting to a stopped server) and takes a core from every later test. A
    test leaving one fails (after it is closed)."""
    if "browser" not in request.fixturenames:
        yield
        return
    failed = request.session.testsfailed
    yield
    b = request.getfixturevalue("browser")
    left = [page.url for context in b.contexts for page in context.pages]
    for context in b.contexts:
        context.close()
    assert not left or request.session.testsfailed > failed, f"pages left open: {left}"
