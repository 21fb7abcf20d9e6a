"""A student's server under the hub shows the course read-only: jupyter-server's contents API,
with the contents manager the hub's single-user servers run, refuses every write and still reads."""

import json
import os
import pathlib
import subprocess
import sys
import time
import urllib.error
import urllib.request

import nbformat

from helpers import hub_config
from serving import free_port, stop

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _request(url, token, method="GET", body=None):
    req = urllib.request.Request(url, method=method, data=None if body is None else json.dumps(body).encode(),
                                 headers={"Authorization": f"token {token}", "Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=10) as r:
            return r.status, r.read().decode()
    except urllib.error.HTTPError as exc:
        return exc.code, exc.read().decode()


def test_the_hub_servers_contents_are_read_only(tmp_path):
    lesson = nbformat.writes(nbformat.v4.new_notebook())
    (tmp_path / "lesson.ipynb").write_text(lesson)
    args = next(a for a in hub_config()["Spawner.args"] if a.startswith("--ServerApp.contents_manager_class="))
    port, token = free_port(), "t0k3n"
    server = pathlib.Path(sys.executable).with_name("jupyter-server")
    proc = subprocess.Popen([str(server), f"--port={port}", "--ServerApp.ip=127.0.0.1", "--no-browser",
                             f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={tmp_path}", args,
                             *(["--allow-root"] if os.geteuid() == 0 else [])],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}/api/contents/"
    try:
        deadline = time.time() + 60
        while time.time() < deadline:
            try:
                if _request(url, token)[0] == 200:
                    break
            except OSError:
                pass
            time.sleep(0.3)
        writes = {"create": _request(url + "planted.py", token, "PUT",
                                     {"type": "file", "format": "text", "content": "print('planted')"}),
                  "overwrite": _request(url + "lesson.ipynb", token, "PUT",
                                        {"type": "file", "format": "text", "content": "changed"}),
                  "copy": _request(url, token, "POST", {"copy_from": "lesson.ipynb"}),
                  "untitled": _request(url, token, "POST", {"type": "file"}),
                  "rename": _request(url + "lesson.ipynb", token, "PATCH", {"path": "moved.ipynb"}),
                  "delete": _request(url + "lesson.ipynb", token, "DELETE"),
                  "checkpoint": _request(url + "lesson.ipynb/checkpoints", token, "POST")}
        read = _request(url + "lesson.ipynb", token)
    finally:
        stop(proc)
    for what, (status, text) in writes.items():
        assert status == 403 and "read-only" in text, (what, status, text[:200])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lesson.ipynb"]
    assert (tmp_path / "lesson.ipynb").read_text() == lesson
    assert read[0] == 200

