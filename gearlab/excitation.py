"""Random excitation: transmission-error noise, per-tooth manufacturing errors and flank
waviness, random friction.

The processes in time are sampled on the kernel's half-step grid t0 + k dt/2 (k = 0 …
2 n_steps) as the columns of one array (TE noise in m, friction-coefficient noise,
contact-position noise in m); the kernel interpolates between samples. What belongs to a
tooth (ISO 1328 pitch and profile errors, waviness phases) goes to the kernel as a per-tooth
table, and each pair in contact takes its own two teeth's. Independent random streams are
spawned from ``Scenario.seed`` (TE, friction coefficient, contact position, tooth errors,
waviness phases), so turning friction randomness on or off leaves the TE realisation
unchanged: that is how the seeds' "with versus without" comparisons are made.
"""

from __future__ import annotations

import decimal
import functools
import math
from dataclasses import dataclass, replace

import numpy as np

from ._kernels import noise_table, ziggurat_normals
from .model import MeshTable
from .params import GearPair, Operating, Scenario

__all__ = ["Iso1328Tolerances", "iso1328_tolerances", "random_excitation", "tooth_errors",
           "waviness_phases", "per_tooth_errors", "tooth_table", "composite_te"]


@dataclass(frozen=True)
class Iso1328Tolerances:
    """ISO 1328-1:1995 tolerances of one gear, m (GB/T 10095.1-2008 is identical).

    Attributes
    ----------
    single_pitch : float
        Single pitch deviation f_pt.
    cumulative_pitch : float
        Total cumulative pitch deviation F_p.
    profile_total : float
        Total profile deviation F_α.
    profile_form : float
        Profile form deviation f_fα.
    profile_slope : float
        Profile slope deviation f_Hα.
    """

    single_pitch: float
    cumulative_pitch: float
    profile_total: float
    profile_form: float
    profile_slope: float


def iso1328_tolerances(module: float, diameter: float, grade: int) -> Iso1328Tolerances:
    """Tolerances of ISO 1328-1:1995 for a gear of ``module`` and reference ``diameter`` (m).

    The standard's grade-5 formulas (m and d in mm, results in µm),

        f_pt = 0.3 (m + 0.4 √d) + 4        F_p  = 0.3 m + 1.25 √d + 7
        F_α  = 3.2 √m + 0.22 √d + 0.7      f_fα = 2.5 √m + 0.17 √d + 0.5
        f_Hα = 2 √m + 0.14 √d + 0.5

    scaled by 2^((Q − 5)/2) for grade Q. They are evaluated at the gear's own m and d,
    not at the geometric means of the standard's size bands, and are not rounded.

    Parameters
    ----------
    module : float
        Normal module, m.
    diameter : float
        Reference diameter, m.
    grade : int
        ISO 1328-1 accuracy grade, 1 (finest) to 12.
    """
    if isinstance(grade, bool) or not isinstance(grade, (int, np.integer)) or not 1 <= grade <= 12:
        raise ValueError(f"ISO 1328 grade = {grade!r} is out of range: must be an integer in [1, 12]")
    m, d = module * 1e3, diameter * 1e3
    scale = 2.0 ** ((grade - 5) / 2) * 1e-6
    return Iso1328Tolerances(
        single_pitch=(0.3 * (m + 0.4 * math.sqrt(d)) + 4) * scale,
        cumulative_pitch=(0.3 * m + 1.25 * math.sqrt(d) + 7) * scale,
        profile_total=(3.2 * math.sqrt(m) + 0.22 * math.sqrt(d) + 0.7) * scale,
        profile_form=(2.5 * math.sqrt(m) + 0.17 * math.sqrt(d) + 0.5) * scale,
        profile_slope=(2 * math.sqrt(m) + 0.14 * math.sqrt(d) + 0.5) * scale)


#: where the tail of the 256-layer ziggurat starts (Marsaglia and Tsang 2000)
ZIGGURAT_R = 3.6541528853610088


@functools.cache
def _ziggurat() -> tuple:
    """The tables of :func:`gearlab._kernels.ziggurat_normals`: per layer the acceptance bound of the
    52-bit abscissa, the abscissa's scale and the density at the layer's outer edge, then r. Layers
    of equal area v under f(x) = exp(−x²/2) from the base strip (its rectangle to r and the tail)
    up, their edges x_i by x_(i−1) = f⁻¹(v / x_i + f(x_i)), worked out to 40 digits."""
    with decimal.localcontext(prec=40):
        D = decimal.Decimal
        r = D(ZIGGURAT_R)
        f = lambda x: (-x * x / 2).exp()
        v = r * f(r) + D(math.sqrt(math.pi / 2) * math.erfc(ZIGGURAT_R / math.sqrt(2)))
        x = [D(0)] * 256
        x[255] = r
        for i in range(255, 1, -1):
            x[i - 1] = (-2 * (v / x[i] + f(x[i])).ln()).sqrt()
        base = v / f(r)                                   # the base strip's width, tail included
        scale = D(2) ** 52
        k = np.array([int(r / base * scale)] + [int(x[i - 1] / x[i] * scale) for i in range(1, 256)], np.uint64)
        w = np.array([float(base / scale)] + [float(x[i] / scale) for i in range(1, 256)])
        fx = np.array([1.0] + [float(f(x[i])) for i in range(1, 256)])
    return k, w, fx, ZIGGURAT_R


#: words drawn at a time for the normals: few enough to stay in the cache
_WORDS = 8192


def _normals(rng: np.random.Generator, n: int, out: np.ndarray | None = None) -> np.ndarray:
    """``n`` standard normals (into ``out`` if given) from ``rng``'s words by the compiled ziggurat,
    in about 0.3 the time ``rng.standard_normal`` takes (not its numbers: it uses the words otherwise).
    The words are drawn a few thousand at a time, those left over carried to the next: the normals
    are the same however they are cut."""
    out = np.empty(n) if out is None else out
    done, spare = 0, np.empty(0, np.uint64)
    while done < n:
        want = min(n - done, _WORDS)
        words = np.concatenate((spare, rng.bit_generator.random_raw(want + want // 32 + 16)))
        filled, used = ziggurat_normals(words, *_ziggurat(), out[done:done + want])
        done += filled
        spare = words[used:]
    return out


def _unit_noise(rng: np.random.Generator, n_steps: int, dt: float, scenario: Scenario, out: np.ndarray) -> float:
    """White unit normals on the half-step grid into ``out``, and the AR(1) coefficient that turns them
    into the scenario's noise (:func:`gearlab._kernels.noise_table`): the band-limited model's
    exp(−2π B dt/2), whose statistics are those of the continuous process whatever dt is; or 0 for
    the per-step model's, one normal held through each step."""
    if scenario.noise_model == "step":
        out[:] = np.repeat(_normals(rng, n_steps + 1), 2)[: 2 * n_steps + 1]
        return 0.0
    _normals(rng, 2 * n_steps + 1, out)                  # out[0] starts it in the stationary distribution
    return math.exp(-2 * math.pi * scenario.noise_bandwidth * dt / 2)


@dataclass(frozen=True)
class ToothErrors:
    """Per-tooth manufacturing errors drawn within an ISO 1328 grade, m.

    ``position`` is each tooth's cumulative pitch error (zero mean over the gear),
    ``slope`` its profile slope deviation across the active profile.
    """

    pinion_position: np.ndarray
    pinion_slope: np.ndarray
    gear_position: np.ndarray
    gear_slope: np.ndarray


def tooth_errors(pair: GearPair, grade: int, rng: np.random.Generator) -> ToothErrors:
    """Draw single pitch and profile slope deviations per tooth, Gaussian with 3σ at the
    tolerance and truncated there, so every tooth passes its grade."""
    out = {}
    for member in ("pinion", "gear"):
        z = getattr(pair, member).teeth
        tol = iso1328_tolerances(pair.module, 2 * getattr(pair.pitch_radius, member), grade)
        f_pt = np.clip(rng.normal(0, tol.single_pitch / 3, z), -tol.single_pitch, tol.single_pitch)
        f_pt -= f_pt.mean()                    # the pitches of a whole gear close
        position = np.cumsum(f_pt)
        out[f"{member}_position"] = position - position.mean()
        out[f"{member}_slope"] = np.clip(rng.normal(0, tol.profile_slope / 3, z),
                                         -tol.profile_slope, tol.profile_slope)
    return ToothErrors(**out)


def _per_tooth_te(pair: GearPair, operating: Operating, table: MeshTable, t: np.ndarray,
                  errors: ToothErrors) -> np.ndarray:
    """Composite TE of the per-tooth errors at times t: the stiffness-weighted mean of the
    errors of the pairs in contact (exact for the total normal force of pairs in parallel).
    A pair's error is the two teeth's position errors plus their profile slope deviations
    across the active profile (u from −½ at the pinion root to ½ at its tip)."""
    f_m = pair.mesh_frequency(operating)
    periods = t * f_m
    phase = periods - np.floor(periods)
    # everything but the tooth indices depends on the phase alone, which repeats every mesh
    # period (exactly, at the automatic step): work per distinct phase, then gather
    unique, where = np.unique(np.round(phase, 12), return_inverse=True)
    k = table.slot_stiffness(unique)                                  # (U, S)
    weight = k / k.sum(axis=1, keepdims=True)                         # load share of each slot
    s0, s1 = pair.path_of_contact
    slots = np.arange(k.shape[1])
    u = (s0 + (unique[:, None] + slots) * pair.base_pitch - (s0 + s1) / 2) / (s1 - s0)  # −½ … ½
    mesh_index = np.floor(periods).astype(np.int64)[:, None] - slots  # which engagement
    ip = np.mod(mesh_index, pair.pinion.teeth)
    ig = np.mod(mesh_index, pair.gear.teeth)
    position = errors.pinion_position[ip] + errors.gear_position[ig]
    slope = errors.pinion_slope[ip] - errors.gear_slope[ig]
    return np.sum(weight[where] * position + (weight * u)[where] * slope, axis=1)


def _streams(seed: int) -> list[np.random.Generator]:
    """The run's independent random streams: TE noise, friction coefficient, contact
    position, per-tooth errors, waviness phases (spawned children are fixed by their
    index, so adding a stream leaves the others' draws unchanged)."""
    return [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(5)]


#: per-tooth waviness phase draws, each scaled to a mean of π rad (taken modulo 2π after)
_PHASE_DRAWS = {
    "uniform": lambda rng, n: rng.uniform(0, 2 * math.pi, n),
    "exponential": lambda rng, n: rng.exponential(math.pi, n),
    "chi-square": lambda rng, n: math.pi * rng.chisquare(1, n),
    "poisson": lambda rng, n: rng.poisson(math.pi, n).astype(float),
    "rayleigh": lambda rng, n: rng.rayleigh(math.sqrt(2 * math.pi), n),
}


def waviness_phases(pair: GearPair, scenario: Scenario) -> np.ndarray:
    """Waviness phase of every tooth, rad: row 0 the pinion's, row 1 the gear's (padded
    to the larger tooth count).

    ``"periodic"`` and ``"sinusoidal"`` waviness give every tooth ``waviness_phase``;
    ``"random"`` draws each tooth's phase from ``waviness_distribution`` with the run's
    seed (its own stream: the other random draws do not change with it).
    """
    zp, zg = pair.pinion.teeth, pair.gear.teeth
    phases = np.full((2, max(zp, zg)), float(scenario.waviness_phase))
    if scenario.waviness == "random":
        draw = _PHASE_DRAWS[scenario.waviness_distribution]
        rng = _streams(scenario.seed)[4]
        phases[0, :zp] = draw(rng, zp)
        phases[1, :zg] = draw(rng, zg)
    return np.mod(phases, 2 * math.pi)


def per_tooth_errors(pair: GearPair, scenario: Scenario) -> ToothErrors | None:
    """The run's per-tooth manufacturing errors (``noise_model="per-tooth"`` with random error),
    drawn from their own stream of the seed; None otherwise."""
    if not (scenario.random_error and scenario.noise_model == "per-tooth"):
        return None
    return tooth_errors(pair, scenario.accuracy_grade, _streams(scenario.seed)[3])


def tooth_table(pair: GearPair, scenario: Scenario) -> np.ndarray:
    """Everything the kernel needs per tooth, shape (8, max(z_p, z_g)): the cosine and sine of
    the pinion's, then the gear's waviness phases (:func:`waviness_phases`), then the position and
    profile-slope errors (m, pinion then gear, :func:`per_tooth_errors`; zeros without them).
    Each pair in contact takes its own two teeth's, so the single-mesh model feels their
    stiffness-weighted mean and the tooth-pair model each pair's own."""
    zp, zg = pair.pinion.teeth, pair.gear.teeth
    table = np.zeros((8, max(zp, zg)))
    phases = waviness_phases(pair, scenario)
    table[0:4:2], table[1:4:2] = np.cos(phases), np.sin(phases)
    errors = per_tooth_errors(pair, scenario)
    if errors is not None:
        table[4, :zp], table[5, :zg] = errors.pinion_position, errors.gear_position
        table[6, :zp], table[7, :zg] = errors.pinion_slope, errors.gear_slope
    return table


def composite_te(pair: GearPair, operating: Operating, table: MeshTable, t: np.ndarray,
                 teeth: np.ndarray) -> np.ndarray:
    """The stiffness-weighted per-tooth error of the pairs in contact at times t, m, from the
    errors a :func:`tooth_table` holds: what ``Response.te`` reports of them."""
    zp, zg = pair.pinion.teeth, pair.gear.teeth
    errors = ToothErrors(pinion_position=teeth[4, :zp], pinion_slope=teeth[6, :zp],
                         gear_position=teeth[5, :zg], gear_slope=teeth[7, :zg])
    return _per_tooth_te(pair, operating, table, t, errors)


def random_excitation(pair: GearPair, operating: Operating, scenario: Scenario, table: MeshTable,
                      dt: float, n_steps: int) -> np.ndarray:
    """The random processes of a run from t = 0, sampled every dt/2, shape (2 n_steps + 1, 3).

    Columns: TE noise (m), friction-coefficient noise (added to μ0; the kernel keeps
    μ ≥ 0 by clipping), contact-position noise (m). A deterministic scenario gets an
    empty (0, 3) array, which the kernel skips. Per-tooth errors are not processes in
    time: they reach the kernel per tooth (:func:`tooth_table`).
    """
    if not scenario.is_random:
        return np.zeros((0, 3))
    rng_e, rng_mu, rng_s = _streams(scenario.seed)[:3]
    # per-tooth errors are deterministic in time once drawn; friction noise is then band-limited
    friction_scenario = (replace(scenario, noise_model="band-limited")
                         if scenario.noise_model == "per-tooth" else scenario)
    rho = scenario.friction_correlation if scenario.random_friction else 0.0
    te_std = scenario.te_noise_std if scenario.random_error and scenario.noise_model != "per-tooth" else 0.0
    w = np.empty((3, 2 * n_steps + 1))                    # the white normals (zeros where none is drawn)
    a, own, shared = np.zeros(3), np.zeros(3), np.zeros(3)
    if te_std or rho:
        a[0] = _unit_noise(rng_e, n_steps, dt, friction_scenario, w[0])
        own[0] = te_std
    else:
        w[0] = 0.0
    if scenario.random_friction:
        for column, rng, std in ((1, rng_mu, scenario.mu_std), (2, rng_s, scenario.contact_noise_std)):
            a[column] = _unit_noise(rng, n_steps, dt, friction_scenario, w[column])
            own[column], shared[column] = math.sqrt(1 - rho * rho) * std, rho * std
    else:
        w[1:] = 0.0
    ext = np.empty((w.shape[1], 3))
    noise_table(w, a, own, shared, ext)
    return ext
