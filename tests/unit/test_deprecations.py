"""The names renamed in 0.2 still work for one release, each with a DeprecationWarning that
names its replacement; saved files that use them still load."""

import dataclasses

import pytest

import gearlab
from gearlab import PerGear, Scenario, presets
from gearlab.cli import main as cli
from gearlab.config import RunConfig, load_config, to_toml


def test_pinion_gear_is_per_gear():
    with pytest.warns(DeprecationWarning, match="gearlab.PinionGear is deprecated .* use gearlab.PerGear"):
        assert gearlab.PinionGear is PerGear
    assert isinstance(presets.study_pair().base_radius, PerGear)


def test_the_seed_presets_are_the_study_presets():
    with pytest.warns(DeprecationWarning, match=r"seed_pair\(\) is deprecated .* use presets.study_pair\(\)"):
        old = presets.seed_pair()
    assert old == presets.study_pair()
    with pytest.warns(DeprecationWarning, match="seed_operating"):
        assert presets.seed_operating() == presets.study_operating()
    with pytest.warns(DeprecationWarning, match="preset 'seed' is deprecated .* use 'study'"):
        assert presets.canonical_name("seed") == "study"
    assert "seed" not in presets.PRESETS and presets.canonical_name("moon") == "moon"


def test_scenario_model_is_mesh_model(tmp_path):
    with pytest.warns(DeprecationWarning, match=r"Scenario\(model=…\) is deprecated .* Scenario\(mesh_model=…\)"):
        sc = Scenario(model="tooth-pair")
    assert sc.mesh_model == "tooth-pair" and sc == Scenario(mesh_model="tooth-pair")
    with pytest.warns(DeprecationWarning, match="Scenario.model is deprecated"):
        assert sc.model == "tooth-pair"
    with pytest.warns(DeprecationWarning):
        assert dataclasses.replace(sc, model="single-mesh").mesh_model == "single-mesh"
    # a configuration saved by 0.1 (with `model`) still loads
    path = tmp_path / "old.toml"
    text = to_toml(RunConfig(presets.unity_pair(), presets.unity_operating(), sc), "0.1.0")
    path.write_text(text.replace("mesh_model =", "model ="))
    with pytest.warns(DeprecationWarning):
        assert load_config(path).scenario.mesh_model == "tooth-pair"


def test_the_old_names_work_on_the_command_line(capsys):
    with pytest.warns(DeprecationWarning, match="preset 'seed'"):
        assert cli(["simulate", "--preset", "seed", "--duration", "0.005", "--json"]) == 0
    assert cli(["simulate", "--preset", "unity", "--model", "tooth-pair", "--duration", "0.005", "--json"]) == 0
    assert '"mesh_frequency_Hz"' in capsys.readouterr().out


def test_a_dashboard_link_with_the_old_preset_name_still_opens():
    from gearlab.ui import Dashboard
    with pytest.warns(DeprecationWarning):
        d = Dashboard.from_query_string("preset=seed&speed_rpm=3000", background=False, )
    assert d.settings.preset == "study" and "ignored" not in d.message.value
    d.close()
