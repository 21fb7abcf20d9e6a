"""Cost per RK4 step of the kernel against a minimal RK4 of the same model, in one process.

Run: ``make bench`` (or ``.venv/bin/python benchmarks/bench_kernel.py``). The baseline is the
smallest honest RK4 of the same six coordinates (bearings, mesh spring and damper, friction
with a fixed direction per contact zone, the rigid rotation removed): a rectangular mesh
stiffness, no sub-steps, no options, storing the state of every step as the kernel does. It is
compiled here, for this measurement only. Printed per case: ns per step of the kernel's
tabulated path, of its reference path (the mesh geometry worked out at every stage, as before
the tabulation), and their ratios to the baseline (targets: ≤ 3× with every option off, ≤ 5×
with all on). Then ``simulate`` of 1 s end to end (setup, tables, shooting, output) against the
baseline's second (target: ≤ 3×), and a dashboard-size 0.2 s run.
"""

from __future__ import annotations

import importlib
import math
import time

import numpy as np
from numba import njit

import gearlab
from gearlab import _kernels as K
from gearlab.excitation import random_excitation, tooth_table
from gearlab.model import kernel_parameters, mesh_table, static_state

simulate_module = importlib.import_module("gearlab.simulate")
run = simulate_module._run
PAIR, OP = gearlab.presets.study_pair(), gearlab.presets.study_operating()


def best_of(fn, repeat=5):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


@njit(cache=True, error_model="numpy")
def minimal_rk4(y0, dt, n_steps, P, k_hi, k_lo, eps, out_y):
    """The baseline: RK4 with a rectangular stiffness (k_hi in double contact), storing every step."""
    y = y0.copy()
    k1 = np.empty(12)
    k2 = np.empty(12)
    k3 = np.empty(12)
    k4 = np.empty(12)
    tmp = np.empty(12)
    for n in range(n_steps):
        t = n * dt
        for stage in range(4):
            if stage == 0:
                ts, src, kk = t, y, k1
            elif stage == 1:
                ts, kk = t + 0.5 * dt, k2
                for i in range(12):
                    tmp[i] = y[i] + 0.5 * dt * k1[i]
                src = tmp
            elif stage == 2:
                ts, kk = t + 0.5 * dt, k3
                for i in range(12):
                    tmp[i] = y[i] + 0.5 * dt * k2[i]
                src = tmp
            else:
                ts, kk = t + dt, k4
                for i in range(12):
                    tmp[i] = y[i] + dt * k3[i]
                src = tmp
            phase = ts * P[K.INV_T_MESH] % 1.0
            k = k_hi if phase < eps - 1.0 else k_lo
            q = src[1] - src[4] + P[K.RB_P] * src[2] - P[K.RB_G] * src[5]
            qd = src[7] - src[10] + P[K.RB_P] * src[8] - P[K.RB_G] * src[11]
            e = P[K.E_MEAN] + P[K.E_AMP] * math.sin(P[K.OMEGA_M] * ts + P[K.E_PHASE])
            force = k * (q + e) + P[K.C_MESH] * qd
            friction = (1.0 if phase < 0.5 else -1.0) * P[K.MU0] * force
            for i in range(6):
                kk[i] = src[i + 6]
            kk[6] = (-P[K.KX_P] * src[0] - P[K.CX_P] * src[6] + friction) * P[K.INV_M_P]
            kk[7] = (-P[K.KY_P] * src[1] - P[K.CY_P] * src[7] - force) * P[K.INV_M_P]
            kk[9] = (-P[K.KX_G] * src[3] - P[K.CX_G] * src[9] - friction) * P[K.INV_M_G]
            kk[10] = (-P[K.KY_G] * src[4] - P[K.CY_G] * src[10] + force) * P[K.INV_M_G]
            ap = (P[K.T_P] - P[K.RB_P] * force - friction * P[K.RHO_P0]) * P[K.INV_I_P]
            ag = (-P[K.T_G] + P[K.RB_G] * force + friction * P[K.RHO_G0]) * P[K.INV_I_G]
            arb = P[K.W_P] * ap + P[K.W_G] * ag
            kk[8] = ap - arb
            kk[11] = ag - arb * P[K.RB_P] / P[K.RB_G]
        for i in range(12):
            y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            out_y[n, i] = y[i]
    return y


RELIEVED = gearlab.design_tip_relief(PAIR, OP.torque)
CASES = {
    "every option off (single mesh, in contact, deterministic)": (PAIR, gearlab.Scenario(tooth_separation=False)),
    "the default (single mesh, teeth may separate)": (PAIR, gearlab.Scenario()),
    "random error and friction (the Monte Carlo case)":
        (PAIR, gearlab.Scenario(random_error=True, random_friction=True, seed=1)),
    # tooth pairs, separation, per-tooth errors, random friction, random waviness, tanh friction, tip relief
    "all on (seed 002's model with every option)":
        (RELIEVED, gearlab.Scenario(mesh_model="tooth-pair", random_error=True, noise_model="per-tooth",
                                    random_friction=True, waviness="random", sliding_velocity_scale=0.5, seed=1)),
}


def kernel_arguments(pair, scenario, dt, n_steps):
    table = mesh_table(pair)
    k_mean = float(np.mean(table.stiffness(np.linspace(0, 1, 2000, endpoint=False))))
    P = kernel_parameters(pair, OP, scenario, k_mean)
    y0 = static_state(pair, OP, scenario, float(table.stiffness(0.0)[0]))
    ext = random_excitation(pair, OP, scenario, table, dt, n_steps + 1)
    return y0, P, table, ext, tooth_table(pair, scenario)


def main():
    gearlab.warmup()
    dt = gearlab.simulate(PAIR, OP, duration=1e-3).dt
    n_steps = round(1.0 / dt)
    table = mesh_table(PAIR)
    k_lo, k_hi = table.extremes
    y0, P0, _, _, _ = kernel_arguments(PAIR, gearlab.Scenario(tooth_separation=False), dt, n_steps)
    out = np.empty((n_steps, 12))
    minimal_rk4(y0, dt, 10, P0, k_hi, k_lo, PAIR.contact_ratio, out)
    print(f"cost per RK4 step, seed pair at {OP.speed_rpm:g} rpm, dt = {dt:.4g} s, {n_steps} steps; each figure "
          "the best of 9, the baseline timed again beside every case")
    print(f"  {'case':58s} {'baseline':>9s} {'tabulated':>10s} {'ratio':>6s} {'reference':>10s} {'ratio':>6s}")

    def baseline():
        minimal_rk4(y0, dt, n_steps, P0, k_hi, k_lo, PAIR.contact_ratio, out)

    for label, (pair, scenario) in CASES.items():
        y, P, tab, ext, teeth = kernel_arguments(pair, scenario, dt, n_steps)
        args = (y, 0.0, dt, n_steps, 1, P, tab.breakpoints, tab.coefficients, tab.signs, ext, teeth)
        times = {"base": [], "fast": [], "ref": []}
        for _ in range(9):                    # interleaved, so that a slow moment of the machine hits all three
            for key, fn in (("base", baseline), ("fast", lambda: run(*args)),
                            ("ref", lambda: run(*args, tabulate=False))):
                t0 = time.perf_counter()
                fn()
                times[key].append(time.perf_counter() - t0)
        base, fast, ref = (min(times[k]) / n_steps for k in ("base", "fast", "ref"))
        print(f"  {label:58s} {base * 1e9:6.1f} ns {fast * 1e9:7.1f} ns {fast / base:5.1f}x "
              f"{ref * 1e9:7.1f} ns {ref / base:5.1f}x")
    end_to_end(baseline)


def end_to_end(baseline, repeat=7):
    """``simulate(study pair, study operating, duration=1.0)`` end to end against the minimal
    kernel over the same second, each timed beside a baseline run: the first run of a pair (its
    mesh table and analysis, the shooting), a new operating point of a known pair (the shooting:
    the torque moves by a milli-newton-metre each time), the same run again (everything kept), and
    a dashboard-size 0.2 s run at a new operating point (target: <= 3x for a new operating point)."""
    cases = {
        "1 s, first run of its pair": (1.0, True),
        "1 s, a new operating point": (1.0, False),
        "1 s, the same run again": (1.0, None),
        "0.2 s, a new operating point": (0.2, False),
    }
    print(f"\nsimulate end to end against the minimal kernel over 1 s (medians of {repeat}, each beside a baseline)")
    for label, (duration, cold) in cases.items():
        ratios, times = [], []
        for k in range(repeat):
            op = OP if cold is None else gearlab.Operating(OP.speed_rpm, OP.torque + 1e-3 * (k + 1))
            if cold:
                simulate_module._kept_analysis.cache_clear()
            t0 = time.perf_counter()
            baseline()
            base = time.perf_counter() - t0
            t0 = time.perf_counter()
            gearlab.simulate(PAIR, op, duration=duration)
            times.append(time.perf_counter() - t0)
            ratios.append(times[-1] / base)
        print(f"  {label:32s} {np.median(times) * 1e3:7.1f} ms  {np.median(ratios):5.2f}x the minimal kernel's second")


if __name__ == "__main__":
    main()
