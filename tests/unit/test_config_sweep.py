"""TOML configurations, the compare and sweep commands, and the resonance in a speed sweep."""

import json
import subprocess
import sys

import numpy as np
import pytest

import gearlab
from gearlab import Scenario, presets, simulate
from gearlab.cli import main
from gearlab.config import RunConfig, load_config, save_config
from gearlab.stiffness import mesh_stiffness
from gearlab.sweep import speed_sweep


def test_config_round_trips_every_parameter(tmp_path):
    cfg = RunConfig(presets.unity_pair(), presets.unity_operating(45.2),
                    Scenario(random_error=True, noise_model="per-tooth", seed=12, friction_correlation=0.5),
                    duration=0.1, dt=1e-5, sample_rate=20000.0)
    path = tmp_path / "c.toml"
    save_config(path, cfg)
    assert load_config(path) == cfg
    text = path.read_text()
    assert f'gearlab_version = "{gearlab.__version__}"' in text and "seed = 12" in text


@pytest.mark.parametrize("text,match", [
    ("[operating\nspeed_rpm = 1", "not valid TOML"),
    ('gearlab_version = "0.1.0"\n', "incomplete"),
])
def test_bad_configs_are_refused(tmp_path, text, match):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=match):
        load_config(path)


def test_config_with_an_out_of_range_value_names_it(tmp_path):
    path = tmp_path / "c.toml"
    save_config(path, RunConfig(presets.study_pair(), presets.study_operating(), Scenario()))
    path.write_text(path.read_text().replace("mu_mean = 0.109", "mu_mean = -1.0"))
    with pytest.raises(ValueError, match=r"c.toml.*Scenario.mu_mean = -1.0"):
        load_config(path)


def test_cli_config_then_flags_override(tmp_path, capsys):
    cfg = tmp_path / "c.toml"
    assert main(["simulate", "--duration", "0.01", "--random-error", "--seed", "5", "--save-config", str(cfg)]) == 0
    capsys.readouterr()
    assert main(["simulate", "--config", str(cfg), "--seed", "6", "--json"]) == 0
    sc = json.loads(capsys.readouterr().out)["config"]["scenario"]
    assert sc["seed"] == 6 and sc["random_error"] is True


def test_cli_compare_matches_the_library(capsys):
    assert main(["compare", "--which", "friction", "--duration", "0.05", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    ref = gearlab.random_friction_effect(presets.study_pair(), presets.study_operating(), duration=0.05)
    assert out["percent_change"] == pytest.approx(ref.percent_change)


def test_speed_sweep_peaks_where_the_mesh_frequency_meets_the_mesh_mode():
    """Linear mesh (no separation): the RMS DTE peaks within 5 % of the core's mesh-mode frequency
    at the mean stiffness (measured: 3520 Hz against 3567 Hz)."""
    pair = presets.study_pair()
    f_mode = gearlab.modes(pair, mesh_stiffness(pair).mean).frequencies.max()
    s = speed_sweep(pair, 2340.7, np.linspace(1000, 10000, 61), Scenario(tooth_separation=False), duration=0.05)
    f_peak, _ = s.peak()
    assert abs(f_peak / f_mode - 1) < 0.05
    assert s.rms_dte.max() > 5 * np.median(s.rms_dte)


def test_sweep_is_the_same_on_one_or_two_processes():
    pair = presets.study_pair()
    speeds = [1500.0, 3000.0, 4500.0, 6000.0]
    sc = Scenario(random_error=True, seed=3)
    a = speed_sweep(pair, 2340.7, speeds, sc, duration=0.02, workers=1)
    b = speed_sweep(pair, 2340.7, speeds, sc, duration=0.02, workers=2)
    assert np.array_equal(a.rms_dte, b.rms_dte) and np.array_equal(a.acceleration_std, b.acceleration_std)


def test_cli_sweep_writes_csv(tmp_path):
    out = tmp_path / "s.csv"
    res = subprocess.run([sys.executable, "-m", "gearlab.cli", "sweep", "--from", "1000", "--to", "3000",
                          "--points", "3", "--duration", "0.02", "--workers", "1", "--out", str(out)],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    lines = out.read_text().splitlines()
    assert lines[0].startswith("speed_rpm,mesh_frequency_Hz,rms_dte_m") and len(lines) == 4
    bad = subprocess.run([sys.executable, "-m", "gearlab.cli", "sweep", "--points", "1"], capture_output=True,
                         text=True, timeout=60)
    assert bad.returncode == 2 and "--points 1 is out of range" in bad.stderr


# -- continued sweeps: the jump and hysteresis of a softening resonance -------------------------
@pytest.fixture(scope="module")
def both_ways():
    pair, op = presets.study_pair(), presets.study_operating()
    speeds = np.arange(4000, 7001, 100.0)
    return [speed_sweep(pair, op.torque, speeds, duration=0.05, direction=d) for d in ("up", "down")]


def test_up_and_down_sweeps_differ_over_the_band_of_the_jump_and_agree_away_from_it(both_ways):
    up, down = both_ways
    ratio = np.maximum(up.rms_dte, down.rms_dte) / np.minimum(up.rms_dte, down.rms_dte)
    assert ratio.max() > 1.2                                       # hysteresis
    far = (up.speed_rpm <= 4400) | (up.speed_rpm >= 6000)
    assert np.all(ratio[far] < 1.02)
    linear = speed_sweep(presets.study_pair(), 2340.7, up.speed_rpm, Scenario(tooth_separation=False),
                         duration=0.05, workers=1)
    jump = up.speed_rpm[np.argmax(np.diff(up.rms_dte)) + 1]
    assert jump < linear.peak()[1]                                 # on the softening side of the linear peak
    assert up.separated.max() > 0.3 and np.all(up.dynamic_factor > 1)
    assert up.direction == "up" and {r["direction"] for r in down.rows()} == {"down"}


def test_a_continued_point_starts_from_the_previous_final_state():
    pair, op = presets.study_pair(), presets.study_operating()
    r = simulate(pair, op, duration=0.02)
    again = simulate(pair, op, duration=0.02, transient=0.0, initial_state=r.final_state)
    assert again.dte[0] == pytest.approx(r.dte[-1], rel=1e-9)
    with pytest.raises(ValueError, match="initial_state must be 12 finite numbers"):
        simulate(pair, op, duration=0.01, initial_state=[0.0] * 11)
    with pytest.raises(ValueError, match="direction 'sideways' is not one of independent, up, down"):
        speed_sweep(pair, op.torque, [1000.0], direction="sideways")
    with pytest.raises(ValueError, match="takes no checkpoint"):
        speed_sweep(pair, op.torque, [1000.0], direction="up", checkpoint="x.jsonl")


def test_the_command_line_sweeps_both_ways(tmp_path):
    from gearlab.cli import main
    out = tmp_path / "both.csv"
    assert main(["sweep", "--from", "4500", "--to", "5000", "--points", "3", "--duration", "0.02",
                 "--direction", "both", "--out", str(out), "--json"]) == 0
    lines = out.read_text().splitlines()
    assert len(lines) == 7 and lines[1].endswith(",up") and lines[-1].endswith(",down")
    assert "dynamic_factor" in lines[0] and "separated_fraction" in lines[0]
