"""Speed sweeps: the classic plot of gear dynamics, response against mesh frequency.

The RMS dynamic transmission error (about its mean) and the acceleration standard deviations
of one run per speed; resonance shows where the mesh frequency (or a harmonic of it) meets a
natural frequency, and the time-varying stiffness adds parametric peaks.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from ._plotting import Plottable
from .model import COORDINATES
from .parallel import run_jobs
from .params import GearPair, Operating, Scenario

__all__ = ["SpeedSweep", "speed_sweep"]


@dataclass(frozen=True)
class SpeedSweep(Plottable):
    """One row per speed.

    Attributes
    ----------
    speed_rpm, mesh_frequency : ndarray
        rpm, Hz.
    rms_dte : ndarray
        RMS of the DTE about its mean, m.
    acceleration_std : ndarray, shape (n, 6)
        m/s² (rad/s² for rotations), in :data:`gearlab.model.COORDINATES` order.
    """

    speed_rpm: np.ndarray
    mesh_frequency: np.ndarray
    rms_dte: np.ndarray
    acceleration_std: np.ndarray

    def peak(self) -> tuple[float, float]:
        """(mesh frequency in Hz, speed in rpm) of the largest RMS DTE."""
        i = int(np.argmax(self.rms_dte))
        return float(self.mesh_frequency[i]), float(self.speed_rpm[i])

    def rows(self) -> list[dict]:
        """The sweep as a list of plain dicts (for CSV or JSON)."""
        return [{"speed_rpm": float(s), "mesh_frequency_Hz": float(f), "rms_dte_m": float(d),
                 **{f"{c}_acc_std": float(a) for c, a in zip(COORDINATES, row)}}
                for s, f, d, row in zip(self.speed_rpm, self.mesh_frequency, self.rms_dte, self.acceleration_std)]


def _point(args):
    from .simulate import simulate
    pair, operating, scenario, duration = args
    r = simulate(pair, operating, scenario, duration=duration)
    return float(np.std(r.dte)), [float(np.std(r.acceleration[c])) for c in COORDINATES]


def _read_checkpoint(path, speeds) -> dict:
    """Finished points of an interrupted sweep with the same speeds: {index: result}."""
    done = {}
    if path is None or not os.path.exists(path):
        return done
    with open(path) as fh:
        for line in fh:
            try:
                row = json.loads(line)
            except json.JSONDecodeError:          # a line cut short by the interruption
                continue
            i = row["index"]
            if i < len(speeds) and row["speed_rpm"] == float(speeds[i]):
                done[i] = (row["rms_dte"], row["acceleration_std"])
    return done


def speed_sweep(pair: GearPair, torque: float, speeds_rpm: Sequence[float], scenario: Scenario | None = None,
                duration: float = 0.05, *, workers: int | None = None,
                progress: bool | Callable[[int, int], None] = False, scheduler: object = None,
                checkpoint: str | os.PathLike | None = None) -> SpeedSweep:
    """Run one simulation per pinion speed (rpm) at ``torque`` (N·m), on all cores by default.

    Parameters
    ----------
    pair : GearPair
    torque : float
        Pinion torque, N·m.
    speeds_rpm : sequence of float
        Pinion speeds, rpm.
    scenario : Scenario, optional
        The randomness and options of every point (default: ``Scenario()``).
    duration : float
        Recorded length of each run, s.
    workers : int, optional
        Processes (all cores by default).
    progress : bool or callable
        Show a progress bar, or call ``progress(done, total)``.
    scheduler : None, "local", str or distributed.Client
        Run on Dask instead (see :mod:`gearlab.parallel`).
    checkpoint : str or path-like, optional
        A file to which every finished point is appended as it arrives; a sweep started
        again with the same file runs only the points it does not hold yet.

    Examples
    --------
    >>> from gearlab import presets
    >>> s = speed_sweep(presets.study_pair(), 2340.7, [1000, 2000], duration=0.01, workers=1)
    >>> s.mesh_frequency.tolist()
    [550.0, 1100.0]
    """
    speeds = np.asarray(speeds_rpm, dtype=float)
    if speeds.ndim != 1 or len(speeds) == 0:
        raise ValueError("speed_sweep speeds_rpm must be a non-empty sequence of speeds (rpm)")
    scenario = Scenario() if scenario is None else scenario
    jobs = [(pair, Operating(float(s), torque), scenario, duration) for s in speeds]
    results = _read_checkpoint(checkpoint, speeds)
    log = open(checkpoint, "a") if checkpoint is not None else None
    try:
        for i, result in run_jobs(_point, jobs, workers, progress, scheduler=scheduler, skip=results):
            results[i] = result
            if log is not None:
                log.write(json.dumps({"index": i, "speed_rpm": float(speeds[i]), "rms_dte": result[0],
                                      "acceleration_std": result[1]}) + "\n")
                log.flush()
                os.fsync(log.fileno())
    finally:
        if log is not None:
            log.close()
    return SpeedSweep(speed_rpm=speeds, mesh_frequency=speeds * pair.pinion.teeth / 60,
                      rms_dte=np.array([results[i][0] for i in range(len(speeds))]),
                      acceleration_std=np.array([results[i][1] for i in range(len(speeds))]))
