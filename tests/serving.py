"""Start Voila on a loopback port for an app notebook, and what a headless browser needs to
watch it (shared by the browser tests and the benchmarks; imported as ``serving``)."""

from __future__ import annotations

import os
import pathlib
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request

from typing import Callable

from gearlab.serving.settings import VOILA_FLAGS

__all__ = ["VOILA_FLAGS", "CHROMIUM", "CHROMIUM_FLAGS", "OPEN", "DRAWN_JS", "AXE_TAGS", "axe_violations",
           "as_a_student", "free_port", "start_voila", "stop", "start_postgres"]

#: Debian's Chromium, and the flags it needs headless on a closed network
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--no-first-run"]

#: ``page.goto`` arguments: a page is waited for by what it shows, not by its "load" event (Voila's
#: page asks for fonts from outside, whose failed look-ups on a closed network can hold "load" back
#: for a minute although the page works), and a busy machine may take a minute to serve it
OPEN = dict(wait_until="domcontentloaded", timeout=180_000)

#: the WCAG 2.1 AA rules axe-core checks
AXE_TAGS = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"]


def axe_violations(page) -> list:
    """axe-core's violations (:data:`AXE_TAGS`) on a Playwright page now: [(rule, impact, [targets])]."""
    from axe_playwright_python.sync_playwright import Axe
    # (only the violations' nodes come back: the passes' would double a scan's time on a long page)
    result = Axe().run(page, options={"runOnly": {"type": "tag", "values": AXE_TAGS}, "resultTypes": ["violations"]})
    return [(v["id"], v["impact"], [n["target"] for n in v["nodes"]]) for v in result.response["violations"]]


def as_a_student(page, notebook, timeout: float = 120_000):
    """On the page of the lesson ``notebook`` (a path), do what a student does, yielding what was
    just done: ``"drawn"`` (once every widget is, and every question the notebook makes), then
    ``"prediction committed"`` (its first prediction, the first choice), ``"answer checked"`` (its
    first exercise, a wrong answer) and ``"worked solution revealed"`` (wrong answers until it is
    offered), each as the page has it; a notebook without a prediction or an exercise skips those
    steps. The widgets are found by role and name, as a screen reader finds them
    (``gearlab.ui.question``); each action and what it waits for is bounded by ``timeout`` (ms)."""
    import json
    import re
    code = "".join("".join(c["source"]) for c in json.loads(pathlib.Path(notebook).read_text())["cells"]
                   if c["cell_type"] == "code")
    predictions, exercises = (len(re.findall(rf"\b{kind}\('", code)) for kind in ("predict", "exercise"))
    # Voila mounts the widgets' outputs (its placeholders first) after the page's last cell is
    # there, and each question draws itself later still
    widgets_drawn = f"""() => !document.querySelector('script[type="application/vnd.voila.cell-output+json"]')
        && !document.body.innerText.includes('Loading widget...')
        && document.querySelectorAll('.gearlab-question').length >= {predictions + exercises}"""
    page.wait_for_function(widgets_drawn, timeout=timeout)
    yield "drawn"
    questions = page.locator(".gearlab-question")
    commit = page.get_by_role("button", name="Commit my prediction")
    prediction = questions.filter(has=commit).first
    if predictions:
        choices = prediction.get_by_role("radio")
        if choices.count():
            choices.first.check(timeout=timeout)
        else:
            prediction.get_by_role("textbox").fill("1", timeout=timeout)
        prediction.locator(commit).click(timeout=timeout)
        page.wait_for_function("q => q.dataset.state === 'committed'", arg=prediction.element_handle(),
                               timeout=timeout)
        prediction.locator(".gearlab-explanation").wait_for(state="visible", timeout=timeout)
        page.wait_for_function(widgets_drawn, timeout=timeout)
        yield "prediction committed"
    check = page.get_by_role("button", name=re.compile(r"^Check Exercise"))
    exercise = questions.filter(has=check).first
    if not exercises:
        return
    choices, reveal = exercise.get_by_role("radio"), exercise.get_by_role("button", name="Show the worked solution")
    for attempt in range(1, 2 * max(choices.count(), 1) + 3):      # a choice may be the right one: go round
        if choices.count():
            choices.nth((attempt - 1) % choices.count()).check(timeout=timeout)
        else:
            exercise.get_by_role("textbox").fill("123456789", timeout=timeout)
        exercise.locator(check).click(timeout=timeout)
        page.wait_for_function(f"q => q.dataset.attempts === '{attempt}'", arg=exercise.element_handle(),
                               timeout=timeout)
        if attempt == 1:
            yield "answer checked"
        if reveal.is_visible():
            break
    reveal.click(timeout=timeout)
    exercise.locator(".gearlab-solution").wait_for(state="visible", timeout=timeout)
    yield "worked solution revealed"


#: JavaScript ``i => d``: the drawn data of the i-th bqplot figure on the page (the longest
#: line path among its marks), to tell when a panel has been redrawn
DRAWN_JS = """i => { const f = document.querySelectorAll('.bqplot.figure')[i];
  if (!f) return '';
  return Array.from(f.querySelectorAll('g.curve path.line')).map(p => p.getAttribute('d') || '')
         .reduce((a, b) => b.length > a.length ? b : a, ''); }"""


def free_port() -> int:
    """A TCP port free on 127.0.0.1 now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_voila(notebook, log_path, port: int | None = None, env: dict | None = None,
                timeout: float = 60.0, classroom: bool = False, flags: tuple = ()) -> tuple[subprocess.Popen, str]:
    """Serve ``notebook`` with Voila; return the process and its base URL once it answers.

    ``notebook`` may be a directory: Voila then serves every notebook in it, each at
    ``voila/render/NAME.ipynb``, as ``make lessons`` does. ``classroom=True`` serves it as
    ``make serve`` does, with the configuration beside it (``voila.py`` or ``voila.json``: the
    preheated kernel pool, culling) and no :data:`VOILA_FLAGS`.

    Voila's output goes to ``log_path``; ``env`` adds environment variables (for example
    ``NUMBA_CACHE_DIR``) to the server and so to its kernels; ``flags`` replace the
    :data:`VOILA_FLAGS` of the same option and add the others.
    """
    port = free_port() if port is None else port
    voila = pathlib.Path(sys.executable).with_name("voila")
    notebook = pathlib.Path(notebook)
    if notebook.is_dir():
        target, cwd = [], notebook
    else:
        target, cwd = ([notebook.name], notebook.parent) if classroom else ([str(notebook)], None)
    defaults = () if classroom else VOILA_FLAGS
    options = {f.split("=")[0]: f for f in (*defaults, *flags)}       # the later of the same option
    proc = subprocess.Popen([str(voila), *target, f"--port={port}", *options.values()],
                            stdout=open(log_path, "w"), stderr=subprocess.STDOUT, cwd=cwd,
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


def kernels(server) -> list:
    """The kernels a server (a ``psutil.Process``) runs now: its own children whose command line
    names ipykernel. (Not their children: a kernel runs ``uname -p`` as it starts, and between its
    fork and its exec that process carries the kernel's command line.)"""
    import psutil
    found = []
    for child in server.children():
        try:
            if "ipykernel" in " ".join(child.cmdline()):
                found.append(child)
        except psutil.Error:            # one that has just ended (a zombie, or gone)
            pass
    return found


def stop(proc: subprocess.Popen) -> None:
    """Stop a server started by :func:`start_voila` (it may take a while to stop its kernels)."""
    proc.terminate()
    try:
        proc.wait(10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(10)


def start_postgres() -> tuple[str, Callable[[], None]]:
    """A real PostgreSQL server (Debian's, installed by ``make test``) in a folder of its own, on a
    free loopback port; returns its ``postgresql://`` URL and the function that stops it and
    removes the folder.

    PostgreSQL will not run as root, so when the tests do, the cluster belongs to the
    ``postgres`` user the Debian package makes (in a folder directly under the temporary
    directory, which that user can reach).
    """
    import glob
    import shutil
    import tempfile
    bins = sorted(glob.glob("/usr/lib/postgresql/*/bin"))
    if not bins:
        raise RuntimeError("PostgreSQL is not installed: `make test` installs Debian's postgresql")
    initdb, pg_ctl = (os.path.join(bins[-1], b) for b in ("initdb", "pg_ctl"))
    folder = pathlib.Path(tempfile.mkdtemp(prefix="gearlab-pg-"))
    data, port = folder / "data", free_port()
    as_user = ["runuser", "-u", "postgres", "--"] if os.geteuid() == 0 else []
    if as_user:
        shutil.chown(folder, "postgres")
    subprocess.run([*as_user, initdb, "-D", str(data), "-U", "gearlab", "--auth=trust", "-E", "UTF8"],
                   check=True, capture_output=True)
    subprocess.run([*as_user, pg_ctl, "-D", str(data), "-l", str(folder / "postgres.log"), "-w", "start",
                    "-o", f"-p {port} -k {folder} -c listen_addresses=127.0.0.1"],
                   check=True, capture_output=True)

    def stop_postgres() -> None:
        subprocess.run([*as_user, pg_ctl, "-D", str(data), "-m", "immediate", "stop"], capture_output=True)
        shutil.rmtree(folder, ignore_errors=True)
    return f"postgresql://gearlab@127.0.0.1:{port}/postgres", stop_postgres
