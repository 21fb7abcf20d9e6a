"""The model and kernel against mechanics: conservation, frequencies, statics, order, stability."""

import math

import numpy as np
import pytest

from helpers import constant_table, free_run, mesh_period, with_supports
from gearlab import Operating, Scenario, mesh_stiffness, modes, simulate
from gearlab.model import COORDINATES, equivalent_mass

QUIET = Scenario(te_amplitude=0.0, mu_mean=0.0, tooth_separation=False)


def energy(pair, k_mesh, y):
    """Kinetic plus potential energy of the frictionless constant-stiffness model, J."""
    p, g = pair.pinion, pair.gear
    rb = pair.base_radius
    m = np.array([p.mass, p.mass, p.inertia, g.mass, g.mass, g.inertia])
    ks = np.array([p.stiffness_x, p.stiffness_y, 0, g.stiffness_x, g.stiffness_y, 0])
    q, v = y[:, :6], y[:, 6:]
    delta = q[:, 1] - q[:, 4] + rb.pinion * q[:, 2] - rb.gear * q[:, 5]
    return 0.5 * (v**2 @ m) + 0.5 * (q**2 @ ks) + 0.5 * k_mesh * delta**2


def test_energy_is_conserved_undamped_unforced_constant_stiffness(study):
    """Energy is constant to RK4's own dissipation, which falls as dt⁵ over a fixed time."""
    pair, op = study
    pair = with_supports(pair, 2e8, damping=0.0, mesh_damping_ratio=0.0)
    y0 = np.zeros(12)
    y0[[0, 1, 2, 3, 4, 5]] = [2e-6, 1e-6, 3e-5, -1e-6, 2e-6, 1e-5]
    k = 1.2e9
    drift = []
    for dt, n in ((4e-6, 10000), (2e-6, 20000)):
        y, _, _ = free_run(pair, Operating(2000, 0.0), y0, dt, n, table=constant_table(pair, k))
        e = energy(pair, k, y)
        drift.append(np.max(np.abs(e / e[0] - 1)))
    assert drift[0] < 1e-4
    assert drift[1] < drift[0] / 25       # 2⁵ = 32 in the asymptotic limit


def test_torsional_frequency_is_sqrt_k_over_me(study):
    pair, op = study
    pair = with_supports(pair, 1e13, damping=0.0, mesh_damping_ratio=0.0)
    k = 1.2e9
    f_expected = math.sqrt(k / equivalent_mass(pair)) / (2 * math.pi)
    y0 = np.zeros(12)
    y0[2] = 1e-5
    dt = 2e-7
    y, _, _ = free_run(pair, Operating(2000, 0.0), y0, dt, 40000, table=constant_table(pair, k))
    rb = pair.base_radius
    dte = rb.pinion * y[:, 2] - rb.gear * y[:, 5] + y[:, 1] - y[:, 4]
    up = np.flatnonzero((dte[:-1] < 0) & (dte[1:] >= 0))
    t_cross = (up + dte[up] / (dte[up] - dte[up + 1])) * dt       # linear interpolation
    f_measured = (len(t_cross) - 1) / (t_cross[-1] - t_cross[0])
    assert f_measured == pytest.approx(f_expected, rel=1e-3)
    # the linear modal analysis finds the same torsional mode
    f_modes = modes(pair, k).frequencies
    assert np.min(np.abs(f_modes - f_expected)) < 1e-3 * f_expected


def test_mean_mesh_deflection_is_static_load_over_stiffness(study):
    pair, op = study
    k = 1.3e9
    y, _, f = free_run(pair, op, np.zeros(12), 1e-5, 40000, table=constant_table(pair, k))
    rb = pair.base_radius
    dte = y[:, 1] - y[:, 4] + rb.pinion * y[:, 2] - rb.gear * y[:, 5]
    tail = slice(-10000, None)
    assert np.mean(dte[tail]) == pytest.approx(op.torque / rb.pinion / k, rel=1e-4)
    assert np.mean(f[tail]) == pytest.approx(op.torque / rb.pinion, rel=1e-4)


def test_mean_mesh_force_balances_the_torque_with_varying_stiffness(study):
    pair, op = study
    tm = mesh_period(pair, op)
    # the force jumps with the stiffness: a sample mean needs a fine step to be a good integral
    r = simulate(pair, op, Scenario(mu_mean=0.0), duration=20 * tm, dt=tm / 1000)
    assert np.mean(r.mesh_force[:20000]) == pytest.approx(op.torque / pair.base_radius.pinion, rel=1e-3)


def test_rk4_global_error_falls_as_dt4_with_the_real_stiffness(study):
    """Friction reverses at the pitch point and pairs enter and leave: still fourth order."""
    pair, op = study
    tm = mesh_period(pair, op)
    sc = Scenario(tooth_separation=False)           # friction and harmonic TE on
    final = {}
    for n in (80, 160, 320, 640, 5120):
        r = simulate(pair, op, sc, duration=20 * tm, dt=tm / n, transient=0.0)
        final[n] = r.displacement.array[20 * n]
    err = [np.max(np.abs(final[n] - final[5120]) / np.abs(final[5120]).max()) for n in (80, 160, 320, 640)]
    orders = np.log2(np.array(err[:-1]) / np.array(err[1:]))
    # measured 3.55, 3.82, 3.92: fourth order, approached as dt shrinks
    assert np.all((orders > 3.4) & (orders < 4.6)), orders
    assert abs(orders[-1] - 4) < 0.15 and np.all(np.diff(np.abs(orders - 4)) < 0)


def test_seed_time_step_is_refused_with_the_limit_and_mode(study):
    pair, op = study
    with pytest.raises(ValueError) as exc:
        simulate(pair, op, dt=1.5e-4, duration=0.01)
    msg = str(exc.value)
    assert "dt = 0.00015 s" in msg and "stability limit" in msg and "Hz mode" in msg
    limit = float(msg.split("stability limit ")[1].split(" s")[0])
    assert 1.0e-4 < limit < 1.5e-4


def test_stability_limit_separates_bounded_from_growing(study):
    """Undamped, the limit is 2√2/ω_max; just inside it RK4 stays bounded, just past it and at
    the seeds' 1.5e-4 s step it blows up. (A slow shaft, so that the sub-steps the kernel
    takes at contact changes do not shorten the steps being tested.)"""
    pair, _ = study
    op = Operating(50.0, 0.0)
    pair = with_supports(pair, 2e8, damping=0.0, mesh_damping_ratio=0.0)
    r = simulate(pair, op, duration=0.002)
    k_max = mesh_stiffness(pair).stiffness.max()
    w_max = np.abs(modes(pair, k_max).eigenvalues).max()
    assert r.stability_limit == pytest.approx(2 * math.sqrt(2) / w_max, rel=1e-6)
    table = constant_table(pair, k_max)
    y0 = np.zeros(12)
    y0[2] = 1e-6
    amp = {}
    for factor in (0.98, 1.03):
        y, _, _ = free_run(pair, op, y0, factor * r.stability_limit, 3000,
                           table=table, scenario=QUIET)
        amp[factor] = np.abs(y[-500:, :6]).max() / np.abs(y[:10, :6]).max()
    assert amp[0.98] < 2 and amp[1.03] > 1e3
    with pytest.raises(FloatingPointError, match="non-finite"):
        free_run(pair, op, y0, 1.5e-4, 100000, table=table, scenario=QUIET)


def test_deterministic_spectrum_has_lines_only_at_mesh_harmonics(study):
    pair, op = study
    tm = mesh_period(pair, op)
    r = simulate(pair, op, duration=100 * tm)
    n = round(tm / r.dt) * 100                       # exactly 100 mesh periods
    for name in ("pinion_y", "gear_theta"):
        a = r.acceleration[name][:n]
        spec = np.abs(np.fft.rfft(a - a.mean())) ** 2
        freqs = np.fft.rfftfreq(n, r.dt)
        harmonic = np.isclose(freqs / 1100.0, np.round(freqs / 1100.0), atol=1e-6)
        assert spec[harmonic].sum() / spec.sum() > 0.999


def test_dte_and_displacements_peak_at_fm_and_2fm(study):
    """The DTE and the LOA displacements have their two largest lines at f_m and 2 f_m.

    (Accelerations weight power by f⁴ and the 3.9 kHz mesh mode amplifies 3 f_m and 4 f_m,
    so in acceleration those lines lead: a difference from the seeds worth teaching.)
    """
    pair, op = study
    tm = mesh_period(pair, op)
    r = simulate(pair, op, duration=100 * tm)
    n = round(tm / r.dt) * 100
    for x in (r.dte, r.displacement["pinion_y"], r.displacement["gear_y"]):
        spec = np.abs(np.fft.rfft(x[:n] - x[:n].mean())) ** 2
        top = np.fft.rfftfreq(n, r.dt)[np.argsort(spec)[-2:]]
        assert set(np.round(top)) == {1100.0, 2200.0}


def test_automatic_step_and_transient(study):
    pair, op = study
    r = simulate(pair, op, duration=0.01)
    tm = mesh_period(pair, op)
    steps = tm / r.dt
    assert steps == pytest.approx(round(steps), abs=1e-9)
    assert r.transient / tm == pytest.approx(round(r.transient / tm), abs=1e-6)
    assert r.t[0] == pytest.approx(r.transient)
    assert r.dt < r.stability_limit / 4


def test_tooth_separation_near_resonance_and_never_pulls(study):
    """Near the mesh mode (f_m ≈ 3.9 kHz at 6800 rpm) a 20 µm TE unloads the teeth; at
    2000 rpm the gears follow the same TE quasi-statically and stay in contact."""
    pair, _ = study
    near = Operating(6800.0, 2340.7)
    on = simulate(pair, near, Scenario(te_amplitude=20e-6), duration=0.02)
    off = simulate(pair, near, Scenario(te_amplitude=20e-6, tooth_separation=False), duration=0.02)
    assert on.mesh_force.min() == 0.0 and np.all(on.mesh_force[on.mesh_deflection <= 0] == 0.0)
    assert 0.1 < np.mean(on.mesh_force == 0.0) < 0.9
    assert off.mesh_force.min() < 0
    slow = simulate(pair, study[1], Scenario(te_amplitude=20e-6), duration=0.02)
    assert slow.mesh_force.min() > 0


def test_friction_drives_the_off_line_of_action_motion(study):
    pair, op = study
    without = simulate(pair, op, Scenario(mu_mean=0.0), duration=0.01)
    with_ = simulate(pair, op, duration=0.01)
    assert np.all(without.displacement["pinion_x"] == 0.0)
    assert with_.acceleration["pinion_x"].std() > 1.0


def test_rigid_body_rotation_is_removed(study):
    pair, op = study
    r = simulate(pair, op, duration=0.01)
    ratio = pair.base_radius.pinion / pair.base_radius.gear
    momentum = pair.pinion.inertia * r.velocity["pinion_theta"] + pair.gear.inertia * ratio * r.velocity["gear_theta"]
    scale = pair.pinion.inertia * np.abs(r.velocity["pinion_theta"]).max()
    assert np.abs(momentum).max() < 1e-9 * scale


def test_same_inputs_same_result_bit_for_bit(study):
    pair, op = study
    a, b = simulate(pair, op, duration=0.005), simulate(pair, op, duration=0.005)
    assert np.array_equal(a.acceleration.array, b.acceleration.array)
    assert np.array_equal(a.mesh_force, b.mesh_force)


def test_response_carries_its_inputs_and_units(study):
    pair, op = study
    r = simulate(pair, op, duration=0.005)
    assert tuple(r.acceleration) == COORDINATES
    assert r.pair is pair and r.operating is op and r.scenario == Scenario()
    assert r.mesh_frequency == pytest.approx(1100.0)
    assert r.sample_rate == pytest.approx(1 / r.dt)
    assert r.displacement["gear_y"].shape == r.t.shape == r.dte.shape == r.mesh_force.shape
    with pytest.raises(ValueError):
        r.acceleration["pinion_y"][0] = 1.0
    with pytest.raises(KeyError, match="unknown coordinate 'pinion_z'"):
        r.acceleration["pinion_z"]
    assert r.version


def test_sample_rate_decimates(study):
    pair, op = study
    r = simulate(pair, op, duration=0.01, sample_rate=10_000)
    assert r.sample_rate == pytest.approx(1 / (r.dt * round(1 / (10_000 * r.dt))))


@pytest.mark.parametrize("kwargs,match", [
    ({"duration": -1.0}, "duration"), ({"duration": float("nan")}, "duration"),
    ({"dt": 0.0}, "dt"), ({"dt": "small"}, "dt"), ({"transient": -1.0}, "transient"),
    ({"sample_rate": 0}, "sample_rate"), ({"duration": 200.0}, "samples"),
    ({"duration": 7e-268, "dt": 7e-268}, "RK4 steps"),          # found by hypothesis: overflowed
    ({"duration": 5e3, "sample_rate": 1.0}, "RK4 steps"),
])
def test_simulate_rejects(study, kwargs, match):
    pair, op = study
    with pytest.raises((ValueError, TypeError), match=match):
        simulate(pair, op, **kwargs)


def test_simulate_rejects_wrong_types(study):
    pair, op = study
    with pytest.raises(TypeError, match="operating must be a gearlab.Operating"):
        simulate(pair, {"speed_rpm": 2000})
    with pytest.raises(TypeError, match="scenario must be a gearlab.Scenario"):
        simulate(pair, op, scenario="random")


@pytest.mark.parametrize("sample_rate", [None, 1e4])
def test_the_period_mean_of_the_mesh_force_is_the_transmitted_load(study, sample_rate):
    """Torque balance without friction: over whole mesh periods ⟨N⟩ = T_p / r_bp. The stored force
    averaged over each sample interval gives it; point samples of the jumping force are 0.9 % off."""
    pair, op = study
    r = simulate(pair, op, Scenario(mu_mean=0.0), duration=0.2, sample_rate=sample_rate)
    per_period = round(r.sample_rate / r.mesh_frequency)
    whole = (len(r.t) - 1) // per_period * per_period
    load = op.torque / pair.base_radius.pinion
    assert r.average_mesh_force[:whole].mean() == pytest.approx(load, rel=1e-4)
    assert abs(r.mesh_force[:whole].mean() / load - 1) > 1e-3            # why the average is needed


@pytest.mark.parametrize("mesh_model", ["single-mesh", "tooth-pair"])
def test_fourth_order_with_the_teeth_separating(study, mesh_model):
    """With contact loss located (each sub-step ends where a gap crosses zero), RK4 keeps its
    order with 61 % of the time separated: DTE and acceleration std against a run at dt/16.
    (Without it the std converged at first order and the DTE waveform at 0.6–2.5.)"""
    pair, _ = study
    op = Operating(5500.0, 2340.7)
    sc = Scenario(mesh_model=mesh_model)
    d0 = simulate(pair, op, sc, duration=0.005).dt
    runs = {k: simulate(pair, op, sc, duration=0.03, dt=d0 / k, transient=0.03, sample_rate=1 / d0)
            for k in (2, 4, 8, 16)}
    ref = runs[16]
    assert np.mean(ref.mesh_force == 0) > 0.3
    m = min(len(r.t) for r in runs.values())
    dte = [np.abs(runs[k].dte[:m] - ref.dte[:m]).max() for k in (2, 4, 8)]
    std = [abs(runs[k].acceleration["pinion_y"][:m].std() - ref.acceleration["pinion_y"][:m].std()) for k in (4, 8)]
    assert np.log2(dte[0] / dte[1]) >= 3.5 and np.log2(dte[1] / dte[2]) >= 3.5
    assert np.log2(std[0] / std[1]) >= 3.5
