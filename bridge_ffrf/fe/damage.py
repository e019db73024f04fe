"""A damaged FE bridge: ``weakened``, the stiffness of named element groups (beam or shell
sections) over a stretch of the bridge scaled by (1 - loss), their mass unchanged: a section
loss (corrosion of a girder's flanges, cracking of a deck) as a share of the elements'
stiffness. The scaling goes through the elements' material, E times (1 - loss) in a copy of it
(``<material>_weakened``, used by copies of the sections, ``<section>_weakened``): every
stiffness of the element (axial, bending, shear, torsion; G follows E at the same Poisson
ratio) is scaled alike, so its stiffness matrix is (1 - loss) times the sound one, and its
mass, from the density, is not touched. On a composite girder bridge a loss of the girders'
stiffness lowers the composite section's less (the deck's share stays).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import validation as v
from .model import BridgeModel

#: The suffix of the weakened copies of a material and of a section.
SUFFIX = "_weakened"


def _midpoints_x(model: BridgeModel, nodes: np.ndarray) -> np.ndarray:
    return model.node_xyz[nodes, 0].mean(axis=1) if len(nodes) else np.zeros(0)


def weakened(model: BridgeModel, loss: float, zone: tuple[float, float], sections) -> BridgeModel:
    """``model`` with the stiffness of the elements of ``sections`` whose midpoints' x [m] lie in
    ``zone`` = (start, end) [m] times (1 - ``loss``), mass unchanged (module docstring).

    Parameters
    ----------
    model : BridgeModel
    loss : float
        The share of the elements' stiffness lost [-], in [0, 1).
    zone : (float, float)
        [m] along x, start below end.
    sections : sequence of str
        Names of beam sections or shell sections of ``model`` (e.g. ``("girder",)``).

    Raises
    ------
    ValueError
        For a loss outside [0, 1), a zone that is not (start, end), a section the model does not
        have, or a zone that holds no element of the sections.
    """
    v.number("weakened", "loss", loss, low=0.0, high=1.0)
    if loss >= 1.0:
        raise ValueError(f"weakened.loss must be below 1 (a share of the stiffness), got {loss!r}")
    zone = tuple(v.numbers_("weakened", "zone", zone, unit="m"))
    if len(zone) != 2 or not zone[0] < zone[1]:
        raise ValueError(f"weakened.zone must be (start, end) [m] with start < end, got {zone!r}")
    names = tuple(v.sequence("weakened", "sections", sections, kind=str))
    known = (*model.beam_sections, *model.shell_sections)
    for name in names:
        v.choice("weakened", "sections", name, known)
    beam_in = _inside(model.beam_section, _midpoints_x(model, model.beam_nodes), names, zone)
    shell_in = _inside(model.shell_section, _midpoints_x(model, model.shell_nodes), names, zone)
    if not (beam_in.any() or shell_in.any()):
        raise ValueError(f"weakened.zone {zone} holds no element of the sections {list(names)} of {model.name!r}")
    materials = dict(model.materials)
    beams, shells = dict(model.beam_sections), dict(model.shell_sections)
    suffix = _free_suffix(model, names)
    for table in (beams, shells):
        for name in [n for n in names if n in table]:
            sound = table[name]
            mat = materials[sound.material]
            materials[sound.material + suffix] = dataclasses.replace(mat, E=mat.E * (1 - loss))
            table[name + suffix] = dataclasses.replace(sound, material=sound.material + suffix)
    return dataclasses.replace(
        model,
        name=f"{model.name}{SUFFIX}",
        materials=materials,
        beam_sections=beams,
        shell_sections=shells,
        beam_section=tuple(s + suffix if d else s for s, d in zip(model.beam_section, beam_in, strict=True)),
        shell_section=tuple(s + suffix if d else s for s, d in zip(model.shell_section, shell_in, strict=True)),
    )


def _free_suffix(model: BridgeModel, names) -> str:
    """``SUFFIX``, or ``SUFFIX`` and a number where a model weakened before holds those names: a
    second zone gets copies of its own, so that the first zone keeps its loss."""
    taken = {*model.materials, *model.beam_sections, *model.shell_sections}
    sections = {**model.beam_sections, **model.shell_sections}
    stems = {*names, *(sections[n].material for n in names)}
    k = 1
    while any(stem + (SUFFIX if k == 1 else f"{SUFFIX}{k}") in taken for stem in stems):
        k += 1
    return SUFFIX if k == 1 else f"{SUFFIX}{k}"


def _inside(section_of, mid_x, names, zone) -> np.ndarray:
    named = np.array([s in names for s in section_of], bool)
    return named & (mid_x >= zone[0]) & (mid_x <= zone[1]) if len(named) else named
