"""The tyre-road-bridge contact kernel, shared by every engine.

For tyre w at bridge position (x_w(t), y_w) with x_w = x0 + s t (s = direction * speed):

    u_surface  = Phi_w q + r_w                      (deck deflection + road elevation, up)
    du_surface = Phi_w dq + s (dPhi_w/dx q + r'_w)  (with the convective term)
    delta      = u_surface - B_w y,  ddelta = du_surface - B_w dy   (y: vehicle coordinates)
    P_w        = W_w + k_w delta + c_w ddelta       (paper Eq. 4; W: static wheel load)

with P_w >= 0 when lift-off is allowed. The bridge receives -Phi_w^T P_w (the whole wheel
load, downward); the vehicle receives B_w^T (P_w - W_w) (its coordinates are deviations from
static equilibrium, where W balances gravity). Shape-function rows, road elevations and
slopes are tabulated once per time step; times off the grid are evaluated directly. The
Jacobian of these forces is exact (piecewise linear in the state).

A vehicle that changes speed (``SpeedChange``; s = dx/dt varies) has a longitudinal tyre force:
every tyre uses the same share of its load, mu_w = -a_w / g (a_w the vehicle's acceleration
along x), so the forces add up to the vehicle's mass times its deceleration and an airborne tyre
carries none; the deck receives mu_w P_w along x through the longitudinal rows Phi_x,w. The
vehicle's own inertia, m_i a at each body's height h_i above the road against the tyre forces at
the road, is a pitching couple -a sum_i m_i h_i on its pitching body (``couples``).
"""

from __future__ import annotations

import functools

import numpy as np

from bridge_ffrf.deck import DeckInterpolator
from bridge_ffrf.reduction.modal import ModalBridge
from vehicles.model import GRAVITY

from ..road import Road
from .reuse import Reuse, digest
from .wheels import Wheels


class ContactTables:
    """Per-step tables of the contact geometry for times ``h * (0 .. n_steps)``."""

    def __init__(
        self,
        modal: ModalBridge,
        road: Road,
        wheels: Wheels,
        h: float,
        n_steps: int,
        deck: DeckInterpolator,
        modal_rows: bool = True,
        reuse: Reuse | None = None,
        kernels=None,
    ):
        self.modal = modal
        # deck_rows(deck, x, y), road_surface(road, x, track), wheel_columns: the same numbers, faster
        self.kernels = kernels
        self.road = road
        self.wheels = wheels
        self.h = float(h)
        self.deck = deck
        self._reuse = reuse
        times = self.h * np.arange(n_steps + 1)
        self.times = times
        geometry = self._geometry(times, modal_rows)
        self.r, self.dr, self.v, self.mu = geometry[2:6]
        self.rows, self.longitudinal_rows = geometry[7:]
        if modal_rows:
            self.__dict__["_modal_rows"] = (geometry[0], geometry[1], geometry[6])
        # the braking couples: their (pass, body), and (wheel, factor) turning a wheel's mu into each
        self.couple_targets, self.couple_rows = _couples(wheels)

    # the mode-shape rows per step and wheel, (n_t, n_wheels, n_modes): made in the constructor, or on
    # first use when ``modal_rows=False`` (the compiled engine gathers them from ``rows`` as it steps)
    @functools.cached_property
    def _modal_rows(self):
        nt, nw, m = len(self.times), len(self.wheels.names), self.modal.n_modes
        phi, dphi = (a.reshape(nt, nw, m) for a in self.rows.modal(self.modal.mode_shapes))
        lrows = self.longitudinal_rows
        return phi, dphi, None if lrows is None else lrows.modal(self.modal.mode_shapes)[0].reshape(nt, nw, m)

    phi = property(lambda self: self._modal_rows[0], doc="Mode-shape rows Phi_w (n_t, n_wheels, n_modes).")
    dphi = property(lambda self: self._modal_rows[1], doc="Their x-derivatives [1/m], the same shape.")
    phix = property(lambda self: self._modal_rows[2], doc="Longitudinal rows (varying speed), else None.")

    def _geometry(self, times: np.ndarray, modal_rows: bool = True):
        w = self.wheels
        x, v, a = w.kinematics(times)  # (nt, nw)
        nt, nw = x.shape
        points = (x.ravel(), np.tile(w.y, nt))
        make = (
            (lambda: self.deck.rows(*points))
            if self.kernels is None
            else (lambda: self.kernels.deck_rows(self.deck, *points))
        )
        rows = self.shared(lambda: ("rows", id(self.deck), digest(x), digest(w.y)), make, self.deck)
        m = self.modal.n_modes
        shape = (nt, nw, m)
        phi = dphi = None
        if modal_rows:
            phi, dphi = (g.reshape(shape) for g in rows.modal(self.modal.mode_shapes))
        if self.kernels is not None:  # every wheel in one call
            r, dr = self.kernels.road_tables(self.road, x, w.track)
        else:
            r, dr = np.zeros((nt, nw)), np.zeros((nt, nw))
            for track in dict.fromkeys(w.track):  # the wheels on one path read it in one call
                on = [j for j in range(nw) if w.track[j] == track]
                r[:, on], dr[:, on] = self.road.surface(x[:, on], track)
        mu = phix = lrows = None
        if w.varying_speed:
            lrows = self.shared(
                lambda: ("longitudinal rows", id(rows)),
                lambda: self.deck.longitudinal_rows(*points, vertical=rows),
                rows,
            )
            if modal_rows:
                phix = lrows.modal(self.modal.mode_shapes)[0].reshape(shape)
            mu = -a / GRAVITY
        return phi, dphi, r, dr, v, mu, phix, rows, lrows

    def shared(self, key, make, *anchors):
        """``make()``, or the value a run before made for the key ``key()`` gives (``Reuse``;
        ``anchors``: the objects whose ids the key holds). Every key here is of the wheels'
        positions at every step (``Reuse.keeps("geometry")``)."""
        if self._reuse is None or not self._reuse.keeps("geometry"):
            return make()
        return self._reuse.get(key(), make, anchors)

    def at(self, t: float):
        """(phi, dphi, r, dr, v, mu, phix) at time t: the table row if t is on the grid, else
        computed (mu, phix: None at constant speed)."""
        k = int(round(t / self.h))
        if 0 <= k < len(self.times) and abs(t - k * self.h) <= 1e-9 * max(1.0, abs(t)):
            return tuple(
                None if g is None else g[k] for g in (self.phi, self.dphi, self.r, self.dr, self.v, self.mu, self.phix)
            )
        last = self.__dict__.get("_off_grid")
        if last is not None and last[0] == t:  # Runge-Kutta stages share their mid-step time
            return last[1]
        geometry = self._geometry(np.array([t]))[:7]
        self._off_grid = (t, tuple(None if g is None else g[0] for g in geometry))
        return self._off_grid[1]

    def couples(self, t: float) -> np.ndarray:
        """Pitching couples [N m] on ``couple_targets`` ((pass, body) of each) at time t."""
        if not self.couple_targets:
            return np.zeros(0)
        wheel, factor = self.couple_rows
        return factor * self.at(t)[5][wheel]  # mu = -a_x / g of one of the pass's wheels

    # ------------------------------------------------------------------ the kernel
    def loads(self, t, q, dq, y, dy, lift_off: bool, geometry=None):
        """Wheel loads P [N] (n_wheels,) and the dynamic tyre force F = P - W."""
        phi, dphi, r, dr, v = (self.at(t) if geometry is None else geometry)[:5]
        w = self.wheels
        delta = phi @ q + r - w.B @ y
        ddelta = phi @ dq + v * (dphi @ q + dr) - w.B @ dy
        P = w.static_load + w.stiffness * delta + w.damping * ddelta
        if lift_off:
            P = np.maximum(P, 0.0)
        return P, P - w.static_load

    def generalized_forces(self, t, q, dq, y, dy, lift_off: bool) -> tuple[np.ndarray, np.ndarray]:
        """Forces on the modal coordinates and on the vehicle coordinates."""
        geometry = self.at(t)
        P, F = self.loads(t, q, dq, y, dy, lift_off, geometry)
        fq = -geometry[0].T @ P
        if geometry[5] is not None:  # longitudinal tyre forces on the deck
            fq = fq + geometry[6].T @ (geometry[5] * P)
        return fq, self.wheels.B.T @ F

    def jacobian(self, t, q, dq, y, dy, lift_off: bool, f_q: float, f_dq: float) -> np.ndarray:
        """-f_q d(forces)/d(state) - f_dq d(forces)/d(rates): Exudyn's jacobianUserFunction."""
        geometry = self.at(t)
        phi, dphi, v = geometry[0], geometry[1], geometry[4]
        w = self.wheels
        active = np.ones(len(w.names))
        if lift_off:
            P, _ = self.loads(t, q, dq, y, dy, False, geometry)
            active = (P > 0).astype(float)
        a = np.hstack([phi, -w.B])  # d delta / d state
        a_conv = np.hstack([v[:, None] * dphi, np.zeros_like(w.B)])  # d ddelta / d state
        k = (active * w.stiffness)[:, None]
        c = (active * w.damping)[:, None]
        # forces = -a^T P (+ e^T mu P along x): -d forces = (a - mu e)^T dP
        out = a if geometry[5] is None else a - np.hstack([geometry[5][:, None] * geometry[6], np.zeros_like(w.B)])
        return f_q * (out.T @ (k * a + c * a_conv)) + f_dq * (out.T @ (c * a))

    def compiled(self, lift_off: bool):
        """This kernel compiled (``scenarios.crossing.contact_forces.CompiledContact``): ``forces``
        and ``jacobian`` of the state x = (q, y), the same equations, for engines calling it per residual."""
        from .contact_forces import CompiledContact

        return CompiledContact(self, lift_off)

    # ------------------------------------------------------------------ post-processing
    def loads_history(self, q, dq, y, dy, lift_off: bool) -> np.ndarray:
        """Wheel loads (n_t, n_wheels) on the table grid from state histories (n_t, .); with
        ``lift_off`` a tyre that would pull on the road carries zero load (it is airborne)."""
        w = self.wheels
        delta = np.einsum("twm,tm->tw", self.phi, q) + self.r - y @ w.B.T
        ddelta = (
            np.einsum("twm,tm->tw", self.phi, dq)
            + self.v * (np.einsum("twm,tm->tw", self.dphi, q) + self.dr)
            - dy @ w.B.T
        )
        P = w.static_load + w.stiffness * delta + w.damping * ddelta
        return np.maximum(P, 0.0) if lift_off else P

    def static_modal_response(self, columns: np.ndarray) -> np.ndarray:
        """sum_w W_w Phi_w(t) @ columns, (n_t, k): the modal force of the static wheel loads at their
        positions of each step projected on ``columns`` (n_modes, k), from the interpolation rows
        (k projections per node DOF instead of n_modes)."""
        key = lambda: (
            "static response",
            id(self.rows),
            id(self.modal),
            digest(columns),
            digest(self.wheels.static_load),
        )
        return self.shared(key, lambda: self._static_modal_response(columns), self.rows, self.modal)

    def _static_modal_response(self, columns: np.ndarray) -> np.ndarray:
        import scipy.sparse as sp

        n_nodes, n_dof, m = self.modal.mode_shapes.shape
        node_values = self.modal.mode_shapes.reshape(n_nodes * n_dof, m) @ columns  # (n_node_dofs, k)
        rows, nt = self.rows, len(self.times)
        per_step = rows.weights.size // nt  # one sparse row per step: its wheels' entries, W_w x weight
        weighted = rows.weights.reshape(nt, -1) * np.repeat(self.wheels.static_load, rows.weights.shape[1])
        loads = sp.csr_matrix(
            (weighted.ravel(), (rows.nodes * n_dof + rows.dofs).ravel(), per_step * np.arange(nt + 1)),
            shape=(nt, n_nodes * n_dof),
        )
        return loads @ node_values

    def nodal_vertical_forces(self, loads: np.ndarray, nodes: np.ndarray) -> np.ndarray:
        """Vertical nodal forces [N] (n_t, len(nodes)) that the wheel loads put on ``nodes``
        through the deck's shape functions (downward loads: negative)."""
        return -_nodal(self.rows, 2, loads, nodes)

    def nodal_longitudinal_forces(self, loads: np.ndarray, nodes: np.ndarray) -> np.ndarray:
        """Nodal forces along x [N] (n_t, len(nodes)) of the tyres' longitudinal forces mu P."""
        return _nodal(self.longitudinal_rows, 0, self.mu * loads, nodes)


def _nodal(rows, dof: int, forces: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    """sum_w weight(node, dof) force_w: point forces at the wheels as nodal forces, (n_t, len(nodes))."""
    nt, nw = forces.shape
    k = rows.nodes.shape[1]
    rn = rows.nodes.reshape(nt, nw, k)
    rw = np.where(rows.dofs == dof, rows.weights, 0.0).reshape(nt, nw, k)
    out = np.zeros((nt, len(nodes)))
    for i, node in enumerate(nodes):
        out[:, i] = np.einsum("twk,tw->t", (rn == node) * rw, forces)
    return out


def _couples(wheels: Wheels):
    """The pitching couples of vehicles that change speed: ((pass, body), ...), and per couple
    one wheel of its pass and the factor turning that wheel's mu = -a_x / g into the couple
    -a sum_i m_i h_i [N m] (a = direction a_x along the vehicle's travel)."""
    targets, wheel, factor = [], [], []
    if not wheels.varying_speed:
        return (), (np.zeros(0, int), np.zeros(0))
    for k, (name, model) in enumerate(wheels.models):
        pitching = [b for b in model.bodies if "ry" in b.dofs]
        if not pitching:
            continue
        j, direction = next((j, d) for j, (index, d) in enumerate(wheels.motions) if index == k)
        targets.append((name, max(pitching, key=lambda b: b.mass).name))
        wheel.append(j)
        factor.append(direction * GRAVITY * sum(b.mass * b.height for b in model.bodies))
    return tuple(targets), (np.array(wheel, int), np.array(factor))
