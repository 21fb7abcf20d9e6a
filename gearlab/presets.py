"""The two example pairs of the seed papers, with every assumption stated.

Study pair (the random-error and friction study of seeds 000/001, Table 1; named ``"seed"``
before 0.2, which clashed with the random seed): 33/26 teeth, module 7 mm, 20°, face 69 mm,
masses 10.6 / 7.43 kg, inertias 0.14767 / 0.061426 kg·m², 2000 rpm, 2340.7 N·m,
accuracy grade 6. The seeds give no supports, damping or bores; the defaults here are:

* support stiffness 2e8 N/m in x and y for both members (within the usual
  1e8–1e9 N/m of rolling-element bearings). It puts every support mode (0.5–0.83 kHz)
  below the 1100 Hz mesh frequency, so the preset is not parked on a resonance (5e8
  puts one at 1093 Hz), and it reproduces the seeds' ordering: y above x, gear above pinion;
* support damping for a 5 % damping ratio of each member on its supports,
  c = 2 · 0.05 · sqrt(k m);
* mesh damping ratio 0.05;
* steel, E = 206 GPa, ν = 0.3;
* bore radii 40 mm (pinion) and 35 mm (gear), used only by the fillet-foundation
  term of the mesh stiffness.

The seeds' inertias are kept as published, but they are not physical: 0.14767 kg·m² at 10.6 kg
is a radius of gyration of 118 mm, beyond the pinion's 115.5 mm pitch radius, twice what a solid
disc out to the tip can have (0.080 kg·m²; the gear: 0.0614 against 0.036). ``GearPair`` says so
with an :class:`~gearlab.params.ImplausibleWarning`; lesson 01 uses it as an example of checking
published data.

Unity pair (seed 002, the Ohio State / NASA rig): 28/28 teeth, 8 per inch
diametral pitch (module 3.175 mm), 20°, face 6.35 mm, outside diameter 94.95 mm
(addendum 0.953 m), root diameter 79.73 mm (dedendum 1.444 m), E = 206.9 GPa.
Masses and inertias are not given: they are **derived** as steel (7850 kg/m³)
annular discs from the pitch radius to an assumed 12.7 mm bore (a 1-inch shaft),
m = ρ b π (r² − r_i²) ≈ 0.284 kg and I = m (r² + r_i²) / 2 ≈ 3.04e-4 kg·m².
Supports: 1e8 N/m, 5 % damping, as for the seed pair.
"""

from __future__ import annotations

import math
import warnings

from ._deprecated import renamed_function, warn
from .params import Gear, GearPair, ImplausibleWarning, Operating, Scenario

__all__ = ["study_pair", "study_operating", "unity_pair", "unity_operating", "noise_scenario", "PRESETS",
           "STEEL_DENSITY", "canonical_name"]

STEEL_DENSITY = 7850.0  # kg/m³


def _supported_gear(teeth: int, mass: float, inertia: float, bore_radius: float,
                    support_stiffness: float, damping_ratio: float = 0.05) -> Gear:
    c = 2 * damping_ratio * math.sqrt(support_stiffness * mass)
    return Gear(teeth=teeth, mass=mass, inertia=inertia, bore_radius=bore_radius,
                stiffness_x=support_stiffness, stiffness_y=support_stiffness,
                damping_x=c, damping_y=c)


def study_pair() -> GearPair:
    """The 33/26 pair of seeds 000/001 (Table 1), with the documented defaults above (its
    implausible inertias are the seeds': the :class:`~gearlab.ImplausibleWarning` they raise
    is documented here rather than repeated on every use)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ImplausibleWarning)
        return GearPair(
            pinion=_supported_gear(33, 10.6, 0.14767, 0.040, 2e8),
            gear=_supported_gear(26, 7.43, 0.061426, 0.035, 2e8),
            module=0.007, pressure_angle=math.radians(20), face_width=0.069,
            mesh_damping_ratio=0.05, youngs_modulus=206e9, poisson_ratio=0.3)


def study_operating() -> Operating:
    """2000 rpm pinion speed and 2340.7 N·m input torque (seeds 000/001)."""
    return Operating(speed_rpm=2000.0, torque=2340.7)


def unity_pair() -> GearPair:
    """The 28/28 unity pair of seed 002, masses and inertias derived from steel geometry."""
    module, face, bore = 0.0254 / 8, 0.00635, 0.0127
    r = module * 28 / 2
    mass = STEEL_DENSITY * face * math.pi * (r**2 - bore**2)
    inertia = mass * (r**2 + bore**2) / 2
    member = _supported_gear(28, mass, inertia, bore, 1e8)
    return GearPair(pinion=member, gear=member, module=module,
                    pressure_angle=math.radians(20), face_width=face,
                    addendum=(0.09495 / 2 - r) / module, dedendum=(r - 0.07973 / 2) / module,
                    mesh_damping_ratio=0.05, youngs_modulus=206.9e9, poisson_ratio=0.3)


def unity_operating(torque: float = 22.6) -> Operating:
    """Seed 002's lightest torque, 22.6 N·m (also 45.2 and 90.4), at an assumed 4000 rpm."""
    return Operating(speed_rpm=4000.0, torque=torque)


def noise_scenario(**changes) -> Scenario:
    """Seed 002's setting: the tooth-pair model, perfect involutes (no static transmission
    error), Coulomb sliding friction μ0 = 0.109 (seed 002 gives no value: this is seeds
    000/001's), smooth flanks unless ``changes`` say otherwise (any Scenario field).

    >>> noise_scenario(waviness="random").mesh_model
    'tooth-pair'
    """
    return Scenario(**{"mesh_model": "tooth-pair", "te_amplitude": 0.0, **changes})


#: name → (pair factory, operating factory), for the dashboard and the command line
PRESETS = {"study": (study_pair, study_operating), "unity": (unity_pair, unity_operating)}

#: preset names before 0.2 (deprecated)
_OLD_NAMES = {"seed": "study"}


def canonical_name(name: str) -> str:
    """The current name of preset ``name``: an old name (``"seed"``) gives its new one with a
    warning; anything else is returned as it is (and refused where it is used).

    Parameters
    ----------
    name : str
        A preset name.
    """
    if name in _OLD_NAMES:
        warn(f"preset {name!r}", f"{_OLD_NAMES[name]!r}")
        return _OLD_NAMES[name]
    return name


seed_pair = renamed_function(study_pair, "seed_pair")
seed_operating = renamed_function(study_operating, "seed_operating")
