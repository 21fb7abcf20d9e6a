"""Cost of randomness, and Monte Carlo parallel speed-up.

Run: ``.venv/bin/python benchmarks/bench_random.py``. Prints the wall time of a 0.5 s run
of the seed pair for each noise model, and for seed 002's tooth-pair model with waviness,
against the deterministic single-mesh run (target: at most 1.5x), a Monte Carlo of 200 realisations
of 0.5 s on one and on two processes (target speed-up >= 1.7x on 2 cores), and one of 1000
realisations of 1 s on 2 cores (target <= 15 s) on local processes, on a Dask cluster started
before (as a lab's would be) and on the embedded one, whose start is counted.
"""

from __future__ import annotations

import time
import warnings

import dask
import numpy as np

import gearlab
from gearlab import Scenario

PAIR, OP = gearlab.presets.study_pair(), gearlab.presets.study_operating()


def best_of(fn, repeat=5):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main():
    gearlab.warmup()
    print("cost of a 0.5 s run of the seed pair (best of 5)")
    base = best_of(lambda: gearlab.simulate(PAIR, OP, duration=0.5))
    print(f"  {'deterministic':44s} {base * 1e3:7.1f} ms   1.00x")
    for label, sc in (("random error, band-limited", Scenario(random_error=True)),
                      ("random error + friction, band-limited", Scenario(random_error=True, random_friction=True)),
                      ("random error + friction, per step", Scenario(random_error=True, random_friction=True,
                                                                      noise_model="step")),
                      ("random error (per tooth) + friction", Scenario(random_error=True, random_friction=True,
                                                                        noise_model="per-tooth")),
                      ("tooth-pair model, smooth flanks", Scenario(mesh_model="tooth-pair")),
                      ("tooth-pair, random waviness, tanh friction", Scenario(
                          mesh_model="tooth-pair", waviness="random", sliding_velocity_scale=0.5))):
        w = best_of(lambda sc=sc: gearlab.simulate(PAIR, OP, sc, duration=0.5))
        print(f"  {label:44s} {w * 1e3:7.1f} ms   {w / base:.2f}x")

    sc = Scenario(random_error=True, random_friction=True)
    print("\nMonte Carlo: 200 realisations of 0.5 s (random error + friction)")
    times = {}
    for workers in (1, 2):
        t0 = time.perf_counter()
        mc = gearlab.monte_carlo(PAIR, OP, sc, n=200, duration=0.5, workers=workers)
        times[workers] = time.perf_counter() - t0
        print(f"  {workers} process{'es' if workers > 1 else '  '}: {times[workers]:6.2f} s "
              f"({times[workers] / 200 * 1e3:.1f} ms per realisation)")
    print(f"  parallel speed-up on 2 cores: {times[1] / times[2]:.2f}x")
    print(f"  pinion y acceleration std: {mc.std('pinion_y')} m/s² (mean [95 % CI])")

    print("\none realisation of 1 s (random error + friction), this release against the previous path")
    now = best_of(lambda: gearlab.simulate(PAIR, OP, sc, duration=1.0))
    before = best_of(lambda: gearlab.simulate(PAIR, OP, sc, duration=1.0, tabulate=False, transient=0.0927))
    print(f"  periodic start, tabulated kernel: {now * 1e3:6.1f} ms; full transient, reference kernel: "
          f"{before * 1e3:6.1f} ms; ratio {before / now:.2f}x")

    print("\nMonte Carlo: 1000 realisations of 1 s (random error + friction) on 2 cores (target <= 15 s)")
    from distributed import Client, LocalCluster

    t0 = time.perf_counter()
    with dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}):
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster)
    client.run(gearlab.warmup)
    warnings.filterwarnings("ignore", "Port .* is already in use")         # the embedded one's, below
    print(f"  (a Dask cluster of 2 workers started, gearlab loaded in them: {time.perf_counter() - t0:.2f} s)")
    results = {}
    for label, kw in (("local processes", {}), ("Dask, started before", {"scheduler": client}),
                      ("Dask, embedded (its start counted)", {"scheduler": "local"})):
        t0 = time.perf_counter()
        results[label] = gearlab.monte_carlo(PAIR, OP, sc, n=1000, duration=1.0, workers=2, **kw)
        print(f"  {label:36s}: {time.perf_counter() - t0:6.2f} s")
    client.close()
    cluster.close()
    local, *others = results.values()
    print(f"  the same numbers on all: {all(np.array_equal(local.samples, o.samples) for o in others)}; "
          f"pinion y acceleration std {local.std('pinion_y')} m/s²")


if __name__ == "__main__":
    main()
