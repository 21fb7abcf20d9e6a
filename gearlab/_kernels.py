"""Every numba-compiled function of gearlab: the equations of motion and fixed-step RK4.

Float64 arrays and scalars only; nothing here knows about dataclasses. ``model.py``
packs the parameters into the vector ``P`` (:data:`PARAMETERS`) and the mesh into a
periodic piecewise-Chebyshev table. All functions are ``cache=True`` so a process
pays the compile once per installation.

State y (12): x_p, y_p, θ_p, x_g, y_g, θ_g, then their velocities. x is off the
line of action (LOA), y along it; θ_g is positive in the gear's direction of rotation.
"""

import math

import numpy as np
from numba import njit

#: The parameter vector P, slot by slot: (name, symbol, SI unit, section of docs/physics.md).
#: This table is the one definition of P: the index constants below follow its order (a test
#: checks it), and :func:`gearlab.model.kernel_parameters` fills every slot by name, once.
PARAMETERS = (
    ("INV_M_P", "1/m_p", "1/kg", "Coordinates and frame"),
    ("INV_M_G", "1/m_g", "1/kg", "Coordinates and frame"),
    ("INV_I_P", "1/I_p", "1/(kg·m²)", "Coordinates and frame"),
    ("INV_I_G", "1/I_g", "1/(kg·m²)", "Coordinates and frame"),
    ("RB_P", "r_bp", "m", "Forces and arms"),
    ("RB_G", "r_bg", "m", "Forces and arms"),
    ("KX_P", "k_xp", "N/m", "Coordinates and frame"),
    ("KY_P", "k_yp", "N/m", "Coordinates and frame"),
    ("KX_G", "k_xg", "N/m", "Coordinates and frame"),
    ("KY_G", "k_yg", "N/m", "Coordinates and frame"),
    ("CX_P", "c_xp", "N·s/m", "Coordinates and frame"),
    ("CY_P", "c_yp", "N·s/m", "Coordinates and frame"),
    ("CX_G", "c_xg", "N·s/m", "Coordinates and frame"),
    ("CY_G", "c_yg", "N·s/m", "Coordinates and frame"),
    ("C_MESH", "c_m", "N·s/m", "Forces and arms"),
    ("T_P", "T_p", "N·m", "Forces and arms"),
    ("T_G", "T_g = T_p r_bg / r_bp", "N·m", "Forces and arms"),
    ("RHO_P0", "ρ_p(0), pinion flank curvature radius at the pitch point", "m", "Forces and arms"),
    ("RHO_G0", "ρ_g(0), gear flank curvature radius at the pitch point", "m", "Forces and arms"),
    ("T_MESH", "T_m = 1/f_m", "s", "Mesh stiffness"),
    ("S_START", "s_A, start of the path of contact from the pitch point", "m", "Mesh stiffness"),
    ("P_BASE", "p_b, base pitch", "m", "Mesh stiffness"),
    ("E_MEAN", "e_0, mean transmission error", "m", "Forces and arms"),
    ("E_AMP", "e_a, transmission error amplitude", "m", "Forces and arms"),
    ("OMEGA_M", "ω_m = 2π f_m", "rad/s", "Forces and arms"),
    ("E_PHASE", "φ_e, transmission error phase", "rad", "Forces and arms"),
    ("MU0", "μ_0, mean friction coefficient", "1", "Forces and arms"),
    ("SEPARATION", "teeth may separate (0 or 1)", "1", "Forces and arms"),
    ("W_P", "I_p / (I_p + I_g r²), rigid-rotation weight of the pinion", "1", "Coordinates and frame"),
    ("W_G", "I_g r / (I_p + I_g r²), rigid-rotation weight of the gear", "1", "Coordinates and frame"),
    ("INV_T_MESH", "f_m = 1/T_m", "1/s", "Mesh stiffness"),
    ("TOOTH_PAIR", "one spring per tooth pair (0 or 1)", "1", "Seed 002: one spring per tooth pair, waviness, sound"),
    ("FRICTION_RATE", "(Ω_p + Ω_g) / v_0, friction smoothing rate along the path", "1/m",
     "Seed 002: one spring per tooth pair, waviness, sound"),
    ("H_P", "H_p, pinion waviness amplitude", "m", "Seed 002: one spring per tooth pair, waviness, sound"),
    ("H_G", "H_g, gear waviness amplitude", "m", "Seed 002: one spring per tooth pair, waviness, sound"),
    ("KAPPA", "κ, waviness wave number", "rad/m", "Seed 002: one spring per tooth pair, waviness, sound"),
    ("Z_P", "z_p, pinion teeth", "1", "Coordinates and frame"),
    ("Z_G", "z_g, gear teeth", "1", "Coordinates and frame"),
    ("TOOTH_ERRORS", "per-tooth ISO 1328 errors (0 or 1)", "1", "Forces and arms"),
    ("S_MID", "middle of the path of contact from the pitch point", "m", "Mesh stiffness"),
    ("INV_PATH", "1 / length of the path of contact", "1/m", "Mesh stiffness"),
    ("Q_LIMIT", "q (compression) past which a run is stopped as growing without bound", "m", "Integration"),
    ("BACKLASH", "b, backlash along the line of action (0: no back flanks)", "m", "Backlash and tip relief"),
    ("S_END", "s_E, end of the path of contact from the pitch point", "m", "Mesh stiffness"),
    ("RELIEF_P", "C_p, pinion tip relief at its tip", "m", "Backlash and tip relief"),
    ("RELIEF_LEN_P", "L_p, length of the path over which the pinion relief applies", "m", "Backlash and tip relief"),
    ("RELIEF_POW_P", "1 (linear) or 2 (parabolic) pinion relief", "1", "Backlash and tip relief"),
    ("RELIEF_G", "C_g, gear tip relief at its tip", "m", "Backlash and tip relief"),
    ("RELIEF_LEN_G", "L_g, length of the path over which the gear relief applies", "m", "Backlash and tip relief"),
    ("RELIEF_POW_G", "1 (linear) or 2 (parabolic) gear relief", "1", "Backlash and tip relief"),
)
N_PARAMS = len(PARAMETERS)
(INV_M_P, INV_M_G, INV_I_P, INV_I_G, RB_P, RB_G, KX_P, KY_P, KX_G, KY_G, CX_P, CY_P, CX_G, CY_G,
 C_MESH, T_P, T_G, RHO_P0, RHO_G0, T_MESH, S_START, P_BASE, E_MEAN, E_AMP, OMEGA_M, E_PHASE, MU0,
 SEPARATION, W_P, W_G, INV_T_MESH, TOOTH_PAIR, FRICTION_RATE, H_P, H_G, KAPPA, Z_P, Z_G, TOOTH_ERRORS,
 S_MID, INV_PATH, Q_LIMIT, BACKLASH, S_END, RELIEF_P, RELIEF_LEN_P, RELIEF_POW_P, RELIEF_G, RELIEF_LEN_G,
 RELIEF_POW_G) = range(N_PARAMS)

# rows of the per-tooth table: cosine and sine of the waviness phases, then position and
# profile-slope errors (m)
(TEETH_COS_P, TEETH_SIN_P, TEETH_COS_G, TEETH_SIN_G, TEETH_POS_P, TEETH_POS_G, TEETH_SLOPE_P,
 TEETH_SLOPE_G) = range(8)

# columns of the tabulated random excitation, sampled every half step
EXT_E, EXT_MU, EXT_S = 0, 1, 2

#: the functions the integration calls at every stage: they allocate nothing, so they are
#: compiled without numba's reference counting, whose atomic increments and decrements of
#: every array argument otherwise cost more than the arithmetic (measured: 4×, see
#: benchmarks/bench_kernel.py)
_leaf = njit(cache=True, error_model="numpy", _nrt=False)


# the mesh geometry of one instant, as the right-hand side uses it (:func:`_geometry`): per pair
# slot its stiffness (N/m), friction direction (±1, 0 out of contact), friction direction times
# the smoothing factor, place s on the line of action (m), tip-relief loss (m), and the sine and
# cosine of the waviness angles κ(ρ_p + s) and κ(ρ_g − s), in blocks of one value per slot; then
# sin(ω_m t + φ_e)
(GEO_K, GEO_SIGN, GEO_FRICTION, GEO_S, GEO_RELIEF, GEO_SIN_P, GEO_COS_P, GEO_SIN_G,
 GEO_COS_G) = range(9)
GEO_BLOCKS = 9


@_leaf
def _clenshaw(c, piece, j, x):
    """Chebyshev series sum_k c[piece, j, k] T_k(x)."""
    b1 = 0.0
    b2 = 0.0
    for k in range(c.shape[2] - 1, 0, -1):
        b1, b2 = 2.0 * x * b1 - b2 + c[piece, j, k], b1
    return x * b1 - b2 + c[piece, j, 0]


@_leaf
def _geometry(t, piece, kper, P, bp, coef, sign, geo, row):
    """Write into ``geo[row]`` (``GEO_BLOCKS`` × slots + 1 values, see ``GEO_*``) the mesh
    geometry at instant t, on table piece ``piece`` of mesh period ``kper``: everything of the
    right-hand side that depends on time alone, so that it can be tabulated once per mesh period."""
    n_slots = coef.shape[1]
    phase = t * P[INV_T_MESH] - kper
    a = bp[piece]
    b = bp[piece + 1]
    xc = (2.0 * phase - a - b) / (b - a)
    for j in range(n_slots):
        sg = sign[piece, j]
        s = P[S_START] + (phase + j) * P[P_BASE]
        k = 0.0
        friction = 0.0
        relief = 0.0
        if sg != 0.0:
            k = _clenshaw(coef, piece, j, xc)
            friction = sg * math.tanh(P[FRICTION_RATE] * abs(s)) if P[FRICTION_RATE] != 0.0 else sg
            if P[RELIEF_P] != 0.0:                       # material taken off near each tip
                x = (s - P[S_END]) / P[RELIEF_LEN_P] + 1.0
                if x > 0.0:
                    relief += P[RELIEF_P] * x ** P[RELIEF_POW_P]
            if P[RELIEF_G] != 0.0:
                x = (P[S_START] - s) / P[RELIEF_LEN_G] + 1.0
                if x > 0.0:
                    relief += P[RELIEF_G] * x ** P[RELIEF_POW_G]
        geo[row, GEO_K * n_slots + j] = k
        geo[row, GEO_SIGN * n_slots + j] = sg
        geo[row, GEO_FRICTION * n_slots + j] = friction
        geo[row, GEO_S * n_slots + j] = s
        geo[row, GEO_RELIEF * n_slots + j] = relief
        wavy = P[H_P] != 0.0 or P[H_G] != 0.0
        geo[row, GEO_SIN_P * n_slots + j] = math.sin(P[KAPPA] * (P[RHO_P0] + s)) if wavy else 0.0
        geo[row, GEO_COS_P * n_slots + j] = math.cos(P[KAPPA] * (P[RHO_P0] + s)) if wavy else 0.0
        geo[row, GEO_SIN_G * n_slots + j] = math.sin(P[KAPPA] * (P[RHO_G0] - s)) if wavy else 0.0
        geo[row, GEO_COS_G * n_slots + j] = math.cos(P[KAPPA] * (P[RHO_G0] - s)) if wavy else 0.0
    geo[row, GEO_BLOCKS * n_slots] = math.sin(P[OMEGA_M] * t + P[E_PHASE])


@njit(cache=True, error_model="numpy")
def rhs(t, y, dy, P, bp, coef, sign, piece, kper, ext, t0, half, teeth, work):
    """Right-hand side of the equations of motion, each pair in or out of contact by the sign
    of its gap at this instant (see :func:`_forces`); writes dy and returns the mesh force N.
    ``work`` is (2, slots) or larger."""
    n_slots = coef.shape[1]
    contact = np.ones(n_slots + 2)
    scratch = np.empty((3, n_slots + 2))
    geo = np.empty((1, GEO_BLOCKS * n_slots + 1))
    _geometry(t, piece, kper, P, bp, coef, sign, geo, 0)
    n = _forces(y, dy, P, geo, 0, kper, _noise(t, ext, t0, half), teeth, scratch, contact, True)
    for r in range(2):
        for j in range(n_slots):
            work[r, j] = scratch[r, j]
    return n


#: small functions of the right-hand side that :func:`_forces` and :func:`_gaps` share, inlined
#: into both (a call would cost more than their arithmetic)
_inline = njit(cache=True, error_model="numpy", _nrt=False, inline="always")


@_inline
def _noise(t, ext, t0, half):
    """The random excitation at instant t (TE noise, m; friction-coefficient noise; contact-position
    noise, m), linearly interpolated between its half-step samples; zeros for a deterministic run."""
    if ext.shape[0] <= 1:
        return 0.0, 0.0, 0.0
    f = (t - t0) * (1.0 / half)
    i = int(f)
    if f < 0.0:
        i = 0
    elif i > ext.shape[0] - 2:
        i = ext.shape[0] - 2
    w = f - i
    return ((1.0 - w) * ext[i, EXT_E] + w * ext[i + 1, EXT_E], (1.0 - w) * ext[i, EXT_MU] + w * ext[i + 1, EXT_MU],
            (1.0 - w) * ext[i, EXT_S] + w * ext[i + 1, EXT_S])


@_inline
def _deflection(delta, P, geo, row, n_slots, j, m, teeth, wavy, errors):
    """Deflection of pair slot j (in contact) for the mesh deflection delta (m): less the tip relief of
    its two teeth, plus their waviness and manufacturing errors (tooth indices from mesh period m)."""
    dj = delta - geo[row, GEO_RELIEF * n_slots + j]
    if wavy or errors:
        ip = (m - j) % int(P[Z_P])                   # the pinion and gear teeth of this pair
        ig = (m - j) % int(P[Z_G])
        if wavy:                                     # sin(κ(ρ + s) + φ) of each tooth's phase φ
            dj += (P[H_P] * (geo[row, GEO_SIN_P * n_slots + j] * teeth[TEETH_COS_P, ip]
                             + geo[row, GEO_COS_P * n_slots + j] * teeth[TEETH_SIN_P, ip])
                   + P[H_G] * (geo[row, GEO_SIN_G * n_slots + j] * teeth[TEETH_COS_G, ig]
                               + geo[row, GEO_COS_G * n_slots + j] * teeth[TEETH_SIN_G, ig]))
        if errors:
            s = geo[row, GEO_S * n_slots + j]        # pitch position, and profile slope across the path
            dj += (teeth[TEETH_POS_P, ip] + teeth[TEETH_POS_G, ig]
                   + (teeth[TEETH_SLOPE_P, ip] - teeth[TEETH_SLOPE_G, ig]) * (s - P[S_MID]) * P[INV_PATH])
    return dj


@_leaf
def _gaps(t, q, qd, P, geo, row, kper, ext, t0, half, teeth, work):
    """The gaps of :func:`_forces` alone, into ``work[2]``, for DTE q (m) and its rate qd (m/s):
    all that locating a contact change needs. (``_forces`` works them out in its own loop over the
    pairs, with their loads: calling this from it was measured 7 % slower per step.)"""
    n_slots = (geo.shape[1] - 1) // GEO_BLOCKS
    delta = q + P[E_MEAN] + P[E_AMP] * geo[row, GEO_BLOCKS * n_slots] + _noise(t, ext, t0, half)[0]
    ktot = 0.0
    for j in range(n_slots):
        ktot += geo[row, GEO_K * n_slots + j]
    inv_k = 1.0 / ktot if ktot > 0.0 else 0.0
    cq = P[C_MESH] * qd * inv_k
    wavy = P[H_P] != 0.0 or P[H_G] != 0.0
    errors = P[TOOTH_ERRORS] != 0.0
    kd = 0.0
    for j in range(n_slots):
        work[2, j] = 0.0
        if geo[row, GEO_SIGN * n_slots + j] != 0.0:
            dj = _deflection(delta, P, geo, row, n_slots, j, int(kper), teeth, wavy, errors)
            work[2, j] = min(dj, dj + cq)
            kd += geo[row, GEO_K * n_slots + j] * dj
    lumped = kd * inv_k
    work[2, n_slots] = min(lumped, lumped + cq)
    work[2, n_slots + 1] = min(-(lumped + P[BACKLASH]), -(lumped + P[BACKLASH] + cq))


@_leaf
def _forces(y, dy, P, geo, row, kper, noise, teeth, work, contact, decide):
    """Right-hand side of the equations of motion at an instant whose mesh geometry ``geo[row]``
    (of mesh period ``kper``, see :func:`_geometry`) and random excitation ``noise`` (:func:`_noise`:
    the RK4 stages that share an instant share it) are given; writes dy and returns the mesh force N.

    Contact and friction direction are constant within a piece of the mesh table, which is
    what lets RK4 keep its order across contact changes. ``teeth`` holds, per pinion and gear
    tooth, the waviness phase and the manufacturing errors (rows ``TEETH_*``); each pair's
    deflection takes its own two teeth's. On return ``work[0]`` holds each pair slot's
    stiffness, ``work[1]`` its normal load and ``work[2]`` its *gap* g_j = min(d_j, d_j + c q̇ / k),
    positive in contact (``work[2, slots]`` the lumped mesh's, ``work[2, slots + 1]`` the back
    flanks'; :func:`_gaps` computes them alone). With tooth separation, ``contact[j]`` (``contact[slots]`` for the lumped mesh,
    ``contact[slots + 1]`` for the back flanks) says whether a pair is in contact: held fixed
    over a (sub)step, so that RK4 keeps its order (the step ends where a gap crosses zero); with
    ``decide`` it is set here from the gaps. Each pair's deflection loses the tip relief of its
    two teeth at its place on the path.
    """
    rbp = P[RB_P]
    rbg = P[RB_G]
    n_slots = (geo.shape[1] - 1) // GEO_BLOCKS
    e_noise, mu_noise, s_noise = noise
    e = P[E_MEAN] + P[E_AMP] * geo[row, GEO_BLOCKS * n_slots] + e_noise
    mu = P[MU0] + mu_noise
    if mu < 0.0:
        mu = 0.0

    q = y[1] - y[4] + rbp * y[2] - rbg * y[5]          # relative LOA displacement (DTE)
    qd = y[7] - y[10] + rbp * y[8] - rbg * y[11]
    delta = q + e

    ktot = 0.0
    for j in range(n_slots):
        work[0, j] = geo[row, GEO_K * n_slots + j]
        ktot += work[0, j]
    inv_k = 1.0 / ktot if ktot > 0.0 else 0.0
    cq = P[C_MESH] * qd * inv_k                          # the mesh damping, shared like the stiffness
    per_pair = P[TOOTH_PAIR] != 0.0
    separation = P[SEPARATION] != 0.0
    wavy = P[H_P] != 0.0 or P[H_G] != 0.0
    errors = P[TOOTH_ERRORS] != 0.0
    m = int(kper)
    n = 0.0
    kd = 0.0                                             # Σ k_j d_j, for the lumped mesh and the back flanks
    for j in range(n_slots):
        work[1, j] = 0.0
        work[2, j] = 0.0
        if geo[row, GEO_SIGN * n_slots + j] == 0.0:
            continue
        dj = _deflection(delta, P, geo, row, n_slots, j, m, teeth, wavy, errors)   # this pair's deflection
        nj = work[0, j] * (dj + cq)
        kd += work[0, j] * dj
        work[2, j] = min(dj, dj + cq)
        if per_pair and separation:
            if decide:
                contact[j] = 1.0 if work[2, j] > 0.0 else 0.0
            if contact[j] == 0.0:
                nj = 0.0
        work[1, j] = nj
        n += nj
    lumped = kd * inv_k                                  # the stiffness-weighted deflection
    if not per_pair:
        # one mesh spring: lumped loss of contact, load shared in proportion to stiffness
        work[2, n_slots] = min(lumped, lumped + cq)
        if separation:
            if decide:
                contact[n_slots] = 1.0 if work[2, n_slots] > 0.0 else 0.0
            if contact[n_slots] == 0.0:
                n = 0.0
        for j in range(n_slots):
            work[1, j] = work[0, j] * inv_k * n

    # sliding friction of each pair, reversing at the pitch point, on its own moment arms
    ffx = 0.0                                            # friction on the pinion, +x
    tp = 0.0
    tg = 0.0
    if mu != 0.0:
        for j in range(n_slots):
            fj = geo[row, GEO_FRICTION * n_slots + j] * mu * work[1, j]
            s = geo[row, GEO_S * n_slots + j] + s_noise
            ffx += fj
            tp += fj * (P[RHO_P0] + s)
            tg += fj * (P[RHO_G0] - s)
    if P[BACKLASH] > 0.0 and separation:
        # the back flanks: in contact past the backlash, with the drive side's stiffness and
        # damping, and no friction; their load is negative (it pushes the teeth apart)
        work[2, n_slots + 1] = min(-(lumped + P[BACKLASH]), -(lumped + P[BACKLASH] + cq))
        if decide:
            contact[n_slots + 1] = 1.0 if work[2, n_slots + 1] > 0.0 else 0.0
        if contact[n_slots + 1] != 0.0:
            back = ktot * (lumped + P[BACKLASH] + cq)
            n += back
            for j in range(n_slots):
                work[1, j] += work[0, j] * inv_k * back
    for k in range(6):
        dy[k] = y[k + 6]
    dy[6] = (-P[KX_P] * y[0] - P[CX_P] * y[6] + ffx) * P[INV_M_P]
    dy[7] = (-P[KY_P] * y[1] - P[CY_P] * y[7] - n) * P[INV_M_P]
    dy[9] = (-P[KX_G] * y[3] - P[CX_G] * y[9] - ffx) * P[INV_M_G]
    dy[10] = (-P[KY_G] * y[4] - P[CY_G] * y[10] + n) * P[INV_M_G]
    ap = (P[T_P] - rbp * n - tp) * P[INV_I_P]
    ag = (-P[T_G] + rbg * n + tg) * P[INV_I_G]
    # remove the rigid-body rotation (mass-orthogonal projection): the drive holds
    # the mean speed, so only the relative rotation vibrates
    arb = P[W_P] * ap + P[W_G] * ag
    dy[8] = ap - arb
    dy[11] = ag - arb * rbp / rbg
    return n


@_leaf
def _rk4(t, h, y, P, geo, mid, end, kper, ext, t0, half, teeth, work, contact, k1, k2, k3, k4, tmp, n1):
    """One classical RK4 step of length h from (t, y), in place, with the mesh geometry at its
    middle and end in rows ``mid`` and ``end`` of ``geo``; k1 must hold f(t, y) and n1 the mesh force there. Returns the impulse
    of the mesh force over the step by the same quadrature, h (n1 + 2 n2 + 2 n3 + n4) / 6, N·s, and the random
    excitation at the step's end (for the right-hand side there)."""
    noise = _noise(t + 0.5 * h, ext, t0, half)
    for i in range(12):
        tmp[i] = y[i] + 0.5 * h * k1[i]
    n2 = _forces(tmp, k2, P, geo, mid, kper, noise, teeth, work, contact, False)
    for i in range(12):
        tmp[i] = y[i] + 0.5 * h * k2[i]
    n3 = _forces(tmp, k3, P, geo, mid, kper, noise, teeth, work, contact, False)
    noise = _noise(t + h, ext, t0, half)
    for i in range(12):
        tmp[i] = y[i] + h * k3[i]
    n4 = _forces(tmp, k4, P, geo, end, kper, noise, teeth, work, contact, False)
    for i in range(12):
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    return h / 6.0 * (n1 + 2.0 * n2 + 2.0 * n3 + n4), noise


@_leaf
def _locate(mid_phase, bp):
    """Mesh period index and table piece that contain ``mid_phase`` (binary search)."""
    kper = math.floor(mid_phase)
    f = mid_phase - kper
    lo = 0
    hi = bp.shape[0] - 2
    while lo < hi:
        m = (lo + hi + 1) // 2
        if f >= bp[m]:
            lo = m
        else:
            hi = m - 1
    return kper, lo


@_leaf
def _next_break(ta, tb, tm, inv_tm, bp):
    """The first mesh-table breakpoint after ta (the end of ta's piece), or tb if that comes first.

    Phases are nudged by 1e-9 of a mesh period: far above the rounding of t / T_m at any
    phase a run reaches (a step just on a breakpoint belongs to the piece after it), far
    below anything physical. The result is always later than ta, so every loop advances.
    """
    kper, piece = _locate(ta * inv_tm + 1e-9, bp)
    nxt = (kper + bp[piece + 1]) * tm
    if nxt > tb - 1e-9 * tm or nxt <= ta:
        nxt = tb
    return nxt


@_leaf
def _plan_step(t, dt, P, bp, coef, sign, offset, length, piece, kper, geo, first):
    """Cut the step [t, t + dt] at the mesh-table breakpoints it contains, from row ``first`` on:
    per sub-step its start (``offset`` from t), ``length``, table ``piece`` and mesh period, and in
    rows 3 row … 3 row + 2 of ``geo`` the mesh geometry at its start, middle and end (the instants RK4 evaluates).
    Returns the number of sub-steps and whether the last one's piece goes on past t + dt (so that
    the right-hand side at the step's end is the next step's first)."""
    tm = P[T_MESH]
    inv_tm = P[INV_T_MESH]
    tb = t + dt
    ta = t
    row = first
    while True:
        nxt = _next_break(ta, tb, tm, inv_tm, bp)
        kp, pc = _locate(0.5 * (ta + nxt) * inv_tm, bp)
        h = nxt - ta
        offset[row] = ta - t
        length[row] = h
        piece[row] = pc
        kper[row] = kp
        _geometry(ta, pc, kp, P, bp, coef, sign, geo, 3 * row)
        _geometry(ta + 0.5 * h, pc, kp, P, bp, coef, sign, geo, 3 * row + 1)
        _geometry(ta + h, pc, kp, P, bp, coef, sign, geo, 3 * row + 2)
        row += 1
        if nxt >= tb:
            break
        ta = nxt
    kn, pn = _locate(tb * inv_tm + 1e-9, bp)
    return row - first, kn == kper[row - 1] and pn == piece[row - 1]


@_leaf
def _max_substeps(dt, P, bp):
    """An upper bound on the sub-steps of one step of length dt."""
    return (bp.shape[0] - 1) * (int(dt * P[INV_T_MESH]) + 2) + 1


@njit(cache=True, error_model="numpy")
def periodic_plan(n_per, P, bp, coef, sign):
    """The sub-step plan (see :func:`_plan_step`) of every step of one mesh period cut into
    ``n_per`` equal steps, period-relative: steps n and n + n_per share it. Returns (first
    sub-step of each step, with the total last; whether each step's end continues its last
    piece; offsets, lengths, pieces, mesh periods, geometry of the sub-steps with two rows of
    scratch at its end)."""
    dt = P[T_MESH] / n_per
    rows = n_per * _max_substeps(dt, P, bp)
    offset = np.empty(rows)
    length = np.empty(rows)
    piece = np.empty(rows, dtype=np.int64)
    kper = np.empty(rows)
    geo = np.empty((3 * rows + 2, GEO_BLOCKS * coef.shape[1] + 1))
    first = np.empty(n_per + 1, dtype=np.int64)
    goes_on = np.zeros(n_per, dtype=np.bool_)
    row = 0
    for i in range(n_per):
        first[i] = row
        count, goes_on[i] = _plan_step(i * dt, dt, P, bp, coef, sign, offset, length, piece, kper, geo, row)
        row += count
    first[n_per] = row
    goes_on[n_per - 1] = False                           # the next period starts on piece 0
    return first, goes_on, offset[:row], length[:row], piece[:row], kper[:row], geo[:3 * row + 2]


#: the most contact changes located within one step (past it, a chattering contact is
#: integrated as it comes, as without event location)
MAX_EVENTS = 32


@_leaf
def _first_flip(work, contact, sign, piece, n_slots, per_pair, backlash):
    """The first contact whose gap (``work[2]``) disagrees with ``contact``, or −1. The contacts
    that can change: each pair in contact on this piece (one spring per pair), else the lumped
    mesh's; then the back flanks' where there is backlash."""
    if per_pair:
        for j in range(n_slots):
            if sign[piece, j] != 0.0 and (work[2, j] > 0.0) != (contact[j] != 0.0):
                return j
    elif (work[2, n_slots] > 0.0) != (contact[n_slots] != 0.0):
        return n_slots
    if backlash and (work[2, n_slots + 1] > 0.0) != (contact[n_slots + 1] != 0.0):
        return n_slots + 1
    return -1


@_leaf
def _dte_ends(ya, fa, yb, fb, P, ends):
    """Into ``ends``: the DTE q, its rate and their time derivatives at the start (ya, fa = f(ya))
    and end (yb, fb) of a (sub)step, the data of q's and q̇'s cubic Hermite interpolants over it."""
    for k, (y, f) in enumerate(((ya, fa), (yb, fb))):
        ends[4 * k] = y[1] - y[4] + P[RB_P] * y[2] - P[RB_G] * y[5]
        ends[4 * k + 1] = f[1] - f[4] + P[RB_P] * f[2] - P[RB_G] * f[5]
        ends[4 * k + 2] = y[7] - y[10] + P[RB_P] * y[8] - P[RB_G] * y[11]
        ends[4 * k + 3] = f[7] - f[10] + P[RB_P] * f[8] - P[RB_G] * f[11]


@_leaf
def _hermite(a, da, b, db, h, s):
    """The cubic Hermite interpolant at fraction s of a step of length h, from the values a, b
    and derivatives da, db at its ends."""
    s2 = s * s
    s3 = s2 * s
    return ((2.0 * s3 - 3.0 * s2 + 1.0) * a + (s3 - 2.0 * s2 + s) * h * da
            + (-2.0 * s3 + 3.0 * s2) * b + (s3 - s2) * h * db)


@_leaf
def _gap_at(ends, h, s, ta, P, bp, coef, sign, piece, kper, ext, t0, half, teeth, work, geo, row, j):
    """Gap j at fraction s of a (sub)step, on the cubic Hermite interpolant of the state (of which
    the gaps need only the DTE and its rate, see :func:`_dte_ends`; ``geo[row]`` is scratch)."""
    q = _hermite(ends[0], ends[1], ends[4], ends[5], h, s)
    qd = _hermite(ends[2], ends[3], ends[6], ends[7], h, s)
    _geometry(ta + s * h, piece, kper, P, bp, coef, sign, geo, row)
    _gaps(ta + s * h, q, qd, P, geo, row, kper, ext, t0, half, teeth, work)
    return work[2, j]


@_leaf
def _crossing(g0, g1, side, j, ends, h, ta, P, bp, coef, sign, piece, kper, ext, t0, half, teeth, work, geo, row):
    """The fraction s of a (sub)step at which gap j (times ``side``: g0 > 0 at s = 0, g1 <= 0 at
    s = 1) crosses zero along the step's interpolant (:func:`_gap_at`), by Chandrupatla's method
    (inverse quadratic interpolation where the last three gaps allow it, else bisection, from a
    false-position start, on the side of the random excitation's sample inside the step where
    the gap crosses): to |g| <= 1e-11 of g0 - g1 (the gap's rounding is some 1e-12 of it), or
    else the side past zero of a bracket of 1e-13. Returns s and whether ``geo[row]`` holds the
    geometry there (the last gap's). (Measured on the Monte Carlo case: 4.1 gaps per contact
    change; the Illinois false position to 1e-12 took 9.9.)"""
    tol = 1e-11 * (g0 - g1)
    x1, f1, x2, f2 = 0.0, g0, 1.0, g1                # the newest point and the other end of the bracket
    x3, f3 = 1.0, g1                                 # the one they replaced
    if ext.shape[0] > 1:
        # the noise is linear between its half-step samples: the gap is smooth on either side of a
        # sample inside the step, so the search starts on the side of it where the gap crosses
        s = (t0 + (math.floor((ta - t0) / half + 1e-9) + 1.0) * half - ta) / h
        if 1e-9 < s < 1.0 - 1e-9:
            f = side * _gap_at(ends, h, s, ta, P, bp, coef, sign, piece, kper, ext, t0, half, teeth, work, geo, row, j)
            if abs(f) <= tol:
                return s, True
            if f > 0.0:
                x1, f1 = s, f
            else:
                x2, f2 = s, f
    t = f1 / (f1 - f2)
    for _ in range(60):
        t = min(max(t, 0.5e-13 / abs(x2 - x1)), 1.0 - 0.5e-13 / abs(x2 - x1))
        x = x1 + t * (x2 - x1)
        f = side * _gap_at(ends, h, x, ta, P, bp, coef, sign, piece, kper, ext, t0, half, teeth, work, geo, row, j)
        if (f > 0.0) == (f1 > 0.0):
            x3, f3 = x1, f1
        else:
            x3, f3, x2, f2 = x2, f2, x1, f1
        x1, f1 = x, f
        if abs(f1) <= tol:                           # the crossing, to rounding of the gap
            return x1, True
        if abs(x2 - x1) < 1e-13:
            break
        xi = (x1 - x2) / (x3 - x2)
        phi = (f1 - f2) / (f3 - f2)
        if phi * phi < xi and (1.0 - phi) * (1.0 - phi) < 1.0 - xi:
            t = f1 / (f2 - f1) * f3 / (f2 - f3) + (x3 - x1) / (x2 - x1) * f1 / (f3 - f1) * f2 / (f3 - f2)
        else:
            t = 0.5
    return (x1, True) if f1 <= 0.0 else (x2, False)


@_leaf
def _add_moments(h, k1, k2, k3, k4, kb, moments):
    """Add to ``moments`` (see :func:`integrate`) a (sub)step of length h over which the accelerations
    are smooth, from their values at its start (k1) and end (kb, before any jump there) and their
    mean over it (the RK4 increment of the velocities over h): the quadratic with these three is
    squared and integrated exactly (Simpson's rule). The error is O(h⁵) per step, as the state's, so
    the std converges like the trajectory however the accelerations jump between sub-steps (point
    samples, one per step, are O(dt) off at every jump)."""
    for c in range(6):
        a0 = moments[2, c]
        start = k1[6 + c] - a0
        end = kb[6 + c] - a0
        mean = (k1[6 + c] + 2.0 * k2[6 + c] + 2.0 * k3[6 + c] + k4[6 + c]) / 6.0 - a0
        middle = 1.5 * mean - 0.25 * (start + end)       # the quadratic's value mid-step
        moments[0, c] += h * mean
        moments[1, c] += h / 6.0 * (start * start + 4.0 * middle * middle + end * end)
    moments[3, 0] += h


@njit(cache=True, error_model="numpy", nogil=True)
def integrate(y0, t0, dt, n_steps, stride, P, bp, coef, sign, ext, teeth, out_y, out_acc, out_f,
              out_pairs, out_avg, moments, tail, n_per):
    """Fixed-step RK4 from t0, storing every ``stride``-th step: the state, the accelerations,
    the mesh force and the normal load of each pair slot at that instant, and in ``out_avg``
    the mesh force *averaged over the sample interval that starts there* (its impulse over
    ``stride`` steps divided by their length, by the RK4 quadrature), whose mean over whole
    mesh periods is the transmitted load however the samples fall on the stiffness jumps.
    With ``tail`` the run goes one sample interval past ``n_steps`` to complete the last
    sample's average; without it the last average holds the instantaneous force. Into
    ``moments`` (4, 6), whatever the stride, go the time integrals of the six accelerations over
    the run's ``n_steps`` steps, (sub)step by (sub)step (:func:`_add_moments`): the integrals of
    a − a(t0) and of (a − a(t0))² (rows 0 and 1), a(t0) (row 2) and the time they cover (in row
    3's first column).

    A step that contains a mesh-table breakpoint (a pair entering or leaving
    contact, or a pair crossing the pitch point) is split into sub-steps that end
    exactly on it, so the integrand is smooth inside every (sub)step. With tooth
    separation, each pair's (or the lumped mesh's) contact is held fixed over a sub-step,
    and a sub-step in which a gap changes sign is cut at the crossing — the root of the
    gap along the step's cubic Hermite interpolant, by Chandrupatla's method — redone up
    to it, and the contact switched there: the integration keeps its order through loss and
    recovery of contact.

    With ``n_per`` > 0, dt is T_m / n_per and t0 a whole number of steps: every step's
    sub-steps and mesh geometry are then those of the same step of the first mesh period,
    tabulated once (:func:`periodic_plan`); with 0 they are worked out at every step (the
    reference path, the same to rounding).

    Returns the number of stored samples, or −(index + 1) of the first sample whose
    state was not finite or whose DTE q passed ``P[Q_LIMIT]`` in compression (the run stops
    there: it grows without bound, and nothing past it would be physical; the moments then
    hold the steps up to it).
    """
    separation = P[SEPARATION] != 0.0
    per_pair = P[TOOTH_PAIR] != 0.0
    y = y0.copy()
    k1 = np.empty(12)
    k2 = np.empty(12)
    k3 = np.empty(12)
    k4 = np.empty(12)
    tmp = np.empty(12)
    ya = np.empty(12)
    fa = np.empty(12)
    fb = np.empty(12)
    ends = np.empty(8)
    n_slots = coef.shape[1]
    work = np.empty((3, n_slots + 2))
    contact = np.ones(n_slots + 2)
    backlash = P[BACKLASH] > 0.0
    if n_per > 0:
        first, goes_on, offset, length, piece, kper, geo = periodic_plan(n_per, P, bp, coef, sign)
        n0 = int(round(t0 / dt))
    else:
        rows = _max_substeps(dt, P, bp)
        first = np.zeros(2, dtype=np.int64)
        goes_on = np.zeros(1, dtype=np.bool_)
        offset = np.empty(rows)
        length = np.empty(rows)
        piece = np.empty(rows, dtype=np.int64)
        kper = np.empty(rows)
        geo = np.empty((3 * rows + 2, GEO_BLOCKS * n_slots + 1))
        n0 = 0
    cut = geo.shape[0] - 2                               # scratch rows: the geometry of a sub-step cut at a contact change
    stored = 0
    last = (n_steps // stride) * stride                  # the step of the last stored sample
    end = last + stride if tail else n_steps
    impulse = 0.0
    fn = 0.0
    have_k1 = False                                      # k1 (and fn, work) already hold f at the step start
    # the step within its mesh period and the mesh periods before it, and the steps since the last
    # sample (n % stride), counted rather than divided for (three integer divisions a step cost 4-9 % of it)
    i = n0 % n_per if n_per > 0 else 0
    periods = n0 // n_per if n_per > 0 else 0
    since = 0
    for n in range(end + 1):
        t = t0 + n * dt
        if n > 0:
            since = since + 1 if since + 1 < stride else 0
            if n_per > 0:
                i += 1
                if i == n_per:
                    i = 0
                    periods += 1
        if n_per > 0:
            k_base = float(periods)
        else:
            k_base = 0.0
            count, goes_on[0] = _plan_step(t, dt, P, bp, coef, sign, offset, length, piece, kper, geo, 0)
            first[1] = count
        for r in range(first[i], first[i + 1]):
            ta = t + offset[r]
            h = length[r]
            kp = kper[r] + k_base
            pc = piece[r]
            mid = 3 * r + 1                              # the geometry at the sub-step's start, middle, end
            end_row = mid + 1                            # (the start's is row mid − 1)
            if not have_k1:
                fn = _forces(y, k1, P, geo, 3 * r, kp, _noise(ta, ext, t0, dt / 2), teeth, work, contact, True)
            have_k1 = False
            if r == first[i]:
                if n == 0:
                    for c in range(6):
                        moments[2, c] = k1[6 + c]
                if n > 0 and since == 0:
                    out_avg[stored - 1] = impulse / (stride * dt)  # the sample interval that has just ended
                    impulse = 0.0
                if since == 0 and n <= last:
                    for c in range(12):
                        out_y[stored, c] = y[c]
                        if not math.isfinite(y[c]):
                            return -(stored + 1)
                    if y[1] - y[4] + P[RB_P] * y[2] - P[RB_G] * y[5] > P[Q_LIMIT]:
                        return -(stored + 1)             # a compression growing without bound: stop
                    # (a DTE far below zero is free flight of separated teeth with no torque to close
                    # them, which the model lets drift unless a backlash brings the back flanks in:
                    # not a growing vibration)
                    for c in range(6):
                        out_acc[stored, c] = k1[6 + c]
                    out_f[stored] = fn
                    out_avg[stored] = fn
                    for j in range(n_slots):
                        out_pairs[stored, j] = work[1, j]
                    stored += 1
                if n == end:
                    return stored
            # the right-hand side at the sub-step's end: to locate contact changes, and as the
            # next step's start when the step ends inside this piece
            at_end = r == first[i + 1] - 1 and goes_on[i]
            events = 0
            while True:
                locate = separation and events < MAX_EVENTS
                if locate:
                    for c in range(12):
                        ya[c] = y[c]
                        fa[c] = k1[c]
                step_impulse, noise = _rk4(ta, h, y, P, geo, mid, end_row, kp, ext, t0, dt / 2, teeth, work,
                                           contact, k1, k2, k3, k4, tmp, fn)
                fn_end = _forces(y, fb, P, geo, end_row, kp, noise, teeth, work, contact, at_end and not locate)
                jf = _first_flip(work, contact, sign, pc, n_slots, per_pair, backlash) if locate else -1
                if jf < 0:
                    if n < n_steps:
                        _add_moments(h, k1, k2, k3, k4, fb, moments)
                    if at_end:
                        for c in range(12):
                            k1[c] = fb[c]
                        fn = fn_end
                        have_k1 = True
                    break
                # a gap changed sign in this sub-step: find where, along its interpolant (the first
                # such gap, signed: > 0 while it agrees with the contact)
                side = 1.0 if contact[jf] != 0.0 else -1.0
                g_end = side * work[2, jf]                   # the end's gaps are still in work
                _dte_ends(ya, fa, y, fb, P, ends)
                _gaps(ta, ends[0], ends[2], P, geo, mid - 1, kp, ext, t0, dt / 2, teeth, work)
                s_cross, there = _crossing(max(side * work[2, jf], 1e-300), g_end, side, jf, ends, h, ta, P, bp,
                                           coef, sign, pc, kp, ext, t0, dt / 2, teeth, work, geo, cut)
                h_cross = s_cross * h
                if not there:                                # the geometry at the crossing, in row cut
                    _geometry(ta + h_cross, pc, kp, P, bp, coef, sign, geo, cut)
                # redo the sub-step up to the crossing, with the contact as it was
                for c in range(12):
                    y[c] = ya[c]
                    k1[c] = fa[c]
                _geometry(ta + 0.5 * h_cross, pc, kp, P, bp, coef, sign, geo, cut + 1)
                cross_impulse, noise = _rk4(ta, h_cross, y, P, geo, cut + 1, cut, kp, ext, t0, dt / 2, teeth, work,
                                            contact, k1, k2, k3, k4, tmp, fn)
                impulse += cross_impulse
                if n < n_steps:                              # (with the accelerations there before the switch)
                    _forces(y, fb, P, geo, cut, kp, noise, teeth, work, contact, False)
                    _add_moments(h_cross, k1, k2, k3, k4, fb, moments)
                contact[jf] = 1.0 - contact[jf]              # and switch it there
                # the rest of the sub-step, from the crossing (row cut) to its end (row end_row)
                h = ta + h - (ta + h_cross)
                ta = ta + h_cross
                _geometry(ta + 0.5 * h, pc, kp, P, bp, coef, sign, geo, cut + 1)
                mid = cut + 1
                fn = _forces(y, k1, P, geo, cut, kp, noise, teeth, work, contact, False)
                events += 1
            impulse += step_impulse
    return stored


_U64 = np.uint64


@njit(cache=True, error_model="numpy")
def ziggurat_normals(bits, k, w, f, r, out):
    """Standard normals into ``out`` from the random 64-bit words ``bits``, by Marsaglia and Tsang's
    ziggurat of 256 layers (J. Stat. Softw. 5(8), 2000), whose tables ``k``, ``w``, ``f`` and tail
    start ``r`` :func:`gearlab.excitation._ziggurat` computes: a word gives the layer (8 bits),
    the sign (1) and the abscissa (52); 99 % of them are accepted at once, the others take one or a
    few more words (uniforms of 53 bits) for the wedge or tail test. Returns how many entries were
    filled and how many words they used: fewer than ``out`` holds when the words ran out (the last
    normal is then begun again, from its first word, by the next call)."""
    j = 0
    for i in range(out.shape[0]):
        start = j
        while True:
            if j >= bits.shape[0]:
                return i, start
            word = bits[j]
            j += 1
            layer = int(word & _U64(0xFF))
            negative = (word >> _U64(8)) & _U64(1)
            mantissa = word >> _U64(12)
            x = mantissa * w[layer]
            if mantissa < k[layer]:
                break
            if layer == 0:                       # the base strip past r: the tail, by exponentials
                xx = -1.0                            # (drawn until accepted: the strip's share is the tail's)
                while xx < 0.0:
                    if j + 2 > bits.shape[0]:
                        return i, start
                    u1 = (bits[j] >> _U64(11)) * (1.0 / 9007199254740992.0)
                    u2 = (bits[j + 1] >> _U64(11)) * (1.0 / 9007199254740992.0)
                    j += 2
                    xx = -math.log1p(-u1) / r
                    if -2.0 * math.log1p(-u2) <= xx * xx:
                        xx = -1.0
                x = r + xx
                break
            else:                                # a wedge: under the curve between the layer's edges
                if j >= bits.shape[0]:
                    return i, start
                u = (bits[j] >> _U64(11)) * (1.0 / 9007199254740992.0)
                j += 1
                if f[layer] + u * (f[layer - 1] - f[layer]) < math.exp(-0.5 * x * x):
                    break
        out[i] = -x if negative else x
    return out.shape[0], j


@njit(cache=True, error_model="numpy")
def noise_table(w, a, own, shared, out):
    """The excitation table out (n, 3) from the white unit normals w (3, n), in one pass over its
    rows (the whole of it in memory once: on a busy machine the passes cost more than the
    arithmetic). Row c of w becomes the stationary unit-variance AR(1) samples x_0 = w_0,
    x_k = a_c x_(k−1) + sqrt(1 − a_c²) w_k (the exact discretisation of an Ornstein–Uhlenbeck
    process, a = exp(−h/τ) for a sample interval h and a time constant τ; a_c = 0 keeps w as it
    is), and out[k, c] = own[c] x_c + shared[c] x_0: column c its own noise and a share of the TE
    noise's (a noise not drawn must be zeros)."""
    b0, b1, b2 = math.sqrt(1.0 - a[0] * a[0]), math.sqrt(1.0 - a[1] * a[1]), math.sqrt(1.0 - a[2] * a[2])
    x0, x1, x2 = w[0, 0], w[1, 0], w[2, 0]
    for k in range(out.shape[0]):
        if k > 0:
            x0 = a[0] * x0 + b0 * w[0, k]
            x1 = a[1] * x1 + b1 * w[1, k]
            x2 = a[2] * x2 + b2 * w[2, k]
        out[k, 0] = own[0] * x0
        out[k, 1] = own[1] * x1 + shared[1] * x0
        out[k, 2] = own[2] * x2 + shared[2] * x0


@njit(cache=True, error_model="numpy")
def minmax_envelope(y, n_bins, out_idx):
    """Indices of the minimum and maximum of y in each of n_bins equal bins, in time order.

    Writes up to 2 n_bins indices into out_idx and returns how many; drawing the points
    at these indices shows every excursion a screen of n_bins columns can show.
    """
    n = y.shape[0]
    k = 0
    for b in range(n_bins):
        lo = b * n // n_bins
        hi = (b + 1) * n // n_bins
        if hi <= lo:
            continue
        imin = lo
        imax = lo
        for i in range(lo + 1, hi):
            if y[i] < y[imin]:
                imin = i
            if y[i] > y[imax]:
                imax = i
        first, second = (imin, imax) if imin <= imax else (imax, imin)
        out_idx[k] = first
        k += 1
        if second != first:
            out_idx[k] = second
            k += 1
    return k
