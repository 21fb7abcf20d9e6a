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
