"""The compiled engine's loop with the vehicles as blocks (``CompiledOptions(exited="drop")``).

The equations of ``newmark_loop`` (its docstring) solved in their block structure. The wheel-load
system (I + M) P = b couples two tyres only through the deck (G D^-1 E^T, the rows of the tyres
on it) or through their own vehicle (g B A^-1 B^T, block-diagonal per vehicle, as are A^-1, C,
K and B): in each step the vehicles with a tyre on the deck form one system, and every other
vehicle one of its own. Each is solved as ``newmark_loop`` solves the whole (Gaussian
elimination; the contact set iterated until consistent), and each vehicle's predictor and update
take its own coordinates and tyres alone. In exact arithmetic the solution is the dense one;
the sums run over fewer terms, and the Newmark diagonal is applied as a multiplication by its
inverse, so the round-off differs.

A vehicle whose every tyre is past the deck's far end can no longer load the bridge: from that
step (``exit_step``) it is no longer integrated, and its coordinates, rates, accelerations and
wheel loads hold their last values. The bridge's response is the dense loop's to round-off; the
vehicle's own records after its exit are not its motion (``CompiledOptions.exited``).

The steps run without numba's reference counting (``_steps``): every array is made before them,
and the step's array views and tuple items then cost no atomic increment and decrement each (on
the paper bridge's stream they were about 40 % of the loop's time; the arithmetic is the same,
and so are the histories, bit for bit). The exit steps: ``table_kernels.exit_steps``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .newmark import BETA, GAMMA
from .newmark_loop import (
    FASTMATH,
    INLINE,
    NO_CONTACT_SET,
    OK,
    SINGULAR,
    footing_force,
    gauss_solve,
    initial_state,
    woodbury,
)


@njit(cache=True, fastmath=FASTMATH)
def integrate_blocks(h, modes, rows, vehicles, lift, max_sets, out, blocks):
    """``newmark_loop.integrate`` by vehicle blocks (module docstring).

    Parameters
    ----------
    h, modes, rows, vehicles, lift, max_sets, out
        As ``newmark_loop.integrate``'s.
    blocks : (wheel_start, coord_start, exit_step)
        Vehicle v's tyres are ``wheel_start[v]:wheel_start[v + 1]`` and its coordinates
        ``coord_start[v]:coord_start[v + 1]`` (int64, (n_v + 1,) each); from time index
        ``exit_step[v]`` ((n_v,), n_t if never) it is past the deck and held.

    Returns
    -------
    (status, step, contact sets tried over the run: per step the most any system took)
    """
    q, y, P = out[0], out[3], out[6]
    m, nw, ny = q.shape[1], P.shape[1], y.shape[1]
    ws, cs, exit_step = blocks
    initial_state(modes, rows, vehicles, lift, out)
    ieff = 1.0 / (1.0 + GAMMA * h * modes[1] + BETA * h * h * modes[0])  # 1 / the Newmark diagonal
    pred = (np.zeros(m), np.zeros(m), np.zeros(m), np.zeros(ny), np.zeros(ny), np.zeros(ny), np.zeros(ny), np.zeros(ny))
    W, B, bw = vehicles[2], vehicles[3], pred[7]
    for v in range(exit_step.shape[0]):  # B^T W, the static wheel loads on each vehicle's coordinates
        for i in range(cs[v], cs[v + 1]):
            for w in range(ws[v], ws[v + 1]):
                bw[i] += B[w, i] * W[w]
    system = (np.zeros((nw, m)), np.zeros((nw, m)), np.zeros((nw, m)), np.zeros((nw, m)), np.zeros(nw))
    solve = (np.zeros((nw, nw)), np.zeros((nw, nw)), np.zeros(nw), np.zeros(nw), np.zeros(nw, np.int64))
    contact = np.ones(nw, np.bool_)
    for w in range(nw):
        contact[w] = P[0, w] > 0.0 or not lift
    work = (np.zeros(nw, np.bool_), np.zeros(nw, np.int64), contact, np.zeros(m), np.zeros(modes[2].shape[1]))
    return _steps(h, modes, ieff, rows, vehicles, lift, max_sets, out, blocks, pred, system, solve, work)


@njit(cache=True, fastmath=FASTMATH, _nrt=False)
def _steps(h, modes, ieff, rows, vehicles, lift, max_sets, out, blocks, pred, system, solve, work):
    """Steps 1 .. n_t - 1 of ``integrate_blocks`` in the arrays it made (``work``: which tyres are
    on the deck, a system's tyres, the contact set, two scratch rows for the footings), compiled
    without numba's reference counting (``_nrt=False``; nothing is allocated here: module docstring)."""
    nt, P = out[0].shape[0], out[6]
    ws, cs, exit_step = blocks
    nv = exit_step.shape[0]
    on, group, contact = work[0], work[1], work[2]
    tried = 0
    for n in range(nt - 1):
        n1 = n + 1
        _predict_blocks(h, n, modes, ieff, vehicles, blocks, out, pred, work)
        _system_blocks(h, n1, ieff, modes, rows, vehicles, blocks, pred, system, on, work)
        most = 0
        n_g = 0  # the coupled system: every tyre of the vehicles with a tyre on the deck
        for v in range(nv):
            if n1 < exit_step[v] and _any(on, ws[v], ws[v + 1]):
                for w in range(ws[v], ws[v + 1]):
                    group[n_g] = w
                    n_g += 1
        if n_g > 0:
            status, sets = _group_loads(system, on, vehicles[6], group, n_g, solve, contact, lift, max_sets, P, n1)
            if status != OK:
                return status, n1, tried + sets
            most = max(most, sets)
        for v in range(nv):  # each vehicle off the deck alone
            if n1 < exit_step[v] and not _any(on, ws[v], ws[v + 1]) and ws[v + 1] > ws[v]:
                for a in range(ws[v + 1] - ws[v]):
                    group[a] = ws[v] + a
                status, sets = _group_loads(
                    system, on, vehicles[6], group, ws[v + 1] - ws[v], solve, contact, lift, max_sets, P, n1
                )
                if status != OK:
                    return status, n1, tried + sets
                most = max(most, sets)
        tried += max(most, 1)
        _advance_blocks(h, n1, system[3], on, vehicles[5], blocks, pred, out)
    return OK, nt - 1, tried


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _any(on, w0, w1):
    for w in range(w0, w1):
        if on[w]:
            return True
    return False


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _rdot(a, row, b, i0, i1):
    """sum a[row, i] b[i] over i0 <= i < i1 (the row indexed in place: a slice a[row] would cost
    its reference count in every step)."""
    s = 0.0
    for i in range(i0, i1):
        s += a[row, i] * b[i]
    return s


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _predict_blocks(h, n, modes, ieff, vehicles, blocks, out, pred, work):
    """``newmark_loop._predict`` with each vehicle's sums over its own coordinates and tyres;
    a vehicle past the deck (step n + 1 >= its exit step) holds its state instead."""
    om2, damp = modes[0], modes[1]
    Ainv, Cy, Ky, couples = vehicles[4], vehicles[8], vehicles[9], vehicles[10]
    q, dq, ddq, y, dy, ddy, P = out
    qp, dqp, aq0, yp, dyp, ay0, ry, bw = pred
    ws, cs, exit_step = blocks
    h2 = h * h
    for j in range(q.shape[1]):
        qp[j] = q[n, j] + h * dq[n, j] + h2 * (0.5 - BETA) * ddq[n, j]
        dqp[j] = dq[n, j] + h * (1.0 - GAMMA) * ddq[n, j]
        aq0[j] = -(damp[j] * dqp[j] + om2[j] * qp[j]) * ieff[j]
    if modes[3].shape[0] > 0:  # footing dashpots: a_q0 = D^-1 (r_q - U diag(c) U^T dqp)
        force = work[3]
        for j in range(q.shape[1]):
            force[j] = 0.0
        footing_force(modes, dqp, force)
        for j in range(q.shape[1]):
            aq0[j] += force[j] * ieff[j]
        woodbury(modes, aq0, work[4])
    for v in range(exit_step.shape[0]):
        c0, c1 = cs[v], cs[v + 1]
        if n + 1 >= exit_step[v]:
            for i in range(c0, c1):
                y[n + 1, i], dy[n + 1, i], ddy[n + 1, i] = y[n, i], dy[n, i], ddy[n, i]
            for w in range(ws[v], ws[v + 1]):
                P[n + 1, w] = P[n, w]
            continue
        for i in range(c0, c1):
            yp[i] = y[n, i] + h * dy[n, i] + h2 * (0.5 - BETA) * ddy[n, i]
            dyp[i] = dy[n, i] + h * (1.0 - GAMMA) * ddy[n, i]
        for i in range(c0, c1):
            s = 0.0
            for i2 in range(c0, c1):
                s += Cy[i, i2] * dyp[i2] + Ky[i, i2] * yp[i2]
            ry[i] = couples[n + 1, i] - bw[i] - s
        for i in range(c0, c1):
            ay0[i] = _rdot(Ainv, i, ry, c0, c1)


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _pdot(a, row, p, n, w0, w1):
    """sum a[row, w] p[n, w] over w0 <= w < w1 (rows indexed in place, as ``_rdot``)."""
    s = 0.0
    for w in range(w0, w1):
        s += a[row, w] * p[n, w]
    return s


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _gather(rows, n, w, phi, dphi):
    """phi, dphi of wheel w at time index n from its deck rows; False when off the deck."""
    flat, cols, wts, dwts = rows[:4]
    k, m = cols.shape[2], flat.shape[1]
    if not _on_deck(rows, n, w):
        return False
    for j in range(m):
        phi[j] = dphi[j] = 0.0
    for i in range(k):
        a, da, row = wts[n, w, i], dwts[n, w, i], cols[n, w, i]
        for j in range(m):
            phi[j] += a * flat[row, j]
            dphi[j] += da * flat[row, j]
    return True


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _on_deck(rows, n, w):
    """Whether wheel w has a non-zero deck row weight at time index n."""
    wts, dwts = rows[2], rows[3]
    for i in range(wts.shape[2]):
        if wts[n, w, i] != 0.0 or dwts[n, w, i] != 0.0:
            return True
    return False


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _plate_row(rows, n, w, g, cv, ieff, pred, G, E):
    """Wheel w's G = g phi + cv dphi/dx and E = D^-1 phi (rows w of ``G``, ``E``) from its four
    deck rows at time index n, and its sums (phi qp, phi dqp, dphi qp, G aq0), in one pass over
    the modes (the mode shapes' rows indexed in place, no slice)."""
    flat, cols, wts, dwts = rows[0], rows[1], rows[2], rows[3]
    qp, dqp, aq0 = pred[0], pred[1], pred[2]
    r0, r1, r2, r3 = cols[n, w, 0], cols[n, w, 1], cols[n, w, 2], cols[n, w, 3]
    a0, a1, a2, a3 = wts[n, w, 0], wts[n, w, 1], wts[n, w, 2], wts[n, w, 3]
    d0, d1, d2, d3 = dwts[n, w, 0], dwts[n, w, 1], dwts[n, w, 2], dwts[n, w, 3]
    u = du = ddu = gq = 0.0
    for j in range(G.shape[1]):
        x0, x1, x2, x3 = flat[r0, j], flat[r1, j], flat[r2, j], flat[r3, j]
        p = a0 * x0 + a1 * x1 + a2 * x2 + a3 * x3
        d = d0 * x0 + d1 * x1 + d2 * x2 + d3 * x3
        gj = g * p + cv * d
        G[w, j] = gj
        E[w, j] = p * ieff[j]
        u += p * qp[j]
        du += p * dqp[j]
        ddu += d * qp[j]
        gq += gj * aq0[j]
    return u, du, ddu, gq


@njit(cache=True, fastmath=FASTMATH)
def _longitudinal(rows, n, w, lrow):
    """mu phi_x of wheel w at time index n (varying speed)."""
    flat, lcols, lwts = rows[0], rows[4], rows[5]
    for j in range(flat.shape[1]):
        lrow[j] = 0.0
    for i in range(lcols.shape[2]):
        a, row = rows[9][n, w] * lwts[n, w, i], lcols[n, w, i]
        for j in range(flat.shape[1]):
            lrow[j] += a * flat[row, j]


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _system_blocks(h, n1, ieff, modes, rows, vehicles, blocks, pred, system, on, work):
    """``newmark_loop._system``'s rows and b for the tyres of the vehicles still integrated
    (``on``: which are on the deck; E = D^-1 (phi - mu phi_x)); M is formed per system in
    ``_group_loads``."""
    r, dr, v = rows[6], rows[7], rows[8]
    k, c, W, B = vehicles[0], vehicles[1], vehicles[2], vehicles[3]
    qp, dqp, aq0, yp, dyp, ay0 = pred[:6]
    phi, dphi, G, E, b = system
    ws, cs, exit_step = blocks
    m = G.shape[1]
    bh2 = BETA * h * h
    varying = rows[4].shape[0] > 0
    four = rows[1].shape[2] == 4 and not varying
    for veh in range(exit_step.shape[0]):
        c0, c1 = cs[veh], cs[veh + 1]
        for w in range(ws[veh], ws[veh + 1]):
            on[w] = False
            if n1 >= exit_step[veh]:
                continue
            g = k[w] * bh2 + c[w] * GAMMA * h
            u = du = ddu = gq = 0.0
            if four:  # a plate deck at constant speed: the rows, G and E in one pass
                if _on_deck(rows, n1, w):
                    on[w] = True
                    u, du, ddu, gq = _plate_row(rows, n1, w, g, c[w] * v[n1, w] * bh2, ieff, pred, G, E)
                    if modes[3].shape[0] > 0:
                        woodbury(modes, E[w], work[4])
            elif _gather(rows, n1, w, phi[w], dphi[w]):
                on[w] = True
                cv = c[w] * v[n1, w] * bh2
                for j in range(m):
                    G[w, j] = g * phi[w, j] + cv * dphi[w, j]
                    u += phi[w, j] * qp[j]
                    du += phi[w, j] * dqp[j]
                    ddu += dphi[w, j] * qp[j]
                    gq += G[w, j] * aq0[j]
                if varying:
                    _longitudinal(rows, n1, w, E[w])
                    for j in range(m):
                        E[w, j] = (phi[w, j] - E[w, j]) * ieff[j]
                else:
                    for j in range(m):
                        E[w, j] = phi[w, j] * ieff[j]
                if modes[3].shape[0] > 0:  # E scaled by D^-1 with the footings' dashpots
                    woodbury(modes, E[w], work[4])
            p0 = W[w] + k[w] * (u + r[n1, w] - _rdot(B, w, yp, c0, c1))
            p0 += c[w] * (du + v[n1, w] * (ddu + dr[n1, w]) - _rdot(B, w, dyp, c0, c1))
            b[w] = p0 + gq - g * _rdot(B, w, ay0, c0, c1)


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _group_loads(system, on, Hy, g, ng, solve, contact, lift, max_sets, P, n1):
    """The loads ``P[n1]`` of the tyres ``g[:ng]`` (one system: the tyres of the vehicles the deck
    couples, or one vehicle's) solving (I + M) P = b over those in ``contact``, the contact set
    updated until it is consistent, as ``newmark_loop._contact_loads``: (status, sets tried)."""
    G, E, b = system[2], system[3], system[4]
    Mm, A, rhs, x, index = solve
    m = G.shape[1]
    for a in range(ng):  # M over the system, in its own numbering
        for a2 in range(ng):
            s = Hy[g[a], g[a2]]
            if on[g[a]] and on[g[a2]]:
                t = 0.0
                for j in range(m):
                    t += G[g[a], j] * E[g[a2], j]
                s += t
            Mm[a, a2] = s
    for attempt in range(max_sets):
        na = 0
        for a in range(ng):
            if contact[g[a]]:
                index[na] = a
                na += 1
        for i in range(na):
            rhs[i] = b[g[index[i]]]
            for i2 in range(na):
                A[i, i2] = Mm[index[i], index[i2]] + (1.0 if i == i2 else 0.0)
        if not gauss_solve(A, rhs, np.int64(na), x):
            return SINGULAR, attempt + 1
        for a in range(ng):
            P[n1, g[a]] = 0.0
        for i in range(na):
            P[n1, g[index[i]]] = x[i]
        if not lift:
            return OK, 1
        changed = False
        for a in range(ng):  # touching: the load it carries is >= 0, or the one it would carry is > 0
            w = g[a]
            if contact[w]:
                touching = P[n1, w] >= 0.0
            else:
                s = b[w]
                for a2 in range(ng):
                    s -= Mm[a, a2] * P[n1, g[a2]]
                touching = s > 0.0
            if touching != contact[w]:
                contact[w] = touching
                changed = True
        if not changed:
            return OK, attempt + 1
    return NO_CONTACT_SET, max_sets


@njit(cache=True, fastmath=FASTMATH, inline=INLINE)
def _advance_blocks(h, n1, E, on, AinvBt, blocks, pred, out):
    """Accelerations from the loads and the Newmark update of step n1, each vehicle from its own
    tyres (a vehicle past the deck was held by ``_predict_blocks``)."""
    qp, dqp, aq0, yp, dyp, ay0 = pred[:6]
    q, dq, ddq, y, dy, ddy, P = out
    ws, cs, exit_step = blocks
    m = q.shape[1]
    for j in range(m):
        ddq[n1, j] = aq0[j]
    for w in range(P.shape[1]):
        if on[w]:
            for j in range(m):
                ddq[n1, j] -= E[w, j] * P[n1, w]
    for j in range(m):
        q[n1, j] = qp[j] + BETA * h * h * ddq[n1, j]
        dq[n1, j] = dqp[j] + GAMMA * h * ddq[n1, j]
    for v in range(exit_step.shape[0]):
        if n1 >= exit_step[v]:
            continue
        for i in range(cs[v], cs[v + 1]):
            ddy[n1, i] = ay0[i] + _pdot(AinvBt, i, P, n1, ws[v], ws[v + 1])
            y[n1, i] = yp[i] + BETA * h * h * ddy[n1, i]
            dy[n1, i] = dyp[i] + GAMMA * h * ddy[n1, i]
