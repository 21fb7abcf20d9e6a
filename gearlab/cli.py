"""The ``gearlab`` command line.

    gearlab simulate --preset seed --random-error --duration 0.5 --out run.npz --json
    gearlab simulate --stiffness my_ldp_stiffness.csv --te measured_te.csv --out run.csv
    gearlab demo

Exit codes: 0 success, 2 a bad argument, file or parameter (one line on stderr saying what and
where), 1 anything else.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import os
import sys

import numpy as np

from . import presets
from .analysis import psd, std_table
from .io import _atomic_write, config_of
from .meshdata import load_stiffness_csv, load_te_csv
from .model import COORDINATES
from .params import NOISE_MODELS, Operating, Scenario
from .simulate import simulate

__all__ = ["main"]


def _scenario_flags(parser: argparse.ArgumentParser) -> None:
    """One flag per Scenario field, named after it, defaulting to the Scenario default."""
    group = parser.add_argument_group("scenario (SI units; defaults as gearlab.Scenario)")
    for f in dataclasses.fields(Scenario):
        flag = "--" + f.name.replace("_", "-")
        if f.type in ("bool", bool):
            group.add_argument(flag, action=argparse.BooleanOptionalAction, default=f.default)
        elif f.name == "noise_model":
            group.add_argument(flag, choices=NOISE_MODELS, default=f.default)
        else:
            group.add_argument(flag, type=int if f.type in ("int", int) else float, default=f.default,
                               help=f"{f.metadata.get('unit', '')}".strip() or None)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="gearlab", description="Vibration of spur gear pairs.")
    sub = p.add_subparsers(dest="command", required=True)
    sim = sub.add_parser("simulate", help="run one simulation and save or summarise it")
    sim.add_argument("--preset", choices=list(presets.PRESETS), default="seed")
    sim.add_argument("--speed", type=float, help="pinion speed, rpm (preset's by default)")
    sim.add_argument("--torque", type=float, help="pinion torque, N·m (preset's by default)")
    sim.add_argument("--duration", type=float, default=0.25, help="recorded length, s")
    sim.add_argument("--dt", type=float, help="RK4 step, s (automatic by default)")
    sim.add_argument("--stiffness", help="mesh stiffness CSV (phase or position_m, stiffness_N_per_m)")
    sim.add_argument("--te", help="measured transmission error CSV (position, te_m)")
    sim.add_argument("--te-period", choices=("mesh", "pinion", "gear"), default="mesh",
                     help="what one period of the --te table spans")
    sim.add_argument("--out", help="write the response: .npz (everything) or .csv (time series)")
    sim.add_argument("--json", action="store_true", help="print a JSON summary on stdout")
    _scenario_flags(sim)
    sub.add_parser("demo", help="print a one-screen demonstration")
    return p


def _summary(r) -> dict:
    spec = psd(r, "pinion_theta")
    return {"mesh_frequency_Hz": r.mesh_frequency, "dt_s": r.dt, "samples": len(r.t),
            "acceleration_std": std_table(r).values,
            "peaks": [{"frequency_Hz": p.frequency, "label": p.label, "psd": p.density} for p in spec.peaks()],
            "config": config_of(r)}


def _write_csv(r, path) -> None:
    header = ["t_s", *[f"{c}_acc" for c in COORDINATES], "dte_m", "te_m", "mesh_force_N"]
    rows = np.column_stack([r.t, r.acceleration.array, r.dte, r.te, r.mesh_force])

    def write(fh):
        text = open(fh.fileno(), "w", closefd=False, newline="")
        text.write("# gearlab response; accelerations in m/s² (rad/s² for theta); config: "
                   + json.dumps(config_of(r)) + "\n")
        w = csv.writer(text)
        w.writerow(header)
        w.writerows(rows.tolist())
        text.flush()
    _atomic_write(path, write)


def _simulate(args) -> int:
    pair_factory, op_factory = presets.PRESETS[args.preset]
    pair, op = pair_factory(), op_factory()
    op = Operating(op.speed_rpm if args.speed is None else args.speed,
                   op.torque if args.torque is None else args.torque)
    scenario = Scenario(**{f.name: getattr(args, f.name) for f in dataclasses.fields(Scenario)})
    mesh = load_stiffness_csv(args.stiffness, pair) if args.stiffness else None
    te = load_te_csv(args.te, args.te_period) if args.te else None
    if args.out and not args.out.endswith((".npz", ".csv")):
        raise ValueError(f"--out {args.out!r}: the file name must end in .npz or .csv")
    r = simulate(pair, op, scenario, duration=args.duration, dt=args.dt, mesh=mesh, te=te)
    if args.out:
        (r.save if args.out.endswith(".npz") else lambda p: _write_csv(r, p))(args.out)
    if args.json:
        json.dump(_summary(r), sys.stdout, indent=1)
        sys.stdout.write("\n")
    elif not args.out:
        print(std_table(r).to_text())
    return 0


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command == "demo":
            from .demo import main as demo
            demo()
            return 0
        return _simulate(args)
    except (ValueError, TypeError, FloatingPointError) as exc:
        print(f"gearlab: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:                       # the reader stopped (e.g. `| head`): not an error
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:
        print(f"gearlab: error: {os.strerror(exc.errno) if exc.errno else exc}: {exc.filename}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
