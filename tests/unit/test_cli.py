"""The command line: round trips, tables in, readable errors with reliable exit codes."""

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

import gearlab
from gearlab import Scenario, presets, simulate
from gearlab.cli import main


def run(*args):
    return subprocess.run([sys.executable, "-m", "gearlab.cli", *args], capture_output=True, text=True,
                          timeout=120)


def test_simulate_to_npz_round_trips(tmp_path):
    out = tmp_path / "r.npz"
    assert main(["simulate", "--duration", "0.02", "--random-error", "--seed", "4", "--out", str(out)]) == 0
    r = gearlab.load_response(out)
    ref = simulate(presets.study_pair(), presets.study_operating(), Scenario(random_error=True, seed=4), duration=0.02)
    assert np.array_equal(r.acceleration.array, ref.acceleration.array)
    assert r.scenario == ref.scenario and r.pair == ref.pair and r.version == gearlab.__version__


def test_simulate_to_csv_and_json(tmp_path, capsys):
    out = tmp_path / "r.csv"
    assert main(["simulate", "--preset", "unity", "--duration", "0.01", "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["mesh_frequency_Hz"] == pytest.approx(28 * 4000 / 60)
    assert summary["config"]["operating"]["torque"] == 22.6
    with open(out) as fh:
        comment = fh.readline()
        rows = list(csv.reader(fh))
    assert comment.startswith("# gearlab response") and '"preset"' not in comment
    assert rows[0][:2] == ["t_s", "pinion_x_acc"] and len(rows) - 1 == summary["samples"]


def test_stiffness_and_te_tables_from_the_command_line(tmp_path):
    pair = presets.study_pair()
    k = tmp_path / "k.csv"
    gearlab.save_stiffness_csv(k, pair)
    te = tmp_path / "te.csv"
    phase = np.linspace(0, 1, 201)
    te.write_text("position,te_m\n" + "\n".join(f"{p!r},{float(2e-6 * np.sin(2 * np.pi * p))!r}" for p in phase.tolist()))
    out = tmp_path / "r.npz"
    assert main(["simulate", "--duration", "0.01", "--stiffness", str(k), "--te", str(te), "--te-amplitude", "0",
                 "--out", str(out)]) == 0
    r = gearlab.load_response(out)
    assert np.std(r.te) > 1e-6 and r.mesh.coefficients.shape[-1] == 11     # the spline table was used


@pytest.mark.parametrize("args,words", [
    (["simulate", "--torque", "-5"], "Operating.torque = -5.0"),
    (["simulate", "--dt", "1.5e-4"], "stability limit"),
    (["simulate", "--stiffness", "/no/such.csv"], "cannot read it"),
    (["simulate", "--out", "r.txt"], "must end in .npz or .csv"),
    (["simulate", "--mu-mean", "3"], "Scenario.mu_mean = 3.0"),
])
def test_bad_input_exits_2_with_one_line(args, words):
    res = run(*args)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("gearlab: error:") and words in lines[0]


def test_bad_flags_exit_2():
    res = run("simulate", "--speeed", "3")
    assert res.returncode == 2 and "unrecognized arguments" in res.stderr


def test_corrupt_response_file_is_refused(tmp_path):
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip file")
    with pytest.raises(ValueError, match="not a gearlab response file"):
        gearlab.load_response(bad)


def test_noise_levels_and_torque_sweep_as_json(tmp_path, capsys):
    flags = ["--preset", "unity", "--mesh-model", "tooth-pair", "--te-amplitude", "0", "--duration", "0.05"]
    assert main(["noise", *flags, "--waviness", "random", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["total_dB"]) == 5 and out["frequencies_Hz"][0] == pytest.approx(1866.67, abs=0.01)
    assert "estimate" in out["transfer_functions"] and out["strongest_between_harmonics_dB"] > 50
    assert main(["noise", *flags, "--sweep", "torque", "--values", "22.6", "45.2", "--workers", "1", "--json"]) == 0
    sweep = json.loads(capsys.readouterr().out)
    assert sweep["dB_per_doubling"] == pytest.approx([6.02] * 5, abs=0.05)


def test_noise_with_a_bad_transfer_file_exits_2_with_one_line(tmp_path):
    bad = tmp_path / "tf.csv"
    bad.write_text("frequency_Hz,loa_Pa_per_m_s2,oloa_Pa_per_m_s2\n100,0.1,0.1\n90,0.1,0.1\n")
    p = run("noise", "--preset", "unity", "--duration", "0.01", "--transfer", str(bad))
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "increase strictly" in p.stderr
    p = run("noise", "--preset", "unity", "--waviness", "wobbly")
    assert p.returncode == 2 and "wobbly" in p.stderr


@pytest.mark.parametrize("args,words", [
    (["noise", "--preset", "unity", "--speed", "30000", "--duration", "0.02"],
     "harmonic 5 of the mesh frequency is 70000 Hz, above the run's Nyquist frequency 56000 Hz; "
     "ask for at most 4 (--harmonics)"),
    (["sweep", "--monte-carlo", "3", "--checkpoint", "mc.jsonl"], "--checkpoint: only for a speed sweep"),
    (["sweep", "--monte-carlo", "3", "--out", "mc.csv", "--points", "5"], "--out, --points: only for a speed sweep"),
    (["sweep", "--direction", "both", "--checkpoint", "both.jsonl"], "it takes no --checkpoint"),
    (["sweep", "--points", "100000000"], "--points 100000000 is out of range: must be in [2, 10000]"),
    (["simulate", "--config", "/dev/zero"], "larger than 1000 kB"),
])
def test_what_crashed_or_was_ignored_exits_2_with_one_line(args, words, tmp_path):
    res = subprocess.run([sys.executable, "-m", "gearlab.cli", *args], capture_output=True, text=True,
                         timeout=120, cwd=tmp_path)
    lines = res.stderr.strip().splitlines()
    assert res.returncode == 2 and len(lines) == 1 and lines[0].startswith("gearlab: error:"), res.stderr[-800:]
    assert words in lines[0]
    assert not list(tmp_path.iterdir())                     # nothing was started, nothing written


def test_a_deeply_nested_configuration_exits_2_with_one_line(tmp_path):
    path = tmp_path / "deep.toml"
    path.write_text("pair = " + "[" * 5000 + "]" * 5000 + "\n")
    res = run("simulate", "--config", str(path))
    assert res.returncode == 2 and res.stderr.count("\n") == 1 and "nested too deeply" in res.stderr


def test_fewer_harmonics_at_that_speed_run(capsys):
    assert main(["noise", "--preset", "unity", "--speed", "30000", "--duration", "0.02", "--harmonics", "3",
                 "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["frequencies_Hz"] == pytest.approx([14000, 28000, 42000])


def test_a_sweep_says_it_cuts_a_longer_duration(capsys):
    assert main(["sweep", "--points", "2", "--workers", "1", "--duration", "9000", "--json"]) == 0
    assert "a sweep records at most 0.25 s at each speed; the duration 9000 s is cut to it" in capsys.readouterr().err
