"""The bridges of the drive-by study, a user's bridge file, and a beam with a damaged zone.

``STUDY_BRIDGES`` by name: ``"beam"``, a 25 m simply supported beam (EI 4.8125e9 N m^2,
4800 kg/m, 8 m wide; values ours, first bending 2.52 Hz); ``"paper"``, the paper's bridge with
pinned bearings (PIN-WO, two 53 m spans; ``scenarios.paper.paper_bridge``); ``"beam40"``, a 40 m
simply supported beam (EI 3.3e10 N m^2, 8000 kg/m, 8 m wide; values ours, first bending
1.99 Hz). ``user_bridge(path)`` reads a Python file that defines ``bridge`` (a ``BridgeModel``,
or a function ``bridge(refine=1)`` returning one), as ``vbi bridge`` does. The true frequencies
are the modal model's first two modes labelled ``"bending"``
(``bridge_ffrf.reduction.modes.label_modes``).

``damaged_beam`` is a beam whose EI is reduced by ``loss`` over the elements in a stretch.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bridge_ffrf import beam_bridge, reduce_bridge
from bridge_ffrf import validation as v
from bridge_ffrf.deck import deck_x_range
from bridge_ffrf.reduction.modes import label_modes

#: The beams (ours): span [m], EI [N m^2], mass per length [kg/m], width [m].
BEAMS = {
    "beam": {"span": 25.0, "EI": 2.75e10 * 0.175, "mass_per_length": 4800.0, "width": 8.0},
    "beam40": {"span": 40.0, "EI": 3.3e10, "mass_per_length": 8000.0, "width": 8.0},
}
BEAM = BEAMS["beam"]
STUDY_BRIDGES = ("beam", "paper", "beam40")
#: Modes of the paper bridge's and a user bridge's modal models (the paper bridge's 20th is at 14.2 Hz,
#: above the 11 Hz wheel hop of the sensor car); 6 for the beams.
PAPER_MODES = 20


@dataclass(frozen=True, eq=False)
class StudyBridge:
    """A reduced bridge of the study: name, modal model, true bending frequencies [Hz] (two),
    the sensor's lane and the other traffic's lane (``None``: the beam's centreline, and the
    traffic 2 m off it)."""

    name: str
    modal: object
    true_hz: np.ndarray
    sensor_lane: str | None
    traffic_lane: str | None
    half_waves: np.ndarray | None = None  # [m] half-wave length of each bending mode on the sensor's path
    path_shapes: tuple | None = None  # each bending mode's (x [m] from the deck's start, shape [-]) on the path

    @property
    def length(self) -> float:
        lo, hi = deck_x_range(self.modal)
        return float(hi - lo)


def _bending(modal) -> list[int]:
    bending = [k for k, label in enumerate(label_modes(modal)) if label == "bending"][:2]
    if len(bending) < 2:
        raise ValueError(
            f"the bridge {modal.name!r} has fewer than two bending modes among its {len(modal.frequencies_hz)}"
        )
    return bending


#: A deflection below this share of the mode's largest on the path is a node, not a half-wave.
NODE_SHARE = 0.01


def path_shapes(modal, modes, y: float = 0.0, points: int = 801) -> tuple:
    """Each mode's deflection along the line ``y`` [m] of the deck: (x [m] from the deck's start,
    (points,), shape [-] scaled to a largest modulus of 1) per mode of ``modes`` (indices)."""
    from bridge_ffrf.deck import DeckInterpolator

    deck = DeckInterpolator(modal)
    lo, hi = deck.x_range
    x = np.linspace(lo, hi, points)
    w = deck.rows(x, y).modal(modal.mode_shapes[:, :, list(modes)])[0]
    return tuple((x - lo, col / np.abs(col).max()) for col in w.T)


def half_wave_lengths(modal, modes, y: float = 0.0, points: int = 801) -> np.ndarray:
    """[m] the deck length over the number of half-waves of each mode's deflection along the line
    ``y`` [m] (its sign changes plus one, counted where it exceeds ``NODE_SHARE`` of its largest):
    a vehicle at speed v sees mode k's frequency split into f_k -+ v / (2 L_k)
    (``closed_form``, Yang, Lin & Yau 2004, where L_k = L / k on a simply supported span)."""
    out = []
    for x, col in path_shapes(modal, modes, y, points):
        length = x[-1]
        sign = np.sign(col[np.abs(col) > NODE_SHARE * np.abs(col).max()])
        out.append(length / (1 + np.count_nonzero(np.diff(sign))))
    return np.array(out)


def from_modal(name: str, modal) -> StudyBridge:
    """A ``StudyBridge`` of any modal model: lanes, if it has them, the first for the sensor and
    the last for the other traffic."""
    lanes = list(getattr(modal, "lanes", {}) or {})
    sensor = lanes[0] if lanes else None
    bending = _bending(modal)
    y = modal.lanes[sensor][0] if sensor else 0.0
    true_hz = modal.frequencies_hz[bending]
    return StudyBridge(name, modal, true_hz, sensor, lanes[-1] if lanes else None, half_wave_lengths(modal, bending, y),
                       path_shapes(modal, bending, y))  # fmt: skip


def beam_model(name: str = "beam", loss: float = 0.0, zone: tuple[float, float] = (0.0, 0.0)):
    """The ``BridgeModel`` of beam ``name`` (of ``BEAMS``), its EI reduced by ``loss`` over ``zone``."""
    b = BEAMS[name]
    model = beam_bridge([b["span"]], b["EI"], b["mass_per_length"], 40, width=b["width"])
    return damaged_beam(model, loss, zone) if loss > 0 else model


def study_bridge(name: str, paper_modes: int = PAPER_MODES) -> StudyBridge:
    """The study bridge ``name`` (a key of ``STUDY_BRIDGES``), reduced."""
    v.choice("study_bridge", "name", name, STUDY_BRIDGES)
    if name == "paper":
        from ..paper.bridge import paper_bridge

        return from_modal(name, reduce_bridge(paper_bridge("pin", "WO"), n_modes=paper_modes))
    return from_modal(name, reduce_bridge(beam_model(name), n_modes=6))


def user_bridge(path: Path, n_modes: int = PAPER_MODES) -> StudyBridge:
    """The bridge a user's file defines (``vbi bridge``'s format: ``bridge``, a ``BridgeModel`` or
    a function ``bridge(refine=1)``), reduced, named after the file.

    Raises
    ------
    ValueError
        For a missing file, a file that does not define ``bridge``, or one that is not a bridge.
    """
    return from_modal(Path(path).stem, reduce_bridge(user_model(path), n_modes=n_modes))


def user_model(path: Path):
    """The ``BridgeModel`` a user's bridge file defines (``user_bridge``), not reduced.

    Raises
    ------
    ValueError
        For a missing file, a file that does not define ``bridge``, or one that is not a bridge.
    """
    import runpy

    from bridge_ffrf import BridgeModel

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"user_bridge: file {path} does not exist")
    namespace = runpy.run_path(str(path), run_name="vbi_bridge")
    bridge = namespace.get("bridge")
    model = bridge() if callable(bridge) and not isinstance(bridge, BridgeModel) else bridge
    if not isinstance(model, BridgeModel):
        raise ValueError(f"{path} must define 'bridge': a BridgeModel, or a function bridge(refine=1) returning one")
    return model


def damaged_beam(model, loss: float, zone: tuple[float, float]):
    """``model`` (a beam of ``beam_bridge``) with EI times (1 - ``loss``) in the elements whose
    midpoints lie in ``zone`` = (start, end) [m]; mass unchanged.

    Raises
    ------
    ValueError
        For a loss outside [0, 1) or a zone that holds no element.
    """
    v.number("damaged_beam", "loss", loss, low=0.0, high=1.0)
    if loss >= 1.0:
        raise ValueError(f"damaged_beam.loss must be below 1 (a share of EI), got {loss!r}")
    x = model.node_xyz[:, 0]
    mid = 0.5 * (x[model.beam_nodes[:, 0]] + x[model.beam_nodes[:, 1]])
    inside = (mid >= zone[0]) & (mid <= zone[1])
    if not inside.any():
        raise ValueError(
            f"damaged_beam.zone {zone} holds no element of {model.name!r} (x {x.min():g} .. {x.max():g} m)"
        )
    sections = dict(model.beam_sections)
    sound = sections["beam"]
    sections["damaged"] = dataclasses.replace(sound, Iy=sound.Iy * (1 - loss), Iz=sound.Iz * (1 - loss))
    names = tuple("damaged" if d else s for s, d in zip(model.beam_section, inside, strict=True))
    return dataclasses.replace(model, beam_sections=sections, beam_section=names, name=f"{model.name}_damaged")
