"""gearlab: vibration of spur gear pairs, for teaching and analysis.

Three lines for a demo::

    import gearlab
    r = gearlab.simulate(gearlab.presets.seed_pair(), gearlab.presets.seed_operating())
    print(gearlab.std_table(r).to_text())
"""

__version__ = "0.1.0"

from . import acoustics, analysis, presets
from .analysis import (compare, phase_portrait, poincare_section, psd, random_error_effect,
                       random_friction_effect, std_table)
from .excitation import iso1328_tolerances
from .io import load_response
from .meshdata import (TransmissionErrorTable, constant_stiffness, load_stiffness_csv, load_te_csv,
                       rectangular_stiffness, save_stiffness_csv, sinusoidal_stiffness,
                       stiffness_from_arrays)
from .model import MeshTable, mesh_table, modes
from .montecarlo import monte_carlo
from .params import Gear, GearPair, Operating, PinionGear, Scenario
from .simulate import Response, simulate, warmup
from .stiffness import iso6336_stiffness, mesh_stiffness, tooth_pair_stiffness

__all__ = ["Gear", "GearPair", "Operating", "PinionGear", "Scenario", "Response", "MeshTable",
           "simulate", "warmup", "mesh_stiffness", "tooth_pair_stiffness", "iso6336_stiffness",
           "mesh_table", "modes", "presets", "analysis", "std_table", "compare", "psd",
           "phase_portrait", "poincare_section", "random_error_effect", "random_friction_effect",
           "monte_carlo", "iso1328_tolerances", "constant_stiffness", "sinusoidal_stiffness",
           "rectangular_stiffness", "stiffness_from_arrays", "load_stiffness_csv",
           "save_stiffness_csv", "TransmissionErrorTable", "load_te_csv", "load_response", "acoustics", "ui"]


def __getattr__(name):
    """``gearlab.ui`` is imported on first use: scripts and workers need not load the widgets."""
    if name == "ui":
        import importlib
        return importlib.import_module(".ui", __name__)
    raise AttributeError(f"module 'gearlab' has no attribute {name!r}")
