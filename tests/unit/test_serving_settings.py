"""Every gearlab server's settings come from one table (gearlab.serving.settings): the flags the
Makefile passes, make serve's apps/voila.py and a hub's arguments are derived from it."""

import pathlib
import re
import subprocess
import sys

import pytest
from traitlets.config import Config, PyFileConfigLoader

from gearlab.serving import settings

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _column(kind):
    i = settings.KINDS.index(kind)
    return {name: values[i] for name, values in settings.TABLE.items() if values[i] is not None}


@pytest.mark.parametrize("kind", ["app", "hub"])
def test_the_flags_are_the_tables_column(kind):
    printed = subprocess.run([sys.executable, "-m", "gearlab.serving.settings", "--flags", kind],
                             capture_output=True, text=True, check=True, cwd=ROOT).stdout.split()
    assert tuple(printed) == settings.flags(kind)
    parsed = {}
    for name, value in (f[2:].split("=", 1) for f in printed):      # a list: its name once per item
        parsed.setdefault(name, []).append(value)
    assert parsed == {name: [str(v) for v in (value if isinstance(value, list) else [value])]
                      for name, value in _column(kind).items()}
    assert settings.kernel_env(kind) == {k: v[settings.KINDS.index(kind)] for k, v in settings.KERNEL_ENV.items()
                                         if v[settings.KINDS.index(kind)] is not None}


def test_make_serve_reads_the_tables_class_column_and_its_kernels_environment():
    loaded = PyFileConfigLoader("voila.py", path=str(ROOT / "apps")).load_config()
    flat = {f"{section}.{trait}": value for section, traits in loaded.items() for trait, value in traits.items()}
    env = flat.pop("VoilaKernelManager.default_env_variables")
    assert flat == _column("serve")
    assert env == settings.kernel_env("serve") and env["GEARLAB_KERNEL_MEMORY"] == "1500M"
    assert Config(settings.config("serve")) == loaded


def test_every_voila_the_makefile_runs_takes_the_tables_settings():
    text = (ROOT / "Makefile").read_text()
    assert re.search(r"^SETTINGS = .*-m gearlab\.serving\.settings --flags$", text, re.M)
    recipes = {target: body for target, body in re.findall(r"^([a-z-]+):[^\n]*\n((?:\t[^\n]*\n)+)", text, re.M)}
    for target in ("app", "noise", "lessons", "class"):
        assert "bin/voila " in recipes[target] and "$$($(SETTINGS) app)" in recipes[target], target
    assert "cd apps && " in recipes["serve"] and "SETTINGS" not in recipes["serve"]    # apps/voila.py


def test_every_server_bounds_and_culls_its_kernels_and_hides_tracebacks():
    for kind in settings.KINDS:
        table = _column(kind)
        assert 0 < table["CappedKernelManager.max_kernels"] <= 40, kind
        assert table["MappingKernelManager.cull_idle_timeout"] <= 150, kind          # a couple of minutes
        assert table["MappingKernelManager.cull_connected"] is False, kind            # open pages are kept
        assert table["VoilaConfiguration.show_tracebacks"] is False, kind
    assert _column("app")["Voila.ip"] == "127.0.0.1"


def test_a_kind_that_is_not_one_is_named():
    with pytest.raises(ValueError, match="kind = 'lab': it is one of app, serve, hub"):
        settings.flags("lab")
    with pytest.raises(ValueError, match="Voila.logging_config of kind 'serve' is not a command-line value"):
        settings.flags("serve")
