"""The cluster's configuration (deploy/z2jh-values.yaml) is one the Zero to JupyterHub chart
accepts, and gives each student's server what ``make hub`` gives it."""

import copy
import pathlib

import jsonschema
import pytest
import yaml

from helpers import hub_config

ROOT = pathlib.Path(__file__).resolve().parents[2]
CHART = pathlib.Path(__file__).parent / "data" / "z2jh"          # the chart's defaults and schema


def _load(path: pathlib.Path) -> dict:
    return yaml.safe_load(path.read_text())


def _merge(defaults: dict, values: dict) -> dict:
    """Helm's merge of a values file over the chart's defaults: mappings merge key by key, a
    null removes the default, anything else replaces it."""
    out = dict(defaults)
    for key, value in values.items():
        if value is None:
            out.pop(key, None)
        elif isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


def _errors(values: dict) -> list[str]:
    schema = _load(CHART / "values.schema.yaml")
    merged = _merge(_load(CHART / "values.yaml"), values)
    return [f"{'.'.join(map(str, e.absolute_path))}: {e.message}"
            for e in jsonschema.Draft7Validator(schema).iter_errors(merged)]


VALUES = _load(ROOT / "deploy" / "z2jh-values.yaml")


def test_the_values_pass_the_charts_schema():
    assert _errors(VALUES) == []


@pytest.mark.parametrize("path, value", [(("singleuser", "memroy"), {"limit": "1G"}),      # a typo
                                         (("singleuser", "cpu", "limit"), "one core"),     # a wrong type
                                         (("cull", "timeout"), 30.5)])
def test_the_schema_check_refuses_what_helm_would(path, value):
    bad = copy.deepcopy(VALUES)
    node = bad
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    assert any(e.startswith(".".join(path[:-1])) for e in _errors(bad)), _errors(bad)


def test_a_students_pod_runs_the_server_make_hub_runs():
    """The same single-user server arguments (kernel culling, the meter, the lean activity reading,
    read-only files, no terminals) and the same per-student settings in the environment."""
    hub = hub_config(("Spawner.args", "Spawner.environment", "Spawner.mem_limit", "Spawner.cpu_limit"))
    pod = VALUES["singleuser"]
    assert pod["memory"]["limit"] == hub["Spawner.mem_limit"] and pod["cpu"]["limit"] == hub["Spawner.cpu_limit"]
    assert pod["cmd"][0] == "jupyterhub-singleuser"
    assert sorted(pod["cmd"][1:]) == sorted(a for a in hub["Spawner.args"] if a != "--allow-root")
    shared = {k: v for k, v in hub["Spawner.environment"].items()
              if k not in ("NUMBA_CACHE_DIR", "GEARLAB_CLASS_LOG", "JUPYTERHUB_ACTIVITY_INTERVAL")}
    assert shared and shared.items() <= pod["extraEnv"].items()
    assert "GEARLAB_CLASS_LOG" in pod["extraEnv"]
