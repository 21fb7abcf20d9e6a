"""Analysis of a :class:`gearlab.Response`: statistics, the seeds' comparisons, spectra, phase space.

Functions take a response and return plain arrays or small frozen result objects; nothing
here integrates except the two comparison helpers, which call :func:`gearlab.simulate`. The
series and phase space come from :mod:`gearlab.signals`, the spectra from
:mod:`gearlab.spectra`; both are exported here.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from typing import TYPE_CHECKING

import numpy as np

from .params import GearPair, Operating, Scenario
from .signals import COORDINATES, QUANTITIES, envelope, phase_portrait, poincare_section, signal
from .spectra import Peak, Spectrum, psd

if TYPE_CHECKING:
    from .simulate import Response

__all__ = ["envelope", "StdTable", "Comparison", "Spectrum", "Peak", "std_table", "compare",
           "random_error_effect", "random_friction_effect", "psd", "phase_portrait",
           "poincare_section", "signal", "QUANTITIES"]


# -- standard deviations and the seeds' comparisons --------------------------------------

@dataclass(frozen=True)
class StdTable:
    """Standard deviation of each acceleration, m/s² (rad/s² for the rotations)."""

    values: dict

    def __getitem__(self, coordinate: str) -> float:
        return self.values[coordinate]

    def to_text(self) -> str:
        """The seeds' layout: pinion and gear rows, x, y and torsional columns."""
        head = f"{'':8s}{'x (m/s²)':>12s}{'y (m/s²)':>12s}{'θ (rad/s²)':>12s}"
        rows = [f"{m:8s}" + "".join(f"{self.values[f'{m}_{c}']:12.4g}" for c in ("x", "y", "theta"))
                for m in ("pinion", "gear")]
        return "\n".join([head, *rows])


def std_table(response: Response) -> StdTable:
    """Standard deviations of the six accelerations of ``response``: over its time, from the
    integration's own moments (``Response.acceleration_std``) where the response has them, else
    over its samples.

    Parameters
    ----------
    response : Response
        The run (accelerations in m/s², rad/s² for rotations).
    """
    if response.acceleration_std is not None:
        return StdTable({c: float(v) for c, v in zip(COORDINATES, response.acceleration_std)})
    return StdTable({c: float(np.std(response.acceleration[c])) for c in COORDINATES})


@dataclass(frozen=True)
class Comparison:
    """Two std tables side by side and the percentage change from ``reference`` to ``changed``."""

    reference: StdTable
    changed: StdTable
    reference_label: str
    changed_label: str

    @property
    def percent_change(self) -> dict:
        """100 (changed − reference) / reference for each coordinate."""
        return {c: 100 * (self.changed[c] / self.reference[c] - 1) for c in COORDINATES}

    def to_text(self) -> str:
        lines = []
        for member in ("pinion", "gear"):
            lines.append(f"{member}{'':22s}{'x (m/s²)':>12s}{'y (m/s²)':>12s}{'θ (rad/s²)':>12s}")
            for label, tab in ((self.changed_label, self.changed), (self.reference_label, self.reference)):
                lines.append(f"  {label:26s}" + "".join(f"{tab[f'{member}_{c}']:12.4g}" for c in ("x", "y", "theta")))
            lines.append(f"  {'change':26s}" + "".join(f"{self.percent_change[f'{member}_{c}']:+11.1f}%"
                                                        for c in ("x", "y", "theta")))
        return "\n".join(lines)


def compare(reference: Response, changed: Response, reference_label: str = "reference",
            changed_label: str = "changed") -> Comparison:
    """Compare the acceleration statistics of two responses.

    Parameters
    ----------
    reference, changed : Response
        The run to compare against, and the changed run.
    reference_label, changed_label : str
        How the tables name them.
    """
    return Comparison(std_table(reference), std_table(changed), reference_label, changed_label)


def _effect(pair, operating, scenario, duration, reference: dict, changed: dict, labels) -> Comparison:
    """Run ``scenario`` with the ``reference`` and the ``changed`` flags (same seed) and compare."""
    from .simulate import simulate
    sc = scenario or Scenario()
    a, b = (simulate(pair, operating, replace(sc, **flags), duration=duration) for flags in (reference, changed))
    return compare(a, b, *labels)


def random_error_effect(pair: GearPair, operating: Operating, scenario: Scenario | None = None,
                        duration: float = 0.5) -> Comparison:
    """Seeds' Table 3: random transmission error on versus off, friction constant in both.

    Parameters
    ----------
    pair, operating : GearPair, Operating
    scenario : Scenario, optional
        Everything else, and the seed both runs share; ``Scenario()`` by default.
    duration : float
        Recorded length of each run, s.
    """
    return _effect(pair, operating, scenario, duration, dict(random_error=False, random_friction=False),
                   dict(random_error=True, random_friction=False), ("without random error", "with random error"))


def random_friction_effect(pair: GearPair, operating: Operating, scenario: Scenario | None = None,
                           duration: float = 0.5) -> Comparison:
    """Seeds' Table 5: random friction parameters versus constant ones, random error on in both.

    Parameters
    ----------
    pair, operating : GearPair, Operating
    scenario : Scenario, optional
        Everything else, and the seed both runs share; ``Scenario()`` by default.
    duration : float
        Recorded length of each run, s.
    """
    return _effect(pair, operating, scenario, duration, dict(random_error=True, random_friction=False),
                   dict(random_error=True, random_friction=True),
                   ("constant friction parameters", "random friction parameters"))
