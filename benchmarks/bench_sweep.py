"""Sweep throughput on local processes and on a Dask LocalCluster (points of 0.5 s).

Run: ``.venv/bin/python benchmarks/bench_sweep.py``. A speed sweep of the seed pair (40 speeds,
0.5 s each, random error on) on 1 and 2 local processes and on a 2-worker LocalCluster; prints
points per second, the scaling efficiency of 2 processes over 1, and Dask's overhead per task
(from a sweep of trivially short runs). Checks that the three give identical results.
"""

from __future__ import annotations

import time

import numpy as np
from distributed import Client, LocalCluster

from gearlab import Scenario, presets, warmup
from gearlab.sweep import speed_sweep, speed_sweeps_both_ways

PAIR = presets.study_pair()
SPEEDS = np.linspace(1000.0, 8000.0, 40)
SC = Scenario(random_error=True, seed=1)


def timed(**kwargs):
    t0 = time.perf_counter()
    s = speed_sweep(PAIR, 2340.7, SPEEDS, SC, duration=kwargs.pop("duration", 0.5), **kwargs)
    return time.perf_counter() - t0, s


def main():
    warmup()
    t1, s1 = timed(workers=1)
    t2, s2 = timed(workers=2)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        timed(scheduler=client, duration=0.001)                  # workers import gearlab, load numba
        td, sd = timed(scheduler=client)
        tiny_dask, _ = timed(scheduler=client, duration=0.001)
    tiny_local, _ = timed(workers=1, duration=0.001)
    n = len(SPEEDS)
    print(f"speed sweep, {n} points of 0.5 s (seed pair, random error):")
    print(f"  1 local process   {t1:6.2f} s  {n / t1:6.1f} points/s")
    print(f"  2 local processes {t2:6.2f} s  {n / t2:6.1f} points/s  scaling efficiency {t1 / (2 * t2):.0%}")
    print(f"  2-worker Dask LocalCluster {td:6.2f} s  {n / td:6.1f} points/s  ({t1 / (2 * td):.0%} of ideal)")
    print(f"  Dask overhead per task ≈ {(tiny_dask * 2 - tiny_local) / n * 1e3:.1f} ms "
          f"(2-worker cluster on 1 ms runs: {tiny_dask:.2f} s; in process: {tiny_local:.2f} s)")
    same = all(np.array_equal(a.rms_dte, s1.rms_dte) and np.array_equal(a.acceleration_std, s1.acceleration_std)
               for a in (s2, sd))
    print(f"  results identical across executors: {same}")

    # a continued sweep up and down through the softening resonance (deterministic, teeth may separate)
    speeds = np.linspace(4000.0, 7000.0, 61)
    t0 = time.perf_counter()
    up, down = (speed_sweep(PAIR, 2340.7, speeds, duration=0.05, direction=d) for d in ("up", "down"))
    t_serial = time.perf_counter() - t0
    t0 = time.perf_counter()
    up2, down2 = speed_sweeps_both_ways(PAIR, 2340.7, speeds, duration=0.05)
    t_both = time.perf_counter() - t0
    band = speeds[np.abs(up.rms_dte / down.rms_dte - 1) > 0.2]
    print(f"61-point sweep up and down, 4000-7000 rpm, 0.05 s per point: {t_both:.2f} s on 2 processes "
          f"({t_serial:.2f} s one after the other, ratio {t_serial / t_both:.2f}); identical: "
          f"{np.array_equal(up.rms_dte, up2.rms_dte) and np.array_equal(down.rms_dte, down2.rms_dte)}; "
          f"up and down differ by > 20 % in RMS DTE at {band.min():.0f}-{band.max():.0f} rpm")


if __name__ == "__main__":
    main()
