"""Stiffness and TE as data and as shapes; the Mathieu instability tongue."""

import math

import numpy as np
import pytest

from helpers import free_run, with_supports
from gearlab import (Operating, Scenario, TransmissionErrorTable, constant_stiffness, load_stiffness_csv,
                     load_te_csv, mesh_stiffness, modes, rectangular_stiffness, save_stiffness_csv,
                     simulate, sinusoidal_stiffness, stiffness_from_arrays)


def rel(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


def test_potential_energy_stiffness_round_trips_through_csv(study, tmp_path):
    pair, op = study
    path = tmp_path / "k.csv"
    save_stiffness_csv(path, pair)
    ref = simulate(pair, op, duration=0.05)
    back = simulate(pair, op, duration=0.05, mesh=load_stiffness_csv(path, pair))
    assert rel(back.dte, ref.dte) < 1e-6 and rel(back.acceleration.array, ref.acceleration.array) < 1e-5
    assert back.mesh is not ref.mesh


def test_total_stiffness_table_round_trips_without_friction(study, tmp_path):
    """A total table cannot say how double contact shares the load, which only friction feels."""
    pair, op = study
    path = tmp_path / "kt.csv"
    save_stiffness_csv(path, pair, n=360, per_pair=False)
    sc = Scenario(mu_mean=0.0)
    ref = simulate(pair, op, sc, duration=0.05)
    back = simulate(pair, op, sc, duration=0.05, mesh=load_stiffness_csv(path, pair))
    assert rel(back.dte, ref.dte) < 1e-5
    k = mesh_stiffness(pair, 997)
    assert rel(load_stiffness_csv(path, pair).stiffness(k.phase), k.stiffness) < 1e-5


def test_shapes(study):
    pair, _ = study
    phase = np.linspace(0, 1, 500, endpoint=False)
    assert np.allclose(constant_stiffness(pair, 1e9).stiffness(phase), 1e9)
    s = sinusoidal_stiffness(pair, 1.2e9, 0.3).stiffness(phase)
    assert rel(s, 1.2e9 * (1 + 0.3 * np.cos(2 * np.pi * phase))) < 1e-12
    r = rectangular_stiffness(pair, 0.8e9, 1.4e9).stiffness(phase)
    double = phase < pair.contact_ratio - 1
    assert np.allclose(r[double], 1.4e9) and np.allclose(r[~double], 0.8e9)


@pytest.mark.parametrize("fn,args,match", [
    (constant_stiffness, (-1e9,), "stiffness = -1000000000.0 N/m"),
    (sinusoidal_stiffness, (1e9, 1.5), "amplitude_ratio = 1.5"),
    (rectangular_stiffness, (1e9, float("nan")), "double = nan"),
])
def test_shapes_reject(study, fn, args, match):
    with pytest.raises(ValueError, match=match):
        fn(study[0], *args)


def _write(tmp_path, text):
    p = tmp_path / "t.csv"
    p.write_text(text)
    return p


GOOD = "phase,stiffness_N_per_m\n0,1e9\n0.25,1.1e9\n0.5,1.2e9\n0.75,1.1e9\n"


@pytest.mark.parametrize("text,match", [
    ("phase,stiffness_N_per_m\n0,1e9\n0.5,1e9\n0.25,1e9\n0.75,1e9\n", r"increase strictly; row 3 \(0.25\)"),
    ("phase,stiffness_N_per_m\n0,1e9\n0.25,-1e9\n0.5,1e9\n0.75,1e9\n", r"must be positive; row 2"),
    ("phase,stiffness_N_per_m\n0,1e9\n0.25,nan\n0.5,1e9\n0.75,1e9\n", r"not finite in row 2"),
    ("angle,k\n0,1e9\n0.25,1e9\n0.5,1e9\n0.75,1e9\n", r"header must be 'phase,stiffness_N_per_m'"),
    ("phase,stiffness_N_per_m\n0,1e9\n", r"at least 4 rows, got 1"),
    ("phase,stiffness_N_per_m\n0,1e9\n0.25,abc\n", r"row 2 is not numeric"),
    ("phase,stiffness_N_per_m\n0,1e9,5\n", r"row 1 has 3 columns"),
    ("phase,stiffness_N_per_m\n0.1,1e9\n0.3,1e9\n0.5,1e9\n0.7,1e9\n", r"must cover \[0, 1\]"),
    ("phase,stiffness_N_per_m\n0,1e9\n0.1,1e9\n0.2,1e9\n0.3,1e9\n", r"must cover \[0, 1\]"),
    ("phase,stiffness_N_per_m\n0,1e9\n0.3,1e9\n0.6,1e9\n1.0,2e9\n", r"periodic"),
    ("position_m,stiffness_N_per_m\n0,1e9\n0.001,1e9\n0.002,1e9\n0.003,1e9\n", r"must cover \[-0.0167"),
    ("", "empty file"),
])
def test_malformed_stiffness_files_are_refused(study, tmp_path, text, match):
    with pytest.raises(ValueError, match=match):
        load_stiffness_csv(_write(tmp_path, text), study[0])


def test_good_file_and_unreadable_files(study, tmp_path):
    table = load_stiffness_csv(_write(tmp_path, GOOD), study[0])
    assert table.stiffness(0.5)[0] == pytest.approx(1.2e9)
    with pytest.raises(ValueError, match="cannot read it"):
        load_stiffness_csv(tmp_path / "missing.csv", study[0])
    binary = tmp_path / "b.csv"
    binary.write_bytes(b"\xff\xfe\x00\x81" * 10)
    with pytest.raises(ValueError, match="not a text CSV"):
        load_stiffness_csv(binary, study[0])
    with pytest.raises(ValueError, match="equal length"):
        stiffness_from_arrays(study[0], [0, 0.5], [1e9])


def test_measured_te_table_acts_like_the_harmonic_te(study, tmp_path):
    pair, op = study
    phase = np.linspace(0, 1, 4001)
    path = tmp_path / "te.csv"
    path.write_text("position,te_m\n" + "\n".join(f"{float(p)!r},{5e-6 * math.sin(2 * math.pi * p)!r}" for p in phase))
    table = load_te_csv(path)
    harmonic = simulate(pair, op, Scenario(te_amplitude=5e-6), duration=0.02)
    measured = simulate(pair, op, Scenario(te_amplitude=0.0), duration=0.02, te=table)
    assert rel(measured.te, harmonic.te) < 1e-5
    assert rel(measured.dte, harmonic.dte) < 1e-3
    per_rev = TransmissionErrorTable("pinion", phase, 2e-6 * np.sin(2 * np.pi * phase))
    r = simulate(pair, op, Scenario(te_amplitude=0.0), duration=0.06, te=per_rev)
    f_p = pair.shaft_frequency(op).pinion
    assert rel(r.te, 2e-6 * np.sin(2 * np.pi * f_p * r.t)) < 1e-5
    with pytest.raises(ValueError, match="in metres"):
        TransmissionErrorTable("mesh", phase, 5 * np.sin(2 * np.pi * phase))
    with pytest.raises(ValueError, match="period = 'day'"):
        TransmissionErrorTable("day", phase, 0 * phase)


# -- parametric resonance -------------------------------------------------------------------

EPS = 0.1


def _grows(pair, k0, w_n, a, periods=1000):
    """Does the undamped torsional response grow with k = k0 (1 + ε cos ω_m t), ω_m = 2 ω_n / √a?"""
    w_m = 2 * w_n / math.sqrt(a)
    op = Operating(w_m / (2 * math.pi) * 60 / pair.pinion.teeth, 0.0)
    t_m = 2 * math.pi / w_m
    y0 = np.zeros(12)
    y0[2] = 1e-6
    n = 48
    y, _, _ = free_run(pair, op, y0, t_m / n, periods * n, table=sinusoidal_stiffness(pair, k0, EPS),
                       stride=n)
    rb = pair.base_radius
    dte = np.abs(rb.pinion * y[:, 2] - rb.gear * y[:, 5])
    return dte[-periods // 10:].max() > 100 * dte[: periods // 10].max()


def _series_edges(eps):
    """First tongue from Abramowitz & Stegun 20.2.25 with q = a ε / 2, solved for a."""
    lower = upper = 1.0
    for _ in range(50):
        q = lower * eps / 2
        lower = 1 - q - q**2 / 8 + q**3 / 64 - q**4 / 1536
        q = upper * eps / 2
        upper = 1 + q - q**2 / 8 - q**3 / 64 - q**4 / 1536
    return lower, upper


def test_first_mathieu_tongue(study):
    """Inside b1(q) < a < a1(q) the undamped response grows; outside it stays bounded.

    Edges found by bisection agree with the series to within 0.001 in a (measured 0.00025; the growth
    criterion, x100 over 1000 mesh periods, sets a slightly narrower tongue).
    """
    pair = with_supports(study[0], 1e12, damping=0.0, mesh_damping_ratio=0.0)
    k0 = 1.2e9
    md = modes(pair, k0)
    energy = md.mass_diagonal[:, None] * np.abs(md.shapes) ** 2
    torsional = np.argmax((energy[2] + energy[5]) / energy.sum(axis=0))
    w_n = abs(md.eigenvalues[torsional])
    lower, upper = _series_edges(EPS)
    assert _grows(pair, k0, w_n, 1.0)
    assert not _grows(pair, k0, w_n, lower - 0.02) and not _grows(pair, k0, w_n, upper + 0.02)
    edges = []
    for inside, outside in ((1.0, lower - 0.02), (1.0, upper + 0.02)):
        for _ in range(9):
            mid = (inside + outside) / 2
            inside, outside = (mid, outside) if _grows(pair, k0, w_n, mid) else (inside, mid)
        edges.append((inside + outside) / 2)
    assert edges[0] == pytest.approx(lower, abs=0.001)
    assert edges[1] == pytest.approx(upper, abs=0.001)


# -- growth is detected, the run stopped before overflow, and reported ------------------------
def _tongue_run(study, ratio, zeta=0.005):
    """The study pair with k = k̄ (1 + 0.3 cos ω_m t) and light damping, at ω_m = ratio × ω_n."""
    import dataclasses
    import warnings

    from gearlab import InstabilityWarning, Scenario, simulate
    pair = dataclasses.replace(study[0], mesh_damping_ratio=zeta)
    k0 = mesh_stiffness(pair).mean
    f_n = max(modes(pair, k0).frequencies)
    op = Operating(ratio * f_n * 60 / pair.pinion.teeth, study[1].torque)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", InstabilityWarning)
        r = simulate(pair, op, Scenario(te_amplitude=1e-6, mu_mean=0.0, tooth_separation=False),
                     duration=0.05, mesh=sinusoidal_stiffness(pair, k0, 0.3))
    return r, [w for w in caught if issubclass(w.category, InstabilityWarning)]


def test_inside_the_first_tongue_the_run_is_stopped_and_reported(study):
    r, warned = _tongue_run(study, 2.0)
    assert r.unstable and warned and "grows without bound, growing ×10 every" in str(warned[0].message)
    assert np.all(np.isfinite(r.dte)) and np.abs(r.dte).max() < 0.1          # stopped long before 1e78
    assert len(r.t) < 0.05 * r.sample_rate


def test_outside_the_tongue_no_warning(study):
    r, warned = _tongue_run(study, 1.3)
    assert not r.unstable and not warned and len(r.t) >= 0.05 * r.sample_rate


def test_an_unstable_run_is_a_message_in_the_dashboard_and_a_line_on_the_command_line(study, tmp_path, capsys):
    import dataclasses
    from gearlab.cli import main
    from gearlab.config import RunConfig, save_config
    from gearlab.ui import Dashboard
    r, _ = _tongue_run(study, 2.0)
    d = Dashboard(background=False, duration=0.05)
    good = d.response
    d._run = lambda settings, custom: r                        # settings that go unstable
    d.set(torque=1000.0)
    assert d.response is good and "grow without bound" in d.message.value and "last good run" in d.message.value
    d.close()
    # the command line: the same pair and stiffness from files, one warning line, exit 0
    pair = dataclasses.replace(study[0], mesh_damping_ratio=0.005)
    k0 = mesh_stiffness(pair).mean
    table = tmp_path / "k.csv"
    phases = np.arange(200) / 200
    table.write_text("phase,stiffness_N_per_m\n" + "".join(f"{p},{k0 * (1 + 0.3 * np.cos(2 * np.pi * p))}\n"
                                                           for p in phases))
    config = tmp_path / "c.toml"
    save_config(config, RunConfig(pair, r.operating, r.scenario, duration=0.05))
    capsys.readouterr()
    assert main(["simulate", "--config", str(config), "--stiffness", str(table), "--json"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert all(line.startswith("gearlab: warning: ") for line in err)           # one line each, no source dump
    assert sum("the response grows without bound" in line for line in err) == 1
