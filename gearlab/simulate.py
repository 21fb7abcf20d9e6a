"""``simulate(pair, operating, scenario)`` → :class:`Response`: step choice, stability check, run."""

from __future__ import annotations

import functools
import json
import math
import os
import threading
import warnings
from collections.abc import Mapping
from typing import NamedTuple
from dataclasses import asdict, dataclass, field

import numpy as np

from . import _atomic, _kernels as K, spectra
from ._plotting import Plottable
from .excitation import composite_te, random_excitation, tooth_table
from .meshdata import TransmissionErrorTable
from .model import (AUTO_OMEGA_DT, COORDINATES, GROWTH_LIMIT, MeshTable, kernel_parameters, mesh_damping,
                    mesh_table, modes, stability_limit, static_state)
from .params import GearPair, ImplausibleWarning, Operating, Scenario

__all__ = ["Coordinates", "Response", "InstabilityWarning", "simulate", "warmup"]


class InstabilityWarning(RuntimeWarning):
    """A run grew without bound (parametric instability, or a step the stability check could
    not foresee) and was stopped; the :class:`Response` holds what came before, with
    ``unstable=True``."""

#: the most samples one response may store (each sample holds 19 float64 values)
MAX_SAMPLES = 5_000_000

#: the most RK4 steps one run may take (a few minutes of computing)
MAX_STEPS = 200_000_000

#: a run whose |DTE| passes this fraction of the module is warned about as implausible
IMPLAUSIBLE_DTE = 0.1

#: Newton steps the periodic start may take before it falls back to a transient
SHOOTING_STEPS = 8

#: time constants of the least damped mode a random run settles for after its periodic start:
#: its random part starts from rest and then has 1 − e⁻⁷ = 99.9 % of its stationary variance
RANDOM_SETTLE = 3.5


class Coordinates(Mapping):
    """Read-only mapping from coordinate name (``pinion_x`` … ``gear_theta``) to its samples.

    ``array`` holds all six as columns of one (n, 6) array, in :data:`COORDINATES` order.
    """

    def __init__(self, array: np.ndarray):
        array.setflags(write=False)
        self.array = array

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.array[:, COORDINATES.index(name)]
        except ValueError:
            raise KeyError(f"unknown coordinate {name!r}; choose from {', '.join(COORDINATES)}") from None

    def __iter__(self):
        return iter(COORDINATES)

    def __len__(self) -> int:
        return len(COORDINATES)

    def __repr__(self) -> str:
        return f"Coordinates({', '.join(COORDINATES)}; {self.array.shape[0]} samples)"


@dataclass(frozen=True, eq=False)
class Response(Plottable):
    """The result of :func:`simulate`, with everything needed to reproduce it.

    Attributes
    ----------
    t : ndarray
        Sample times, s, counted from the start of the run (the first sample follows
        the discarded transient, if any, and falls at the start of a mesh period).
    dt : float
        Integration step, s.
    displacement, velocity, acceleration : Coordinates
        Per coordinate: m, m/s, m/s² for translations; rad, rad/s, rad/s² for rotations.
        Rotations are vibratory: the rigid-body rotation at nominal speed is removed.
    dte : ndarray
        Dynamic transmission error along the line of action,
        y_p − y_g + r_bp θ_p − r_bg θ_g, m.
    te : ndarray
        Composite transmission error e(t) that excited the run (harmonic and random), m.
    mu : ndarray
        Friction coefficient μ(t) of the run (random and clipped at 0 with
        ``random_friction``), at the sample times.
    mesh_force : ndarray
        Normal mesh force (sum over the pairs in contact) at the sample instants, with the
        state it belongs to, N. For means over time use ``average_mesh_force``: a point
        sample of a force that jumps biases its mean by O(dt) (0.9 % at the automatic step).
    average_mesh_force : ndarray
        The mesh force averaged over each sample interval [t_i, t_i + 1/sample_rate) — the
        impulse the mesh transmits in it, per second — N; its mean over whole mesh periods is
        the transmitted load (T_p / r_bp without friction).
    pair_loads : ndarray, shape (n, S)
        Normal load N_i of each pair slot at the sample instants, N (0 out of contact); slot i is the pair at
        s = s_start + (phase + i) p_b on the line of action (``mesh.signs`` tells which
        slots are in contact on each piece of the mesh period).
    pair, operating, scenario
        The parameters of the run.
    mesh : MeshTable
        The mesh stiffness used.
    transient : float
        Length of the discarded start, s: 0 for a deterministic run that starts on its periodic
        steady state (``start`` says how the run began).
    stability_limit : float
        RK4 stability limit of this model, s; ``limiting_mode`` names the mode.
    unstable : bool
        True when the run grew without bound and was stopped (an :class:`InstabilityWarning`
        said so): the arrays end where |DTE| passed a thousand times its physical scale.
    start : str
        How the run began: on its periodic steady state (found by shooting, with the largest
        Floquet multiplier of that orbit), or from rest or a given state after a transient,
        and why.
    acceleration_std : ndarray, shape (6,), optional
        Standard deviation of each acceleration over the record's time, m/s² (rad/s² for
        rotations), in :data:`gearlab.model.COORDINATES` order, whatever ``sample_rate`` kept:
        from the time integrals of a and a² over every integration (sub)step, which converge
        like the trajectory (as dt⁴) although the accelerations jump at every contact change
        (the std of point samples converges only as dt there; docs/physics.md, "Integration").
        None for a run stopped as growing without bound, and for a response read from a file
        that lacks it.
    """

    t: np.ndarray
    dt: float
    displacement: Coordinates
    velocity: Coordinates
    acceleration: Coordinates
    dte: np.ndarray
    te: np.ndarray
    mu: np.ndarray
    mesh_force: np.ndarray
    average_mesh_force: np.ndarray
    pair_loads: np.ndarray
    pair: GearPair
    operating: Operating
    scenario: Scenario
    mesh: MeshTable = field(repr=False)
    transient: float
    stability_limit: float
    limiting_mode: str
    version: str
    unstable: bool = False
    start: str = ""
    acceleration_std: np.ndarray | None = field(default=None, repr=False)

    _views = "response_views"

    @property
    def mesh_frequency(self) -> float:
        """Mesh frequency of the run, Hz."""
        return self.pair.mesh_frequency(self.operating)

    @property
    def sample_rate(self) -> float:
        """Samples per second of the stored series, Hz."""
        return 1.0 / (self.t[1] - self.t[0])

    @property
    def samples_per_mesh_period(self) -> float:
        """Stored samples per mesh period (dimensionless). The automatic step follows the highest
        natural frequency, not the speed, so at high speed it falls to a few: enough for the
        integration, too few to draw a waveform (a figure joins its samples with straight lines)."""
        return self.sample_rate / self.mesh_frequency

    def psd(self, quantity: str = "pinion_theta", kind: str = "acceleration",
            resolution: float | None = None) -> spectra.Spectrum:
        """Welch power spectral density of one series (:func:`gearlab.psd`).

        Parameters
        ----------
        quantity, kind : str
            As for :func:`gearlab.analysis.signal`.
        resolution : float, optional
            Frequency spacing, Hz (see :func:`gearlab.psd`).
        """
        return spectra.psd(self, quantity, kind, resolution)

    def save(self, path) -> None:
        """Write this response, its mesh and its configuration to an NPZ file (atomically);
        read it back with :func:`gearlab.load_response`."""
        save_response(self, path)

    @property
    def dynamic_factor(self) -> float:
        """Largest mesh force over the static load T_p / r_bp (dimensionless; NaN without torque)."""
        static = self.operating.torque / self.pair.base_radius.pinion
        return float(self.mesh_force.max() / static) if static > 0 else float("nan")

    @property
    def contact_fractions(self) -> dict:
        """Fractions of the samples in drive-side contact, separated, and on the back flanks."""
        return {"drive": float(np.mean(self.mesh_force > 0)), "separated": float(np.mean(self.mesh_force == 0)),
                "back": float(np.mean(self.mesh_force < 0))}

    @property
    def final_state(self) -> np.ndarray:
        """The state at the last sample (displacements then velocities, SI), to continue from."""
        return np.concatenate([self.displacement.array[-1], self.velocity.array[-1]])

    @property
    def mesh_deflection(self) -> np.ndarray:
        """Mesh deflection δ = dte + e(t), m; the teeth are out of contact where δ ≤ 0."""
        return self.dte + self.te


def config_of(response) -> dict:
    """The configuration of a run as plain JSON-able data."""
    return {"gearlab_version": response.version, "pair": asdict(response.pair),
            "operating": asdict(response.operating),
            "scenario": asdict(response.scenario), "dt": response.dt,
            "transient": response.transient, "duration": float(response.t[-1] - response.t[0]),
            "stability_limit": response.stability_limit, "limiting_mode": response.limiting_mode,
            "unstable": response.unstable, "start": response.start}


def save_response(response: Response, path: str | os.PathLike) -> None:
    """Write a response, its mesh and its configuration to an NPZ file, atomically.

    Parameters
    ----------
    response : Response
    path : str or path-like
        The file to write (``.npz``).
    """
    arrays = {"t": response.t, "displacement": response.displacement.array,
              "velocity": response.velocity.array, "acceleration": response.acceleration.array,
              "dte": response.dte, "te": response.te, "mu": response.mu, "mesh_force": response.mesh_force,
              "average_mesh_force": response.average_mesh_force,
              "pair_loads": response.pair_loads,
              "mesh_breakpoints": response.mesh.breakpoints, "mesh_coefficients": response.mesh.coefficients,
              "mesh_signs": response.mesh.signs, "config": np.array(json.dumps(config_of(response)))}
    if response.acceleration_std is not None:
        arrays["acceleration_std"] = response.acceleration_std
    _atomic.write(path, lambda fh: np.savez_compressed(fh, **arrays))


def _positive(name: str, value, hi: float, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"simulate {name} must be a number in {unit}, got {value!r}")
    v = float(value)
    if not (math.isfinite(v) and 0 < v <= hi):
        raise ValueError(f"simulate {name} = {value!r} {unit} is out of range: must be in (0, {hi:g}] {unit}")
    return v


class _Setup(NamedTuple):
    """What :func:`simulate` works out before it integrates (see :func:`_setup`)."""

    scenario: Scenario
    table: MeshTable
    P: np.ndarray
    dt: float
    mesh_args: tuple
    teeth: np.ndarray
    y0: np.ndarray
    start: str
    n_tr: int
    n_rec: int
    stride: int
    dt_max: float
    mode: str


def _setup(pair, operating, scenario, duration, dt, transient, sample_rate, initial_state, mesh, te, tabulate,
           max_steps) -> _Setup:
    """Check :func:`simulate`'s arguments and work out its run: the step, the kernel's arrays, the
    start (periodic or after a transient of n_tr steps), the recorded steps and the stride."""
    for name, value, cls in (("pair", pair, GearPair), ("operating", operating, Operating)):
        if not isinstance(value, cls):
            raise TypeError(f"simulate {name} must be a gearlab.{cls.__name__}, got {type(value).__name__}")
    scenario = Scenario() if scenario is None else scenario
    if not isinstance(scenario, Scenario):
        raise TypeError(f"simulate scenario must be a gearlab.Scenario, got {type(scenario).__name__}")
    duration = _positive("duration", duration, 1e4, "s")

    if mesh is not None and not isinstance(mesh, MeshTable):
        raise TypeError(f"simulate mesh must be a gearlab.MeshTable, got {type(mesh).__name__}")
    if te is not None and not isinstance(te, TransmissionErrorTable):
        raise TypeError(f"simulate te must be a gearlab.TransmissionErrorTable, got {type(te).__name__}")
    table, k_start, k_mean, k_max, w_max, dt_max, mode, decay = (
        _pair_analysis(pair) if mesh is None else _analysis(pair, mesh))
    P = kernel_parameters(pair, operating, scenario, k_mean)
    t_mesh = P[K.T_MESH]
    if dt is None:
        dt = t_mesh / math.ceil(t_mesh * w_max / AUTO_OMEGA_DT)
    else:
        dt = _positive("dt", dt, 1.0, "s")
        if dt > dt_max:
            raise ValueError(
                f"simulate dt = {dt:.4g} s is past the RK4 stability limit {dt_max:.4g} s of this "
                f"model, set by its {mode} at the stiffest mesh instant ({k_max:.3g} N/m); "
                f"use dt <= {dt_max:.4g} s, or dt=None to choose an accurate step")
    if transient is not None and (isinstance(transient, bool) or not isinstance(transient, (int, float))
                                  or not (math.isfinite(transient) and 0 <= transient <= 1e4)):
        raise ValueError(f"simulate transient = {transient!r} s is out of range: must be in [0, 1e4] s")
    if isinstance(max_steps, bool) or not isinstance(max_steps, int) or max_steps < 1:
        raise ValueError(f"max_steps = {max_steps!r}: it must be a whole number of steps ≥ 1")
    _check_steps(transient or 0.0, duration, dt, t_mesh, max_steps)
    y0 = static_state(pair, operating, scenario, k_start)
    if initial_state is not None:
        given = np.asarray(initial_state, dtype=float)
        if given.shape != (12,) or not np.all(np.isfinite(given)):
            raise ValueError(f"simulate initial_state must be 12 finite numbers (displacements in m and rad, then "
                             f"velocities), got shape {given.shape}")
        y0 = given.copy()
    mesh_args = (P, table.breakpoints, table.coefficients, table.signs)
    teeth = tooth_table(pair, scenario)
    origin = "the given state" if initial_state is not None else "static equilibrium"
    if transient is None:
        try:
            y0, start = _kept_periodic_state(y0, dt, P, mesh_args, teeth, pair, te, tabulate,
                                        follow=initial_state is not None)
            # the random part of a random run starts from rest: let it settle to its stationary variance
            transient = RANDOM_SETTLE / decay if scenario.is_random and decay > 0 else 0.0
            if transient:
                start += f", then {transient * 1e3:.3g} ms for the random excitation to settle"
        except _NotPeriodic as why:
            transient = 10.0 / decay if decay > 0 else 0.0
            transient = min(max(transient, 20 * t_mesh), 1000 * t_mesh)
            start = f"{origin}, then a {transient * 1e3:.3g} ms transient: {why}"
    else:
        start = f"{origin}, then a {transient * 1e3:.3g} ms transient (as asked)"
    _check_steps(transient, duration, dt, t_mesh, max_steps)
    n_tr = math.ceil(math.ceil(transient / t_mesh - 1e-9) * t_mesh / dt - 1e-9)  # whole mesh periods
    stride = 1 if sample_rate is None else max(1, round(1 / (_positive("sample_rate", sample_rate, 1e9, "Hz") * dt)))
    n_rec = math.ceil(duration / dt)
    n_out = n_rec // stride + 1
    if n_out > MAX_SAMPLES:
        raise ValueError(f"simulate would store {n_out:,} samples (duration {duration:g} s at dt "
                         f"{dt:.3g} s); the limit is {MAX_SAMPLES:,}: shorten duration or set sample_rate")
    return _Setup(scenario, table, P, dt, mesh_args, teeth, y0, start, n_tr, n_rec, stride, dt_max, mode)


def acceleration_std(pair: GearPair, operating: Operating, scenario: Scenario, duration: float) -> np.ndarray:
    """The six acceleration standard deviations over the record of ``simulate(pair, operating,
    scenario, duration)`` (its time-averaged ``acceleration_std``, bit for bit) without its samples or its
    :class:`Response`: what an ensemble keeps of a realisation, m/s² (rad/s² for rotations).
    A run that grows without bound takes :func:`simulate`'s path, and its std over the samples
    it kept before the stop (as :func:`gearlab.analysis.std_table` gives them)."""
    _, table, P, dt, mesh_args, teeth, y0, _, n_tr, n_rec, _ = _setup(
        pair, operating, scenario, duration, None, None, None, None, None, None, True, MAX_STEPS)[:11]
    # the same excitation as simulate's (a shorter draw of the same streams: its first samples)
    ext = random_excitation(pair, operating, scenario, table, dt, n_tr + n_rec)
    try:
        t0 = 0.0
        if n_tr:
            y0 = _run(y0, 0.0, dt, n_tr, n_tr, *mesh_args, ext[: 2 * n_tr + 1], teeth, tail=False)[0][-1]
            t0 = n_tr * dt
        return _run(y0, t0, dt, n_rec, n_rec, *mesh_args, ext[2 * n_tr:], teeth, tail=False)[-1]
    except _Stopped:
        r = simulate(pair, operating, scenario, duration)
        return r.acceleration.array.std(axis=0) if r.acceleration_std is None else r.acceleration_std


def simulate(pair: GearPair, operating: Operating, scenario: Scenario | None = None,
             duration: float = 0.25, dt: float | None = None, *,
             transient: float | None = None, sample_rate: float | None = None,
             initial_state: np.ndarray | None = None,
             mesh: MeshTable | None = None, te: TransmissionErrorTable | None = None,
             tabulate: bool = True, max_steps: int = MAX_STEPS) -> Response:
    """Integrate the six-coordinate spur-pair model by fixed-step RK4.

    Parameters
    ----------
    pair : GearPair
    operating : Operating
    scenario : Scenario, optional
        Excitation and contact settings; ``Scenario()`` by default.
    duration : float
        Length of the recorded response after the transient, s.
    dt : float, optional
        Integration step, s. By default it is chosen so that the highest natural
        frequency ω_max of the model gives ω_max dt ≤ 0.5 with a whole number of steps
        per mesh period. A step past the RK4 stability limit raises ``ValueError``.
    transient : float, optional
        Start to integrate and discard, s, rounded up to whole mesh periods. By default none:
        the run starts on its periodic steady state, found by shooting over one mesh period
        (Newton's method on the period map, from the static equilibrium or ``initial_state``;
        for the linear model its first step is exact), and a random run then integrates
        3.5 time constants of its least damped mode while its random part settles. Where the
        excitation is not periodic in the mesh period (per-tooth errors, random waviness, a
        measured TE, a step that does not divide the period) or no stable periodic orbit is
        found (instability, chaos, a subharmonic response), it falls back to ten time constants,
        at least 20 and at most 1000 mesh periods; ``Response.start`` says which, and why.
    sample_rate : float, optional
        Store only about this many samples per second (every k-th step), Hz; every
        step by default.
    initial_state : ndarray, shape (12,), optional
        Where the run starts: the six displacements (m, rad) then their velocities (m/s,
        rad/s), vibratory parts as in :class:`Response` — e.g. ``previous.final_state``,
        which continues a run at new settings (a speed sweep that follows a resonance).
        By default the static equilibrium.
    mesh : MeshTable, optional
        Mesh stiffness to use (see :mod:`gearlab.meshdata`); the potential-energy
        stiffness of ``pair`` by default.
    te : TransmissionErrorTable, optional
        A measured static transmission error, added to the scenario's harmonic and
        random parts.
    tabulate : bool
        Tabulate the mesh geometry once per mesh period when the step divides it (the
        default, several times faster); ``False`` evaluates it at every stage (the reference
        path: the same results to rounding).
    max_steps : int
        How many RK4 steps (transient and duration) the run may take at most; more raises
        ``ValueError`` saying how long a run fits. The served dashboards pass a lower one.

    Returns
    -------
    Response

    Raises
    ------
    ValueError
        For a bad argument, a step past the stability limit, or a run that would
        store more than 5 million samples or take more than 200 million steps.

    Examples
    --------
    >>> import gearlab
    >>> r = gearlab.simulate(gearlab.presets.study_pair(), gearlab.presets.study_operating(), duration=0.01)
    >>> round(r.mesh_frequency)
    1100
    """
    from . import __version__

    run = _setup(pair, operating, scenario, duration, dt, transient, sample_rate, initial_state, mesh, te, tabulate,
                 max_steps)
    scenario, table, P, dt, mesh_args, teeth, y0, start, n_tr, n_rec, stride, dt_max, mode = run
    n_out = n_rec // stride + 1
    ext = random_excitation(pair, operating, scenario, table, dt, n_tr + n_rec + stride)  # + the last interval
    if te is not None:
        if not len(ext):
            ext = np.zeros((2 * (n_tr + n_rec + stride) + 1, 3))
        ext[:, K.EXT_E] += te(np.arange(len(ext)) * (dt / 2), pair, operating)
    def record(y_start, t_start):
        return _run(y_start, t_start, dt, n_rec, stride, *mesh_args, ext[round(2 * t_start / dt):], teeth,
                    tabulate=tabulate)

    y_static, t0, stopped = y0, 0.0, None
    if n_tr:
        try:
            y_tr, *_ = _run(y0, 0.0, dt, n_tr, n_tr, *mesh_args, ext[: 2 * n_tr + 1], teeth, tail=False,
                            tabulate=tabulate)
            y0, t0 = y_tr[-1], n_tr * dt
        except _Stopped:
            pass                          # growing already in the transient: the record starts at rest
    try:
        arrays = record(y0, t0)
    except _Stopped as first:
        stop = first
        if t0 > 0:                        # it was growing through the transient: record it from rest
            t0 = 0.0
            try:
                arrays, stopped = record(y_static, 0.0), n_out     # (it passes the limit later)
            except _Stopped as again:
                stop = again
        if stopped is None:
            arrays, stopped = stop.arrays, max(stop.index, 2)      # what came before the stop
        arrays = (*(a[:stopped] for a in arrays[:-1]), None)   # (past the last sample it grew)
        n_out = stopped
    y, acc, force, pair_loads, average, acc_std = arrays
    recorded = ext[round(2 * t0 / dt):]
    at_samples = recorded[: 2 * stride * (n_out - 1) + 1: 2 * stride] if len(recorded) else None
    t = np.arange(n_out) * (dt * stride)
    t += t0
    # te, mu and dte computed in place: on a busy machine each fresh temporary of a long run costs
    # more in page faults than its arithmetic
    rb = pair.base_radius
    disp = y[:, :6]
    te = P[K.OMEGA_M] * t
    te += scenario.te_phase
    np.sin(te, out=te)
    te *= scenario.te_amplitude
    te += scenario.te_mean
    if at_samples is not None:
        te += at_samples[:, K.EXT_E]
        mu = np.maximum(scenario.mu_mean + at_samples[:, K.EXT_MU], 0.0)
    else:
        mu = np.full(n_out, max(scenario.mu_mean, 0.0))
    if P[K.TOOTH_ERRORS]:
        te += composite_te(pair, operating, table, t, teeth)
    dte = disp[:, 1] - disp[:, 4]
    arm = rb.pinion * disp[:, 2]
    dte += arm
    np.multiply(disp[:, 5], rb.gear, out=arm)
    dte -= arm
    response = Response(
        t=t, dt=dt, displacement=Coordinates(disp), velocity=Coordinates(y[:, 6:]),
        acceleration=Coordinates(acc), dte=dte, te=te, mu=mu, mesh_force=force,
        average_mesh_force=average, pair_loads=pair_loads,
        pair=pair, operating=operating, scenario=scenario, mesh=table,
        transient=t0, stability_limit=dt_max, limiting_mode=mode, version=__version__,
        unstable=stopped is not None, start=start, acceleration_std=acc_std)
    if stopped is not None:
        warnings.warn(_growth_message(response, P[K.Q_LIMIT]), InstabilityWarning, stacklevel=2)
    elif (peak := float(np.max(np.abs(response.dte)))) > IMPLAUSIBLE_DTE * pair.module:
        warnings.warn(f"the DTE reaches {peak * 1e3:.3g} mm, {peak / pair.module:.0%} of the module: far beyond the "
                      "micrometres of elastic tooth deflection this linear-elastic model is made for (teeth this "
                      "far apart or this deep in each other are not in it); check the load and the stiffness",
                      ImplausibleWarning, stacklevel=2)
    return response


def _check_steps(transient: float, duration: float, dt: float, t_mesh: float, limit: int) -> None:
    """Refuse a run of more than ``limit`` steps (transient in whole mesh periods)."""
    steps = (math.ceil(transient / t_mesh - 1e-9) * t_mesh + duration) / dt
    if steps > limit:
        raise ValueError(f"simulate: this run would take {steps:,.0f} RK4 steps (transient {transient:.3g} s and "
                         f"duration {duration:g} s at dt {dt:.3g} s); the limit is {limit:,}: "
                         f"shorten it to {duration * limit / steps:.3g} s, lower the speed or raise dt")


def _analysis(pair: GearPair, table: MeshTable) -> tuple:
    """What a run needs of its pair and mesh alone: (table, stiffness at phase 0, mean and
    largest stiffness, N/m; highest natural frequency, rad/s; RK4 stability limit, s, and the
    mode that sets it; decay rate of the least damped mode at the mean stiffness, 1/s)."""
    k_max = table.extremes[1]
    k_mean = float(np.mean(table.stiffness(np.linspace(0, 1, 2001)[:-1])))
    c_mesh = mesh_damping(pair, k_mean)
    stiffest = modes(pair, k_max, c_mesh)
    dt_max, mode = stability_limit(stiffest)
    decay = float(np.min(-modes(pair, k_mean, c_mesh).eigenvalues.real))
    return (table, float(table.stiffness(0.0)[0]), k_mean, k_max, float(np.abs(stiffest.eigenvalues).max()),
            dt_max, mode, decay)


def _pair_analysis(pair: GearPair) -> tuple:
    """:func:`_analysis` with the pair's potential-energy mesh, kept for the pairs used last (a
    dashboard recomputes one pair at many settings); each run gets its own copy of the table."""
    table, *rest = _kept_analysis(pair)
    return (MeshTable(table.breakpoints.copy(), table.coefficients.copy(), table.signs.copy()), *rest)


@functools.lru_cache(maxsize=32)
def _kept_analysis(pair: GearPair) -> tuple:
    return _analysis(pair, mesh_table(pair))


def _growth_message(r: Response, limit: float) -> str:
    """What an unstable run says: where it stopped, and how fast it grew."""
    periods = max(1, round(r.sample_rate / r.mesh_frequency))
    swings = [np.ptp(r.dte[i:i + periods]) for i in range(0, len(r.t) - periods + 1, periods)]
    rate = ""
    if len(swings) >= 4 and min(swings) > 0:
        half = len(swings) // 2
        slope = np.polyfit(np.arange(half, len(swings)) * periods / r.sample_rate, np.log(swings[half:]), 1)[0]
        if slope > 0:
            rate = f", growing ×10 every {math.log(10) / slope * 1e3:.3g} ms"
    return (f"the response grows without bound{rate}: stopped at t = {r.t[-1]:.4g} s when the DTE passed "
            f"{limit:.3g} m (a thousand times its physical scale). Parametric instability (the mesh frequency "
            f"near twice a natural frequency, with too little damping), or a step the stability check "
            f"could not foresee; the response up to there has unstable=True")


class _NotPeriodic(Exception):
    """The run has no periodic steady state to start on; the message says why."""


def _periodic_state(guess, dt, P, mesh_args, teeth, pair, te, tabulate, follow):
    """The state at t = 0 of the stable periodic steady state (period T_m) of the run's
    deterministic part, by shooting from ``guess``; and a sentence saying how it was found.

    Newton's method on F(y) = φ(y) − y, φ the map over one mesh period, with its Jacobian by
    finite differences, in coordinates scaled by the run's deflection scale. The rigid rotation
    Θ = I_p θ_p + I_g r θ_g and its rate are conserved by the equations of motion (the drive
    holds the mean speed), so φ − I is singular along them: the unknowns are restricted to the
    ten directions that keep both at the guess's values, an invariant subspace. Raises
    :class:`_NotPeriodic` where the excitation is not periodic in T_m, Newton does not
    converge, or the orbit found is unstable (a Floquet multiplier of modulus ≥ 1). With ``follow``
    (a state given to continue from) and contact loss, Newton starts from the guess itself, so a
    sweep stays on its branch (where the branch has ended the run falls back to the transient
    from the guess, which shows the jump); otherwise from the linear model's orbit (exact in
    one step)."""
    n_per = steps_per_period(P[K.T_MESH], dt)
    zp, zg = pair.pinion.teeth, pair.gear.teeth
    wavy = P[K.H_P] != 0 or P[K.H_G] != 0
    if P[K.TOOTH_ERRORS]:
        raise _NotPeriodic("the per-tooth errors repeat only once per revolution, not every mesh period")
    if wavy and max(np.ptp(teeth[:2, :zp], axis=1).max(), np.ptp(teeth[2:4, :zg], axis=1).max()) > 0:
        raise _NotPeriodic("the random waviness differs from tooth to tooth")
    if te is not None:
        raise _NotPeriodic("a measured transmission error need not repeat every mesh period")
    if not n_per:
        raise _NotPeriodic(f"the time step does not divide the mesh period ({dt:.4g} s into {P[K.T_MESH]:.4g} s)")
    rb = pair.base_radius
    deflection = P[K.Q_LIMIT] / GROWTH_LIMIT
    scale = np.array([1, 1, 1 / rb.pinion, 1, 1, 1 / rb.gear] * 2) * deflection
    scale[6:] *= P[K.OMEGA_M]
    # the ten directions, in scaled coordinates: every coordinate but the two rotations, which
    # move together only at fixed Θ = I_p θ_p + I_g r θ_g (and likewise for the rates)
    weight = np.array([pair.pinion.inertia * scale[2], pair.gear.inertia * rb.pinion / rb.gear * scale[5]])
    basis = np.zeros((12, 10))
    for column, coordinate in enumerate((0, 1, 3, 4, 6, 7, 9, 10)):
        basis[coordinate, column] = 1.0
    basis[[2, 5], 8] = basis[[8, 11], 9] = np.array([-weight[1], weight[0]]) / np.hypot(*weight)
    no_noise = np.zeros((0, 3))

    def residual(y, P_run):
        end = _run(y, 0.0, dt, n_per, n_per, P_run, *mesh_args[1:], no_noise, teeth, tail=False,
                   tabulate=tabulate)[0][-1]
        return basis.T @ ((end - y) / scale)

    def shoot(y, P_run, step, jacobian=None):
        """Newton with a backtracking line search; ``step`` is the finite-difference step in
        scaled units (the linear map is affine: any step is exact to rounding)."""
        F = residual(y, P_run)
        for done in range(SHOOTING_STEPS + 1):
            if np.max(np.abs(F)) < 1e-9 and jacobian is not None:
                return y, jacobian, done
            if done == SHOOTING_STEPS:
                break
            if jacobian is None or done > 0:
                jacobian = np.column_stack([residual(y + step * scale * b, P_run) - F for b in basis.T]) / step
            delta = scale * (basis @ np.linalg.solve(jacobian, -F))
            for fraction in (1.0, 0.5, 0.25, 0.125):
                trial = y + fraction * delta
                F_trial = residual(trial, P_run)
                if np.max(np.abs(F_trial)) < np.max(np.abs(F)):
                    break
            y, F = trial, F_trial
        raise _NotPeriodic("this response does not repeat every mesh period: it may be chaotic, or repeat only "
                           f"every few periods (Newton's method found no periodic orbit in {SHOOTING_STEPS} steps)")

    def stable(y, jacobian, done):
        monodromy = jacobian + np.eye(basis.shape[1])                # reduced to the ten directions
        multiplier = float(np.max(np.abs(np.linalg.eigvals(monodromy))))
        if multiplier >= 1.0:
            raise _NotPeriodic("the response that repeats every mesh period is unstable, so the motion settles on "
                              f"another (the periodic orbit's Floquet multiplier is {multiplier:.4g})")
        return y, (f"on its periodic steady state (shooting, {done} Newton step{'s' * (done != 1)}, largest "
                   f"Floquet multiplier {multiplier:.3g})")

    linear = P.copy()
    linear[K.SEPARATION] = 0.0
    try:
        if follow and P[K.SEPARATION]:                                # a branch to follow: from the given state
            return stable(*shoot(guess, P, 1e-6))                     # (where it has ended, the transient jumps)
        y, jacobian, done = shoot(guess, linear, 1e-2)               # the teeth held in contact: one step
        if P[K.SEPARATION]:                                           # then with contact loss, if it happens
            y, jacobian, more = shoot(y, P, 1e-6, jacobian)
            done += more
        return stable(y, jacobian, done)
    except _Stopped:
        raise _NotPeriodic("the response grows without bound from the periodic start") from None
    except np.linalg.LinAlgError:
        raise _NotPeriodic("no response repeating every mesh period was found (the period map is singular)") from None


_KEPT_STATES: dict = {}
_KEPT_LOCK = threading.Lock()


def _kept_periodic_state(guess, dt, P, mesh_args, teeth, pair, te, tabulate, follow):
    """:func:`_periodic_state`, kept for the last few deterministic parts (the realisations of an
    ensemble, and a dashboard toggling a random option, share theirs: the shooting sees no noise)."""
    if te is not None:
        return _periodic_state(guess, dt, P, mesh_args, teeth, pair, te, tabulate, follow)
    key = (pair, dt, tabulate, follow, *(np.asarray(a).tobytes() for a in (guess, P, *mesh_args[1:], teeth)))
    with _KEPT_LOCK:
        kept = _KEPT_STATES.get(key)
    if kept is None:
        try:
            kept = _periodic_state(guess, dt, P, mesh_args, teeth, pair, te, tabulate, follow)
        except _NotPeriodic as why:
            kept = str(why)
        with _KEPT_LOCK:
            _KEPT_STATES[key] = kept
            while len(_KEPT_STATES) > 16:
                del _KEPT_STATES[next(iter(_KEPT_STATES))]
    if isinstance(kept, str):
        raise _NotPeriodic(kept)
    return kept[0].copy(), kept[1]


class _Stopped(FloatingPointError):
    """The kernel stopped a run that grew without bound; ``arrays`` hold the samples so far."""

    def __init__(self, message: str, index: int, arrays: tuple):
        super().__init__(message)
        self.index, self.arrays = index, arrays


def steps_per_period(t_mesh: float, dt: float) -> int:
    """The whole number of steps dt in a mesh period t_mesh (both s), or 0 if it is not one
    (or more than a run may take)."""
    ratio = t_mesh / dt
    if not 0.5 <= ratio <= MAX_STEPS:
        return 0
    n = round(ratio)
    return n if abs(ratio - n) < 1e-9 * n else 0


def _run(y0, t0, dt, n_steps, stride, P, bp, coef, sign, ext, teeth, tail=True, tabulate=True):
    """Call the kernel: the samples (state, accelerations, mesh force, pair loads, interval-average
    force) and the std of each acceleration over the run's time (from the kernel's time integrals). A run that grows without bound raises
    :class:`_Stopped` (a ``FloatingPointError``) with them up to there (``tail``: see
    :func:`gearlab._kernels.integrate`). With ``tabulate`` and a step that divides the mesh
    period, from a start on a whole step, the kernel tabulates the mesh geometry once per period."""
    n_per = steps_per_period(P[K.T_MESH], dt) if tabulate else 0
    if n_per and abs(t0 / dt - round(t0 / dt)) > 1e-6:
        n_per = 0
    n_out = n_steps // stride + 1
    out_y, out_acc, out_f = np.empty((n_out, 12)), np.empty((n_out, 6)), np.empty(n_out)
    out_pairs = np.empty((n_out, coef.shape[1]))
    out_avg = np.empty(n_out)
    moments = np.zeros((4, 6))
    got = K.integrate(np.ascontiguousarray(y0, float), float(t0), float(dt), int(n_steps),
                      int(stride), P, bp, coef, sign, ext, teeth, out_y, out_acc, out_f, out_pairs, out_avg,
                      moments, bool(tail), int(n_per))
    span = moments[3, 0] if moments[3, 0] > 0 else 1.0   # (no step: a zero std)
    std = np.sqrt(np.maximum(moments[1] / span - (moments[0] / span) ** 2, 0.0))
    arrays = (out_y, out_acc, out_f, out_pairs, out_avg, std)
    if got < 0:
        raise _Stopped(f"the response became non-finite or grew past {P[K.Q_LIMIT]:.3g} m at "
                       f"t = {t0 + (-got - 1) * stride * dt:.6g} s; the parameters drive the model out of its "
                       "valid range", -got - 1, arrays)
    return arrays


def warmup() -> None:
    """Compile (or load from the cache) the kernel by running a tiny case."""
    from .presets import study_operating, study_pair

    simulate(study_pair(), study_operating(), duration=1e-3, transient=0.0)
