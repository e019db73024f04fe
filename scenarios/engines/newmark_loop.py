"""The compiled engine's time-stepping loop (numba, cached on disk).

The reference engine's equations (``scenarios.engines.reference``: Newmark beta = 1/4,
gamma = 1/2 on the modal coordinates q and the vehicle coordinates y, the contact kernel of
``scenarios.crossing.contact``) with the coupling solved exactly in each step. With the
accelerations (a_q, a_y) at t + h unknown, Newmark makes every wheel load affine in them:

    P = P0 + G a_q - g B a_y,     g = k beta h^2 + c gamma h,
    G_w = g_w Phi_w + c_w v_w beta h^2 dPhi_w/dx

(P0: the loads of the predicted state), and the bridge and vehicle equations with the loads
held give a_q = D^-1 (r_q - E^T P), a_y = A^-1 (B^T (P - W) + couples + r_y) (D the diagonal
Newmark matrix of the modes, A the vehicles' effective matrix, E = Phi - mu Phi_x the rows
through which the loads reach the modes). Eliminating the accelerations leaves, per step, one
small system in the wheel loads alone,

    (I + M) P = b,     M = G D^-1 E^T + g B A^-1 B^T,

solved by Gaussian elimination. With lift-off (P >= 0) the system holds for the wheels in
contact and P = 0 for the others; the contact set is that of the previous step, changed to
the wheels whose load would be positive and solved again until it no longer changes (a
semismooth Newton iteration on the piecewise-linear equation P = max(P(a), 0), which the
reference engine solves by fixed-point iteration).

The shape-function rows are gathered from the deck's interpolation rows (node DOF, weight)
in the loop instead of tabulating Phi for every step and wheel: the same sums, in another
order (round-off).

Arguments travel in tuples (see ``integrate``); every array is float64 or int64 and
C-contiguous, so one compiled specialisation serves every scenario. ``integrate`` makes every
array, and its steps (``_steps``) run without numba's reference counting: each array view and
tuple item of a step would cost an atomic increment and decrement (half the loop's time on the
windows of ``examples/traffic_hour.py``; the histories are the same, bit for bit). The machine code is the
host's (numba compiles for the CPU it runs on): on another CPU the sums may round differently.
"""

from __future__ import annotations

import numba
import numpy as np
from numba import njit

from .newmark import BETA, GAMMA

#: Floating-point licences: sums may be reassociated (so that numba vectorises the dot products)
#: and a multiply-add fused; no assumption about NaN, infinity or signed zeros. The loop then
#: takes 0.77 of its time in strict IEEE order on the paper crossing (120 modes), and its modal
#: states change by 2.8e-15 of their peaks (``python benchmarks/bench_compiled.py --strict``).
FASTMATH = {"reassoc", "contract"}
#: The numba that compiled the loop (a result's ``versions``).
NUMBA_VERSION = numba.__version__
#: The step's parts are inlined into ``integrate`` (numba's own inlining, before LLVM's): no call
#: per step and wheel hands its tuples of arrays over. The same arithmetic: the histories are
#: bit-identical to those of the calls.
INLINE = "always"
#: Status codes of ``integrate``.
OK, NO_CONTACT_SET, SINGULAR = 0, 1, 2


@njit(cache=True, fastmath=FASTMATH)
def integrate(h, modes, rows, vehicles, lift, max_sets, out):
    """Newmark steps 1 .. n_t - 1 from the initial state in row 0 of the histories.

    Parameters
    ----------
    h : float
        Step [s].
    modes : (om2, damp, U, c, V, Wm)
        omega^2 [1/s^2] and 2 zeta omega [1/s] of the modes, (m,) each; the footings' dashpots
        U diag(c) U^T (U (m, r), c (r,) [1/s per unit U^2]) and the Woodbury factors of the
        Newmark matrix D = diag(eff) + gamma h U diag(c) U^T: V = diag(eff)^-1 U (m, r), Wm (r, r),
        D^-1 x = y - V Wm U^T y with y = x / eff. r = 0 on rigid supports (the diagonal path alone).
    rows : (flat, cols, wts, dwts, lcols, lwts, r, dr, v, mu)
        ``flat`` (n_node_dofs, m): mass-normalised mode shapes, one row per node DOF; ``cols``,
        ``wts``, ``dwts`` (n_t, n_w, k): the deck interpolation rows of every wheel at every step
        (row of ``flat``, weight [-], d weight / dx [1/m]); ``lcols``, ``lwts`` (n_t, n_w, k_x):
        longitudinal rows (shape (0, 0, 0) at constant speed); ``r``, ``dr``, ``v``, ``mu``
        (n_t, n_w): road elevation [m], slope [-], wheel speed dx/dt [m/s], longitudinal share -a/g.
    vehicles : (k, c, W, B, Ainv, AinvBt, Hy, Minv, Cy, Ky, couples)
        Tyre stiffness [N/m], damping [N s/m], static load [N] (n_w,); B (n_w, n_y) the axle
        displacement per vehicle coordinate; A^-1 (A = M + gamma h C + beta h^2 K of the
        suspension), A^-1 B^T, g B A^-1 B^T, M^-1, C, K; the braking couples (n_t, n_y) [N m].
    lift : bool
        Tyre lift-off (no tensile load).
    max_sets : int
        Contact sets tried per step before giving up.
    out : (q, dq, ddq, y, dy, ddy, P)
        Histories (n_t, .), row 0 of q, dq, y, dy holding the initial state; P the wheel loads [N].

    Returns
    -------
    (status, step, contact sets tried over the run)
    """
    q, y, P = out[0], out[3], out[6]
    m, nw, ny = q.shape[1], P.shape[1], y.shape[1]
    initial_state(modes, rows, vehicles, lift, out)
    eff = 1.0 + GAMMA * h * modes[1] + BETA * h * h * modes[0]
    pred = (np.zeros(m), np.zeros(m), np.zeros(m), np.zeros(ny), np.zeros(ny), np.zeros(ny))
    system = (np.zeros((nw, m)), np.zeros((nw, m)), np.zeros((nw, m)), np.zeros((nw, m)), np.zeros(nw))
    solve = (np.zeros((nw, nw)), np.zeros((nw, nw)), np.zeros(nw), np.zeros(nw), np.zeros(nw, np.int64))
    deck = np.zeros(nw, np.int64)
    contact = np.ones(nw, np.bool_)
    for w in range(nw):
        contact[w] = P[0, w] > 0.0 or not lift
    work = (np.zeros(ny), np.zeros(m), np.zeros(modes[2].shape[1]))
    return _steps(h, modes, eff, rows, vehicles, lift, max_sets, out, pred, system, solve, deck, contact, work)


@njit(cache=True, fastmath=FASTMATH, _nrt=False)
def _steps(h, modes, eff, rows, vehicles, lift, max_sets, out, pred, system, solve, deck, contact, work):
    """Steps 1 .. n_t - 1 of ``integrate`` in the arrays it made (``work``: scratch rows for the
    vehicles' forces and the footings), compiled without numba's reference counting (nothing is
    allocated here; ``block_loop``'s module docstring says what that saves)."""
    nt, P = out[0].shape[0], out[6]
    tried = 0
    for n in range(nt - 1):
        _predict(h, n, modes, eff, vehicles, out, pred, work)
        n_on = _system(h, n + 1, eff, modes, rows, vehicles, pred, system, deck, solve[0], work[2])
        status, sets = _contact_loads(system[4], solve, contact, lift, max_sets, P[n + 1])
        tried += sets
        if status != OK:
            return status, n + 1, tried
        _advance(h, n + 1, system[3], deck[:n_on], vehicles[5], pred, out)
    return OK, nt - 1, tried


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _rows(rows, n, w, phi, dphi, e):
    """phi, dphi (the wheel's mode-shape row and its x-derivative) and e = phi - mu phi_x at
    time index n; False (rows untouched) when the wheel is off the deck."""
    flat, cols, wts, dwts, lcols, lwts = rows[:6]
    k, m = cols.shape[2], flat.shape[1]
    on = False
    for i in range(k):
        on = on or wts[n, w, i] != 0.0 or dwts[n, w, i] != 0.0
    if not on:
        return False
    for j in range(m):
        phi[j] = dphi[j] = 0.0
    for i in range(k):
        a, da, row = wts[n, w, i], dwts[n, w, i], cols[n, w, i]
        for j in range(m):
            phi[j] += a * flat[row, j]
            dphi[j] += da * flat[row, j]
    for j in range(m):
        e[j] = phi[j]
    for i in range(lcols.shape[2] if lcols.shape[0] > 0 else 0):  # longitudinal tyre forces
        a, row = rows[9][n, w] * lwts[n, w, i], lcols[n, w, i]
        for j in range(m):
            e[j] -= a * flat[row, j]
    return True


@njit(cache=True, fastmath=FASTMATH)
def initial_state(modes, rows, vehicles, lift, out):
    """Loads and accelerations at t = 0 from the initial state (the reference engine's start)."""
    om2, damp = modes[0], modes[1]
    r, dr, v = rows[6], rows[7], rows[8]
    k, c, W, B = vehicles[0], vehicles[1], vehicles[2], vehicles[3]
    Minv, Cy, Ky, couples = vehicles[7], vehicles[8], vehicles[9], vehicles[10]
    q, dq, ddq, y, dy, ddy, P = out
    m, nw, ny = q.shape[1], P.shape[1], y.shape[1]
    phi, dphi, e = np.zeros(m), np.zeros(m), np.zeros(m)
    for j in range(m):
        ddq[0, j] = -damp[j] * dq[0, j] - om2[j] * q[0, j]
    if modes[3].shape[0] > 0:
        footing_force(modes, dq[0], ddq[0])
    force = np.zeros(ny)
    for i in range(ny):
        force[i] = couples[0, i] - _dot(Cy[i], dy[0]) - _dot(Ky[i], y[0])
    for w in range(nw):
        u = du = ddu = 0.0
        on = _rows(rows, np.int64(0), w, phi, dphi, e)
        if on:
            u, du, ddu = _dot(phi, q[0]), _dot(phi, dq[0]), _dot(dphi, q[0])
        p = W[w] + k[w] * (u + r[0, w] - _dot(B[w], y[0]))
        p += c[w] * (du + v[0, w] * (ddu + dr[0, w]) - _dot(B[w], dy[0]))
        if lift and p < 0.0:
            p = 0.0
        P[0, w] = p
        for j in range(m if on else 0):
            ddq[0, j] -= e[j] * p
        for i in range(ny):
            force[i] += B[w, i] * (p - W[w])
    for i in range(ny):
        ddy[0, i] = _dot(Minv[i], force)


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _predict(h, n, modes, eff, vehicles, out, pred, work):
    """Newmark predictors at step n + 1 and the accelerations with zero wheel loads:
    qp, dqp, aq0 = D^-1 r_q; yp, dyp, ay0 = A^-1 (r_y + couples - B^T W)."""
    om2, damp = modes[0], modes[1]
    W, B, Ainv, Cy, Ky, couples = vehicles[2], vehicles[3], vehicles[4], vehicles[8], vehicles[9], vehicles[10]
    q, dq, ddq, y, dy, ddy = out[0], out[1], out[2], out[3], out[4], out[5]
    qp, dqp, aq0, yp, dyp, ay0 = pred
    h2 = h * h
    for j in range(q.shape[1]):
        qp[j] = q[n, j] + h * dq[n, j] + h2 * (0.5 - BETA) * ddq[n, j]
        dqp[j] = dq[n, j] + h * (1.0 - GAMMA) * ddq[n, j]
        aq0[j] = -(damp[j] * dqp[j] + om2[j] * qp[j]) / eff[j]
    if modes[3].shape[0] > 0:  # footing dashpots: a_q0 = D^-1 (r_q - U diag(c) U^T dqp)
        force = work[1]
        for j in range(q.shape[1]):
            force[j] = 0.0
        footing_force(modes, dqp, force)
        for j in range(q.shape[1]):
            aq0[j] += force[j] / eff[j]
        woodbury(modes, aq0, work[2])
    ny = y.shape[1]
    for i in range(ny):
        yp[i] = y[n, i] + h * dy[n, i] + h2 * (0.5 - BETA) * ddy[n, i]
        dyp[i] = dy[n, i] + h * (1.0 - GAMMA) * ddy[n, i]
    ry = work[0]
    for i in range(ny):
        ry[i] = couples[n + 1, i] - _dot(Cy[i], dyp) - _dot(Ky[i], yp)
        for w in range(W.shape[0]):
            ry[i] -= B[w, i] * W[w]
    for i in range(ny):
        ay0[i] = _dot(Ainv[i], ry)


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _system(h, n1, eff, modes, rows, vehicles, pred, system, deck, Mm, t):
    """The wheel-load system of step n1: the rows of the wheels on the deck (their indices in
    ``deck``; E scaled by D^-1), b, and M = G D^-1 E^T + g B A^-1 B^T. Returns how many wheels
    are on the deck."""
    r, dr, v = rows[6], rows[7], rows[8]
    k, c, W, B, Hy = vehicles[0], vehicles[1], vehicles[2], vehicles[3], vehicles[6]
    qp, dqp, aq0, yp, dyp, ay0 = pred
    phi, dphi, G, E, b = system
    nw, m = G.shape
    bh2 = BETA * h * h
    n_on = 0
    for w in range(nw):  # b = the loads at a_q = aq0, a_y = ay0
        g = k[w] * bh2 + c[w] * GAMMA * h
        u = du = ddu = gq = 0.0
        if _rows(rows, n1, w, phi[w], dphi[w], E[w]):
            deck[n_on] = w
            n_on += 1
            cv = c[w] * v[n1, w] * bh2
            for j in range(m):
                G[w, j] = g * phi[w, j] + cv * dphi[w, j]
                u += phi[w, j] * qp[j]
                du += phi[w, j] * dqp[j]
                ddu += dphi[w, j] * qp[j]
                gq += G[w, j] * aq0[j]
                E[w, j] /= eff[j]
            if modes[3].shape[0] > 0:  # E scaled by D^-1 with the footings' dashpots
                woodbury(modes, E[w], t)
        p0 = (
            W[w] + k[w] * (u + r[n1, w] - _dot(B[w], yp)) + c[w] * (du + v[n1, w] * (ddu + dr[n1, w]) - _dot(B[w], dyp))
        )
        b[w] = p0 + gq - g * _dot(B[w], ay0)
    for w in range(nw):
        for w2 in range(nw):
            Mm[w, w2] = Hy[w, w2]
    for a in range(n_on):
        for a2 in range(n_on):
            s = 0.0
            for j in range(m):
                s += G[deck[a], j] * E[deck[a2], j]
            Mm[deck[a], deck[a2]] += s
    return n_on


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _contact_loads(b, solve, contact, lift, max_sets, load):
    """The loads solving (I + M) P = b over the wheels in ``contact`` (P = 0 for the others),
    the contact set updated until it is consistent: (status, sets tried)."""
    Mm, A, rhs, x, index = solve
    nw = b.shape[0]
    for attempt in range(max_sets):
        na = 0
        for w in range(nw):
            if contact[w]:
                index[na] = w
                na += 1
        for a in range(na):
            rhs[a] = b[index[a]]
            for a2 in range(na):
                A[a, a2] = Mm[index[a], index[a2]] + (1.0 if a == a2 else 0.0)
        if not gauss_solve(A, rhs, np.int64(na), x):
            return SINGULAR, attempt + 1
        for w in range(nw):
            load[w] = 0.0
        for a in range(na):
            load[index[a]] = x[a]
        if not lift:
            return OK, 1
        changed = False
        for w in range(nw):  # touching: the load it carries is >= 0, or the one it would carry is > 0
            touching = load[w] >= 0.0 if contact[w] else b[w] - _dot(Mm[w], load) > 0.0
            if touching != contact[w]:
                contact[w] = touching
                changed = True
        if not changed:
            return OK, attempt + 1
    return NO_CONTACT_SET, max_sets


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _advance(h, n1, E, on_deck, AinvBt, pred, out):
    """Accelerations from the loads, and the Newmark update of step n1."""
    qp, dqp, aq0, yp, dyp, ay0 = pred
    q, dq, ddq, y, dy, ddy, P = out
    for j in range(q.shape[1]):
        ddq[n1, j] = aq0[j]
    for w in on_deck:
        for j in range(q.shape[1]):
            ddq[n1, j] -= E[w, j] * P[n1, w]
    for j in range(q.shape[1]):
        q[n1, j] = qp[j] + BETA * h * h * ddq[n1, j]
        dq[n1, j] = dqp[j] + GAMMA * h * ddq[n1, j]
    for i in range(y.shape[1]):
        ddy[n1, i] = ay0[i] + _dot(AinvBt[i], P[n1])
        y[n1, i] = yp[i] + BETA * h * h * ddy[n1, i]
        dy[n1, i] = dyp[i] + GAMMA * h * ddy[n1, i]


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def gauss_solve(A, b, n, x):
    """x[:n] = A[:n, :n]^-1 b[:n] by Gaussian elimination with partial pivoting; A and b are
    overwritten. False if A is singular."""
    for col in range(n):
        piv = col
        for i in range(col + 1, n):
            if abs(A[i, col]) > abs(A[piv, col]):
                piv = i
        if A[piv, col] == 0.0:
            return False
        for j in range(col, n):
            A[col, j], A[piv, j] = A[piv, j], A[col, j]
        b[col], b[piv] = b[piv], b[col]
        for i in range(col + 1, n):
            f = A[i, col] / A[col, col]
            for j in range(col + 1, n):
                A[i, j] -= f * A[col, j]
            b[i] -= f * b[col]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= A[i, j] * x[j]
        x[i] = s / A[i, i]
    return True


@njit(cache=True, fastmath=FASTMATH)
def footing_force(modes, dq, out):
    """out -= U diag(c) U^T dq: the footings' dashpot force on the modes."""
    U, c = modes[2], modes[3]
    for i in range(c.shape[0]):
        s = c[i] * _dot(U[:, i], dq)
        for j in range(U.shape[0]):
            out[j] -= U[j, i] * s


@njit(cache=True, fastmath=FASTMATH)
def woodbury(modes, y, t):
    """y <- y - V Wm U^T y: from diag(eff)^-1 x to D^-1 x (Woodbury's identity); ``t`` a scratch
    row (r,)."""
    U, V, Wm = modes[2], modes[4], modes[5]
    r = U.shape[1]
    for i in range(r):
        t[i] = _dot(U[:, i], y)
    for i in range(r):
        s = _dot(Wm[i], t)
        for j in range(y.shape[0]):
            y[j] -= V[j, i] * s


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _dot(a, b):
    s = 0.0
    for j in range(a.shape[0]):
        s += a[j] * b[j]
    return s
