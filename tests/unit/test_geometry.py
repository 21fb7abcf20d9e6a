"""Involute geometry against hand-computed values."""

import math

import numpy as np
import pytest

from gearlab import presets


def test_seed_pair_radii_and_contact_ratio(study):
    pair, op = study
    assert pair.pitch_radius == pytest.approx((0.1155, 0.091))
    assert pair.base_radius == pytest.approx((0.1155 * math.cos(math.radians(20)),
                                              0.091 * math.cos(math.radians(20))))
    assert pair.tip_radius == pytest.approx((0.1225, 0.098))
    assert pair.root_radius == pytest.approx((0.10675, 0.08225))
    assert pair.contact_ratio == pytest.approx(1.648, abs=0.005)


def test_unity_pair_contact_ratio():
    assert presets.unity_pair().contact_ratio == pytest.approx(1.57, abs=0.01)
    assert presets.unity_pair().centre_distance == pytest.approx(0.0889)


def test_frequencies(study):
    pair, op = study
    assert pair.mesh_frequency(op) == pytest.approx(1100.0)
    fp, fg = pair.shaft_frequency(op)
    assert fp == pytest.approx(33.333, abs=1e-3) and fg == pytest.approx(42.308, abs=1e-3)


def test_path_of_contact_ends_on_the_tip_circles(study):
    pair, _ = study
    s0, s1 = pair.path_of_contact
    rho = pair.curvature_radius(np.array([s0, s1]))
    rb, ra = pair.base_radius, pair.tip_radius
    # contact starts on the gear tip, ends on the pinion tip
    assert math.hypot(rb.gear, rho.gear[0]) == pytest.approx(ra.gear)
    assert math.hypot(rb.pinion, rho.pinion[1]) == pytest.approx(ra.pinion)
    assert (s1 - s0) == pytest.approx(pair.contact_ratio * pair.base_pitch)


def test_curvature_radii_sum_to_the_line_of_action(study):
    pair, _ = study
    s = np.linspace(*pair.path_of_contact, 7)
    rho = pair.curvature_radius(s)
    length = pair.centre_distance * math.sin(pair.pressure_angle)   # T1T2
    assert np.allclose(rho.pinion + rho.gear, length)
    assert float(pair.curvature_radius(0.0).pinion) == pytest.approx(pair.pitch_radius.pinion
                                                                     * math.sin(pair.pressure_angle))


def test_sliding_velocity_vanishes_and_reverses_at_the_pitch_point(study):
    pair, op = study
    v = pair.sliding_velocity(np.array([-0.01, 0.0, 0.01]), op)
    assert v[0] < 0 and v[1] == 0 and v[2] > 0
    wp, wg = (2 * math.pi * f for f in pair.shaft_frequency(op))
    rho = pair.curvature_radius(0.01)
    assert v[2] == pytest.approx(wp * rho.pinion - wg * rho.gear)


# -- the root fillet a rack cuts --------------------------------------------------------------
FILLET_CASES = [(name, member) for name in ("study", "unity") for member in ("pinion", "gear")]


def _fillet(name, member):
    from gearlab.geometry import rack_fillet
    pair = presets.PRESETS[name][0]()
    z = getattr(pair, member).teeth
    return pair, z, rack_fillet(z, pair.module, pair.pressure_angle, pair.addendum, pair.dedendum)


@pytest.mark.parametrize("name,member", FILLET_CASES)
def test_the_fillet_runs_from_the_root_circle_into_the_involute_without_a_kink(name, member):
    from gearlab.geometry import half_tooth_angle_at_base, tooth_profile
    pair, z, f = _fillet(name, member)
    alpha, rb = pair.pressure_angle, getattr(pair.base_radius, member)
    X, h, dX = f.profile(np.array([math.pi / 2, alpha]))
    # at γ = π/2 on the root circle, θ_f from the centre line
    assert math.hypot(X[0], h[0]) == pytest.approx(getattr(pair.root_radius, member), rel=1e-12)
    assert math.atan2(h[0], X[0]) == pytest.approx(f.root_angle, rel=1e-12)
    # at γ = α on the involute, at the form radius, with the involute's slope
    assert not f.undercut and rb < f.form_radius < getattr(pair.pitch_radius, member)
    u = math.sqrt((f.form_radius / rb) ** 2 - 1)
    a2 = half_tooth_angle_at_base(z, alpha)
    Xi, hi, dXi = tooth_profile(u, rb, a2)
    assert (X[1], h[1]) == pytest.approx((float(Xi), float(hi)), rel=1e-9)
    e = 1e-6
    _, h_up, _ = f.profile(alpha + e)
    _, h_in, _ = tooth_profile(u - e, rb, a2)
    X_up, _, _ = f.profile(alpha + e)
    X_in, _, _ = tooth_profile(u - e, rb, a2)
    assert (h_up - h[1]) / (X_up - X[1]) == pytest.approx((h_in - hi) / (X_in - Xi), rel=1e-4)   # tangent
    # dX/dγ is the derivative of X
    g = np.linspace(alpha + 0.01, math.pi / 2 - 0.01, 7)
    numeric = (f.profile(g + e)[0] - f.profile(g - e)[0]) / (2 * e)
    assert f.profile(g)[2] == pytest.approx(numeric, rel=1e-6)


def test_the_rack_tip_radius_and_its_full_round_limit():
    """ρ = c* m / (1 − sin α) for the study pair's 0.25 clearance; the unity pair's 0.49 would
    overlap, so its rack is fully rounded: the two fillets of a space meet in its middle."""
    pair, z, f = _fillet("study", "pinion")
    assert f.radius == pytest.approx(0.25 * pair.module / (1 - math.sin(pair.pressure_angle)), rel=1e-12)
    assert 0.085 < f.root_angle < 0.095                              # not the base half angle α2 = 0.0625
    pair, z, f = _fillet("unity", "pinion")
    assert f.radius < (pair.dedendum - pair.addendum) * pair.module / (1 - math.sin(pair.pressure_angle))
    assert f.root_angle == pytest.approx(math.pi / z, rel=1e-12)     # the middle of the tooth space


def test_the_outline_with_its_fillets_is_the_whole_gear():
    from gearlab.geometry import gear_outline
    pair, z, f = _fillet("study", "pinion")
    x, y = gear_outline(z, pair.base_radius.pinion, pair.tip_radius.pinion, pair.root_radius.pinion,
                        pair.pressure_angle, fillet=f)
    r = np.hypot(x, y)
    assert r.min() == pytest.approx(pair.root_radius.pinion, rel=1e-9) and r.max() == pytest.approx(
        pair.tip_radius.pinion, rel=1e-9)
    assert len(x) == z * (2 * (8 + 7) + 3)                           # 8 involute and 7 fillet points a flank
