"""The tyre-road-bridge contact kernel, shared by every engine.

For tyre w at bridge position (x_w(t), y_w) with x_w = x0 + s t (s = direction * speed):

    u_surface  = Phi_w q + r_w                      (deck deflection + road elevation, up)
    du_surface = Phi_w dq + s (dPhi_w/dx q + r'_w)  (with the convective term)
    delta      = u_surface - B_w y,  ddelta = du_surface - B_w dy   (y: vehicle coordinates)
    P_w        = W_w + k_w delta + c_w ddelta       (paper Eq. 4; W: static wheel load)

with P_w >= 0 when lift-off is allowed. The bridge receives -Phi_w^T P_w (the whole wheel
load, downward); the vehicle receives B_w^T (P_w - W_w) (its coordinates are deviations from
static equilibrium, where W balances gravity). Shape-function rows, road elevations and
slopes are tabulated once per time step (constant speed); times off the grid are evaluated
directly. The Jacobian of these forces is exact (piecewise linear in the state).
"""

from __future__ import annotations

import numpy as np

from bridge_ffrf.deck import DeckInterpolator
from bridge_ffrf.modal import ModalBridge

from ..road import Road
from .wheels import Wheels


class ContactTables:
    """Per-step tables of the contact geometry for times ``h * (0 .. n_steps)``."""

    def __init__(self, modal: ModalBridge, road: Road, wheels: Wheels, h: float, n_steps: int, deck: DeckInterpolator):
        self.modal = modal
        self.road = road
        self.wheels = wheels
        self.h = float(h)
        self.deck = deck
        times = self.h * np.arange(n_steps + 1)
        self.times = times
        self.phi, self.dphi, self.r, self.dr, self.rows = self._geometry(times)

    def _geometry(self, times: np.ndarray):
        w = self.wheels
        x = w.x0[None, :] + w.velocity[None, :] * times[:, None]  # (nt, nw)
        nt, nw = x.shape
        rows = self.deck.rows(x.ravel(), np.tile(w.y, nt))
        phi, dphi = rows.modal(self.modal.mode_shapes)
        m = self.modal.n_modes
        r = np.zeros((nt, nw))
        dr = np.zeros((nt, nw))
        for j in range(nw):
            r[:, j] = self.road.elevation(x[:, j], w.track[j])
            dr[:, j] = self.road.slope(x[:, j], w.track[j])
        return phi.reshape(nt, nw, m), dphi.reshape(nt, nw, m), r, dr, rows

    def at(self, t: float):
        """(phi, dphi, r, dr) at time t: the table row if t is on the grid, else computed."""
        k = int(round(t / self.h))
        if 0 <= k < len(self.times) and abs(t - k * self.h) <= 1e-9 * max(1.0, abs(t)):
            return self.phi[k], self.dphi[k], self.r[k], self.dr[k]
        last = self.__dict__.get("_off_grid")
        if last is not None and last[0] == t:  # Runge-Kutta stages share their mid-step time
            return last[1]
        phi, dphi, r, dr, _ = self._geometry(np.array([t]))
        self._off_grid = (t, (phi[0], dphi[0], r[0], dr[0]))
        return self._off_grid[1]

    # ------------------------------------------------------------------ the kernel
    def loads(self, t, q, dq, y, dy, lift_off: bool, geometry=None):
        """Wheel loads P [N] (n_wheels,) and the dynamic tyre force F = P - W."""
        phi, dphi, r, dr = self.at(t) if geometry is None else geometry
        w = self.wheels
        delta = phi @ q + r - w.B @ y
        ddelta = phi @ dq + w.velocity * (dphi @ q + dr) - w.B @ dy
        P = w.static_load + w.stiffness * delta + w.damping * ddelta
        if lift_off:
            P = np.maximum(P, 0.0)
        return P, P - w.static_load

    def generalized_forces(self, t, q, dq, y, dy, lift_off: bool) -> tuple[np.ndarray, np.ndarray]:
        """Forces on the modal coordinates and on the vehicle coordinates."""
        geometry = self.at(t)
        P, F = self.loads(t, q, dq, y, dy, lift_off, geometry)
        return -geometry[0].T @ P, self.wheels.B.T @ F

    def jacobian(self, t, q, dq, y, dy, lift_off: bool, f_q: float, f_dq: float) -> np.ndarray:
        """-f_q d(forces)/d(state) - f_dq d(forces)/d(rates): Exudyn's jacobianUserFunction."""
        geometry = self.at(t)
        phi, dphi = geometry[0], geometry[1]
        w = self.wheels
        active = np.ones(len(w.names))
        if lift_off:
            P, _ = self.loads(t, q, dq, y, dy, False, geometry)
            active = (P > 0).astype(float)
        a = np.hstack([phi, -w.B])  # d delta / d state
        a_conv = np.hstack([w.velocity[:, None] * dphi, np.zeros_like(w.B)])  # d ddelta / d state
        k = (active * w.stiffness)[:, None]
        c = (active * w.damping)[:, None]
        return f_q * (a.T @ (k * a + c * a_conv)) + f_dq * (a.T @ (c * a))

    # ------------------------------------------------------------------ post-processing
    def loads_history(self, q, dq, y, dy, lift_off: bool) -> np.ndarray:
        """Wheel loads (n_t, n_wheels) on the table grid from state histories (n_t, .); with
        ``lift_off`` a tyre that would pull on the road carries zero load (it is airborne)."""
        w = self.wheels
        delta = np.einsum("twm,tm->tw", self.phi, q) + self.r - y @ w.B.T
        ddelta = (
            np.einsum("twm,tm->tw", self.phi, dq)
            + w.velocity * (np.einsum("twm,tm->tw", self.dphi, q) + self.dr)
            - dy @ w.B.T
        )
        P = w.static_load + w.stiffness * delta + w.damping * ddelta
        return np.maximum(P, 0.0) if lift_off else P

    def nodal_vertical_forces(self, loads: np.ndarray, nodes: np.ndarray) -> np.ndarray:
        """Vertical nodal forces [N] (n_t, len(nodes)) that the wheel loads put on ``nodes``
        through the deck's shape functions (downward loads: negative)."""
        nt, nw = loads.shape
        k = self.rows.nodes.shape[1]
        rn = self.rows.nodes.reshape(nt, nw, k)
        rw = np.where(self.rows.dofs == 2, self.rows.weights, 0.0).reshape(nt, nw, k)
        out = np.zeros((nt, len(nodes)))
        for i, node in enumerate(nodes):
            out[:, i] = -np.einsum("twk,tw->t", (rn == node) * rw, loads)
        return out
