"""gearlab: vibration of spur gear pairs, for teaching and analysis.

Three lines for a demo::

    import gearlab
    r = gearlab.simulate(gearlab.presets.study_pair(), gearlab.presets.study_operating())
    print(gearlab.std_table(r).to_text())
"""

__version__ = "0.2.1"

import importlib
import sys
import types

#: what ``gearlab`` exports, and the module each comes from (``None``: the module itself).
#: Imported on first use, so that ``import gearlab.serving.meter`` in a Jupyter or Voila server (the
#: served settings name it) does not load numpy, scipy and numba into every student's server.
EXPORTS = {
    "acoustics": None, "analysis": None, "presets": None,
    **dict.fromkeys(["Spectrum", "compare", "phase_portrait", "poincare_section", "psd", "random_error_effect",
                     "random_friction_effect", "std_table"], "analysis"),
    "iso1328_tolerances": "excitation",
    **dict.fromkeys(["load_response", "save_response"], "io"),
    **dict.fromkeys(["TransmissionErrorTable", "constant_stiffness", "load_stiffness_csv", "load_te_csv",
                     "rectangular_stiffness", "save_stiffness_csv", "sinusoidal_stiffness",
                     "stiffness_from_arrays"], "meshdata"),
    **dict.fromkeys(["MeshTable", "Modes", "mesh_table", "modes"], "model"),
    **dict.fromkeys(["MonteCarloResult", "monte_carlo"], "montecarlo"),
    **dict.fromkeys(["Gear", "GearPair", "ImplausibleWarning", "Operating", "PerGear", "Scenario"], "params"),
    **dict.fromkeys(["InstabilityWarning", "Response", "simulate", "warmup"], "simulate"),
    **dict.fromkeys(["MeshStiffness", "design_tip_relief", "iso6336_stiffness", "mesh_stiffness",
                     "tooth_pair_stiffness"], "stiffness"),
    **dict.fromkeys(["SpeedSweep", "speed_sweep", "speed_sweeps_both_ways"], "sweep"),
}
__all__ = list(EXPORTS)


class _Package(types.ModuleType):
    """``gearlab.simulate`` stays the function: the import system, loading the submodule of the
    same name on first use, would otherwise set the package's attribute to the module."""

    def __setattr__(self, name: str, value) -> None:
        if not (EXPORTS.get(name) and isinstance(value, types.ModuleType)):
            super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package


def __dir__():
    return sorted({*globals(), *__all__, "ui", "plot"})


def __getattr__(name):
    """Every export, and ``gearlab.ui`` (widgets) and ``gearlab.plot`` (figures), is imported on
    first use: scripts and workers need not load the widgets, and ``from gearlab import *`` does not."""
    if name in EXPORTS or name in ("ui", "plot"):
        module = importlib.import_module(f".{EXPORTS.get(name) or name}", __name__)
        value = module if EXPORTS.get(name) is None else getattr(module, name)
        globals()[name] = value                         # found at once the next time
        return value
    if name == "PinionGear":                            # its old name, kept for one release
        from . import params
        return params.PinionGear
    raise AttributeError(f"module 'gearlab' has no attribute {name!r}")
