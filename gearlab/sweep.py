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

__all__ = ["SpeedSweep", "speed_sweep", "speed_sweeps_both_ways", "DIRECTIONS"]


#: how the points of a sweep start: each afresh, or each from the previous speed's final state
DIRECTIONS = ("independent", "up", "down")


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
    dynamic_factor : ndarray
        Largest mesh force over the static load T_p / r_bp, dimensionless.
    separated : ndarray
        Fraction of the time the teeth are out of contact (mesh force zero).
    direction : str
        ``"independent"`` (each point from rest), ``"up"`` or ``"down"`` (each point from the
        previous speed's final state, in that order of speed: a softening resonance's jump
        and hysteresis show as the two directions differing).
    """

    speed_rpm: np.ndarray
    mesh_frequency: np.ndarray
    rms_dte: np.ndarray
    acceleration_std: np.ndarray
    dynamic_factor: np.ndarray
    separated: np.ndarray
    direction: str = "independent"

    _views = "speed_sweep"

    def peak(self) -> tuple[float, float]:
        """(mesh frequency in Hz, speed in rpm) of the largest RMS DTE."""
        i = int(np.argmax(self.rms_dte))
        return float(self.mesh_frequency[i]), float(self.speed_rpm[i])

    def rows(self) -> list[dict]:
        """The sweep as a list of plain dicts (for CSV or JSON)."""
        return [{"speed_rpm": float(s), "mesh_frequency_Hz": float(f), "rms_dte_m": float(d),
                 "dynamic_factor": float(k), "separated_fraction": float(p),
                 **{f"{c}_acc_std": float(a) for c, a in zip(COORDINATES, row)}, "direction": self.direction}
                for s, f, d, k, p, row in zip(self.speed_rpm, self.mesh_frequency, self.rms_dte,
                                              self.dynamic_factor, self.separated, self.acceleration_std)]


def _measures(r) -> tuple:
    return (float(np.std(r.dte)), [float(np.std(r.acceleration[c])) for c in COORDINATES], r.dynamic_factor,
            r.contact_fractions["separated"])


def _point(args):
    from .simulate import simulate
    pair, operating, scenario, duration = args
    return _measures(simulate(pair, operating, scenario, duration=duration))


def _fingerprint(pair, torque, speeds, scenario, duration) -> str:
    """What a checkpoint belongs to: every input of the sweep, and the gearlab version."""
    import dataclasses
    import hashlib

    from . import __version__
    inputs = {"pair": dataclasses.asdict(pair), "torque": float(torque), "speeds": [float(v) for v in speeds],
              "scenario": dataclasses.asdict(scenario), "duration": float(duration), "version": __version__}
    return hashlib.sha256(json.dumps(inputs, sort_keys=True).encode()).hexdigest()


def _read_checkpoint(path, speeds, fingerprint) -> dict:
    """Finished points of an interrupted sweep of the same inputs: {index: result}. A file written
    for other inputs (another torque, scenario, pair, speeds or version) is refused."""
    done = {}
    if path is None or not os.path.exists(path) or os.path.getsize(path) == 0:
        return done
    with open(path) as fh:
        lines = fh.read().splitlines()
    try:
        head = json.loads(lines[0])
    except (json.JSONDecodeError, IndexError):
        head = {}
    if head.get("fingerprint") != fingerprint:
        raise ValueError(f"checkpoint {os.fspath(path)!r} was written for another sweep (other pair, torque, "
                         "scenario, speeds, duration or gearlab version): remove it, or give another file")
    for line in lines[1:]:
        try:
            row = json.loads(line)
        except json.JSONDecodeError:          # a line cut short by the interruption
            continue
        i = row["index"]
        if i < len(speeds) and row["speed_rpm"] == float(speeds[i]):
            done[i] = (row["rms_dte"], row["acceleration_std"], row["dynamic_factor"], row["separated"])
    return done


def speed_sweep(pair: GearPair, torque: float, speeds_rpm: Sequence[float], scenario: Scenario | None = None,
                duration: float = 0.05, *, workers: int | None = None,
                progress: bool | Callable[[int, int], None] = False, scheduler: object = None,
                checkpoint: str | os.PathLike | None = None, direction: str = "independent") -> SpeedSweep:
    """Run one simulation per pinion speed (rpm) at ``torque`` (N·m), on all cores by default;
    or, with ``direction="up"`` or ``"down"``, one after another in that order of speed, each
    starting from the previous speed's final state (after its own settling), so that a
    softening resonance shows its jump and the up and down sweeps differ over a band.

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
        again with the same file runs only the points it does not hold yet (independent
        sweeps only: a continued sweep depends on its order).
    direction : str
        ``"independent"`` (default; in parallel), ``"up"`` or ``"down"`` (in this process, in
        order of increasing or decreasing speed, continuing each point from the last).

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
    if direction not in DIRECTIONS:
        raise ValueError(f"speed_sweep direction {direction!r} is not one of {', '.join(DIRECTIONS)}")
    if direction != "independent":
        if checkpoint is not None or scheduler is not None:
            raise ValueError("speed_sweep: a continued (up or down) sweep runs in order, in this process: "
                             "it takes no checkpoint or scheduler")
        return _continued(pair, torque, speeds, scenario, duration, direction, progress)
    jobs = [(pair, Operating(float(s), torque), scenario, duration) for s in speeds]
    fingerprint = _fingerprint(pair, torque, speeds, scenario, duration)
    results = _read_checkpoint(checkpoint, speeds, fingerprint)
    log = open(checkpoint, "a") if checkpoint is not None else None
    if log is not None:
        if log.tell() == 0:
            log.write(json.dumps({"fingerprint": fingerprint}) + "\n")
        else:
            with open(checkpoint, "rb") as fh:          # a line cut short must not swallow the next record
                fh.seek(-1, os.SEEK_END)
                if fh.read(1) != b"\n":
                    log.write("\n")
    try:
        for i, result in run_jobs(_point, jobs, workers, progress, scheduler=scheduler, skip=results):
            results[i] = result
            if log is not None:
                log.write(json.dumps({"index": i, "speed_rpm": float(speeds[i]), "rms_dte": result[0],
                                      "acceleration_std": result[1], "dynamic_factor": result[2],
                                      "separated": result[3]}) + "\n")
                log.flush()
                os.fsync(log.fileno())
    finally:
        if log is not None:
            log.close()
    return _sweep(pair, speeds, [results[i] for i in range(len(speeds))], direction)


def _sweep(pair, speeds, results, direction) -> SpeedSweep:
    rms, acc, factor, separated = (np.array(v) for v in zip(*results))
    return SpeedSweep(speed_rpm=speeds, mesh_frequency=speeds * pair.pinion.teeth / 60, rms_dte=rms,
                      acceleration_std=acc, dynamic_factor=factor, separated=separated, direction=direction)


def _direction(args) -> SpeedSweep:
    """One continued sweep (a job for :func:`gearlab.parallel.run_jobs`)."""
    return _continued(*args, progress=False)


def speed_sweeps_both_ways(pair: GearPair, torque: float, speeds_rpm: Sequence[float],
                           scenario: Scenario | None = None, duration: float = 0.05, *,
                           workers: int | None = None) -> tuple[SpeedSweep, SpeedSweep]:
    """The up and the down continued sweeps of :func:`speed_sweep`, run side by side on two
    processes; returns (up, down).

    Parameters
    ----------
    pair : GearPair
    torque : float
        Pinion torque, N·m.
    speeds_rpm : sequence of float
        Pinion speeds, rpm.
    scenario : Scenario, optional
        Default ``Scenario()``.
    duration : float
        Recorded length of each run, s.
    workers : int, optional
        Processes (at most two are used).
    """
    speeds = np.asarray(speeds_rpm, dtype=float)
    if speeds.ndim != 1 or len(speeds) == 0:
        raise ValueError("speed_sweeps_both_ways speeds_rpm must be a non-empty sequence of speeds (rpm)")
    scenario = Scenario() if scenario is None else scenario
    jobs = [(pair, torque, speeds, scenario, duration, d) for d in ("up", "down")]
    done = dict(run_jobs(_direction, jobs, min(2, workers or 2)))
    return done[0], done[1]


def _continued(pair, torque, speeds, scenario, duration, direction, progress) -> SpeedSweep:
    """An up or down sweep: in order, each point from the previous one's final state."""
    from .parallel import progress_bar
    from .simulate import simulate
    order = np.argsort(speeds, kind="stable")[:: 1 if direction == "up" else -1]
    report = progress_bar(len(speeds)) if progress is True else (progress or None)
    results, state = {}, None
    for done, i in enumerate(order, 1):
        r = simulate(pair, Operating(float(speeds[i]), torque), scenario, duration=duration, initial_state=state)
        state = r.final_state
        results[i] = _measures(r)
        if report:
            report(done, len(speeds))
    return _sweep(pair, speeds, [results[i] for i in range(len(speeds))], direction)
