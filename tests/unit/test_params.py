"""Parameters: every bad value gets a clear error naming the field and its range."""

import dataclasses
import math

import pytest

from gearlab import Gear, Operating, Scenario, presets


def test_presets_are_valid_and_documented_values():
    p = presets.study_pair()
    assert (p.pinion.teeth, p.gear.teeth) == (33, 26)
    assert p.module == 0.007 and p.face_width == 0.069
    assert (p.pinion.mass, p.gear.mass) == (10.6, 7.43)
    assert (p.pinion.inertia, p.gear.inertia) == (0.14767, 0.061426)
    o = presets.study_operating()
    assert (o.speed_rpm, o.torque) == (2000.0, 2340.7)


def test_unity_pair_masses_are_derived_from_steel_geometry():
    u = presets.unity_pair()
    r, bore = 0.0254 / 8 * 14, 0.0127
    assert u.pinion.mass == pytest.approx(7850 * 0.00635 * math.pi * (r**2 - bore**2))
    assert u.pinion.inertia == pytest.approx(u.pinion.mass * (r**2 + bore**2) / 2)
    assert 2 * u.tip_radius.pinion == pytest.approx(0.09495)
    assert 2 * u.root_radius.pinion == pytest.approx(0.07973)


GEAR_BAD = [("teeth", 5), ("teeth", 33.0), ("mass", -1.0), ("mass", 0.0), ("mass", float("nan")),
            ("inertia", float("inf")), ("stiffness_x", -1e8), ("stiffness_y", 0.0),
            ("damping_x", -1.0), ("bore_radius", 0.0)]


@pytest.mark.parametrize("field,value", GEAR_BAD)
def test_gear_rejects(field, value):
    good = dataclasses.asdict(presets.study_pair().pinion)
    good[field] = value
    with pytest.raises((ValueError, TypeError), match=rf"Gear\.{field}"):
        Gear(**good)


def test_error_states_value_and_range():
    good = dataclasses.asdict(presets.study_pair().pinion)
    with pytest.raises(ValueError) as exc:
        Gear(**{**good, "mass": -2.5})
    msg = str(exc.value)
    assert "Gear.mass = -2.5 kg" in msg and "(0, 100000] kg" in msg


@pytest.mark.parametrize("field,value", [
    ("module", -0.007), ("pressure_angle", 20.0), ("face_width", 0.0),
    ("addendum", 3.0), ("dedendum", 0.1), ("mesh_damping_ratio", -0.1),
    ("youngs_modulus", 1.0), ("poisson_ratio", 0.5), ("face_width", "wide"), ("module", True),
])
def test_pair_rejects(field, value):
    with pytest.raises((ValueError, TypeError), match=rf"GearPair\.{field}"):
        dataclasses.replace(presets.study_pair(), **{field: value})


def test_pair_rejects_contact_ratio_below_one():
    with pytest.raises(ValueError, match=r"contact ratio 0\.\d+: must be at least 1"):
        dataclasses.replace(presets.study_pair(), addendum=0.5, pressure_angle=math.radians(30))


def test_pair_rejects_bore_outside_root_circle():
    p = presets.study_pair()
    with pytest.raises(ValueError, match=r"GearPair\.gear\.bore_radius = 0\.09 m .*below the root"):
        dataclasses.replace(p, gear=dataclasses.replace(p.gear, bore_radius=0.09))


def test_pair_rejects_non_gear_members():
    with pytest.raises(TypeError, match="GearPair.pinion must be a gearlab.Gear"):
        dataclasses.replace(presets.study_pair(), pinion={"teeth": 33})


@pytest.mark.parametrize("kwargs,field", [
    ({"speed_rpm": 0.0, "torque": 10.0}, "speed_rpm"), ({"speed_rpm": -5.0, "torque": 10.0}, "speed_rpm"),
    ({"speed_rpm": 2000.0, "torque": -1.0}, "torque"), ({"speed_rpm": "fast", "torque": 1.0}, "speed_rpm"),
    ({"speed_rpm": 2000.0, "torque": float("nan")}, "torque"),
])
def test_operating_rejects(kwargs, field):
    with pytest.raises((ValueError, TypeError), match=rf"Operating\.{field}"):
        Operating(**kwargs)


@pytest.mark.parametrize("kwargs,field", [
    ({"mu_mean": -0.1}, "mu_mean"), ({"mu_mean": 2.0}, "mu_mean"), ({"te_amplitude": -1e-6}, "te_amplitude"),
    ({"te_mean": 1.0}, "te_mean"), ({"tooth_separation": "yes"}, "tooth_separation"),
])
def test_scenario_rejects(kwargs, field):
    with pytest.raises((ValueError, TypeError), match=rf"Scenario\.{field}"):
        Scenario(**kwargs)


def test_parameters_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        presets.study_pair().module = 0.01


def test_the_largest_seeds_are_accepted():
    """Found by hypothesis: a seed just below 2**63 was refused (compared as a rounded float)."""
    assert Scenario(seed=2**63 - 512).seed == 2**63 - 512
    assert Scenario(seed=2**63 - 1).seed == 2**63 - 1
    with pytest.raises(ValueError, match="Scenario.seed"):
        Scenario(seed=2**63)


def test_an_inertia_beyond_a_solid_disc_is_flagged_and_a_disc_is_not():
    """The seeds' inertias exceed what a solid disc of their mass out to the tip can have."""
    import dataclasses
    import warnings

    from gearlab import ImplausibleWarning, presets
    study = presets.study_pair()
    with pytest.warns(ImplausibleWarning, match=r"pinion.inertia = 0.14767 kg·m² is more than a solid disc"):
        dataclasses.replace(study)
    disc = dataclasses.replace(study.pinion, inertia=study.pinion.mass * study.tip_radius.pinion**2 / 2)
    gear = dataclasses.replace(study.gear, inertia=study.gear.mass * study.root_radius.gear**2 / 2)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ImplausibleWarning)
        dataclasses.replace(study, pinion=disc, gear=gear)
        presets.unity_pair()
