"""The nonlinear mesh: tip relief (static load sharing, the quasi-static dynamic factor), backlash
(back-side contact, energy through impacts, order through impacts)."""

import dataclasses

import numpy as np
import pytest

from gearlab import Operating, Scenario, design_tip_relief, presets, simulate
from gearlab.stiffness import slot_positions, tooth_pair_stiffness
from helpers import constant_table, free_run, with_supports

STUDY, TORQUE = presets.study_pair(), 2340.7
QUIET = dict(te_amplitude=0.0, mu_mean=0.0)


def _relief(pair, s):
    """The relief a pair at s loses, computed here from the definition."""
    s0, s1 = pair.path_of_contact
    p, g = pair.pinion, pair.gear
    n = {"linear": 1, "parabolic": 2}
    out = np.zeros_like(s)
    out += np.where(s > s1 - p.tip_relief_length, p.tip_relief * np.clip((s - (s1 - p.tip_relief_length))
                                                                       / p.tip_relief_length, 0, None) ** n[p.tip_relief_shape], 0)
    out += np.where(s < s0 + g.tip_relief_length, g.tip_relief * np.clip(((s0 + g.tip_relief_length) - s)
                                                                       / g.tip_relief_length, 0, None) ** n[g.tip_relief_shape], 0)
    return out


@pytest.mark.parametrize("shape", ["linear", "parabolic"])
def test_quasi_static_load_sharing_with_relief_is_two_springs_with_a_gap(shape):
    pair = design_tip_relief(STUDY, TORQUE, shape)
    op = Operating(20.0, TORQUE)
    r = simulate(pair, op, Scenario(mesh_model="tooth-pair", **QUIET), duration=1 / pair.mesh_frequency(op))
    phase = (r.t * r.mesh_frequency) % 1.0
    s, active = slot_positions(pair, phase)
    k = np.where(active, tooth_pair_stiffness(pair, np.where(active, s, 0.0)), 0.0)
    gap = _relief(pair, s)
    load = TORQUE / pair.base_radius.pinion
    approach = (load + (k * gap).sum(axis=0)) / k.sum(axis=0)       # both pairs loaded
    expected = np.clip(k * (approach - gap), 0, None)
    lone = (expected > 0).sum(axis=0) < active.sum(axis=0)          # one pair unloaded: the other takes all
    expected[:, lone] = np.where(expected[:, lone] > 0, load, 0.0)
    assert np.abs(r.pair_loads.T - expected).max() < 0.01 * load


def test_the_designed_relief_takes_the_jump_out_of_the_quasi_static_dynamic_factor():
    op = Operating(50.0, TORQUE)
    sc = Scenario(mesh_model="tooth-pair", **QUIET)
    load = TORQUE / STUDY.base_radius.pinion
    plain = simulate(STUDY, op, sc, duration=3 / STUDY.mesh_frequency(op))
    relieved = simulate(design_tip_relief(STUDY, TORQUE), op, sc, duration=3 / STUDY.mesh_frequency(op))
    assert plain.mesh_force.max() / load > 1.5                        # the ringing of the jump
    assert relieved.mesh_force.max() / load <= 1.05


def test_relief_arguments_are_checked():
    with pytest.raises(ValueError, match="tip_relief_length = 0 m is out of range"):
        dataclasses.replace(STUDY, pinion=dataclasses.replace(STUDY.pinion, tip_relief=1e-5))
    with pytest.raises(ValueError, match="design_tip_relief torque = -1 N·m is out of range"):
        design_tip_relief(STUDY, -1)
    with pytest.raises(ValueError, match="tip_relief_shape"):
        dataclasses.replace(STUDY.pinion, tip_relief_shape="cubic")


def test_backlash_brings_the_back_flanks_into_contact():
    op = Operating(5400.0, TORQUE)                                     # past the jump: the teeth fly apart
    free = simulate(STUDY, op, duration=0.05)
    b = 50e-6
    back = simulate(STUDY, op, Scenario(backlash=b), duration=0.05)
    f = back.contact_fractions
    assert f["back"] > 0.05 and abs(sum(f.values()) - 1) < 1e-12 and free.contact_fractions["back"] == 0
    assert free.mesh_deflection.min() < -b / 2                      # without back flanks they fly that far
    assert np.all(back.mesh_force[back.mesh_deflection > -b] >= 0)  # the back side pushes only past −b


def _energy(pair, k, y):
    """Kinetic + support + mesh (with backlash b, constant k) energy of the free system."""
    p, g = pair.pinion, pair.gear
    rb = pair.base_radius
    m = np.array([p.mass, p.mass, p.inertia, g.mass, g.mass, g.inertia])
    ks = np.array([p.stiffness_x, p.stiffness_y, 0, g.stiffness_x, g.stiffness_y, 0])
    q = y[:, 1] - y[:, 4] + rb.pinion * y[:, 2] - rb.gear * y[:, 5]
    mesh = np.where(q > 0, 0.5 * k * q**2, 0.0) + np.where(q < -B, 0.5 * k * (q + B) ** 2, 0.0)
    return 0.5 * (m * y[:, 6:] ** 2).sum(axis=1) + 0.5 * (ks * y[:, :6] ** 2).sum(axis=1) + mesh


B = 20e-6


def _impacts(dt_factor):
    pair = with_supports(STUDY, 2e8, mesh_damping_ratio=0.0)
    k = 1e9
    op = Operating(2000.0, 0.0)
    y0 = np.zeros(12)
    y0[8] = 0.5                                                     # the pinion spun against the gear
    sc = Scenario(tooth_separation=True, backlash=B, **QUIET)
    dt = 2e-6 / dt_factor
    y, _, f = free_run(pair, op, y0, dt, int(0.01 / dt), table=constant_table(pair, k), scenario=sc,
                       stride=dt_factor)
    return pair, k, y, f


def test_energy_is_conserved_through_back_and_drive_impacts():
    pair, k, y, f = _impacts(1)
    assert (f > 0).any() and (f < 0).any() and (f == 0).any()       # both flanks hit, and flight between
    e = _energy(pair, k, y)
    assert np.abs(e - e[0]).max() < 1e-6 * e[0]


def test_fourth_order_through_backlash_impacts():
    runs = {m: _impacts(m)[2] for m in (1, 2, 4)}
    ref = _impacts(16)[2]
    n = min(len(r) for r in runs.values())
    errors = [np.abs(runs[m][:n, :6] - ref[:n, :6]).max() for m in (1, 2, 4)]
    assert np.log2(errors[0] / errors[1]) >= 3.5 and np.log2(errors[1] / errors[2]) >= 3.5
