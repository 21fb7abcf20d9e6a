"""Monte Carlo ensembles: many realisations, each statistic with a 95 % confidence interval.

Realisation i runs with ``Scenario.seed`` replaced by the i-th seed spawned from the
scenario's own seed (``numpy.random.SeedSequence.spawn``), so the ensemble is reproducible
and its members independent, whichever process runs them. Only the six acceleration
standard deviations of each realisation are kept.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from typing import Callable, Sequence

import numpy as np

from ._plotting import Plottable
from .model import COORDINATES
from .parallel import progress_bar, run_jobs
from .params import GearPair, Operating, Scenario

__all__ = ["Estimate", "MonteCarloResult", "spawn_seeds", "monte_carlo"]


def spawn_seeds(seed: int, n: int) -> list[int]:
    """``n`` independent integer seeds spawned from ``seed``."""
    return [int(s.generate_state(1, np.uint64)[0] >> np.uint64(1))
            for s in np.random.SeedSequence(seed).spawn(n)]


@dataclass(frozen=True)
class Estimate:
    """Mean of an ensemble statistic with its 95 % confidence interval (Student t)."""

    mean: float
    low: float
    high: float

    def __str__(self) -> str:
        return f"{self.mean:.4g} [{self.low:.4g}, {self.high:.4g}]"


def _estimate(samples: np.ndarray) -> Estimate:
    m = float(np.mean(samples))
    if len(samples) < 2:
        return Estimate(m, float("nan"), float("nan"))
    from scipy import stats

    half = stats.t.ppf(0.975, len(samples) - 1) * np.std(samples, ddof=1) / np.sqrt(len(samples))
    return Estimate(m, m - half, m + half)


@dataclass(frozen=True)
class MonteCarloResult(Plottable):
    """Acceleration standard deviations of every realisation of every scenario.

    Attributes
    ----------
    samples : ndarray, shape (n_scenarios, n, 6)
        m/s² (rad/s² for rotations), in :data:`gearlab.model.COORDINATES` order.
    scenarios : tuple of Scenario
    seeds : tuple of int
        The spawned seed of each realisation.
    """

    samples: np.ndarray
    scenarios: tuple
    seeds: tuple

    _views = "monte_carlo_views"

    def std(self, coordinate: str, scenario: int = 0) -> Estimate:
        """Ensemble mean of the acceleration std of ``coordinate``, with its 95 % interval."""
        return _estimate(self.samples[scenario, :, COORDINATES.index(coordinate)])

    def percent_change(self, coordinate: str, reference: int = 0, changed: int = 1) -> Estimate:
        """Mean percentage change of the std from scenario ``reference`` to ``changed``.

        The realisations are paired (the same seed in both), so the interval reflects the
        spread of the change itself.
        """
        i = COORDINATES.index(coordinate)
        return _estimate(100 * (self.samples[changed, :, i] / self.samples[reference, :, i] - 1))


#: the most realisations per job: enough that the cost of shipping a job (to a process or a
#: Dask worker) is small beside it, few enough that progress moves and the load stays balanced
CHUNK = 10


def _chunk(args):
    """The acceleration stds of a run of realisations, shape (realisations, scenarios, coordinates):
    each over its run's time, as ``simulate(...).acceleration_std``, without its samples."""
    from .simulate import acceleration_std

    pair, operating, scenarios, seeds, duration = args
    return [[acceleration_std(pair, operating, replace(sc, seed=seed), duration) for sc in scenarios]
            for seed in seeds]


def monte_carlo(pair: GearPair, operating: Operating, scenarios: Scenario | Sequence[Scenario],
                n: int = 100, duration: float = 0.5, *, workers: int | None = None,
                progress: bool | Callable[[int, int], None] = False,
                scheduler: str | object | None = None) -> MonteCarloResult:
    """Run ``n`` realisations of each scenario (paired: realisation i uses the same seed in all).

    Parameters
    ----------
    pair, operating : GearPair, Operating
    scenarios : Scenario or sequence of Scenario
        One scenario, or several to compare (e.g. without and with random error).
    n : int
        Realisations, at least 2.
    duration : float
        Recorded length of each run, s.
    workers : int, optional
        Processes; all cores by default; 1 runs in this process.
    progress : bool or callable
        ``True`` draws a text bar on stderr; a callable receives ``(done, total)``.
    scheduler : None, "local", str or distributed.Client
        Run on a Dask cluster instead of local processes (see :mod:`gearlab.parallel`);
        the results are the same.

    Returns
    -------
    MonteCarloResult

    Examples
    --------
    >>> from gearlab import presets, Scenario
    >>> mc = monte_carlo(presets.study_pair(), presets.study_operating(),
    ...                  [Scenario(), Scenario(random_error=True)], n=4, duration=0.02, workers=1)
    >>> mc.percent_change("pinion_y").mean > 0
    True
    """
    scenarios = (scenarios,) if isinstance(scenarios, Scenario) else tuple(scenarios)
    if not scenarios or not all(isinstance(s, Scenario) for s in scenarios):
        raise TypeError("monte_carlo scenarios must be a gearlab.Scenario or a sequence of them")
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 2 <= n <= 10**6:
        raise ValueError(f"monte_carlo n = {n!r} is out of range: must be an integer in [2, 1e6]")
    seeds = spawn_seeds(scenarios[0].seed, n)
    # in this process one at a time; elsewhere up to CHUNK, at least four jobs per worker
    size = 1 if workers == 1 else max(1, min(CHUNK, n // (4 * (workers or os.cpu_count() or 1))))
    starts = range(0, n, size)
    jobs = [(pair, operating, scenarios, seeds[i:i + size], duration) for i in starts]
    report = progress_bar(n, what="realisations") if progress is True else progress or None
    out = np.empty((len(scenarios), n, len(COORDINATES)))
    for k, rows in run_jobs(_chunk, jobs, workers, report and (lambda done, _: report(min(n, done * size), n)),
                            scheduler=scheduler):
        out[:, starts[k]:starts[k] + len(rows)] = np.swapaxes(rows, 0, 1)
    return MonteCarloResult(samples=out, scenarios=scenarios, seeds=tuple(seeds))
