"""The cluster's configuration (deploy/z2jh-values.yaml) is one the Zero to JupyterHub chart
accepts, and gives each student's server what ``make hub`` gives it; the hub's doors
(gearlab.hubauth) refuse what they must (tests/browser/test_hub.py tries them on the real hub)."""

import copy
import pathlib
import re
from types import SimpleNamespace

import jsonschema
import pytest
import yaml

from helpers import hub_config, in_thread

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
    """The same single-user server arguments (kernel culling, the meter, the kernels' cap,
    read-only files, no terminals) and the same per-student settings in the environment."""
    hub = hub_config(("Spawner.args", "Spawner.environment", "Spawner.mem_limit", "Spawner.cpu_limit"))
    pod = VALUES["singleuser"]
    assert pod["memory"]["limit"] == hub["Spawner.mem_limit"] and pod["cpu"]["limit"] == hub["Spawner.cpu_limit"]
    from gearlab.serving.settings import flags
    assert pod["cmd"] == ["jupyterhub-singleuser", *flags("hub")] and hub["Spawner.args"] == list(flags("hub"))
    shared = {k: v for k, v in hub["Spawner.environment"].items()
              if k not in ("NUMBA_CACHE_DIR", "GEARLAB_CLASS_LOG", "JUPYTERHUB_ACTIVITY_INTERVAL")}
    assert shared and shared.items() <= pod["extraEnv"].items()
    assert "GEARLAB_CLASS_LOG" in pod["extraEnv"]


def test_no_students_server_runs_as_root_or_serves_more_than_voila():
    hub = hub_config(("Spawner.args", "JupyterHub.spawner_class", "JupyterHub.shutdown_on_logout"))
    assert "--allow-root" not in hub["Spawner.args"]
    assert hub["JupyterHub.spawner_class"] == "gearlab.hubauth.ClassSpawner"
    assert "--ServerApp.authorizer_class=gearlab.hubauth.VoilaOnlyAuthorizer" in hub["Spawner.args"]
    allowed = {a.split("=")[1] for a in hub["Spawner.args"] if ".allowed_message_types=" in a}
    assert allowed and not allowed & {"execute_request", "inspect_request", "complete_request", "history_request"}
    pod = VALUES["singleuser"]
    assert pod["uid"] != 0 and pod["allowPrivilegeEscalation"] is False
    assert hub["JupyterHub.shutdown_on_logout"] and VALUES["hub"]["config"]["JupyterHub"]["shutdown_on_logout"]


def test_the_clusters_admin_is_the_platforms_account_and_odd_names_are_refused():
    auth = VALUES["hub"]["config"]["Authenticator"]
    assert auth["admin_users"] and "instructor" not in auth["admin_users"]
    pattern = re.compile(auth["username_pattern"])
    assert pattern.match("35") and pattern.match("ana_b")
    assert not any(pattern.match(n) for n in (" instructor", "instructor\t", "ana\x00", "ana b", "../ana", ""))


class _Clock:
    def __init__(self):
        self.now = 1000.0

    def __call__(self):
        return self.now


def _authenticator(**kw):
    from gearlab.hubauth import ClassAuthenticator
    clock = _Clock()
    auth = ClassAuthenticator(class_password="class-pw", admin_password="admin-pw-of-her-own",
                              admin_users={"instructor"}, clock=clock, **kw)
    return auth, clock


def _login(auth, name, password, client="10.0.0.7"):
    handler = SimpleNamespace(request=SimpleNamespace(remote_ip=client))
    return in_thread(lambda: auth.authenticate(handler, {"username": name, "password": password}))


@pytest.mark.parametrize("name", ["instructor", "Instructor", " instructor", "INSTRUCTOR", "instructor\t",
                                  "\uff29\uff4e\uff53\uff54\uff52\uff55\uff43\uff54\uff4f\uff52"])
def test_no_variant_of_the_admins_name_logs_in_with_the_class_password(name):
    auth, _ = _authenticator()
    assert _login(auth, name, "class-pw") is None
    assert _login(auth, name, "admin-pw-of-her-own") == "instructor"


def test_students_log_in_with_the_class_password_under_a_plain_name_only():
    auth, _ = _authenticator()
    assert _login(auth, " Ana ", "class-pw") == "ana"
    assert _login(auth, "ana", "admin-pw-of-her-own") is None
    for odd in ("ana\x00", "ana b", "../ana", "", "a" * 25, "ana\u202e"):
        assert _login(auth, odd, "class-pw") is None, repr(odd)


def test_failed_logins_lock_a_name_out_for_a_window_that_doubles(caplog):
    auth, clock = _authenticator()
    for _ in range(auth.failures_allowed):
        assert _login(auth, "ben", "guess") is None
    assert _login(auth, "ben", "class-pw") is None                 # locked: the right password too
    assert "too many failed logins" in caplog.text and "'ben'" in caplog.text
    assert _login(auth, "chloe", "class-pw", client="10.0.0.8") == "chloe"     # another name is not
    clock.now += auth.lockout + 1
    assert _login(auth, "ben", "guess") is None                    # one more failure: twice as long
    clock.now += auth.lockout + 1
    assert _login(auth, "ben", "class-pw") is None
    clock.now += auth.lockout
    assert _login(auth, "ben", "class-pw") == "ben"
    assert _login(auth, "ben", "guess") is None                    # a login ends the count
    assert _login(auth, "ben", "class-pw") == "ben"


def test_one_client_guessing_under_many_names_is_locked_out():
    auth, clock = _authenticator(client_failures_allowed=8)
    for i in range(8):
        assert _login(auth, f"s{i}", "guess", client="10.9.9.9") is None
    assert _login(auth, "dora", "class-pw", client="10.9.9.9") is None
    assert _login(auth, "dora", "class-pw", client="10.0.0.1") == "dora"
    clock.now += auth.lockout + 1
    assert _login(auth, "dora", "class-pw", client="10.9.9.9") == "dora"
