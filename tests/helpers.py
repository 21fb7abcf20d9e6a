"""Helpers shared by the tests (imported as `helpers`; tests/ is on pytest's pythonpath)."""

import dataclasses

import pathlib

import numpy as np

from gearlab import Scenario, mesh_table
from gearlab import _kernels as K
from gearlab.excitation import tooth_table
from gearlab.model import kernel_parameters
from gearlab.simulate import _run


def in_thread(coro_fn):
    """Run ``coro_fn()`` on its own event loop in a thread and return its result: in the full
    suite Playwright's loop counts as running in the main thread, where ``asyncio.run`` refuses."""
    import asyncio
    import threading
    box = {}

    def target():
        try:
            box["value"] = asyncio.run(coro_fn())
        except BaseException as exc:          # re-raised in the test's thread
            box["error"] = exc
    t = threading.Thread(target=target)
    t.start()
    t.join(300)
    if "error" in box:
        raise box["error"]
    return box["value"]


def execute_notebook(nb, timeout: float, path=None, extra_arguments=()):
    """Run ``nb`` top to bottom in a fresh kernel as the servers do: through gearlab's
    :class:`~gearlab.serving.client.RepollingKernelClient` (a missed wake-up once held a notebook for its
    whole time limit); ``path`` is the folder it runs in, ``extra_arguments`` are added to the
    kernel's command line. Returns the executed notebook."""
    from nbclient import NotebookClient
    from traitlets.config import Config
    config = Config({"KernelManager": {"client_class": "gearlab.serving.client.RepollingKernelClient"}})
    resources = {"metadata": {"path": str(path)}} if path else {}
    return NotebookClient(nb, timeout=timeout, kernel_name="python3", resources=resources,
                          extra_arguments=list(extra_arguments), config=config).execute()


#: where tests leave what a person should look at (screenshots, logs)
OUTPUT = pathlib.Path(__file__).resolve().parents[1] / "test-output"


def hub_config(names=("Spawner.args", "Spawner.environment")) -> dict:
    """What deploy/jupyterhub_config.py sets, as the hub reads it (in a process of its own, with
    the password ``make hub`` would pass): ``{name: value}`` for each dotted name asked for."""
    import json
    import os
    import subprocess
    import sys
    root = OUTPUT.parent
    code = ("import runpy, json, traitlets.config as t\n"
            "c = t.Config()\n"
            f"runpy.run_path({str(root / 'deploy' / 'jupyterhub_config.py')!r}, init_globals={{'c': c, 'get_config': lambda: c}})\n"
            f"print(json.dumps({{n: c[n.split('.')[0]][n.split('.')[1]] for n in {list(names)!r}}}, default=list))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=root,
                         env={**os.environ, "GEARLAB_HUB_PASSWORD": "x"})
    assert out.returncode == 0, out.stderr[-800:]
    return json.loads(out.stdout.strip().splitlines()[-1])


def with_supports(pair, stiffness, damping=0.0, mesh_damping_ratio=None):
    """The pair with the given support stiffness/damping on both members."""
    def member(g):
        return dataclasses.replace(g, stiffness_x=stiffness, stiffness_y=stiffness,
                                   damping_x=damping, damping_y=damping)
    pair = dataclasses.replace(pair, pinion=member(pair.pinion), gear=member(pair.gear))
    if mesh_damping_ratio is not None:
        pair = dataclasses.replace(pair, mesh_damping_ratio=mesh_damping_ratio)
    return pair


def free_run(pair, operating, y0, dt, n_steps, *, table=None, scenario=None, stride=1):
    """Integrate from an arbitrary initial state with the real kernel (no transient)."""
    scenario = scenario or Scenario(te_amplitude=0.0, mu_mean=0.0, tooth_separation=False)
    table = table or mesh_table(pair)
    k_mean = float(np.mean(table.stiffness(np.linspace(0, 1, 512, endpoint=False))))
    P = kernel_parameters(pair, operating, scenario, k_mean)
    P[K.Q_LIMIT] = np.inf                         # integrate until the state is no longer finite
    y, acc, force, *_ = _run(np.asarray(y0, float), 0.0, dt, n_steps, stride, P, table.breakpoints,
                            table.coefficients, table.signs, np.zeros((0, 3)),
                            tooth_table(pair, scenario))
    return y, acc, force


def constant_table(pair, k):
    return mesh_table(pair, total=lambda phase: np.full_like(phase, k))


def mesh_period(pair, operating):
    return 1.0 / pair.mesh_frequency(operating)


__all__ = ["with_supports", "free_run", "constant_table", "mesh_period", "K", "OUTPUT"]
