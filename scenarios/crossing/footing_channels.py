"""The footing channels of a crossing: what each footing passes to the soil.

Per footing (``ModalBridge.footings``; ``bridge_ffrf.foundations``):

- ``<footing>.footing_force`` [N]: the vertical force the footing exerts on the soil, downward
  positive, self-weight included (the superstructure's and the footing block's, from the full
  static solution): F = F_static - (k w + c w' + m_s w''), w the footing's vertical displacement
  (up positive), k, c, m_s its soil spring, dashpot and soil mass; ``_quasistatic``: F_static - k w
  of the static wheel loads at their current positions with the bridge at rest (subtract it for
  the dynamic component), as the bearing reactions have.
- ``<footing>.footing_moment`` [N m]: the moment the footing exerts on the soil about the
  transverse axis +y, M = M_static + k_r theta + c_r theta' + J_s theta''; and ``_quasistatic``.
"""

from __future__ import annotations

from bridge_ffrf.fe.footings import ROCKING, VERTICAL


def footing_units(modal) -> dict[str, str]:
    """The footing channels of ``modal`` with their units."""
    out = {}
    for name in modal.footings:
        for quantity, unit in (("footing_force", "N"), ("footing_moment", "N*m")):
            out[f"{name}.{quantity}"] = out[f"{name}.{quantity}_quasistatic"] = unit
    return out


def add_footing_channels(modal, tables, q, dq, ddq, channels: dict, units: dict) -> None:
    """Add every footing's force and moment on the soil (module docstring) to ``channels``."""
    if not modal.footings:
        return
    omega2 = modal.omega**2
    for name, f in modal.footings.items():
        imp = f.footing.impedance
        for quantity, dof, sign, static, k, c, m in (
            ("footing_force", VERTICAL, -1.0, f.static_force, imp.vertical_stiffness, imp.vertical_damping,
             imp.vertical_mass),
            ("footing_moment", ROCKING, 1.0, f.static_moment, imp.rocking_stiffness, imp.rocking_damping,
             imp.rocking_inertia),
        ):
            phi = modal.mode_shapes[f.node, dof, :]
            motion = k * (q @ phi) + c * (dq @ phi) + m * (ddq @ phi)
            # the bridge at rest under the static wheel loads: q_s = -sum_w W_w Phi_w / omega^2
            at_rest = -tables.static_modal_response((k * phi / omega2)[:, None])[:, 0]
            channels[f"{name}.{quantity}"] = static + sign * motion
            channels[f"{name}.{quantity}_quasistatic"] = static + sign * at_rest
            units[f"{name}.{quantity}"] = units[f"{name}.{quantity}_quasistatic"] = "N" if dof == VERTICAL else "N*m"
