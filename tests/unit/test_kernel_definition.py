"""The kernel's parameter vector has one definition, filled slot by slot exactly once, and the
compiled kernel computes what its Python source says (run with numba's JIT disabled)."""

import ast
import inspect
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from gearlab import _kernels as K
from gearlab import model, presets
from gearlab.model import kernel_parameters, pack_parameters

RUN = """
import json, sys
import numpy as np
import gearlab
from gearlab import Scenario, presets
pair, op = presets.unity_pair(), presets.unity_operating()
runs = {}
for name, sc in {
    "options off": Scenario(te_amplitude=2e-6),
    "options on": Scenario(mesh_model="tooth-pair", random_error=True, noise_model="per-tooth", random_friction=True,
                           waviness="random", waviness_pinion=1e-6, waviness_gear=5e-7,
                           sliding_velocity_scale=0.3, seed=3),
    "band-limited noise": Scenario(random_error=True, random_friction=True, seed=4),
}.items():
    r = gearlab.simulate(pair, op, sc, duration=0.002, transient=0.001)
    runs[name] = {"y": r.displacement.array.tolist(), "a": r.acceleration.array.tolist(),
                  "f": r.mesh_force.tolist(), "loads": r.pair_loads.tolist()}
json.dump(runs, sys.stdout)
"""


def _runs(jit: bool) -> dict:
    env = {**os.environ, "NUMBA_DISABLE_JIT": "0" if jit else "1"}
    out = subprocess.run([sys.executable, "-c", RUN], capture_output=True, text=True, env=env, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    return json.loads(out.stdout)


def test_every_slot_is_named_once_and_the_constants_follow_the_table():
    names = [row[0] for row in K.PARAMETERS]
    assert len(names) == len(set(names)) == K.N_PARAMS
    assert [getattr(K, name) for name in names] == list(range(K.N_PARAMS))
    for name, symbol, unit, section in K.PARAMETERS:
        assert symbol and unit and f"## {section}" in open("docs/physics.md", encoding="utf-8").read()


def test_kernel_parameters_fills_every_slot_exactly_once():
    source = inspect.getsource(model.kernel_parameters)
    literal = next(n for n in ast.walk(ast.parse(source)) if isinstance(n, ast.Dict))
    keys = [k.value for k in literal.keys]
    assert sorted(keys) == sorted(row[0] for row in K.PARAMETERS)        # each once, none missing
    P = kernel_parameters(presets.study_pair(), presets.study_operating(), presets.noise_scenario(), 1e9)
    assert P.shape == (K.N_PARAMS,) and np.all(np.isfinite(P))
    assert P[K.RB_P] == presets.study_pair().base_radius.pinion and P[K.TOOTH_PAIR] == 1.0


def test_a_missing_or_unknown_slot_is_refused():
    values = {row[0]: 0.0 for row in K.PARAMETERS}
    with pytest.raises(ValueError, match=r"missing \['KAPPA'\]"):
        pack_parameters({k: v for k, v in values.items() if k != "KAPPA"})
    with pytest.raises(ValueError, match=r"unknown \['KAPA'\]"):
        pack_parameters({**values, "KAPA": 1.0})


@pytest.fixture(scope="module")
def compiled_and_interpreted():
    return _runs(jit=True), _runs(jit=False)


@pytest.mark.parametrize("case", ["options off", "options on", "band-limited noise"])
def test_the_compiled_kernel_matches_its_python_source(compiled_and_interpreted, case):
    fast, slow = (run[case] for run in compiled_and_interpreted)
    for key in ("y", "a", "f", "loads"):
        a, b = np.array(fast[key]), np.array(slow[key])
        scale = np.max(np.abs(b)) or 1.0
        assert a.shape == b.shape and np.max(np.abs(a - b)) <= 1e-9 * scale, key
