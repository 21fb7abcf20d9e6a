"""JupyterHub for real (``make hub``'s deploy/jupyterhub_config.py, its spawner, the real
configurable-http-proxy): three students log in, each gets a server of their own and works the
explorer through the hub; no one can open another's server; the culler stops idle servers; with
the course's variants on, each student's user name seeds the numbers of their exercises. And
its doors (gearlab.hubauth), tried as a student would: the class password never makes an admin,
guessing is locked out, a student's token reaches nothing of the hub's nor another's, a
student's server runs no code it is sent and as an unprivileged user, and logout kills the
cookies."""

import asyncio
import grp
import json
import os
import pwd
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.parse
import urllib.request
import uuid

import psutil
import pytest
import requests

from helpers import OUTPUT, hub_config, in_thread
from serving import DRAWN_JS, free_port

ROOT = OUTPUT.parent
OUT = OUTPUT / "browser"
IDLE = 20          # s: the culler's idle time here (a class's is 1800)
PASSWORD = "gear-pair-2026"
ADMIN_PASSWORD = "her-own-7f3a-long"
SALT = "hub-test-2026"     # the course's variant salt (the hub's students get variants on)
CHP = ROOT / ".hub" / "node_modules" / ".bin" / "configurable-http-proxy"


def _students_python(folder):
    """The Python the students' servers can run: this one, or if an unprivileged user cannot run
    it (here pyenv's, under /root), the system's of the same version with this one's packages
    and Jupyter configuration, in a venv in ``folder``."""
    try:
        if subprocess.run([sys.executable, "-c", ""], user=65534, group=65534, extra_groups=[]).returncode == 0:
            return sys.executable
    except PermissionError:
        pass
    venv = os.path.join(folder, ".python")
    subprocess.run([f"/usr/bin/python{sys.version_info.major}.{sys.version_info.minor}", "-m", "venv",
                    "--without-pip", venv], check=True)
    site = next(p for p in sys.path if p.endswith("site-packages") and p.startswith(sys.prefix))
    shim = os.path.join(venv, "lib", f"python{sys.version_info.major}.{sys.version_info.minor}",
                        "site-packages", "gearlab-hub.pth")
    with open(shim, "w") as f:
        f.write(f"import site; site.addsitedir({site!r})\n")
    for data in ("etc/jupyter", "share/jupyter"):             # the extensions enabled, their templates
        os.makedirs(os.path.dirname(os.path.join(venv, data)), exist_ok=True)
        os.symlink(os.path.join(sys.prefix, data), os.path.join(venv, data))
    return os.path.join(venv, "bin", "python")


@pytest.fixture(scope="module")
def hub(tmp_path_factory):
    """(URL, hub process, state folder) of the hub as `make hub` runs it (as root, the numba
    kernels compiled), with a short idle time; the system users and groups it makes are removed
    after."""
    if not CHP.exists():
        pytest.fail(f"{CHP} is missing: `make test` installs configurable-http-proxy (npm)")
    if os.geteuid() != 0:
        pytest.fail("make hub runs each student as a system user of their own: the hub tests need root")
    subprocess.run([sys.executable, "-c", "import gearlab; gearlab.warmup()"], check=True, cwd=ROOT)
    users_before = {p.pw_name for p in pwd.getpwall()}
    groups_before = {g.gr_name for g in grp.getgrall()}
    homes = tempfile.mkdtemp(prefix="gearlab-hub-homes-")     # outside pytest's folder (mode 0700)
    os.chmod(homes, 0o755)
    port = free_port()
    state = tmp_path_factory.mktemp("hub")
    env = {**os.environ, "GEARLAB_HUB_STATE": str(state), "GEARLAB_HUB_HOMES": homes,
           "GEARLAB_HUB_PASSWORD": PASSWORD, "GEARLAB_HUB_ADMIN_PASSWORD": ADMIN_PASSWORD,
           "GEARLAB_HUB_PORT": str(port),
           "GEARLAB_HUB_API_PORT": str(free_port()), "GEARLAB_HUB_PROXY_API_PORT": str(free_port()),
           "GEARLAB_HUB_IDLE": str(IDLE), "GEARLAB_HUB_PYTHON": _students_python(homes),
           "GEARLAB_VARIANTS": "on", "GEARLAB_VARIANT_SALT": SALT}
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
    yield url, proc, state
    proc.terminate()
    try:
        proc.wait(30)
    except subprocess.TimeoutExpired:
        proc.kill()
    for name in {p.pw_name for p in pwd.getpwall()} - users_before:
        if name.startswith("gearlab-"):
            subprocess.run(["userdel", name], check=False)
    for name in {g.gr_name for g in grp.getgrall()} - groups_before:
        if name.startswith("gearlab"):
            subprocess.run(["groupdel", name], check=False)
    shutil.rmtree(homes, ignore_errors=True)


def _servers(hub_proc):
    """User name → the single-user server process the hub runs for them."""
    found = {}
    for child in psutil.Process(hub_proc.pid).children(recursive=True):
        try:
            if any(part.endswith(("jupyterhub-singleuser", "jupyterhub.singleuser")) for part in child.cmdline()):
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
    url, proc, _ = hub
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


@pytest.mark.slow  # ~2-4 min: two students' servers start and draw lesson 1
def test_the_hub_user_name_seeds_each_students_variant(hub, browser):
    from gearlab.lessons import EXERCISES, exercise_for
    from gearlab.variants import Course
    url, proc, _ = hub
    lesson = "lessons/01_spur_pair.ipynb"
    students = {name: exercise_for("mesh-frequency-3000", name, Course(enabled=True, salt=SALT))[0]
                for name in ("kai", "lena")}
    # this salt gives these two numbers of their own, neither the course's (what variants off shows)
    assert len({students["kai"].text, students["lena"].text, EXERCISES["mesh-frequency-3000"].text}) == 3

    def question(page):
        q = page.locator(".gearlab-question", has_text="Exercise 1.2.")
        q.wait_for(timeout=240_000)
        page.wait_for_function("q => /rpm\\?/.test(q.innerText)", arg=q.element_handle(), timeout=120_000)
        return q

    # one after the other: a page left waiting on a busy machine would be idle for the culler
    for name, item in students.items():
        context, page = _log_in(browser, url, name, f"/user/{name}/voila/render/{lesson}")
        q = question(page)
        assert item.text in q.inner_text(), (name, item.text, q.inner_text())
        q.locator("input.gearlab-answer").fill(f"{item.answer():.6g} Hz")
        q.locator("button.gearlab-check").click()
        page.wait_for_function("q => q.dataset.state === 'right'", arg=q.element_handle(), timeout=60_000)
        page.reload(wait_until="domcontentloaded", timeout=120_000)
        again = question(page)
        assert item.text in again.inner_text(), (name, again.inner_text())
        page.wait_for_function("q => q.dataset.state === 'right'", arg=again.element_handle(), timeout=60_000)
        assert "Traceback" not in page.inner_text("body")
        page.goto(url + "hub/logout", wait_until="domcontentloaded", timeout=120_000)   # stops the server
        context.close()
        assert name not in _servers(proc)


# --- the doors, tried as a student would (without a browser: what a script sends) ----------------

def _cookie(session, name):
    return next((c.value for c in session.cookies if c.name == name), None)


def _login(url, name, password):
    """(session, status) of a POST of the hub's login form: 302 logged in, 403 refused."""
    session = requests.Session()
    session.get(url + "hub/login", timeout=60)
    response = session.post(url + "hub/login", allow_redirects=False, timeout=60,
                            data={"username": name, "password": password, "_xsrf": _cookie(session, "_xsrf")})
    return session, response.status_code


def _token(url, session, name):
    """A token of the logged-in ``name``'s, made as their browser would make it."""
    response = session.post(url + f"hub/api/users/{name}/tokens", json={"note": "test"}, timeout=60,
                            headers={"X-XSRFToken": _cookie(session, "_xsrf")})
    assert response.status_code == 201, response.text
    return response.json()["token"]


def _api(url, token, method, path, **kw):
    return requests.request(method, url + path, headers={"Authorization": f"token {token}"}, timeout=120, **kw)


def _start_server(url, token, name):
    response = _api(url, token, "POST", f"hub/api/users/{name}/server")
    assert response.status_code in (201, 202), response.text
    deadline = time.time() + 180
    while not _api(url, token, "GET", f"hub/api/users/{name}").json()["servers"].get("", {}).get("ready"):
        assert time.time() < deadline, f"{name}'s server did not start; see {OUT / 'hub.log'}"
        time.sleep(1)


def test_the_class_password_never_makes_an_admin(hub):
    url = hub[0]
    admin, status = _login(url, "instructor", ADMIN_PASSWORD)
    assert status == 302
    assert _api(url, _token(url, admin, "instructor"), "GET", "hub/api/users").status_code == 200
    for name in ("instructor", "Instructor", " instructor", "INSTRUCTOR", "instructor\t",
                 "\uff49\uff4e\uff53\uff54\uff52\uff55\uff43\uff54\uff4f\uff52"):           # full-width
        session, status = _login(url, name, PASSWORD)
        assert status == 403 and _cookie(session, "jupyterhub-hub-login") is None, repr(name)


def test_guessing_a_password_is_locked_out_and_logged(hub):
    from gearlab.hubauth import ClassAuthenticator
    url = hub[0]
    for _ in range(ClassAuthenticator.failures_allowed.default_value):
        assert _login(url, "dora", "guess")[1] == 403
    assert _login(url, "dora", PASSWORD)[1] == 403                 # the right password, within the window
    assert _login(url, "ivy", PASSWORD)[1] == 302                  # another name is not locked
    log = (OUT / "hub.log").read_text()
    assert "login of 'dora' from 127.0.0.1 refused: too many failed logins" in log


def test_a_students_token_reaches_nothing_of_the_hubs_nor_anothers(hub):
    url = hub[0]
    session, status = _login(url, "gina", PASSWORD)
    assert status == 302 and _login(url, "hal", PASSWORD)[1] == 302
    token = _token(url, session, "gina")
    assert _api(url, token, "GET", "hub/api/user").json()["name"] == "gina"
    for method, path, body in [("GET", "hub/api/users", None), ("GET", "hub/api/users/hal", None),
                               ("POST", "hub/api/users/hal/tokens", {}),
                               ("POST", "hub/api/users/gina/tokens", {"scopes": ["admin:users"]}),
                               ("PATCH", "hub/api/users/gina", {"admin": True}),
                               ("POST", "hub/api/users/hal/server", None), ("DELETE", "hub/api/users/hal/server", None),
                               ("POST", "hub/api/users/mallory", None), ("GET", "hub/api/proxy", None)]:
        response = _api(url, token, method, path, json=body)
        assert response.status_code in (400, 403, 404), (method, path, response.status_code, response.text[:200])
    assert _api(url, token, "GET", "hub/api/user").json()["admin"] is False


async def _shell_replies(ws_url, token, sent):
    """The types of the shell replies to ``sent`` ((type, content) each) on a kernel's websocket,
    read until the last one's (a kernel_info_request's) reply: one sent before it that was run
    would have been answered first."""
    from datetime import datetime, timezone

    from tornado.httpclient import HTTPRequest
    from tornado.websocket import websocket_connect
    connection = await websocket_connect(HTTPRequest(ws_url, headers={"Authorization": f"token {token}"},
                                                     connect_timeout=60))
    session = uuid.uuid4().hex
    for msg_type, content in sent:
        connection.write_message(json.dumps({
            "header": {"msg_id": uuid.uuid4().hex, "msg_type": msg_type, "username": "eve", "session": session,
                       "date": datetime.now(timezone.utc).isoformat(), "version": "5.3"},
            "parent_header": {}, "metadata": {}, "content": content, "channel": "shell", "buffers": []}))
    got = []
    while got.count("kernel_info_reply") < 2:
        raw = await asyncio.wait_for(connection.read_message(), 120)
        assert raw is not None, f"the websocket closed after {got}"
        if isinstance(raw, str) and (msg := json.loads(raw))["channel"] == "shell":
            got.append(msg["header"]["msg_type"])
    connection.close()
    return got


def test_a_students_server_runs_no_code_sent_to_it_and_not_as_root(hub):
    url, proc, state = hub
    session, _ = _login(url, "eve", PASSWORD)
    token = _token(url, session, "eve")
    _start_server(url, token, "eve")
    base = "user/eve/"
    assert _api(url, token, "GET", base + "api/status").status_code == 200
    page = _api(url, token, "GET", base + "voila/render/lessons/00_index.ipynb")   # Voila starts its kernel
    assert page.status_code == 200 and "Traceback" not in page.text
    kernel = _api(url, token, "GET", base + "api/kernels").json()[0]["id"]
    for method, path in [("POST", "api/kernels"), ("POST", "api/sessions"), ("GET", "api/sessions"),
                         ("POST", f"api/kernels/{kernel}/restart"), ("POST", f"api/kernels/{kernel}/interrupt"),
                         ("GET", "api/contents/deploy/jupyterhub_config.py"),
                         ("GET", "files/deploy/jupyterhub_config.py"),
                         ("PUT", "api/contents/mine.ipynb"), ("PUT", "api/contents/lessons/00_index.ipynb"),
                         ("POST", "api/contents/lessons"), ("PATCH", "api/contents/lessons/00_index.ipynb"),
                         ("DELETE", "api/contents/lessons/00_index.ipynb"),
                         ("POST", "api/contents/lessons/00_index.ipynb/checkpoints"), ("GET", "api/terminals")]:
        response = _api(url, token, method, base + path, json={})
        assert response.status_code in (403, 404), (method, path, response.status_code, response.text[:200])

    # the page's kernel connection carries the widgets' messages only: code sent to it is not run
    marker = os.path.join(tempfile.gettempdir(), f"gearlab-hub-ran-{uuid.uuid4().hex}")
    ws_url = url.replace("http", "ws", 1) + base + f"api/kernels/{kernel}/channels"
    code = f"open({marker!r}, 'w').close()"
    replies = in_thread(lambda: _shell_replies(ws_url, token, [
        ("kernel_info_request", {}),
        ("execute_request", {"code": code, "silent": False, "store_history": False, "user_expressions": {},
                             "allow_stdin": False, "stop_on_error": True}),
        ("kernel_info_request", {})]))
    assert replies == ["kernel_info_reply", "kernel_info_reply"] and not os.path.exists(marker)

    # it, and its kernels, run as her system user, which cannot read the hub's secrets
    account = pwd.getpwnam("gearlab-eve")
    server = _servers(proc)["eve"]
    processes = [server, *server.children(recursive=True)]
    assert len(processes) > 1 and account.pw_uid != 0
    assert all(set(p.uids()) == {account.pw_uid} and set(p.gids()) == {account.pw_gid} for p in processes)
    home = os.stat(server.environ()["HOME"])
    assert home.st_uid == account.pw_uid and home.st_mode & 0o077 == 0
    for secret in ("jupyterhub_cookie_secret", "jupyterhub.sqlite"):
        read = subprocess.run(["cat", str(state / secret)], user=account.pw_uid, group=account.pw_gid,
                              extra_groups=[], capture_output=True)
        assert read.returncode != 0 and b"Permission denied" in read.stderr, secret
    assert _api(url, token, "DELETE", "hub/api/users/eve/server").status_code in (202, 204)


def test_logout_ends_every_session_server_side(hub):
    url, proc, _ = hub
    session, _ = _login(url, "fay", PASSWORD)
    token = _token(url, session, "fay")
    _start_server(url, token, "fay")
    assert session.get(url + "user/fay/voila/tree", timeout=120).status_code == 200   # her server's cookie
    assert _cookie(session, "jupyterhub-user-fay")
    other_browser, _ = _login(url, "fay", PASSWORD)
    copied = requests.Session()
    copied.cookies.update(session.cookies)
    assert copied.get(url + "hub/home", allow_redirects=False, timeout=60).status_code == 200

    session.get(url + "hub/logout", timeout=120)
    for browser in (copied, other_browser):
        response = browser.get(url + "hub/home", allow_redirects=False, timeout=60)
        assert response.status_code == 302 and "/hub/login" in response.headers["Location"]
        response = browser.get(url + "user/fay/voila/tree", timeout=120)
        assert "/hub/login" in response.url, response.url
    assert _api(url, token, "GET", "hub/api/user").status_code == 403
    assert "fay" not in _servers(proc)
