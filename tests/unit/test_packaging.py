"""The core installs alone: ``pip install .`` without extras imports gearlab and simulates, with
no widget, Voila, Dask or plotting stack in the environment."""

import pathlib
import shutil
import subprocess
import sys
import venv

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = """
import importlib.util, sys
import gearlab
from gearlab import presets
r = gearlab.simulate(presets.study_pair(), presets.study_operating(), duration=0.01)
absent = [m for m in ("ipywidgets", "bqplot", "voila", "dask", "distributed", "anywidget", "matplotlib")
          if importlib.util.find_spec(m) is not None]
assert not absent, absent
print("core ok", len(r.t))
"""


@pytest.mark.slow  # ~90 s: a fresh virtual environment; CI runs it
def test_the_core_installs_and_simulates_without_the_extras(tmp_path):
    source = tmp_path / "source"                  # a copy: the build leaves nothing in the work tree
    shutil.copytree(ROOT, source, ignore=shutil.ignore_patterns(".venv", ".git", "build", "test-output",
                                                                 "*.egg-info", "__pycache__", ".hypothesis"))
    env = tmp_path / "venv"
    venv.create(env, with_pip=True)
    python = env / "bin" / "python"
    subprocess.run([python, "-m", "pip", "install", "--quiet", "--disable-pip-version-check", str(source)],
                   check=True, timeout=900, cwd=tmp_path)
    out = subprocess.run([python, "-c", SCRIPT], capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-2000:]
    assert "core ok" in out.stdout
    # the CLI's plain commands work too; a report says which extra it needs
    sim = subprocess.run([env / "bin" / "gearlab", "simulate", "--duration", "0.01", "--json"], capture_output=True,
                         text=True, timeout=600, cwd=tmp_path)
    assert sim.returncode == 0, sim.stderr[-2000:]
    rep = subprocess.run([env / "bin" / "gearlab", "report", "--duration", "0.01", "--out", "r.png"],
                         capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert rep.returncode == 2 and "pip install 'gearlab[plot]'" in rep.stderr


def _serve_banner(host: str) -> str:
    """What `make serve HOST=host` prints before Voila starts (then it is stopped)."""
    import os
    import signal
    import time
    from serving import free_port
    proc = subprocess.Popen(["make", "-s", "serve", f"HOST={host}", f"PORT={free_port()}"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    lines, deadline = [], time.time() + 120
    try:
        while time.time() < deadline:
            line = proc.stdout.readline()
            lines.append(line)
            if not line or "for a class:" in line:
                break
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.wait(30)
    return "".join(lines)


def test_make_serve_on_a_network_address_says_loudly_that_it_has_no_login():
    assert "NO LOGIN and NO TLS" in _serve_banner("127.0.0.2")
    assert "WARNING" not in _serve_banner("127.0.0.1")


def test_a_worker_imports_only_what_a_realisation_needs():
    """A process or Dask worker starts by importing gearlab: a realisation (simulate and its std
    table) must not pull in scipy's signal, interpolation or statistics packages, the plots or the
    widgets (together about a second of every worker's start)."""
    script = """
import sys
import gearlab
from gearlab import Scenario, presets
from gearlab.montecarlo import _chunk
_chunk((presets.study_pair(), presets.study_operating(), (Scenario(random_error=True, random_friction=True),),
        [1, 2], 0.01))
heavy = ("scipy.signal", "scipy.interpolate", "scipy.stats", "matplotlib", "ipywidgets", "bqplot", "gearlab.ui",
         "gearlab.plot")
print(sorted(m for m in sys.modules if m.startswith(heavy)))
"""
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         timeout=300, cwd=ROOT)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip() == "[]"


def test_the_servers_settings_load_no_numerics_and_the_package_keeps_its_names():
    """A Jupyter or Voila server (every student's under the hub) imports the classes its settings
    name (:mod:`gearlab.serving`, :mod:`gearlab.hubauth`): they must not load numpy, scipy or
    numba into it (75 MB of every student's server). ``gearlab``'s names come on first use, and
    ``gearlab.simulate`` stays the function once its module of the same name is loaded."""
    script = """
import sys, types
import gearlab.serving.settings, gearlab.serving.managers, gearlab.serving.meter, gearlab.serving.client
import gearlab.hubauth
print(sorted(m for m in ("numpy", "scipy", "numba") if m in sys.modules))
import gearlab
from gearlab import Response                       # loads the module gearlab.simulate
assert callable(gearlab.simulate) and not isinstance(gearlab.simulate, types.ModuleType)
namespace = {}
exec("from gearlab import *", namespace)
assert {n for n in namespace if not n.startswith("__")} == set(gearlab.__all__)
assert set(gearlab.__all__) <= set(dir(gearlab)) and "ui" not in namespace
print(gearlab.simulate(gearlab.presets.study_pair(), gearlab.presets.study_operating(), duration=0.002).t.size)
"""
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert out.returncode == 0, out.stderr[-2000:]
    loaded, steps = out.stdout.split("\n")[:2]
    assert loaded == "[]" and int(steps) > 1
