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

# rows of the per-tooth table: waviness phases (rad), then position and profile-slope errors (m)
TEETH_PHASE_P, TEETH_PHASE_G, TEETH_POS_P, TEETH_POS_G, TEETH_SLOPE_P, TEETH_SLOPE_G = range(6)

# columns of the tabulated random excitation, sampled every half step
EXT_E, EXT_MU, EXT_S = 0, 1, 2


@njit(cache=True, error_model="numpy")
def _clenshaw(c, piece, j, x):
    """Chebyshev series sum_k c[piece, j, k] T_k(x)."""
    b1 = 0.0
    b2 = 0.0
    for k in range(c.shape[2] - 1, 0, -1):
        b1, b2 = 2.0 * x * b1 - b2 + c[piece, j, k], b1
    return x * b1 - b2 + c[piece, j, 0]


@njit(cache=True, error_model="numpy")
def rhs(t, y, dy, P, bp, coef, sign, piece, kper, ext, t0, half, teeth, work):
    """Right-hand side of the equations of motion, each pair in or out of contact by the sign
    of its gap at this instant (see :func:`_rhs`); writes dy and returns the mesh force N.
    ``work`` is (2, slots) or larger."""
    contact = np.ones(coef.shape[1] + 2)
    scratch = np.empty((3, coef.shape[1] + 2))
    n = _rhs(t, y, dy, P, bp, coef, sign, piece, kper, ext, t0, half, teeth, scratch, contact, True)
    for r in range(2):
        for j in range(coef.shape[1]):
            work[r, j] = scratch[r, j]
    return n


@njit(cache=True, error_model="numpy")
def _rhs(t, y, dy, P, bp, coef, sign, piece, kper, ext, t0, half, teeth, work, contact, decide):
    """Right-hand side of the equations of motion; writes dy and returns the mesh force N.

    ``piece`` is the mesh-table piece the current (sub)step lies in and ``kper`` the
    mesh period it belongs to: contact and friction direction are constant within a
    piece, which is what lets RK4 keep its order across contact changes. ``teeth``
    holds, per pinion and gear tooth, the waviness phase and the manufacturing errors
    (rows ``TEETH_*``); each pair's deflection takes its own two teeth's. On return
    ``work[0]`` holds each pair slot's stiffness, ``work[1]`` its normal load and ``work[2]``
    its *gap* g_j = min(d_j, d_j + c q̇ / k), positive in contact (``work[2, slots]`` the lumped
    mesh's, ``work[2, slots + 1]`` the back flanks'). With tooth separation, ``contact[j]``
    (``contact[slots]`` for the lumped mesh, ``contact[slots + 1]`` for the back flanks) says
    whether a pair is in contact: held fixed over a (sub)step, so that RK4 keeps its order (the
    step ends where a gap crosses zero); with ``decide`` it is set here from the gaps. Each
    pair's deflection loses the tip relief of its two teeth at its place on the path.
    """
    rbp = P[RB_P]
    rbg = P[RB_G]
    # random excitation (linear interpolation between half-step samples)
    e_noise = 0.0
    mu_noise = 0.0
    s_noise = 0.0
    if ext.shape[0] > 1:
        f = (t - t0) / half
        i = int(math.floor(f))
        if i < 0:
            i = 0
        elif i > ext.shape[0] - 2:
            i = ext.shape[0] - 2
        w = f - i
        e_noise = (1.0 - w) * ext[i, EXT_E] + w * ext[i + 1, EXT_E]
        mu_noise = (1.0 - w) * ext[i, EXT_MU] + w * ext[i + 1, EXT_MU]
        s_noise = (1.0 - w) * ext[i, EXT_S] + w * ext[i + 1, EXT_S]
    e = P[E_MEAN] + P[E_AMP] * math.sin(P[OMEGA_M] * t + P[E_PHASE]) + e_noise
    mu = P[MU0] + mu_noise
    if mu < 0.0:
        mu = 0.0

    q = y[1] - y[4] + rbp * y[2] - rbg * y[5]          # relative LOA displacement (DTE)
    qd = y[7] - y[10] + rbp * y[8] - rbg * y[11]
    delta = q + e

    # mesh: stiffness of each pair slot on this piece, at this instant
    phase = t * P[INV_T_MESH] - kper
    a = bp[piece]
    b = bp[piece + 1]
    xc = (2.0 * phase - a - b) / (b - a)
    n_slots = coef.shape[1]
    ktot = 0.0
    for j in range(n_slots):
        work[0, j] = _clenshaw(coef, piece, j, xc) if sign[piece, j] != 0.0 else 0.0
        ktot += work[0, j]
    cq = P[C_MESH] * qd / ktot if ktot > 0.0 else 0.0   # the mesh damping, shared like the stiffness
    per_pair = P[TOOTH_PAIR] != 0.0
    separation = P[SEPARATION] != 0.0
    wavy = P[H_P] != 0.0 or P[H_G] != 0.0
    errors = P[TOOTH_ERRORS] != 0.0
    relief = P[RELIEF_P] != 0.0 or P[RELIEF_G] != 0.0
    m = int(kper)
    n = 0.0
    kd = 0.0                                             # Σ k_j d_j, for the lumped mesh and the back flanks
    for j in range(n_slots):
        work[1, j] = 0.0
        work[2, j] = 0.0
        if sign[piece, j] == 0.0:
            continue
        dj = delta                                       # this pair's deflection
        if relief:                                       # material taken off near each tip
            s = P[S_START] + (phase + j) * P[P_BASE]
            x = (s - P[S_END]) / P[RELIEF_LEN_P] + 1.0 if P[RELIEF_P] != 0.0 else 0.0
            if x > 0.0:
                dj -= P[RELIEF_P] * x ** P[RELIEF_POW_P]
            x = (P[S_START] - s) / P[RELIEF_LEN_G] + 1.0 if P[RELIEF_G] != 0.0 else 0.0
            if x > 0.0:
                dj -= P[RELIEF_G] * x ** P[RELIEF_POW_G]
        if wavy or errors:
            s = P[S_START] + (phase + j) * P[P_BASE]
            ip = (m - j) % int(P[Z_P])                   # the pinion and gear teeth of this pair
            ig = (m - j) % int(P[Z_G])
            if wavy:
                dj += (P[H_P] * math.sin(P[KAPPA] * (P[RHO_P0] + s) + teeth[TEETH_PHASE_P, ip])
                       + P[H_G] * math.sin(P[KAPPA] * (P[RHO_G0] - s) + teeth[TEETH_PHASE_G, ig]))
            if errors:                                   # pitch position, and profile slope across the path
                dj += (teeth[TEETH_POS_P, ip] + teeth[TEETH_POS_G, ig]
                       + (teeth[TEETH_SLOPE_P, ip] - teeth[TEETH_SLOPE_G, ig]) * (s - P[S_MID]) * P[INV_PATH])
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
    lumped = kd / ktot if ktot > 0.0 else 0.0            # the stiffness-weighted deflection
    if not per_pair:
        # one mesh spring: lumped loss of contact, load shared in proportion to stiffness
        work[2, n_slots] = min(lumped, lumped + cq)
        if separation:
            if decide:
                contact[n_slots] = 1.0 if work[2, n_slots] > 0.0 else 0.0
            if contact[n_slots] == 0.0:
                n = 0.0
        for j in range(n_slots):
            work[1, j] = work[0, j] / ktot * n if ktot > 0.0 else 0.0

    # sliding friction of each pair, reversing at the pitch point, on its own moment arms
    ffx = 0.0                                            # friction on the pinion, +x
    tp = 0.0
    tg = 0.0
    for j in range(n_slots):
        sg = sign[piece, j]
        if sg == 0.0:
            continue
        s = P[S_START] + (phase + j) * P[P_BASE]
        fj = sg * mu * work[1, j]
        if P[FRICTION_RATE] != 0.0:
            fj *= math.tanh(P[FRICTION_RATE] * abs(s))
        s += s_noise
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
                work[1, j] += work[0, j] / ktot * back if ktot > 0.0 else 0.0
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


@njit(cache=True, error_model="numpy")
def _rk4(t, h, y, P, bp, coef, sign, piece, kper, ext, t0, half, teeth, work, contact, k1, k2, k3, k4, tmp, n1):
    """One classical RK4 step of length h from (t, y), in place; k1 must hold f(t, y) and n1
    the mesh force there. Returns the impulse of the mesh force over the step by the same
    quadrature, h (n1 + 2 n2 + 2 n3 + n4) / 6, N·s."""
    for i in range(12):
        tmp[i] = y[i] + 0.5 * h * k1[i]
    n2 = _rhs(t + 0.5 * h, tmp, k2, P, bp, coef, sign, piece, kper, ext, t0, half, teeth, work, contact, False)
    for i in range(12):
        tmp[i] = y[i] + 0.5 * h * k2[i]
    n3 = _rhs(t + 0.5 * h, tmp, k3, P, bp, coef, sign, piece, kper, ext, t0, half, teeth, work, contact, False)
    for i in range(12):
        tmp[i] = y[i] + h * k3[i]
    n4 = _rhs(t + h, tmp, k4, P, bp, coef, sign, piece, kper, ext, t0, half, teeth, work, contact, False)
    for i in range(12):
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    return h / 6.0 * (n1 + 2.0 * n2 + 2.0 * n3 + n4)


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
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


#: the most contact changes located within one step (past it, a chattering contact is
#: integrated as it comes, as without event location)
MAX_EVENTS = 32


@njit(cache=True, error_model="numpy")
def _flips(work, contact, sign, piece, n_slots, per_pair, backlash, flip):
    """Mark in ``flip`` the contacts whose gap (``work[2]``) disagrees with ``contact``; how many."""
    count = 0
    for j in range(n_slots + 2):
        flip[j] = 0.0
        active = ((j < n_slots and per_pair and sign[piece, j] != 0.0) or (j == n_slots and not per_pair)
                  or (j == n_slots + 1 and backlash))
        if active and (work[2, j] > 0.0) != (contact[j] != 0.0):
            flip[j] = 1.0
            count += 1
    return count


@njit(cache=True, error_model="numpy")
def _gap_at(ya, fa, yb, fb, h, s, ta, yi, dyi, P, bp, coef, sign, piece, kper, ext, t0, half, teeth, work,
            contact, j):
    """Gap j at fraction s of a (sub)step, on its cubic Hermite interpolant."""
    _hermite(ya, fa, yb, fb, h, s, yi)
    _rhs(ta + s * h, yi, dyi, P, bp, coef, sign, piece, kper, ext, t0, half, teeth, work, contact, False)
    return work[2, j]


@njit(cache=True, error_model="numpy")
def _hermite(ya, fa, yb, fb, h, s, out):
    """The cubic Hermite interpolant of a step of length h at fraction s."""
    s2 = s * s
    s3 = s2 * s
    h00 = 2.0 * s3 - 3.0 * s2 + 1.0
    h10 = s3 - 2.0 * s2 + s
    h01 = -2.0 * s3 + 3.0 * s2
    h11 = s3 - s2
    for i in range(12):
        out[i] = h00 * ya[i] + h10 * h * fa[i] + h01 * yb[i] + h11 * h * fb[i]


@njit(cache=True, error_model="numpy", nogil=True)
def integrate(y0, t0, dt, n_steps, stride, P, bp, coef, sign, ext, teeth, out_y, out_acc, out_f,
              out_pairs, out_avg, tail):
    """Fixed-step RK4 from t0, storing every ``stride``-th step: the state, the accelerations,
    the mesh force and the normal load of each pair slot at that instant, and in ``out_avg``
    the mesh force *averaged over the sample interval that starts there* (its impulse over
    ``stride`` steps divided by their length, by the RK4 quadrature), whose mean over whole
    mesh periods is the transmitted load however the samples fall on the stiffness jumps.
    With ``tail`` the run goes one sample interval past ``n_steps`` to complete the last
    sample's average; without it the last average holds the instantaneous force.

    A step that contains a mesh-table breakpoint (a pair entering or leaving
    contact, or a pair crossing the pitch point) is split into sub-steps that end
    exactly on it, so the integrand is smooth inside every (sub)step. With tooth
    separation, each pair's (or the lumped mesh's) contact is held fixed over a sub-step,
    and a sub-step in which a gap changes sign is cut at the crossing — the root of the
    gap along the step's cubic Hermite interpolant, by bisection — redone up to it, and the
    contact switched there: the integration keeps its order through loss and recovery of
    contact.

    Returns the number of stored samples, or −(index + 1) of the first sample whose
    state was not finite or whose DTE q passed ``P[Q_LIMIT]`` in compression (the run stops
    there: it grows without bound, and nothing past it would be physical).
    """
    tm = P[T_MESH]
    inv_tm = P[INV_T_MESH]
    half = 0.5 * dt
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
    yi = np.empty(12)
    n_slots = coef.shape[1]
    work = np.empty((3, n_slots + 2))
    contact = np.ones(n_slots + 2)
    flip = np.zeros(n_slots + 2)
    backlash = P[BACKLASH] > 0.0
    stored = 0
    last = (n_steps // stride) * stride                  # the step of the last stored sample
    end = last + stride if tail else n_steps
    impulse = 0.0
    for n in range(end + 1):
        t = t0 + n * dt
        tb = t + dt
        # the first (sub)step ends at the next breakpoint after t, or at t + dt
        ta = t
        nxt = _next_break(ta, tb, tm, inv_tm, bp)
        kp, piece = _locate(0.5 * (ta + nxt) * inv_tm, bp)
        fn = _rhs(ta, y, k1, P, bp, coef, sign, piece, kp, ext, t0, half, teeth, work, contact, True)
        if n > 0 and n % stride == 0:
            out_avg[stored - 1] = impulse / (stride * dt)  # the sample interval that has just ended
            impulse = 0.0
        if n % stride == 0 and n <= last:
            for i in range(12):
                out_y[stored, i] = y[i]
                if not math.isfinite(y[i]):
                    return -(stored + 1)
            if y[1] - y[4] + P[RB_P] * y[2] - P[RB_G] * y[5] > P[Q_LIMIT]:
                return -(stored + 1)                     # a compression growing without bound: stop
            # (a DTE far below zero is free flight of separated teeth with no torque to close
            # them, which this model, without back flanks, lets drift: not a growing vibration)
            for i in range(6):
                out_acc[stored, i] = k1[6 + i]
            out_f[stored] = fn
            out_avg[stored] = fn
            for j in range(n_slots):
                out_pairs[stored, j] = work[1, j]
            stored += 1
        if n == end:
            break
        events = 0
        while True:
            locate = separation and events < MAX_EVENTS
            if locate:
                for i in range(12):
                    ya[i] = y[i]
                    fa[i] = k1[i]
            step_impulse = _rk4(ta, nxt - ta, y, P, bp, coef, sign, piece, kp, ext, t0, half, teeth, work,
                                contact, k1, k2, k3, k4, tmp, fn)
            if locate:
                _rhs(nxt, y, fb, P, bp, coef, sign, piece, kp, ext, t0, half, teeth, work, contact, False)
                if _flips(work, contact, sign, piece, n_slots, per_pair, backlash, flip) > 0:
                    # a gap changed sign in this sub-step: find where, along its interpolant, by the
                    # Illinois false position on the first such gap (signed: > 0 while it agrees)
                    jf = 0
                    while flip[jf] == 0.0:
                        jf += 1
                    side = 1.0 if contact[jf] != 0.0 else -1.0
                    h = nxt - ta
                    hi, g_hi = 1.0, side * work[2, jf]           # the end's gaps are still in work
                    lo, g_lo = 0.0, side * _gap_at(ya, fa, y, fb, h, 0.0, ta, yi, tmp, P, bp, coef, sign, piece,
                                                   kp, ext, t0, half, teeth, work, contact, jf)
                    if g_lo <= 0.0:                              # it agreed only marginally at the start
                        g_lo = 1e-300
                    kept = 0
                    for _ in range(60):
                        mid = hi - g_hi * (hi - lo) / (g_hi - g_lo) if g_hi != g_lo else 0.5 * (lo + hi)
                        if not lo < mid < hi:
                            mid = 0.5 * (lo + hi)
                        g_mid = side * _gap_at(ya, fa, y, fb, h, mid, ta, yi, tmp, P, bp, coef, sign, piece, kp,
                                               ext, t0, half, teeth, work, contact, jf)
                        if g_mid > 0.0:
                            lo, g_lo = mid, g_mid
                            kept = kept + 1 if kept >= 0 else 1
                            if kept >= 2:
                                g_hi *= 0.5
                        else:
                            hi, g_hi = mid, g_mid
                            kept = kept - 1 if kept <= 0 else -1
                            if kept <= -2:
                                g_lo *= 0.5
                        if hi - lo < 1e-13 or g_mid == 0.0:
                            break
                    for j in range(n_slots + 2):
                        flip[j] = 1.0 if j == jf else 0.0
                    # redo the sub-step up to the crossing, with the contact as it was
                    t_cross = ta + hi * h
                    for i in range(12):
                        y[i] = ya[i]
                        k1[i] = fa[i]
                    impulse += _rk4(ta, t_cross - ta, y, P, bp, coef, sign, piece, kp, ext, t0, half, teeth,
                                    work, contact, k1, k2, k3, k4, tmp, fn)
                    for j in range(n_slots + 2):               # and switch it there
                        if flip[j] != 0.0:
                            contact[j] = 1.0 - contact[j]
                    ta = t_cross
                    fn = _rhs(ta, y, k1, P, bp, coef, sign, piece, kp, ext, t0, half, teeth, work, contact, False)
                    events += 1
                    continue
            impulse += step_impulse
            if nxt >= tb:
                break
            ta = nxt
            nxt = _next_break(ta, tb, tm, inv_tm, bp)
            kp, piece = _locate(0.5 * (ta + nxt) * inv_tm, bp)
            fn = _rhs(ta, y, k1, P, bp, coef, sign, piece, kp, ext, t0, half, teeth, work, contact, True)
    return stored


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
