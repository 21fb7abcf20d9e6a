"""The ``gearlab`` command line.

    gearlab simulate --preset study --random-error --duration 0.5 --out run.npz --json
    gearlab simulate --stiffness my_ldp_stiffness.csv --te measured_te.csv --out run.csv
    gearlab simulate --config run.toml --seed 3 --save-config run3.toml
    gearlab compare --which error --json
    gearlab sweep --from 1000 --to 10000 --points 61 --out sweep.csv --checkpoint sweep.jsonl
    gearlab sweep --monte-carlo 200 --random-error --scheduler tcp://127.0.0.1:8786
    gearlab noise --preset unity --mesh-model tooth-pair --te-amplitude 0 --waviness random
    gearlab noise --preset unity --mesh-model tooth-pair --te-amplitude 0 --sweep torque --values 22.6 45.2 90.4
    gearlab report --random-error --out report.html
    gearlab demo
    gearlab gradebook class.sqlite --format canvas --names names.csv --out grades.csv
    gearlab gradebook postgresql://host/class --attempts --out attempts.csv

Every command starts from a preset (``--preset``) or a TOML configuration (``--config``); flags
given explicitly override it.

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
import warnings

import numpy as np

from . import _atomic, presets
from .acoustics import load_transfer_functions, noise_sweep, sound_pressure_levels
from .analysis import psd, random_error_effect, random_friction_effect, std_table
from .config import RunConfig, load_config, save_config
from .io import config_of
from .montecarlo import monte_carlo
from .report import FORMATS, report_format, save_report
from .meshdata import load_stiffness_csv, load_te_csv
from .model import COORDINATES
from .params import ImplausibleWarning
from .simulate import InstabilityWarning
from .params import Operating, Scenario
from .simulate import simulate
from .sweep import speed_sweep, speed_sweeps_both_ways

__all__ = ["main"]

#: a speed sweep's defaults (``--from``, ``--to``, ``--points``) and its most points
_SWEEP = {"start": 500.0, "stop": 8000.0, "points": 41}
MAX_POINTS = 10_000
#: the most a speed sweep records at each speed, s
MAX_SWEEP_DURATION = 0.25


#: flags under their old names (deprecated, removed in 0.3) → the Scenario field they set
_OLD_FLAGS = {"model": "mesh_model"}


def _base_flags(parser: argparse.ArgumentParser) -> None:
    """Where the run starts (preset or configuration), the operating point, and one flag per
    Scenario field; a flag left out keeps the configuration's (or the default) value."""
    parser.add_argument("--preset", type=presets.canonical_name, choices=list(presets.PRESETS), default="study")
    parser.add_argument("--config", help="TOML run configuration to start from (see gearlab.config)")
    parser.add_argument("--save-config", help="write the configuration actually run to this TOML file")
    parser.add_argument("--speed", type=float, help="pinion speed, rpm")
    parser.add_argument("--torque", type=float, help="pinion torque, N·m")
    parser.add_argument("--duration", type=float, help="recorded length of each run, s")
    group = parser.add_argument_group("scenario (SI units; defaults as gearlab.Scenario)")
    for f in dataclasses.fields(Scenario):
        flags = ["--" + f.name.replace("_", "-")] + [f"--{old}" for old, new in _OLD_FLAGS.items() if new == f.name]
        if f.type in ("bool", bool):
            group.add_argument(*flags, action=argparse.BooleanOptionalAction, default=None)
        elif "choices" in f.metadata:
            group.add_argument(*flags, choices=f.metadata["choices"], default=None)
        else:
            group.add_argument(*flags, type=int if f.type in ("int", int) else float, default=None,
                               help=f"{f.metadata.get('unit', '')}".strip() or None)


def _run_config(args) -> RunConfig:
    """The configuration the flags describe: preset or --config, then the explicit flags."""
    if args.config:
        base = load_config(args.config)
    else:
        pair_factory, op_factory = presets.PRESETS[args.preset]
        base = RunConfig(pair_factory(), op_factory(), Scenario())
    op = Operating(base.operating.speed_rpm if args.speed is None else args.speed,
                   base.operating.torque if args.torque is None else args.torque)
    changes = {f.name: getattr(args, f.name) for f in dataclasses.fields(Scenario)
               if getattr(args, f.name) is not None}
    run = dataclasses.replace(base, operating=op, scenario=dataclasses.replace(base.scenario, **changes))
    if args.duration is not None:
        run = dataclasses.replace(run, duration=args.duration)
    if getattr(args, "dt", None) is not None:
        run = dataclasses.replace(run, dt=args.dt)
    if args.save_config:
        save_config(args.save_config, run)
    return run


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="gearlab", description="Vibration of spur gear pairs.")
    sub = p.add_subparsers(dest="command", required=True)
    sim = sub.add_parser("simulate", help="run one simulation and save or summarise it")
    _base_flags(sim)
    sim.add_argument("--dt", type=float, help="RK4 step, s (automatic by default)")
    sim.add_argument("--stiffness", help="mesh stiffness CSV (phase or position_m, stiffness_N_per_m)")
    sim.add_argument("--te", help="measured transmission error CSV (position, te_m)")
    sim.add_argument("--te-period", choices=("mesh", "pinion", "gear"), default="mesh",
                     help="what one period of the --te table spans")
    sim.add_argument("--out", help="write the response: .npz (everything) or .csv (time series)")
    sim.add_argument("--json", action="store_true", help="print a JSON summary on stdout")
    cmp_ = sub.add_parser("compare", help="the seeds' with/without tables (random error, random friction)")
    _base_flags(cmp_)
    cmp_.add_argument("--which", choices=("error", "friction"), default="error",
                      help="error: Table 3 (random error on/off); friction: Table 5 (friction random/constant)")
    cmp_.add_argument("--json", action="store_true", help="print the tables as JSON")
    sw = sub.add_parser("sweep", help="speed sweep: RMS DTE and accelerations against mesh frequency")
    _base_flags(sw)
    sw.add_argument("--from", dest="start", type=float, help=f"first pinion speed, rpm (default {_SWEEP['start']:g})")
    sw.add_argument("--to", dest="stop", type=float, help=f"last pinion speed, rpm (default {_SWEEP['stop']:g})")
    sw.add_argument("--points", type=int, help=f"number of speeds, 2 to {MAX_POINTS} (default {_SWEEP['points']})")
    sw.add_argument("--workers", type=int, help="processes (all cores by default)")
    sw.add_argument("--scheduler", help="run on Dask: 'local' for an embedded LocalCluster, or a scheduler address")
    sw.add_argument("--checkpoint", help="append each finished point to this file; resume from it if it exists")
    sw.add_argument("--direction", choices=("independent", "up", "down", "both"), default="independent",
                    help="each point afresh (in parallel), or continued from the previous speed going up, "
                         "down, or both ways (shows a resonance's jump and hysteresis)")
    sw.add_argument("--monte-carlo", type=int, metavar="N",
                    help="instead of a speed sweep, N realisations of the scenario: means with 95 %% intervals")
    sw.add_argument("--out", help="write the sweep as CSV")
    sw.add_argument("--json", action="store_true", help="print the sweep as JSON")
    noise = sub.add_parser("noise", help="sound pressure levels at the mesh harmonics (seed 002), or their sweep")
    _base_flags(noise)
    noise.add_argument("--transfer", help="transfer functions CSV (frequency_Hz,loa_Pa_per_m_s2,oloa_Pa_per_m_s2); "
                                          "a labelled physical estimate by default")
    noise.add_argument("--member", choices=("gear", "pinion", "both"), default="gear",
                       help="whose accelerations radiate")
    noise.add_argument("--harmonics", type=int, default=5, help="mesh harmonics to report")
    noise.add_argument("--sweep", choices=("torque", "speed", "waviness"),
                       help="sweep this parameter over --values (N·m, rpm or m) and report dB per doubling")
    noise.add_argument("--values", type=float, nargs="+", help="the sweep's values")
    noise.add_argument("--workers", type=int, help="processes for a sweep (all cores by default)")
    noise.add_argument("--json", action="store_true", help="print the levels as JSON")
    rep = sub.add_parser("report", help="write a report of one run: self-contained HTML, PNG or PDF")
    _base_flags(rep)
    rep.add_argument("--out", required=True, help="the file to write (.html, .png or .pdf)")
    rep.add_argument("--format", choices=FORMATS, help="the format (default: the suffix of --out)")
    sub.add_parser("demo", help="print a one-screen demonstration")
    _gradebook_flags(sub.add_parser("gradebook", help="the class log as a gradebook CSV for Canvas or Moodle, "
                                                      "or its raw attempts"))
    return p


def _gradebook_flags(gb: argparse.ArgumentParser) -> None:
    gb.add_argument("log", help="the class log: a SQLite file or a postgresql:// URL")
    gb.add_argument("--format", dest="layout", choices=("canvas", "moodle"), default="canvas",
                    help="the gradebook import's layout (see docs/classroom.md, Gradebook)")
    gb.add_argument("--attempts", action="store_true",
                    help="write the raw attempt stream instead (student, exercise, variant, answer, verdict, "
                         "slip, time)")
    gb.add_argument("--names", help="CSV mapping the log's student ids to names and LMS ids "
                                    "(columns: student, and any of name, id, sis_user_id, sis_login_id, section, "
                                    "username, idnumber, email)")
    gb.add_argument("--within", type=int, default=3, help="a right answer within this many attempts scores 1")
    gb.add_argument("--partial", type=float, default=0.5, help="the credit of a right answer after them")
    gb.add_argument("--reveal", choices=("zero", "partial", "ignore"), default="zero",
                    help="a worked solution revealed before the first right answer: the score is 0, at most the "
                         "partial credit, or as if not revealed")
    gb.add_argument("--points", type=float, default=1.0, help="what a score of 1 is worth")
    gb.add_argument("--exercises", nargs="+", metavar="NAME",
                    help="the exercises to score (default: every exercise attempted)")
    gb.add_argument("--out", help="the CSV file to write (default: standard output)")


def _summary(r) -> dict:
    spec = psd(r, "pinion_theta")
    return {"mesh_frequency_Hz": r.mesh_frequency, "dt_s": r.dt, "samples": len(r.t),
            "acceleration_std": std_table(r).values,
            "peaks": [{"frequency_Hz": p.frequency, "label": p.label, "psd": p.density} for p in spec.peaks()],
            "config": config_of(r)}


def _write_csv(r, path) -> None:
    header = ["t_s", *[f"{c}_acc" for c in COORDINATES], "dte_m", "te_m", "mesh_force_N"]
    rows = np.column_stack([r.t, r.acceleration.array, r.dte, r.te, r.mesh_force])

    def write(text):
        text.write("# gearlab response; accelerations in m/s² (rad/s² for theta); config: "
                   + json.dumps(config_of(r)) + "\n")
        w = csv.writer(text)
        w.writerow(header)
        w.writerows(rows.tolist())
    _atomic.write_text(path, write)


def _simulate(args) -> int:
    run = _run_config(args)
    mesh = load_stiffness_csv(args.stiffness, run.pair) if args.stiffness else None
    te = load_te_csv(args.te, args.te_period) if args.te else None
    if args.out and not args.out.endswith((".npz", ".csv")):
        raise ValueError(f"--out {args.out!r}: the file name must end in .npz or .csv")
    r = simulate(run.pair, run.operating, run.scenario, mesh=mesh, te=te, **run.run_options())
    if args.out:
        (r.save if args.out.endswith(".npz") else lambda p: _write_csv(r, p))(args.out)
    if args.json:
        json.dump(_summary(r), sys.stdout, indent=1)
        sys.stdout.write("\n")
    elif not args.out:
        print(std_table(r).to_text())
    return 0


def _compare(args) -> int:
    run = _run_config(args)
    effect = random_error_effect if args.which == "error" else random_friction_effect
    c = effect(run.pair, run.operating, run.scenario, duration=run.duration)
    if args.json:
        json.dump({"reference": {"label": c.reference_label, "std": c.reference.values},
                   "changed": {"label": c.changed_label, "std": c.changed.values},
                   "percent_change": c.percent_change}, sys.stdout, indent=1)
        sys.stdout.write("\n")
    else:
        print(c.to_text())
    return 0


def _ensemble(args, run) -> int:
    mc = monte_carlo(run.pair, run.operating, run.scenario, n=args.monte_carlo, duration=run.duration,
                     workers=args.workers, progress=not args.json, scheduler=args.scheduler)
    stats = {c: vars(mc.std(c)) for c in COORDINATES}
    if args.json:
        json.dump({"n": args.monte_carlo, "acceleration_std": stats}, sys.stdout, indent=1)
        sys.stdout.write("\n")
    else:
        for c in COORDINATES:
            print(f"{c:13s} acceleration std {mc.std(c)} (mean [95 % interval])")
    return 0


def _sweep(args) -> int:
    run = _run_config(args)
    if args.monte_carlo is not None:
        # an ensemble keeps no checkpoint and writes no table: refused rather than ignored
        given = [flag for flag, value in (("--checkpoint", args.checkpoint), ("--out", args.out),
                                          ("--from", args.start), ("--to", args.stop), ("--points", args.points))
                 if value is not None] + (["--direction"] if args.direction != "independent" else [])
        if given:
            raise ValueError(f"{', '.join(given)}: only for a speed sweep; a Monte Carlo run (--monte-carlo N) "
                             "keeps no checkpoint and prints its means (--json for a machine-readable copy)")
        return _ensemble(args, run)
    for name, default in _SWEEP.items():
        if getattr(args, name) is None:
            setattr(args, name, default)
    if not 2 <= args.points <= MAX_POINTS:
        raise ValueError(f"--points {args.points} is out of range: must be in [2, {MAX_POINTS}]")
    if args.direction == "both" and (args.checkpoint or args.scheduler):
        raise ValueError("--direction both runs its two sweeps in order, here: it takes no --checkpoint or "
                         "--scheduler")
    if args.out and not args.out.endswith(".csv"):
        raise ValueError(f"--out {args.out!r}: the file name must end in .csv")
    speeds = np.linspace(args.start, args.stop, args.points)
    duration = min(run.duration, MAX_SWEEP_DURATION)
    if duration < run.duration:
        print(f"gearlab: warning: a sweep records at most {MAX_SWEEP_DURATION:g} s at each speed; "
              f"the duration {run.duration:g} s is cut to it", file=sys.stderr)
    directions = ("up", "down") if args.direction == "both" else (args.direction,)
    if args.direction == "both":                  # the two directions side by side, on two processes
        sweeps = list(speed_sweeps_both_ways(run.pair, run.operating.torque, speeds, run.scenario,
                                             duration=duration, workers=args.workers))
    else:
        sweeps = [speed_sweep(run.pair, run.operating.torque, speeds, run.scenario, duration=duration,
                              workers=args.workers, progress=not args.json, scheduler=args.scheduler,
                              checkpoint=args.checkpoint, direction=args.direction)]
    rows = [row for s in sweeps for row in s.rows()]
    if args.out:
        def write(text):
            w = csv.DictWriter(text, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        _atomic.write_text(args.out, write)
    peaks = {s.direction: dict(zip(("mesh_frequency_Hz", "speed_rpm"), s.peak())) for s in sweeps}
    if args.json:
        peak = peaks[directions[0]] if len(peaks) == 1 else peaks
        json.dump({"peak": peak, "rows": rows}, sys.stdout, indent=1)
        sys.stdout.write("\n")
    else:
        for s in sweeps:
            f_peak, n_peak = s.peak()
            k = int(np.argmax(s.rms_dte))
            print(f"{s.direction}: largest RMS DTE at f_m = {f_peak:.0f} Hz ({n_peak:.0f} rpm), dynamic factor "
                  f"{s.dynamic_factor[k]:.2f}, teeth apart {s.separated[k]:.0%} of the time")
    return 0


def _noise(args) -> int:
    run = _run_config(args)
    tf = load_transfer_functions(args.transfer) if args.transfer else None
    if args.sweep:
        if not args.values:
            raise ValueError("--sweep needs --values (at least two)")
        s = noise_sweep(run.pair, run.operating, run.scenario, args.sweep, args.values, duration=run.duration,
                        transfer_functions=tf, harmonics=args.harmonics, member=args.member,
                        workers=args.workers, progress=not args.json)
        out = {"parameter": s.parameter, "values": s.values.tolist(), "levels_dB": s.levels.tolist(),
               "frequencies_Hz": s.frequencies.tolist(), "dB_per_doubling": s.per_doubling().tolist(),
               "overall_dB": s.overall.tolist(), "overall_dB_per_doubling": s.per_doubling(overall=True),
               "transfer_functions": s.source}
        text = s.to_text()
    else:
        lv = sound_pressure_levels(simulate(run.pair, run.operating, run.scenario, **run.run_options()), tf,
                                   harmonics=args.harmonics, member=args.member)
        between = lv.line_total[lv.non_mesh()]
        out = {"frequencies_Hz": lv.frequencies.tolist(), "loa_dB": lv.loa.tolist(), "oloa_dB": lv.oloa.tolist(),
               "total_dB": lv.total.tolist(), "overall_dB": lv.overall(),
               "strongest_between_harmonics_dB": float(between.max()) if between.size else None,
               "transfer_functions": lv.transfer_functions.source}
        text = lv.to_text()
    if args.json:
        json.dump(out, sys.stdout, indent=1)
        sys.stdout.write("\n")
    else:
        print(text)
    return 0


def _report(args) -> int:
    fmt = report_format(args.out, args.format)            # refused before anything is computed
    run = _run_config(args)
    save_report(simulate(run.pair, run.operating, run.scenario, **run.run_options()), args.out, fmt)
    print(f"wrote {args.out}")
    return 0


def _gradebook(args) -> int:
    from . import gradebook
    scoring = gradebook.Scoring(args.within, args.partial, args.reveal, args.points)
    names = gradebook.load_names(args.names) if args.names else None
    rows = gradebook.read_log(args.log)

    def write(text):
        if args.attempts:
            gradebook.write_attempts(rows, text, names)
        else:
            gradebook.write_gradebook(rows, text, args.layout, scoring, names, args.exercises)
    if args.out:
        _atomic.write_text(args.out, write)            # a failed export leaves no half-written gradebook
    else:
        write(sys.stdout)
    return 0


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command == "demo":
            from .demo import main as demo
            demo()
            return 0
        with warnings.catch_warnings(record=True) as caught:      # one line each, not a source dump
            warnings.simplefilter("always", InstabilityWarning)
            warnings.simplefilter("default", ImplausibleWarning)
            code = {"simulate": _simulate, "compare": _compare, "sweep": _sweep, "noise": _noise,
                    "report": _report, "gradebook": _gradebook}[args.command](args)
        for w in caught:
            if issubclass(w.category, (InstabilityWarning, ImplausibleWarning)):
                print(f"gearlab: warning: {w.message}", file=sys.stderr)
        return code
    except (ValueError, TypeError, FloatingPointError, ImportError) as exc:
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
