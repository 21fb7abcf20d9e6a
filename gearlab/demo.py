"""``python -m gearlab.demo``: a one-screen demonstration run of the seed pair (what ``make app`` runs
until the dashboard lands)."""

from __future__ import annotations

import time

import numpy as np

from . import iso6336_stiffness, mesh_stiffness, presets, simulate


def main() -> None:
    pair, op = presets.study_pair(), presets.study_operating()
    k = mesh_stiffness(pair)
    iso = iso6336_stiffness(pair, op)
    print("gearlab demo: the 33/26 seed pair at 2000 rpm, 2340.7 N·m")
    print(f"  contact ratio {pair.contact_ratio:.3f}; mesh frequency {pair.mesh_frequency(op):.0f} Hz; "
          f"shaft frequencies {pair.shaft_frequency(op).pinion:.1f} / {pair.shaft_frequency(op).gear:.1f} Hz")
    print(f"  mesh stiffness (potential energy) {k.stiffness.min() / 1e9:.2f}–{k.stiffness.max() / 1e9:.2f} GN/m, "
          f"mean {k.mean / 1e9:.2f} GN/m; ISO 6336 c_γα·b {iso.mesh_total / 1e9:.2f} GN/m")
    t0 = time.perf_counter()
    r = simulate(pair, op, duration=0.5)
    wall = time.perf_counter() - t0
    print(f"  simulated 0.5 s in {wall * 1e3:.0f} ms (dt {r.dt * 1e6:.2f} µs; RK4 limit "
          f"{r.stability_limit * 1e6:.0f} µs, set by the {r.limiting_mode})")
    print("  acceleration standard deviations (m/s², rad/s² for θ):")
    for member in ("pinion", "gear"):
        row = "  ".join(f"{c}: {np.std(r.acceleration[f'{member}_{c}']):9.2f}" for c in ("x", "y", "theta"))
        print(f"    {member:6s}  {row}")
    print(f"  mean dynamic transmission error {np.mean(r.dte) * 1e6:.2f} µm, "
          f"peak-to-peak {np.ptp(r.dte) * 1e6:.2f} µm")
    print("  The seeds' step of 1.5e-4 s is refused:")
    try:
        simulate(pair, op, dt=1.5e-4)
    except ValueError as exc:
        print(f"    ValueError: {exc}")


if __name__ == "__main__":
    main()
