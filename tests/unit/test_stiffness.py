"""Mesh stiffness: each energy term against a hand-computable beam, and the whole against ISO 6336."""

import dataclasses
import math

import numpy as np
import pytest

from gearlab import iso6336_stiffness, mesh_stiffness, mesh_table, presets, tooth_pair_stiffness
from gearlab.stiffness import (cantilever_compliance, fillet_foundation_compliance,
                               hertz_compliance, tooth_pair_compliances)

E, NU, L = 206e9, 0.3, 0.02
G = E / (2 * (1 + NU))


def uniform_beam(d, h0, alpha1):
    x, w = np.polynomial.legendre.leggauss(20)
    X = d * (x + 1) / 2
    return cantilever_compliance(X[None], np.full((1, 20), h0), (d / 2 * w)[None], np.array([d]),
                                 np.array([h0]), np.array([alpha1]), E, NU, L)


def test_bending_of_a_uniform_cantilever_is_d3_over_3EI():
    d, h0 = 0.01, 0.003
    inertia, area = (2 * h0) ** 3 * L / 12, 2 * h0 * L
    b, s, a = uniform_beam(d, h0, 0.0)
    assert b[0] == pytest.approx(d**3 / (3 * E * inertia), rel=1e-12)
    assert s[0] == pytest.approx(1.2 * d / (G * area), rel=1e-12)
    assert a[0] == 0.0


def test_axial_load_compresses_and_bends_through_its_offset():
    d, h0 = 0.01, 0.003
    inertia, area = (2 * h0) ** 3 * L / 12, 2 * h0 * L
    b, s, a = uniform_beam(d, h0, math.pi / 2)
    assert a[0] == pytest.approx(d / (E * area), rel=1e-12)
    assert b[0] == pytest.approx(h0**2 * d / (E * inertia), rel=1e-12)   # moment F h0 along the beam
    assert s[0] == pytest.approx(0.0, abs=1e-30)


def test_inclined_load_bending_energy():
    d, h0, a1 = 0.01, 0.003, 0.3
    inertia = (2 * h0) ** 3 * L / 12
    c, s_ = math.cos(a1), math.sin(a1)
    expected = (c**2 * d**3 / 3 - c * s_ * h0 * d**2 + s_**2 * h0**2 * d) / (E * inertia)
    assert uniform_beam(d, h0, a1)[0][0] == pytest.approx(expected, rel=1e-12)


def test_hertz_compliance():
    assert hertz_compliance(E, NU, L) == pytest.approx(4 * (1 - 0.09) / (math.pi * 206e9 * 0.02))


def test_fillet_foundation_by_hand():
    # Sainsot et al. (2004) polynomials evaluated by hand at θf = 0.1 rad, hfi = 3, u/S = 0.5, α1 = 0
    th, h = 0.1, 3.0
    terms = [1 / th**2, h**2, h / th, 1 / th, h, 1]
    Ls = sum(c * t for c, t in zip([-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045], terms))
    Ms = sum(c * t for c, t in zip([60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086], terms))
    Ps = sum(c * t for c, t in zip([-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236], terms))
    expected = (Ls * 0.25 + Ms * 0.5 + Ps) / (E * L)
    got = fillet_foundation_compliance(0.5 * 0.004, 0.004, th, h, 0.0, E, L)
    assert float(got) == pytest.approx(expected, rel=1e-12)
    # a load line cutting the centre line higher up bends the body more
    assert fillet_foundation_compliance(0.006, 0.004, th, h, 0.0, E, L) > got


def test_every_term_is_positive_and_tooth_is_stiffest_mid_path(study):
    pair, _ = study
    s0, s1 = pair.path_of_contact
    s = np.array([s0, 0.0, s1])
    for name, c in tooth_pair_compliances(pair, s).items():
        assert np.all(c > 0), name
    k = tooth_pair_stiffness(pair, s)
    assert k[1] > k[0] and k[1] > k[2]
    # loaded near its own root a tooth is stiff in bending, near its tip compliant:
    # contact starts at the pinion root (gear tip) and ends at the pinion tip
    c = tooth_pair_compliances(pair, s)
    assert c["pinion_bending"][0] < c["pinion_bending"][2]
    assert c["gear_bending"][0] > c["gear_bending"][2]


def test_double_contact_is_stiffer_than_single(study):
    pair, _ = study
    k = mesh_stiffness(pair, n=400)
    double = k.phase < pair.contact_ratio - 1
    assert np.all((k.pairs > 0).sum(axis=0)[double] == 2)
    assert np.all((k.pairs > 0).sum(axis=0)[~double] == 1)
    assert k.stiffness[double].min() > 1.4 * k.stiffness[~double].max()


@pytest.mark.parametrize("preset", ["study", "unity"])
def test_mean_mesh_stiffness_is_within_12_percent_of_iso(preset):
    """With the rack-cut fillet: +7 % (study) and −1.4 % (unity) against ISO 6336-1's c_γα·b; with
    the radial flank of 0.2.0 they were −13 % and −23 %."""
    pair = presets.PRESETS[preset][0]()
    iso = iso6336_stiffness(pair)
    assert mesh_stiffness(pair).mean / iso.mesh_total == pytest.approx(1.0, abs=0.12)
    assert 0.7 < mesh_stiffness(pair).pairs.max() / iso.single_total < 1.3


def test_the_foundation_sees_the_fillets_root_angle_and_warns_outside_sainsots_range(study):
    """θ_f is where the rack-cut fillet meets the root circle (0.0913 rad for the study pinion, not
    the base half angle 0.0625 rad); a bore that leaves r_f / r_int outside [1.4, 7] is warned about."""
    import dataclasses
    import warnings

    from gearlab.stiffness import OutsideFitWarning, tooth_pair_compliances
    pair, _ = study
    with warnings.catch_warnings():
        warnings.simplefilter("error", OutsideFitWarning)          # the presets are inside the range
        base = tooth_pair_compliances(pair, np.array([0.0]))["pinion_foundation"]
    thin = dataclasses.replace(pair, pinion=dataclasses.replace(pair.pinion, bore_radius=0.1))   # r_f/r_int 1.07
    with pytest.warns(OutsideFitWarning, match="h_fi = 1.07"):
        tooth_pair_compliances(thin, np.array([0.0]))
    # the foundation compliance by hand with the fillet's θ_f
    from gearlab.geometry import half_tooth_angle_at_base, rack_fillet, tooth_profile
    from gearlab.stiffness import fillet_foundation_compliance
    rb, rf = pair.base_radius.pinion, pair.root_radius.pinion
    theta_f = rack_fillet(33, pair.module, pair.pressure_angle, pair.addendum, pair.dedendum).root_angle
    assert theta_f == pytest.approx(0.0913, abs=5e-4)
    roll = pair.curvature_radius(np.array([0.0])).pinion / rb
    a2 = half_tooth_angle_at_base(33, pair.pressure_angle)
    X_c, h_c, _ = tooth_profile(roll, rb, a2)
    by_hand = fillet_foundation_compliance(X_c - rf - h_c * np.tan(roll - a2), 2 * rf * theta_f, theta_f,
                                           rf / pair.pinion.bore_radius, roll - a2, pair.youngs_modulus,
                                           pair.face_width)
    assert base == pytest.approx(by_hand, rel=1e-12)


def test_iso6336_by_hand_with_the_smaller_wheel_first(study):
    """ISO 6336-1 numbers the smaller wheel 1 (here the 26-tooth gear, which is driven):
    c'_th = 16.39 and c_γα = 18.99 N/(mm·µm) for the study pair, not 16.17 and 18.73."""
    pair, _ = study
    q = 0.04723 + 0.15551 / 26 + 0.25791 / 33
    assert 1 / q == pytest.approx(16.39, abs=0.005)
    c1 = 1 / q * 0.8 * (1 + 0.5 * (1.2 - 1.25))       # N/(mm·µm)
    iso = iso6336_stiffness(pair)
    assert iso.single == pytest.approx(c1 * 1e9)
    assert iso.mesh == pytest.approx(c1 * 1e9 * (0.75 * pair.contact_ratio + 0.25))
    assert iso.mesh / 1e9 == pytest.approx(18.99, abs=0.005)
    assert iso.mesh_total == pytest.approx(iso.mesh * 0.069)
    swapped = dataclasses.replace(pair, pinion=pair.gear, gear=pair.pinion)
    assert iso6336_stiffness(swapped).single == pytest.approx(iso.single)     # who drives does not matter


def test_iso6336_light_load_correction():
    u = presets.unity_pair()
    light = iso6336_stiffness(u, presets.unity_operating(22.6))
    line_load = 22.6 / u.pitch_radius.pinion / 6.35                 # N/mm
    assert light.single == pytest.approx(iso6336_stiffness(u).single * (line_load / 100) ** 0.25)


def test_kernel_table_reproduces_the_stiffness(study):
    pair, _ = study
    k = mesh_stiffness(pair, n=997)
    table = mesh_table(pair)
    assert np.max(np.abs(table.stiffness(k.phase) - k.stiffness)) < 1e-6 * k.stiffness.max()


@pytest.mark.parametrize("n", [0, 3, 2.5, True])
def test_mesh_stiffness_rejects_bad_n(study, n):
    with pytest.raises(ValueError, match="mesh_stiffness n"):
        mesh_stiffness(study[0], n=n)


def test_every_energy_term_counts_against_an_independent_quadrature(study):
    """One tooth pair at the pitch point rebuilt term by term with scipy's adaptive quadrature over
    the tooth the rack cuts (the involute in its roll parameter, the fillet in its angle γ): the
    library's stiffness must be 1 / (their sum) to 1e-7, which no longer holds if any one term
    (bending, shear, axial, foundation or Hertz, of either gear; the smallest is 0.4 %) is dropped."""
    from scipy.integrate import quad

    from gearlab.geometry import half_tooth_angle_at_base, rack_fillet, tooth_profile
    from gearlab.stiffness import fillet_foundation_compliance, hertz_compliance

    pair, _ = study
    E_, nu = pair.youngs_modulus, pair.poisson_ratio
    G_, L_ = E_ / (2 * (1 + nu)), pair.face_width
    total, terms = hertz_compliance(E_, nu, L_), {}
    for member in ("pinion", "gear"):
        z = getattr(pair, member).teeth
        rb, rf = getattr(pair.base_radius, member), getattr(pair.root_radius, member)
        a2 = half_tooth_angle_at_base(z, pair.pressure_angle)
        fillet = rack_fillet(z, pair.module, pair.pressure_angle, pair.addendum, pair.dedendum)
        u_c = float(getattr(pair.curvature_radius(np.array([0.0])), member)[0] / rb)
        X_c, h_c, _ = (float(v) for v in tooth_profile(u_c, rb, a2))
        a1 = u_c - a2
        c, s = math.cos(a1), math.sin(a1)

        def energy(X, h, dX):                       # (bending, shear, axial) integrands per unit of the parameter
            arm = c * (X_c - X) - s * h_c
            inertia, area = 2 * h**3 * L_ / 3, 2 * h * L_
            return np.array([arm**2 / (E_ * inertia), 1.2 * c**2 / (G_ * area), s**2 / (E_ * area)]) * abs(dX)

        u_form = math.sqrt((fillet.form_radius / rb) ** 2 - 1)
        parts = [(lambda u, k: energy(*(float(v) for v in tooth_profile(u, rb, a2)))[k], u_form, u_c),
                 (lambda g, k: energy(*(float(v) for v in fillet.profile(g)))[k], pair.pressure_angle, math.pi / 2)]
        for k, name in enumerate(("bending", "shear", "axial")):
            terms[f"{member}_{name}"] = sum(quad(f, lo, hi, args=(k,), epsabs=0, epsrel=1e-11)[0]
                                            for f, lo, hi in parts)
        terms[f"{member}_foundation"] = float(fillet_foundation_compliance(
            X_c - rf - h_c * math.tan(a1), 2 * rf * fillet.root_angle, fillet.root_angle,
            rf / getattr(pair, member).bore_radius, a1, E_, L_))
    total += sum(terms.values())
    assert float(tooth_pair_stiffness(pair, np.array([0.0]))[0]) == pytest.approx(1 / total, rel=1e-7)
    assert min(terms.values()) / total > 1e3 * 1e-7                    # each term far above the tolerance
    single, double = mesh_stiffness(pair).stiffness.min(), mesh_stiffness(pair).stiffness.max()
    assert (single, double) == pytest.approx((0.933e9, 1.672e9), rel=2e-3) and 1.7 < double / single < 1.9
