"""gearlab: vibration of spur gear pairs, for teaching and analysis.

Three lines for a demo::

    import gearlab
    r = gearlab.simulate(gearlab.presets.study_pair(), gearlab.presets.study_operating())
    print(gearlab.std_table(r).to_text())
"""

__version__ = "0.2.1"

from . import acoustics, analysis, presets
from .analysis import (Spectrum, compare, phase_portrait, poincare_section, psd, random_error_effect,
                       random_friction_effect, std_table)
from .excitation import iso1328_tolerances
from .io import load_response, save_response
from .meshdata import (TransmissionErrorTable, constant_stiffness, load_stiffness_csv, load_te_csv,
                       rectangular_stiffness, save_stiffness_csv, sinusoidal_stiffness,
                       stiffness_from_arrays)
from .model import MeshTable, Modes, mesh_table, modes
from .montecarlo import MonteCarloResult, monte_carlo
from .params import Gear, GearPair, ImplausibleWarning, Operating, PerGear, Scenario
from .simulate import InstabilityWarning, Response, simulate, warmup
from .stiffness import MeshStiffness, design_tip_relief, iso6336_stiffness, mesh_stiffness, tooth_pair_stiffness
from .sweep import SpeedSweep, speed_sweep, speed_sweeps_both_ways

__all__ = ["Gear", "GearPair", "Operating", "PerGear", "Scenario", "ImplausibleWarning", "InstabilityWarning", "Response", "MeshTable",
           "simulate", "warmup", "mesh_stiffness", "tooth_pair_stiffness", "iso6336_stiffness", "design_tip_relief",
           "mesh_table", "modes", "presets", "analysis", "std_table", "compare", "psd",
           "phase_portrait", "poincare_section", "random_error_effect", "random_friction_effect",
           "monte_carlo", "iso1328_tolerances", "constant_stiffness", "sinusoidal_stiffness",
           "rectangular_stiffness", "stiffness_from_arrays", "load_stiffness_csv",
           "save_stiffness_csv", "TransmissionErrorTable", "load_te_csv", "load_response", "save_response",
           "acoustics", "Spectrum", "Modes", "MeshStiffness", "MonteCarloResult", "SpeedSweep", "speed_sweep", "speed_sweeps_both_ways"]


def __getattr__(name):
    """``gearlab.ui`` (widgets) and ``gearlab.plot`` (figures) are imported on first use:
    scripts and workers need not load them, and ``from gearlab import *`` does not."""
    if name in ("ui", "plot"):
        import importlib
        return importlib.import_module(f".{name}", __name__)
    if name == "PinionGear":                            # its old name, kept for one release
        from . import params
        return params.PinionGear
    raise AttributeError(f"module 'gearlab' has no attribute {name!r}")
