"""Monte Carlo ensembles against the bare kernel, and the cost of randomness, in one process.

Run: ``.venv/bin/python benchmarks/bench_random.py [n [repeat]]`` (1000 and 3 by default). Prints

* the cost of a 0.5 s run of the seed pair for each noise model, and for seed 002's tooth-pair
  model with waviness, against the deterministic single-mesh run;
* ``monte_carlo(study pair, Scenario(random_error=True, random_friction=True), n, duration=1.0,
  workers=2)`` on local processes, ``repeat`` times, each beside the *bare-kernel estimate*: n
  times the minimal RK4 of one second (:func:`bench_kernel.minimal_rk4`) over two cores, timed
  just before and just after it in two worker processes at once (so that it meets the machine as the ensemble's
  workers do: on a shared machine a single thread's time would not, its session's two processes
  sharing one autogroup's weight). Target: 1000 in <= 5 s where the estimate is 1.7 s, i.e. a
  ratio <= 2.9. The pool's forkserver starts (and loads gearlab) once per process: its start is
  printed apart;
* each realisation against a bare second timed just before it in the same worker, both workers
  busy (the ensemble's ratio freed of the load's drift over the minute it takes);
* the same ensemble on a Dask cluster started before (as a lab's would be), and that the numbers
  are the same on both.
"""

from __future__ import annotations

import statistics
import sys
import time

import dask
import numpy as np

import gearlab
from bench_kernel import best_of, kernel_arguments, minimal_rk4   # (this directory is on a script's path)
from gearlab import Scenario
from gearlab.montecarlo import spawn_seeds
from gearlab.parallel import run_jobs

PAIR, OP = gearlab.presets.study_pair(), gearlab.presets.study_operating()
ENSEMBLE = Scenario(random_error=True, random_friction=True)


def bare_second():
    """A callable running the minimal RK4 over one second of the study pair at the automatic step."""
    dt = gearlab.simulate(PAIR, OP, duration=1e-3).dt
    n_steps = round(1.0 / dt)
    k_lo, k_hi = gearlab.mesh_table(PAIR).extremes
    y0, P, *_ = kernel_arguments(PAIR, Scenario(tooth_separation=False), dt, n_steps)
    out = np.empty((n_steps, 12))
    minimal_rk4(y0, dt, 10, P, k_hi, k_lo, PAIR.contact_ratio, out)
    return lambda: minimal_rk4(y0, dt, n_steps, P, k_hi, k_lo, PAIR.contact_ratio, out)


def bare_job(k):
    """In a worker: the wall time of one second of the minimal RK4, median of k after a first call, s."""
    bare = bare_second()
    bare()
    return statistics.median(best_of(bare, 1) for _ in range(k))


def paired_job(seeds):
    """In a worker: each realisation's time over that of a bare second timed just before it in the
    same process, one ratio per seed (what the ensemble's ratio is, freed of the load's drift)."""
    from dataclasses import replace
    from gearlab.simulate import acceleration_std

    bare = bare_second()
    ratios = []
    for seed in seeds:
        t0 = time.perf_counter()
        bare()
        t1 = time.perf_counter()
        acceleration_std(PAIR, OP, replace(ENSEMBLE, seed=seed), 1.0)
        ratios.append((time.perf_counter() - t1) / (t1 - t0))
    return ratios


def randomness_cost():
    print("cost of a 0.5 s run of the seed pair (best of 5)")
    base = best_of(lambda: gearlab.simulate(PAIR, OP, duration=0.5))
    print(f"  {'deterministic':44s} {base * 1e3:7.1f} ms   1.00x")
    for label, sc in (("random error, band-limited", Scenario(random_error=True)),
                      ("random error + friction, band-limited", ENSEMBLE),
                      ("random error + friction, per step", Scenario(random_error=True, random_friction=True,
                                                                      noise_model="step")),
                      ("random error (per tooth) + friction", Scenario(random_error=True, random_friction=True,
                                                                        noise_model="per-tooth")),
                      ("tooth-pair model, smooth flanks", Scenario(mesh_model="tooth-pair")),
                      ("tooth-pair, random waviness, tanh friction", Scenario(
                          mesh_model="tooth-pair", waviness="random", sliding_velocity_scale=0.5))):
        w = best_of(lambda sc=sc: gearlab.simulate(PAIR, OP, sc, duration=0.5))
        print(f"  {label:44s} {w * 1e3:7.1f} ms   {w / base:.2f}x")


def estimate(n):
    """The bare-kernel estimate of n realisations on two cores, s."""
    return n * statistics.median(t for _, t in run_jobs(bare_job, [5, 5], workers=2)) / 2


def ensemble(n, **kw):
    """Wall time of the ensemble and the bare-kernel estimate, the mean of those taken just before
    and just after it (a shared machine's load drifts over the minute an ensemble takes), s."""
    before = estimate(n)
    t0 = time.perf_counter()
    result = gearlab.monte_carlo(PAIR, OP, ENSEMBLE, n=n, duration=1.0, workers=2, **kw)
    wall = time.perf_counter() - t0
    return wall, (before + estimate(n)) / 2, result


def main(n=1000, repeat=3):
    gearlab.warmup()
    randomness_cost()
    t0 = time.perf_counter()
    gearlab.monte_carlo(PAIR, OP, ENSEMBLE, n=4, duration=0.01, workers=2)
    print(f"\nthe pool's forkserver started, gearlab loaded in it, and a tiny ensemble: {time.perf_counter() - t0:.2f} s")
    print(f"Monte Carlo: {n} realisations of 1 s (random error + friction) on 2 local processes")
    walls, ratios = [], []
    for _ in range(repeat):
        wall, estimate, local = ensemble(n)
        walls.append(wall)
        ratios.append(wall / estimate)
        print(f"  {wall:6.2f} s, bare-kernel estimate {estimate:5.2f} s: {ratios[-1]:.2f}x", flush=True)
    print(f"  median {statistics.median(walls):.2f} s, {statistics.median(ratios):.2f}x the bare-kernel estimate "
          f"(target <= 2.9x); pinion y acceleration std {local.std('pinion_y')} m/s²")
    seeds = spawn_seeds(1, 60)
    paired = [r for _, rs in run_jobs(paired_job, [seeds[:30], seeds[30:]], workers=2) for r in rs]
    print(f"  a realisation against a bare second timed just before it in the same worker, both workers busy: "
          f"median {statistics.median(paired):.2f}x over {len(paired)}", flush=True)

    from distributed import Client, LocalCluster

    with dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}):
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster)
    client.run(gearlab.warmup)
    wall, estimate, on_dask = ensemble(n, scheduler=client)
    print(f"  Dask, a cluster of 2 started before: {wall:6.2f} s, {wall / estimate:.2f}x the bare-kernel estimate; "
          f"the same numbers as on local processes: {np.array_equal(local.samples, on_dask.samples)}", flush=True)
    client.close()
    cluster.close()


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
