"""The compiled engine: the reference engine's equations with the coupling solved exactly in
each step, in a loop compiled by numba (``newmark_loop``; cached on disk, so a second process
loads the machine code instead of compiling it again).

The equations are those of ``scenarios.engines.reference`` (modal bridge and linear vehicles,
Newmark beta = 1/4, gamma = 1/2, the contact kernel of ``scenarios.crossing.contact``): the
reference engine iterates each step's accelerations to a relative change of 1e-10, this one
solves the step's equations for the wheel loads directly (iterating only where lift-off
changes which tyres touch the road), so the two agree to that tolerance. It is the engine for
many runs (sweeps, Monte-Carlo, traffic); the Exudyn engine stays the default of single runs.
"""

from __future__ import annotations

import dataclasses
import time as _time
from dataclasses import dataclass

import numpy as np

import bridge_ffrf.validation as validation

from ..crossing import (
    Result,
    Reuse,
    RunRecord,
    Scenario,
    SolverError,
    States,
    linear_body_states,
    make_result,
    prepare,
)
from .contract import Engine
from .newmark import BETA, GAMMA, couple_indices, effective_matrix, vehicle_matrices


@dataclass(frozen=True)
class CompiledOptions:
    """Settings of the compiled engine.

    Parameters
    ----------
    max_contact_sets : int
        Contact sets (which tyres touch the road) tried in one step before ``SolverError``.
        Each try solves the step exactly for one set; a set changes only where a tyre lifts off
        or lands: the paper crossing (``scenarios.paper.paper_crossing()``, two axles airborne
        for 0.3-0.5 % of the run) takes 1.002 sets per step (the result's metadata
        ``contact_sets_per_step``).
    exited : str
        What becomes of a vehicle once every tyre of it is past the deck's far end: ``"ride"``
        (default) it is integrated on to the end of the run, in one wheel-load system with every
        other vehicle (``newmark_loop``); ``"drop"`` it is held from that step on, and each step
        solves the vehicles the deck couples in one system and each other vehicle alone
        (``block_loop``). The bridge's response is the same to round-off; the records of a
        vehicle after its exit are not its motion, so ``"drop"`` takes only a ``Scenario`` whose
        ``channels`` name no vehicle channel.
    """

    max_contact_sets: int = 32
    exited: str = "ride"

    def __post_init__(self) -> None:
        validation.integer("CompiledOptions", "max_contact_sets", self.max_contact_sets, low=1, high=10_000)
        validation.choice("CompiledOptions", "exited", self.exited, EXITED)


#: ``CompiledOptions.exited``: a vehicle past the deck's far end rides on, or is dropped.
EXITED = ("ride", "drop")


#: The vehicle arrays in the order ``newmark_loop.integrate`` takes them.
VEHICLE_ARRAYS = ("k", "c", "W", "B", "Ainv", "AinvBt", "Hy", "Minv", "Cy", "Ky", "couples")


class CompiledEngine(Engine):
    name = "compiled"
    Options = CompiledOptions
    description = "the reference engine's equations, coupling solved exactly per step, compiled by numba"

    reuses = True  # takes run(..., reuse=Reuse()): the deck rows, static response and vehicle matrices

    def run(self, scenario: Scenario, options: CompiledOptions, reuse: Reuse | None = None) -> Result:
        try:
            from . import newmark_loop as loop
        except ImportError as err:  # numba is a dependency of the package; a bare environment may lack it
            raise ImportError(f"the compiled engine needs numba ({err}): pip install numba") from None

        from .table_kernels import TABLE_KERNELS

        prepared = prepare(scenario, layout="linear", modal_rows=False, reuse=reuse, kernels=TABLE_KERNELS)
        reuse = Reuse(size=0) if reuse is None else reuse  # nothing kept beyond this run
        h, nt = prepared.step_size, prepared.n_steps + 1
        modal = scenario.bridge
        m = modal.n_modes
        rows = loop_rows(prepared, reuse)
        vehicle = vehicle_arrays(scenario, prepared, h, reuse)
        ny = vehicle["B"].shape[1]
        q, dq, ddq = (np.zeros((nt, m)) for _ in range(3))
        y, dy, ddy = (np.zeros((nt, ny)) for _ in range(3))
        loads = np.zeros((nt, len(prepared.wheels.names)))
        y[0] = vehicle["y0"]
        _initial_rates_and_bridge(scenario, prepared, q, dq, dy)
        modes = reuse.get(("modes", id(modal), h), lambda: _modes(modal, h), (modal,))  # the kernel only reads them
        args = (h, modes, rows, tuple(vehicle[k] for k in VEHICLE_ARRAYS), bool(scenario.tyre_lift_off),
                int(options.max_contact_sets), (q, dq, ddq, y, dy, ddy, loads))  # fmt: skip
        wall = _time.perf_counter()
        if options.exited == "drop":
            from .block_loop import integrate_blocks

            status, step, tried = integrate_blocks(*args, vehicle_blocks(scenario, prepared, rows))
        else:
            status, step, tried = loop.integrate(*args)
        wall = _time.perf_counter() - wall
        if status != loop.OK or not (np.isfinite(q[-1]).all() and np.isfinite(y[-1]).all()):
            why = {
                loop.NO_CONTACT_SET: f"no consistent contact set after {options.max_contact_sets} tries",
                loop.SINGULAR: "singular wheel-load system",
            }.get(status, "non-finite states")
            finite = np.isfinite(q).all(axis=1) & np.isfinite(y).all(axis=1)
            bad = step if status != loop.OK else int(np.argmin(finite))
            raise SolverError(
                f"compiled engine: {why} at t = {bad * h:.6g} s (step {bad} of {nt - 1}, step size {h:g} s); "
                "reduce step_size"
            )
        states = States(prepared.times, q, dq, ddq, y, dy, linear_body_states(prepared, y, ddy), loads)
        record = RunRecord(
            engine=self.name,
            integrator="newmark (coupling solved per step)",
            options=dataclasses.asdict(options),
            versions={"numba": loop.NUMBA_VERSION},
            wall_time_s=wall,
            extra={"contact_sets_per_step": tried / max(nt - 1, 1)},
        )
        return make_result(prepared, states, record)


def _modes(modal, h: float) -> tuple[np.ndarray, ...]:
    """The kernel's ``modes``: omega^2, 2 zeta omega, and the footings' dashpots U, c with the
    Woodbury factors V, Wm of the Newmark matrix (``newmark_loop.integrate``); r = 0 columns on
    rigid supports."""
    om2, damp = np.ascontiguousarray(modal.omega**2), np.ascontiguousarray(modal.modal_damping)
    U, c = modal.footing_dashpots()
    eff = 1.0 + GAMMA * h * damp + BETA * h * h * om2  # as the kernel's (its Newmark diagonal)
    V = U / eff[:, None]
    Wm = np.linalg.inv(np.diag(1.0 / (GAMMA * h * c)) + U.T @ V) if len(c) else np.zeros((0, 0))
    return om2, damp, *(np.ascontiguousarray(a, dtype=float) for a in (U, c, V, Wm))


def _initial_rates_and_bridge(scenario: Scenario, prepared, q, dq, dy) -> None:
    """Row 0 of the histories from ``Scenario.initial_state`` (the bridge's modal state and the
    rates of the vehicles handed on; their coordinates are in ``Prepared.initial_vehicle``)."""
    state = scenario.initial_state
    if state is None:
        return
    q[0], dq[0] = state.modal_displacement, state.modal_velocity
    dy[0] = [prepared.initial_rates[stem] for stem in prepared.coordinates]


def loop_rows(prepared, reuse: Reuse) -> tuple[np.ndarray, ...]:
    """The contact tables as the loop (``newmark_loop.integrate``) reads them: interpolation rows (row of the flattened
    mode shapes, weight, d weight / dx) per step and wheel, the longitudinal rows, road
    elevation and slope, wheel speed and longitudinal share mu, each C-contiguous."""
    tables = prepared.tables
    modal = tables.modal
    n_nodes, n_dof, m = modal.mode_shapes.shape
    nt, nw = len(tables.times), len(tables.wheels.names)
    flat = reuse.get(
        ("flat mode shapes", id(modal)),
        lambda: np.ascontiguousarray(modal.mode_shapes.reshape(n_nodes * n_dof, m)),
        (modal,),
    )

    def reshaped(rows, weights_only=False):
        def make():
            cols = (rows.nodes * n_dof + rows.dofs).reshape(nt, nw, -1)
            out = (np.ascontiguousarray(cols, dtype=np.int64), np.ascontiguousarray(rows.weights.reshape(nt, nw, -1)))
            return out if weights_only else out + (np.ascontiguousarray(rows.dweights_dx.reshape(nt, nw, -1)),)

        return reuse.get(("loop rows", id(rows), n_dof), make, (rows,)) if reuse.keeps("geometry") else make()

    cols, wts, dwts = reshaped(tables.rows)
    if tables.longitudinal_rows is not None:
        lcols, lwts = reshaped(tables.longitudinal_rows, weights_only=True)
        mu = np.ascontiguousarray(tables.mu, dtype=float)
    else:
        lcols, lwts = np.zeros((0, 0, 0), np.int64), np.zeros((0, 0, 0))
        mu = np.zeros((nt, nw))
    road = (np.ascontiguousarray(a, dtype=float) for a in (tables.r, tables.dr, tables.v))
    return (flat, cols, wts, dwts, lcols, lwts, *road, mu)


def vehicle_arrays(scenario: Scenario, prepared, h: float, reuse: Reuse) -> dict[str, np.ndarray]:
    """The vehicles' linear model in the ``"linear"`` layout (block-diagonal M, C, K of the
    suspension, as the reference engine), its Newmark matrix A = M + gamma h C + beta h^2 K
    inverted once (for every run of the same vehicles and step), the tyres, the initial
    coordinates and the pitching couples per step."""
    wheels, tables = prepared.wheels, prepared.tables
    key = ("vehicles", tuple(p.vehicle for p in scenario.passes), h)
    try:
        hash(key)
    except TypeError:  # a vehicle description that cannot be a key: factored for this run alone
        key = ("vehicles", id(scenario))
    arrays = dict(reuse.get(key, lambda: _factored(wheels, prepared.vehicles, h), (scenario,)))
    ny = wheels.B.shape[1]
    y0 = np.array([prepared.initial_vehicle[stem] for stem in prepared.coordinates], dtype=float)
    couples = np.zeros((len(tables.times), ny))
    if tables.couple_targets:
        wheel, factor = tables.couple_rows
        for index, j, f in zip(couple_indices(prepared), wheel, factor, strict=True):
            couples[:, index] += f * tables.mu[:, j]
    arrays.update(couples=couples, y0=y0)
    return arrays


def _factored(wheels, vehicles, h: float) -> dict[str, np.ndarray]:
    """The vehicles' constant arrays: tyres, B, and the inverted Newmark and mass matrices
    (``vehicles``: the passes' models, ``Prepared.vehicles``)."""
    ny = wheels.B.shape[1]
    My, Cy, Ky = vehicle_matrices(vehicles)
    Ainv = np.linalg.inv(effective_matrix(My, Cy, Ky, h)) if ny else np.zeros((0, 0))
    Minv = np.linalg.inv(My) if ny else np.zeros((0, 0))
    B = np.ascontiguousarray(wheels.B, dtype=float)
    g = wheels.stiffness * BETA * h**2 + wheels.damping * GAMMA * h
    c = np.ascontiguousarray
    return {
        "k": c(wheels.stiffness, dtype=float),
        "c": c(wheels.damping, dtype=float),
        "W": c(wheels.static_load, dtype=float),
        "B": B,
        "Ainv": c(Ainv),
        "AinvBt": c(Ainv @ B.T),
        "Hy": c(g[:, None] * (B @ Ainv @ B.T)),
        "Minv": c(Minv),
        "Cy": c(Cy),
        "Ky": c(Ky),
    }


def vehicle_blocks(scenario: Scenario, prepared, rows) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``block_loop.integrate_blocks``'s ``blocks``: each pass's first tyre and first coordinate
    (``"linear"`` layout: pass after pass), and the time index from which it is held: the step
    after its last on the deck, if every tyre of it is past the deck's far end (in its direction
    of travel) at the run's end; 0 if it is past already at the start; n_t otherwise.

    Raises ``ValueError`` when ``Scenario.channels`` may name a vehicle channel (module
    ``block_loop``: a vehicle's records after its exit are not its motion)."""
    from .table_kernels import exit_steps

    names = [p.name for p in scenario.passes]
    chosen = scenario.channels
    vehicle = [] if chosen is None else [c for c in chosen if c.split(".", 1)[0] in names]
    if chosen is None or vehicle:
        what = "every channel (Scenario.channels = None)" if chosen is None else f"the vehicle channel {vehicle[0]!r}"
        raise ValueError(
            f"CompiledOptions(exited='drop') holds a vehicle once it is past the deck, so its records are not its "
            f"motion, but the scenario asks for {what}: choose bridge channels in Scenario.channels, or exited='ride'"
        )
    wheels, tables = prepared.wheels, prepared.tables
    owner = np.array([k for k, _ in wheels.motions], dtype=np.int64)
    wheel_start = np.searchsorted(owner, np.arange(len(names) + 1)).astype(np.int64)
    coord_start = np.concatenate([[0], np.cumsum([len(model.coordinates) for _, model in wheels.models])])
    x = wheels.kinematics(tables.times[[0, -1]])[0]  # (2, n_w): at the start and at the end
    x_lo, x_hi = tables.deck.x_range
    direction = np.array([d for _, d in wheels.motions])
    past = np.where(direction > 0, x > x_hi, x < x_lo)
    exit_step = exit_steps(rows[2], rows[3], wheel_start, past[1], past[0])
    return wheel_start, coord_start.astype(np.int64), exit_step
