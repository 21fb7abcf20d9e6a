"""JupyterHub for real (``make hub``'s deploy/jupyterhub_config.py, the local spawner, the real
configurable-http-proxy): three students log in, each gets a server of their own and works the
explorer through the hub; no one can open another's server; the culler stops idle servers."""

import json
import os
import subprocess
import sys
import time
import urllib.error
import urllib.parse
import urllib.request

import psutil
import pytest

from helpers import OUTPUT, hub_config
from serving import DRAWN_JS, free_port

ROOT = OUTPUT.parent
OUT = OUTPUT / "browser"
IDLE = 20          # s: the culler's idle time here (a class's is 1800)
PASSWORD = "gear-pair-2026"
CHP = ROOT / ".hub" / "node_modules" / ".bin" / "configurable-http-proxy"


@pytest.fixture(scope="module")
def hub(tmp_path_factory):
    """(URL, hub process) of the hub as `make hub` runs it, with a short idle time."""
    if not CHP.exists():
        pytest.fail(f"{CHP} is missing: `make test` installs configurable-http-proxy (npm)")
    port = free_port()
    env = {**os.environ, "GEARLAB_HUB_STATE": str(tmp_path_factory.mktemp("hub")),
           "GEARLAB_HUB_PASSWORD": PASSWORD, "GEARLAB_HUB_PORT": str(port),
           "GEARLAB_HUB_API_PORT": str(free_port()), "GEARLAB_HUB_PROXY_API_PORT": str(free_port()),
           "GEARLAB_HUB_IDLE": str(IDLE)}
    OUT.mkdir(parents=True, exist_ok=True)
    hub_bin = os.path.join(os.path.dirname(sys.executable), "jupyterhub")
    proc = subprocess.Popen([hub_bin, "-f", str(ROOT / "deploy" / "jupyterhub_config.py")], env=env,
                            cwd=ROOT, stdout=open(OUT / "hub.log", "w"), stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}/"
    deadline = time.time() + 60
    while True:
        try:
            urllib.request.urlopen(url + "hub/login", timeout=2)
            break
        except OSError:
            if time.time() > deadline or proc.poll() is not None:
                proc.kill()
                raise RuntimeError(f"the hub did not start; see {OUT / 'hub.log'}") from None
            time.sleep(0.5)
    yield url, proc
    proc.terminate()
    try:
        proc.wait(30)
    except subprocess.TimeoutExpired:
        proc.kill()


def _servers(hub_proc):
    """User name → the single-user server process the hub runs for them."""
    found = {}
    for child in psutil.Process(hub_proc.pid).children(recursive=True):
        try:
            if "jupyterhub-singleuser" in " ".join(child.cmdline()):
                found[child.environ().get("JUPYTERHUB_USER")] = child
        except psutil.Error:
            pass
    return found


def _log_in(browser, url, name, then):
    """A student's browser logs in, asking for the page ``then`` (a path under the hub)."""
    context = browser.new_context(viewport={"width": 1400, "height": 1100})
    page = context.new_page()
    page.goto(url + "hub/login?next=" + urllib.parse.quote(then), wait_until="domcontentloaded",
              timeout=60_000)
    page.fill("#username_input", name)
    page.fill("#password_input", PASSWORD)
    page.click("#login_submit")
    return context, page


@pytest.mark.slow  # ~175 s: the real hub and three students; CI runs it
def test_three_students_each_get_their_own_server_and_work_the_explorer(hub, browser):
    url, proc = hub
    students = ["ana", "ben", "chloe"]
    times, pages = {}, {}
    for name in students:
        t0 = time.perf_counter()
        context, page = _log_in(browser, url, name, f"/user/{name}/voila/render/apps/explorer.ipynb")
        page.wait_for_function(f"({DRAWN_JS})(2).length > 1000", timeout=120_000)
        times[name] = round(time.perf_counter() - t0, 1)
        pages[name] = (context, page)
    servers = _servers(proc)
    assert set(servers) == set(students)
    # at most what a student's container would hold: its server and kernel, resident (what the two
    # share counted twice)
    student_mb = {name: round(sum(p.memory_info().rss for p in [s, *s.children(recursive=True)]) / 1e6)
                  for name, s in servers.items()}
    limit = hub_config(("Spawner.mem_limit",))["Spawner.mem_limit"]
    assert max(student_mb.values()) * 1e6 < int(limit[:-1]) * {"M": 2**20, "G": 2**30}[limit[-1]], student_mb

    # each toggles random error and sees every panel change
    for name, (_, page) in pages.items():
        before = [page.evaluate(DRAWN_JS, i) for i in range(3)]
        page.get_by_role("checkbox", name="random transmission error").click()
        deadline = time.time() + 60
        while any(page.evaluate(DRAWN_JS, i) == b for i, b in enumerate(before)) and time.time() < deadline:
            time.sleep(0.1)
        assert all(page.evaluate(DRAWN_JS, i) != b for i, b in enumerate(before)), name
        assert "Traceback" not in page.inner_text("body")
    pages["ana"][1].screenshot(path=str(OUT / "hub_explorer.png"), full_page=True)

    # nobody opens another's server, nor the hub's API as them
    page = pages["ana"][1]
    response = page.goto(url + "user/ben/voila/render/apps/explorer.ipynb", wait_until="domcontentloaded",
                         timeout=60_000)
    assert response.status == 403 or "/user/ben/" not in page.url, (response.status, page.url)
    assert "f_m =" not in page.inner_text("body")
    # nor opens a shell on their own server (jupyter-server's terminals are off)
    response = page.goto(url + "user/ana/api/terminals", wait_until="domcontentloaded", timeout=60_000)
    assert response.status == 404, (response.status, page.content()[:200])     # 200 "[]" when enabled
    try:
        status = urllib.request.urlopen(url + "user/ben/api/kernels", timeout=10).status
    except urllib.error.HTTPError as exc:
        status = exc.code
    assert status in (401, 403), status

    # every page closed: the culler stops the servers once idle
    for context, _ in pages.values():
        context.close()
    deadline = time.time() + IDLE * 6
    while _servers(proc) and time.time() < deadline:
        time.sleep(2)
    assert not _servers(proc), "idle servers still running"
    (OUT / "hub_times.json").write_text(json.dumps({"login_to_drawn_explorer_s": times,
                                                     "student_rss_mb": student_mb}, indent=1))
