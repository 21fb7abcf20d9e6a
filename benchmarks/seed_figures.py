"""The figures docs/physics.md sets beside the seeds, recomputed: the random-effect tables, the σ_e
that matches seed 000/001 in y, and seed 002's waviness and speed trends, each with and without
tooth separation. Run: ``.venv/bin/python benchmarks/seed_figures.py`` (about a minute).
"""

import math, dataclasses, numpy as np, gearlab
from gearlab import presets, Scenario
from gearlab.acoustics import sound_pressure_levels, noise_sweep
U, OP = presets.unity_pair(), presets.unity_operating()
if __name__ == "__main__":
    # random-effect tables (study pair, 2000 rpm, 0.5 s)
    S, SO = presets.study_pair(), presets.study_operating()
    e = gearlab.random_error_effect(S, SO).percent_change
    f = gearlab.random_friction_effect(S, SO).percent_change
    print("random error %:", {k: round(v, 1) for k, v in e.items()})
    print("random friction %:", {k: round(v, 1) for k, v in f.items()})
    for s in (2.0e-6, 2.2e-6, 2.3e-6, 2.5e-6):
        c = gearlab.random_error_effect(S, SO, Scenario(te_noise_std=s)).percent_change
        print(f"sigma {s*1e6:.1f} um: y {c['pinion_y']:+.0f}% theta {c['pinion_theta']:+.0f}% x {c['pinion_x']:+.0f}%")
    # random waviness 1 -> 2 -> 4 um, strongest line between harmonics
    for sep in (False, True):
        levels = []
        for h in (1e-6, 2e-6, 4e-6):
            r = gearlab.simulate(U, OP, presets.noise_scenario(waviness="random", waviness_pinion=h, tooth_separation=sep), duration=0.1)
            lv = sound_pressure_levels(r); levels.append(lv.line_total[lv.non_mesh()].max())
        print("random waviness, separation", sep, np.round(np.diff(levels), 1))
    # sinusoidal 9 vs 1 um, 8 waves per base pitch
    kappa = 2 * math.pi * 8 / U.base_pitch
    for sep in (True, False):
        lv = []
        for h in (1e-6, 9e-6):
            r = gearlab.simulate(U, OP, presets.noise_scenario(waviness="sinusoidal", waviness_pinion=h, waviness_wavenumber=kappa, tooth_separation=sep), duration=0.1)
            lv.append(sound_pressure_levels(r)); apart = np.mean(r.mesh_force == 0)
        d = lv[1].total - lv[0].total
        o = [10*np.log10(np.sum(10**(l.total/10))) for l in lv]
        print(f"sinusoidal 9 vs 1 um, separation {sep}: harmonics {d.min():+.1f} .. {d.max():+.1f} dB, overall {o[1]-o[0]:+.1f} dB, apart {apart:.0%}")
    # speed trend 1000 -> 8000 rpm, 7 points half an octave apart
    speeds = 1000 * 2 ** (np.arange(7) / 2)
    sw = noise_sweep(U, OP, presets.noise_scenario(tooth_separation=False), "speed", speeds, duration=0.05, workers=1)
    print("speed trend overall dB/doubling", round(sw.per_doubling(overall=True), 2), "per harmonic", np.round(sw.per_doubling(), 1))
