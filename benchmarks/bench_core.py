"""Speed of the RK4 kernel against scipy's solve_ivp (DOP853) on the deterministic seed-pair case.

Run: ``make bench`` (or ``.venv/bin/python benchmarks/bench_core.py``). Prints

* the kernel's throughput at the automatic step (steps/s, wall time per simulated second);
* the error of the kernel and of solve_ivp against a fine-step reference, and their wall
  times, with the speed ratio at matched accuracy;
* the first-call time of a fresh process with a cold and with a warm numba cache.

Both integrators see the same equations and both restart exactly at the contact changes, so
each integrates smooth pieces only. solve_ivp is run twice over: calling the numba-compiled
right-hand side (scipy's best case) and calling the very same function uncompiled
(``rhs.py_func``, what a scipy-only implementation of these equations costs). The
error is the largest deviation of the six displacements, sampled at every mesh-period
start, relative to their largest magnitude.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

import gearlab
from gearlab import _kernels as K
from gearlab.excitation import tooth_table
from gearlab.model import kernel_parameters, mesh_table, static_state

PAIR, OP = gearlab.presets.study_pair(), gearlab.presets.study_operating()
SCEN = gearlab.Scenario(tooth_separation=False)   # friction and harmonic TE on; smooth between contact changes
T_M = 1.0 / PAIR.mesh_frequency(OP)
PERIODS = 110                                      # 0.1 s of response for the accuracy comparison


def best_of(fn, repeat=5):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def kernel_states(n_per_mesh):
    r = gearlab.simulate(PAIR, OP, SCEN, duration=PERIODS * T_M, dt=T_M / n_per_mesh, transient=0.0)
    return r.displacement.array[::n_per_mesh][: PERIODS + 1]


def ivp_states(rtol, rhs=K.rhs, periods=PERIODS):
    table = mesh_table(PAIR)
    k_mean = float(np.mean(table.stiffness(np.linspace(0, 1, 2000, endpoint=False))))
    P = kernel_parameters(PAIR, OP, SCEN, k_mean)
    y = static_state(PAIR, OP, SCEN, float(table.stiffness(0.0)[0]))
    ext = np.zeros((0, 3))
    teeth = tooth_table(PAIR, SCEN)
    work = np.empty((2, table.coefficients.shape[1]))
    dy = np.empty(12)
    out = [y[:6].copy()]
    scale = np.abs(y[:6]).max()
    atol = np.r_[np.full(6, rtol * scale), np.full(6, rtol * scale * 2 * math.pi * 4000)]
    bp = table.breakpoints
    nfev = 0
    for k in range(periods):
        for piece in range(len(bp) - 1):
            def f(t, yy, piece=piece, k=k):
                rhs(t, yy, dy, P, bp, table.coefficients, table.signs, piece, float(k), ext, 0.0, 1.0,
                    teeth, work)
                return dy.copy()
            sol = solve_ivp(f, ((k + bp[piece]) * T_M, (k + bp[piece + 1]) * T_M), y,
                            method="DOP853", rtol=rtol, atol=atol)
            y, nfev = sol.y[:, -1], nfev + sol.nfev
        out.append(y[:6].copy())
    return np.array(out), nfev


def error(states, ref):
    return float(np.max(np.abs(states - ref)) / np.abs(ref).max())


def first_call(cache_dir):
    code = ("import time; t0 = time.perf_counter(); import gearlab; gearlab.warmup(); "
            "print(time.perf_counter() - t0)")
    env = {**os.environ, "NUMBA_CACHE_DIR": cache_dir}
    return float(subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                                text=True, check=True).stdout.strip())


def main():
    gearlab.warmup()
    print("gearlab core benchmark: seed pair, 2000 rpm, deterministic TE and friction")

    # throughput at the automatic step
    wall, r = best_of(lambda: gearlab.simulate(PAIR, OP, duration=1.0))
    steps = round((1.0 + r.transient) / r.dt)
    print(f"\nautomatic step dt = {r.dt:.4g} s ({T_M / r.dt:.0f} steps per mesh period)")
    print(f"  simulate(duration=1 s): {wall * 1e3:.1f} ms wall (best of 5), "
          f"{steps / wall / 1e6:.2f} M steps/s incl. the {r.transient * 1e3:.1f} ms transient")

    # the cost of locating contact loss: the same run and step, the teeth allowed to separate
    # (about 60 % of the time apart at 5400 rpm, past the jump) or held in contact
    fast = gearlab.Operating(5400.0, OP.torque)
    walls = {}
    for separation in (False, True):
        sc = gearlab.Scenario(tooth_separation=separation)
        walls[separation], rs = best_of(lambda sc=sc: gearlab.simulate(PAIR, fast, sc, duration=1.0, dt=r.dt))
    print(f"\nevent location, 5400 rpm, 1 s at dt = {r.dt:.4g} s ({np.mean(rs.mesh_force == 0):.0%} of the time apart): "
          f"{walls[True] * 1e3:.1f} ms with separation, {walls[False] * 1e3:.1f} ms in contact: "
          f"ratio {walls[True] / walls[False]:.2f}")

    # accuracy against a fine reference
    ref = kernel_states(2560)
    n_auto = round(T_M / r.dt)
    print(f"\naccuracy over {PERIODS} mesh periods against RK4 at 2560 steps per mesh period:")
    print(f"  {'integrator':34s} {'error':>9s} {'wall':>9s} {'per sim. s':>11s}")
    rows = {}
    for n in sorted({n_auto, 90, 180}):
        w, st = best_of(lambda n=n: kernel_states(n), 3)
        rows[f"RK4 kernel, {n} steps/mesh"] = (error(st, ref), w)
    ivp_states(1e-6, periods=1)                       # compile the Python-call dispatch of rhs
    for rtol in (1e-4, 1e-5, 1e-6, 1e-8, 1e-10):
        w, (st, nfev) = best_of(lambda rtol=rtol: ivp_states(rtol), 1)
        rows[f"solve_ivp DOP853 rtol={rtol:g}"] = (error(st, ref), w)
    few = 10                                          # the interpreted RHS is slow: 10 periods, scaled
    w, (st, _) = best_of(lambda: ivp_states(1e-5, K.rhs.py_func, few), 1)
    rows["solve_ivp DOP853 rtol=1e-05, py RHS"] = (error(st, ref[: few + 1]), w * PERIODS / few)
    for name, (e, w) in rows.items():
        print(f"  {name:34s} {e:9.2e} {w * 1e3:8.1f} ms {w / (PERIODS * T_M):9.3f} s")
    # matched accuracy: the cheapest solve_ivp run at least as accurate as the automatic kernel
    e_auto, w_auto = rows[f"RK4 kernel, {n_auto} steps/mesh"]
    for label, py in (("compiled RHS", False), ("interpreted RHS", True)):
        ivp = [(w, name) for name, (e, w) in rows.items()
               if name.startswith("solve_ivp") and name.endswith("py RHS") == py and e <= e_auto]
        if ivp:
            w_ivp, name = min(ivp)
            print(f"speed ratio at matched accuracy (error <= {e_auto:.1e}), {label}: "
                  f"{name} / RK4 kernel = {w_ivp / w_auto:.0f}x")
        else:
            print(f"no solve_ivp run with the {label} reached the kernel's accuracy")

    with tempfile.TemporaryDirectory() as cache:
        cold = first_call(cache)
        warm = first_call(cache)
    print(f"\nfirst call in a fresh process (import + warm-up run): cold numba cache {cold:.2f} s, "
          f"warm cache {warm:.2f} s")


if __name__ == "__main__":
    main()
