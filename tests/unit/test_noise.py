"""Seed 002: the tooth-pair model, flank waviness, friction power, and the sound pressure levels."""

import dataclasses
import io
import math
import types

import numpy as np
import pytest

from gearlab import Operating, Scenario, _kernels as K, presets, simulate
from gearlab.acoustics import (TransferFunctions, load_transfer_functions, noise_sweep, radiator_estimate,
                               save_transfer_functions, sound_pressure_levels)
from gearlab.excitation import _PHASE_DRAWS, per_tooth_errors, tooth_table, waviness_phases
from gearlab.meshdata import constant_stiffness
from gearlab.model import kernel_parameters, waviness_wavenumber
from gearlab.stiffness import slot_positions

UNITY, OP = presets.unity_pair(), presets.unity_operating()
RANDOM = presets.noise_scenario(waviness="random", waviness_wavenumber=2 * math.pi * 800)


def run(scenario, duration=0.06, op=OP, **kw):
    return simulate(UNITY, op, scenario, duration=duration, **kw)


# -- the tooth-pair model ------------------------------------------------------------------
def test_tooth_pair_equals_single_mesh_when_nothing_tells_the_pairs_apart():
    """Smooth flanks, no loss of contact: one deflection for every pair either way, so the two
    models are the same equations (the load shares are k_i / Σk in both)."""
    sc = presets.noise_scenario(tooth_separation=False)
    a = run(sc)
    b = run(dataclasses.replace(sc, mesh_model="single-mesh"))
    assert np.allclose(a.acceleration.array, b.acceleration.array, rtol=1e-9, atol=1e-9 * np.abs(b.acceleration.array).max())
    assert np.allclose(a.pair_loads, b.pair_loads, rtol=1e-9, atol=1e-6)


def test_pair_loads_add_up_and_follow_contact():
    r = run(RANDOM, op=presets.unity_operating(90.4))             # seed 002's heaviest torque: every pair loaded
    assert np.allclose(r.pair_loads.sum(axis=1), r.mesh_force, rtol=1e-12, atol=1e-9)
    assert r.pair_loads.min() >= 0                               # tooth-pair separation: never pulls
    # a slot out of contact carries nothing (samples on a contact change can go either way)
    phase = np.mod(r.t * r.mesh_frequency, 1.0)
    _, active = slot_positions(UNITY, phase)
    clear = np.min(np.abs(phase[:, None] - r.mesh.breakpoints[None, :]), axis=1) > 1e-6
    assert np.all(r.pair_loads[clear][~active.T[clear]] == 0)
    assert np.all(r.pair_loads[clear][active.T[clear]] > 0)


def test_each_pair_loses_contact_on_its_own():
    """With a waviness deeper than the static deflection, one pair of two can lift off while the
    other carries the whole load; the single-mesh model cannot show that."""
    deep = dataclasses.replace(RANDOM, waviness_pinion=8e-6, waviness_gear=8e-6)
    r = run(deep, op=Operating(4000, 5.0))
    phase = np.mod(r.t * r.mesh_frequency, 1.0)
    _, active = slot_positions(UNITY, phase)
    two = active.all(axis=0)
    lifted = two & (r.pair_loads.min(axis=1) == 0) & (r.mesh_force > 0)
    assert lifted.any()


def _pair_inputs(sc, periods, s):
    """Each slot's displacement input from the geometry, m: waviness h_p + h_g, or the two
    teeth's position errors plus their slope deviations across the path of contact."""
    index = np.floor(periods).astype(int)[None, :] - np.arange(s.shape[0])[:, None]
    ip, ig = index % UNITY.pinion.teeth, index % UNITY.gear.teeth
    if sc.waviness != "smooth":
        rho = UNITY.curvature_radius(0.0)
        kappa = waviness_wavenumber(UNITY, sc)
        ph = waviness_phases(UNITY, sc)
        return (sc.waviness_pinion * np.sin(kappa * (rho.pinion + s) + ph[0, ip])
                + sc.waviness_gear * np.sin(kappa * (rho.gear - s) + ph[1, ig]))
    e = per_tooth_errors(UNITY, sc)
    s0, s1 = UNITY.path_of_contact
    u = (s - (s0 + s1) / 2) / (s1 - s0)
    return e.pinion_position[ip] + e.gear_position[ig] + (e.pinion_slope[ip] - e.gear_slope[ig]) * u


@pytest.mark.parametrize("source", [dict(waviness="random", waviness_gear=0.5e-6),
                                    dict(random_error=True, noise_model="per-tooth", accuracy_grade=8)])
@pytest.mark.parametrize("model", ["tooth-pair", "single-mesh"])
def test_each_pairs_own_displacement_input_quasi_static(source, model):
    """At 100 rpm (f_m = 47 Hz, far below every mode) the mesh is quasi-static:
    Σ k_i (δ + Δ_i) = N, so the DTE moves by −Σ k_i Δ_i / Σ k_i, with Δ_i the input of the
    pair's own two teeth at its own place: flank waviness, or ISO 1328 pitch and profile-slope
    errors. Computed here from the geometry, not from the kernel."""
    op = Operating(100.0, 22.6)
    mesh = constant_stiffness(UNITY, 4e8)                     # equal shares: k_i = k / pairs
    sc = presets.noise_scenario(mesh_model=model, mu_mean=0.0, tooth_separation=False, seed=3, **source)
    excited = run(sc, duration=0.1, op=op, mesh=mesh)
    plain = run(dataclasses.replace(sc, waviness="smooth", random_error=False), duration=0.1, op=op, mesh=mesh)
    periods = excited.t * excited.mesh_frequency
    phase = periods - np.floor(periods)
    s, active = slot_positions(UNITY, phase)                  # (slots, n)
    expected = -np.sum(np.where(active, _pair_inputs(sc, periods, s), 0), axis=0) / active.sum(axis=0)
    change = excited.dte - plain.dte
    # away from the instants where a pair enters or leaves: the input jumps there, and the
    # supports' 3 kHz modes ring for about a millisecond (5 % of a mesh period) after each jump
    inside = np.min(np.abs(phase[:, None] - excited.mesh.breakpoints[None, :]), axis=1) > 0.05
    err = np.abs(change - expected)[inside].max()
    assert err < 0.02 * np.abs(expected).max(), err


@pytest.mark.parametrize("profile", [0.0, 0.5])
def test_friction_power_is_never_positive_and_vanishes_at_the_pitch_point(profile):
    """The generalized friction forces, taken from the kernel's own equations (μ on minus μ off at
    the same state), times the velocities (nominal rotation plus vibration): the power they
    deliver is ≤ 0 at every state of a run, with abrupt or smooth (tanh) reversal, and falls
    to zero as a pair reaches the pitch point in single contact."""
    sc = presets.noise_scenario(waviness="random", sliding_velocity_scale=profile, mu_mean=0.1)
    r = run(sc, duration=0.02)
    mesh = r.mesh
    k_mean = float(np.mean(mesh.stiffness(np.linspace(0, 1, 2001)[:-1])))
    P_on = kernel_parameters(UNITY, OP, sc, k_mean)
    P_off = P_on.copy()
    P_off[K.MU0] = 0.0
    for P in (P_on, P_off):
        P[[K.W_P, K.W_G]] = 0.0                                # no projection: the raw moments
    omega_p = OP.speed_rpm * math.pi / 30
    omega_g = omega_p * UNITY.pinion.teeth / UNITY.gear.teeth
    teeth = tooth_table(UNITY, sc)
    work = np.empty((2, mesh.coefficients.shape[1]))
    inertia = np.array([UNITY.pinion.mass, UNITY.pinion.mass, UNITY.pinion.inertia,
                        UNITY.gear.mass, UNITY.gear.mass, UNITY.gear.inertia])
    power, pitch_distance = [], []
    s_pitch = [(-UNITY.path_of_contact[0] / UNITY.base_pitch - j) % 1.0 for j in range(2)]
    for i in range(len(r.t)):
        t = r.t[i]
        y = np.r_[r.displacement.array[i], r.velocity.array[i]]
        kper = math.floor(t * r.mesh_frequency)
        piece = int(np.searchsorted(mesh.breakpoints, t * r.mesh_frequency - kper, side="right") - 1)
        f = []
        for P in (P_on, P_off):
            dy = np.empty(12)
            K.rhs(t, y, dy, P, mesh.breakpoints, mesh.coefficients, mesh.signs, piece, float(kper),
                  np.zeros((0, 3)), 0.0, 1.0, teeth, work)
            f.append(dy[6:] * inertia)
        gen = f[0] - f[1]                                     # friction forces and moments
        velocity = y[6:] + np.array([0, 0, omega_p, 0, 0, omega_g])
        power.append(float(gen @ velocity))
        phase = t * r.mesh_frequency - kper
        pitch_distance.append(min(abs(phase - p) for p in s_pitch))
    power, pitch_distance = np.array(power), np.array(pitch_distance)
    scale = np.abs(power).max()
    assert scale > 0
    assert power.max() <= 1e-9 * scale
    near = pitch_distance < 0.02
    assert near.sum() >= 5 and np.abs(power[near]).max() < 0.1 * scale


# -- waviness settings ---------------------------------------------------------------------------
def test_sinusoidal_waviness_fits_whole_waves_in_a_base_pitch():
    sc = Scenario(waviness="sinusoidal", waviness_wavenumber=2 * math.pi * 857)
    kappa = waviness_wavenumber(UNITY, sc)
    assert kappa * UNITY.base_pitch / (2 * math.pi) == pytest.approx(8.0)
    assert waviness_wavenumber(UNITY, dataclasses.replace(sc, waviness="periodic")) == 2 * math.pi * 857


@pytest.mark.parametrize("name", sorted(_PHASE_DRAWS))
def test_phase_distributions_have_mean_pi(name):
    draws = _PHASE_DRAWS[name](np.random.default_rng(1), 200_000)
    assert draws.mean() == pytest.approx(math.pi, rel=0.01)


def test_waviness_phases_are_reproducible_and_leave_other_draws_alone():
    a, b = waviness_phases(UNITY, RANDOM), waviness_phases(UNITY, RANDOM)
    assert np.array_equal(a, b) and np.ptp(a[0]) > 1
    assert not np.array_equal(a, waviness_phases(UNITY, dataclasses.replace(RANDOM, seed=1)))
    periodic = waviness_phases(UNITY, dataclasses.replace(RANDOM, waviness="periodic", waviness_phase=1.0))
    assert np.all(periodic == 1.0)
    # the TE noise of a run does not depend on whether the flanks are wavy (the same start for
    # both: random waviness has no periodic steady state to start on)
    noisy = dataclasses.replace(RANDOM, random_error=True)
    assert np.array_equal(run(noisy, 0.01, transient=0.01).te,
                          run(dataclasses.replace(noisy, waviness="smooth"), 0.01, transient=0.01).te)


@pytest.mark.parametrize("field,value", [("mesh_model", "lumped"), ("waviness", "rough"),
                                         ("waviness_distribution", "normal"), ("waviness_pinion", -1e-6),
                                         ("waviness_wavenumber", 0.0), ("sliding_velocity_scale", -1.0),
                                         ("mesh_model", 3)])
def test_bad_waviness_and_model_settings_are_refused_by_name(field, value):
    with pytest.raises((ValueError, TypeError), match=f"Scenario.{field}"):
        Scenario(**{field: value})


# -- sound pressure levels -------------------------------------------------------------------------
def fake_response(accelerations, f_m=1000.0, rate=64_000.0, duration=0.1, teeth=(20, 20)):
    t = np.arange(int(duration * rate)) / rate
    acc = {c: np.zeros_like(t) for c in ("pinion_x", "pinion_y", "gear_x", "gear_y")}
    for name, fn in accelerations.items():
        acc[name] = fn(t)
    pair = types.SimpleNamespace(pinion=types.SimpleNamespace(teeth=teeth[0]),
                                 gear=types.SimpleNamespace(teeth=teeth[1]))
    return types.SimpleNamespace(t=t, acceleration=acc, mesh_frequency=f_m, pair=pair)


def test_level_of_a_pure_tone_is_analytic():
    """a(t) = A sin(2π·2f_m t) through |Γ| gives L = 20 log10(|Γ| A/√2 / 20 µPa) at 2 f_m, and
    the floor elsewhere; LOA and OLOA add in energy."""
    A = 3.0
    r = fake_response({"gear_y": lambda t: A * np.sin(2 * np.pi * 2000 * t),
                       "gear_x": lambda t: A * np.cos(2 * np.pi * 2000 * t)})
    tf = radiator_estimate()
    gamma = float(tf(np.array([2000.0]))[0][0])         # the line lies at 2000 Hz
    lv = sound_pressure_levels(r, tf)
    expected = 20 * math.log10(gamma * A / math.sqrt(2) / 20e-6)
    assert lv.loa[1] == pytest.approx(expected, abs=1e-9) and lv.oloa[1] == pytest.approx(expected, abs=1e-9)
    assert lv.total[1] == pytest.approx(expected + 10 * math.log10(2), abs=1e-9)
    assert lv.loa[[0, 2, 3, 4]].max() < expected - 150            # at the floor: nothing there
    both = sound_pressure_levels(r, tf, member="both")
    assert both.total[1] == pytest.approx(lv.total[1], abs=1e-9)      # the pinion is still


def test_smooth_flanks_radiate_only_mesh_harmonics_and_random_phases_add_lines_between():
    """Seed 002, Fig. 4 and 5: smooth or periodic flanks repeat every mesh period; random
    per-tooth phases repeat only every revolution and fill in the shaft-order lines."""
    smooth = sound_pressure_levels(run(presets.noise_scenario(), 0.1))
    periodic = sound_pressure_levels(run(dataclasses.replace(RANDOM, waviness="periodic"), 0.1))
    random = sound_pressure_levels(run(RANDOM, 0.1))
    for lv in (smooth, periodic):
        assert lv.line_total[lv.non_mesh()].max() < lv.total.min() - 80
    between = random.line_total[random.non_mesh()]
    assert between.max() > smooth.line_total[smooth.non_mesh()].max() + 80
    assert between.max() > random.total.min() - 40
    # and the lines between sit on shaft orders: f_m / 28 apart
    loud = random.line_frequencies[random.non_mesh()][between > between.max() - 20]
    order = loud / (random.mesh_frequency / 28)
    assert np.allclose(order, np.round(order), atol=1e-6)


def test_non_mesh_lines_rise_6_db_per_doubling_of_the_waviness():
    """Seed 002: "with an octave increase in H there is a 6 dB increase … at non-mesh harmonics": a
    property of its linear model (with separation allowed, 2 µm unloads the teeth 3.6 % of the time)."""
    linear = dataclasses.replace(RANDOM, tooth_separation=False)
    a = sound_pressure_levels(run(linear, 0.1))
    b = sound_pressure_levels(run(dataclasses.replace(linear, waviness_pinion=2e-6), 0.1))
    mask = a.non_mesh() & (a.line_total > a.line_total[a.non_mesh()].max() - 20)
    rise = np.median(b.line_total[mask] - a.line_total[mask])
    assert rise == pytest.approx(20 * math.log10(2), abs=0.5)


def test_doubling_the_torque_raises_the_mesh_harmonics_6_db():
    """Seed 002: "almost 6 dB … with a doubling of T" (accept 4-8 dB). On smooth flanks every
    excitation (k(t) and the friction) is proportional to the load, so the model is linear in T
    while the teeth stay in contact: 20 log10 2 = 6.02 dB at every harmonic."""
    s = noise_sweep(UNITY, OP, presets.noise_scenario(), "torque", [22.6, 45.2, 90.4], duration=0.05, workers=1)
    slope = s.per_doubling()
    assert np.all((slope > 4) & (slope < 8))
    assert slope == pytest.approx(np.full(5, 20 * math.log10(2)), abs=0.05)


def test_levels_are_reproducible_from_the_seed():
    a = sound_pressure_levels(run(RANDOM, 0.03))
    b = sound_pressure_levels(run(RANDOM, 0.03))
    c = sound_pressure_levels(run(dataclasses.replace(RANDOM, seed=9), 0.03))
    assert np.array_equal(a.line_total, b.line_total)
    assert not np.array_equal(a.line_total, c.line_total)


# -- transfer functions ------------------------------------------------------------------------------
def test_transfer_functions_round_trip_and_interpolate_log_log(tmp_path):
    tf = TransferFunctions(np.array([100.0, 1000.0, 10000.0]), np.array([0.01, 0.1, 1.0]),
                           np.array([0.2, 0.2, 0.2]), source="test")
    save_transfer_functions(tmp_path / "tf.csv", tf)
    back = load_transfer_functions(tmp_path / "tf.csv")
    assert np.allclose(back.loa, tf.loa) and "measured" in back.source and not back.is_estimate
    loa, oloa = back([316.227766])
    assert loa[0] == pytest.approx(0.0316227766) and oloa[0] == pytest.approx(0.2)
    assert radiator_estimate().is_estimate and "estimate" in sound_pressure_levels(run(RANDOM, 0.01)).transfer_functions.source


@pytest.mark.parametrize("text,needle", [
    ("f,loa,oloa\n1,1,1\n2,1,1\n", "header must be"),
    ("frequency_Hz,loa_Pa_per_m_s2,oloa_Pa_per_m_s2\n100,0.1,0.1\n", "length >= 2"),
    ("frequency_Hz,loa_Pa_per_m_s2,oloa_Pa_per_m_s2\n100,0.1,0.1\n50,0.1,0.1\n", "increase strictly"),
    ("frequency_Hz,loa_Pa_per_m_s2,oloa_Pa_per_m_s2\n100,-0.1,0.1\n200,0.1,0.1\n", "positive"),
    ("frequency_Hz,loa_Pa_per_m_s2,oloa_Pa_per_m_s2\n100,nan,0.1\n200,0.1,0.1\n", "positive and finite"),
    ("frequency_Hz,loa_Pa_per_m_s2,oloa_Pa_per_m_s2\n100,abc,0.1\n", "not numeric"),
    ("frequency_Hz,loa_Pa_per_m_s2,oloa_Pa_per_m_s2\n100,0.1\n", "expected 3"),
    ("", "empty"),
])
def test_bad_transfer_function_files_are_refused_clearly(text, needle):
    with pytest.raises(ValueError, match=needle):
        load_transfer_functions(io.StringIO(text))


def test_binary_and_missing_transfer_function_files(tmp_path):
    (tmp_path / "b.csv").write_bytes(b"\x89PNG\x00\xff\xfe")
    for path, needle in ((tmp_path / "b.csv", "not a text CSV"), (tmp_path / "none.csv", "cannot read")):
        with pytest.raises(ValueError, match=needle):
            load_transfer_functions(path)


def test_a_harmonic_outside_the_transfer_functions_is_an_error_not_an_extrapolation():
    tf = TransferFunctions(np.array([100.0, 5000.0]), np.ones(2), np.ones(2), source="narrow")
    with pytest.raises(ValueError, match="5600 Hz is outside"):
        sound_pressure_levels(run(RANDOM, 0.01), tf)
    assert sound_pressure_levels(run(RANDOM, 0.01), tf, harmonics=2).line_frequencies.max() <= 5000


@pytest.mark.parametrize("kw,needle", [({"harmonics": 0}, "harmonics"), ({"member": "shaft"}, "member"),
                                       ({"transfer_functions": "tf.csv"}, "TransferFunctions")])
def test_bad_sound_level_arguments(kw, needle):
    with pytest.raises((ValueError, TypeError), match=needle):
        sound_pressure_levels(run(RANDOM, 0.01), **kw)


@pytest.mark.parametrize("kw,needle", [({"parameter": "colour", "values": [1, 2]}, "parameter"),
                                       ({"parameter": "torque", "values": [22.6]}, "at least two"),
                                       ({"parameter": "torque", "values": [22.6, -1]}, "positive"),
                                       ({"parameter": "speed", "values": "fast"}, "numbers"),
                                       ({"parameter": "waviness", "values": [1e-6, 2e-6]}, "not 'smooth'")])
def test_bad_noise_sweeps_are_refused(kw, needle):
    with pytest.raises(ValueError, match=needle):
        noise_sweep(UNITY, OP, presets.noise_scenario(), duration=0.01, workers=1, **kw)


# -- the default radiator: a baffled piston, valid across the band ---------------------------
def test_the_piston_radiator_tends_to_the_compact_formula_at_low_ka():
    from gearlab.acoustics import AIR_DENSITY
    tf = radiator_estimate(area=0.05, distance=0.152)
    compact = AIR_DENSITY * 0.05 / (2 * np.pi * 0.152)
    assert tf(np.array([5.0]))[0][0] == pytest.approx(compact, rel=1e-3)


def test_the_piston_radiates_rho_c_s_v2_at_high_ka():
    from gearlab.acoustics import AIR_DENSITY, SOUND_SPEED
    S, r, f = 0.05, 0.152, 50e3
    gamma = radiator_estimate(area=S, distance=r)(np.array([f]))[0][0]
    v = 1.0 / (2 * np.pi * f)                            # 1 m/s² RMS
    power = (gamma * 1.0) ** 2 / (AIR_DENSITY * SOUND_SPEED) * 2 * np.pi * r**2
    assert power == pytest.approx(AIR_DENSITY * SOUND_SPEED * S * v**2, rel=0.02)


@pytest.mark.parametrize("ka", [0.3, 1.0, 2.0, 5.0])
def test_the_piston_resistance_equals_its_radiated_directivity(ka):
    """R(ka) = 1 − J₁(2ka)/(ka) against the power of the far-field pattern 2J₁(ka sin θ)/(ka sin θ)
    integrated over the half space (an independent route to the same number)."""
    from scipy.integrate import quad
    from scipy.special import j1
    from gearlab.acoustics import piston_resistance

    def pattern(theta):
        x = ka * np.sin(theta)
        d = 1.0 if x < 1e-9 else 2 * j1(x) / x
        return d * d * np.sin(theta)
    integral, _ = quad(pattern, 0, np.pi / 2, limit=200)
    # W / (ρ c S v²) = (ka)² / 2 × ∫ D² sin θ dθ for a baffled piston
    assert float(piston_resistance(ka)) == pytest.approx(ka**2 / 2 * integral, rel=1e-6)


def test_every_level_still_says_it_is_an_estimate():
    tf = radiator_estimate()
    assert tf.is_estimate and tf.source.startswith("estimate: baffled piston")


def test_implausible_results_are_warned_about_and_plausible_ones_are_not():
    """Issue 18, finding 8: within the dashboards' ranges the unity pair at 6000 N·m gives a DTE
    of a whole module and levels of a jet engine; both are said, an ordinary run says nothing."""
    import warnings

    from gearlab.params import ImplausibleWarning
    heavy = presets.unity_operating(6000.0)
    with pytest.warns(ImplausibleWarning, match=r"the DTE reaches 3.\d+ mm, 9\d% of the module"):
        r = run(presets.noise_scenario(), 0.05, op=heavy)
    with pytest.warns(ImplausibleWarning, match=r"a mesh harmonic reaches 1[5-9]\d\.\d dB"):
        sound_pressure_levels(r)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ImplausibleWarning)
        sound_pressure_levels(run(presets.noise_scenario(), 0.05))           # seed 002's 22.6 N·m
