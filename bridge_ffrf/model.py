"""The FE bridge as data: a frozen ``BridgeModel`` and its JSON schema.

A model is nodes, beam and shell elements, sections, materials, lumped (non-structural)
masses, supports and named node sets, all in SI units. It is a description only:
``bridge_ffrf.assembly`` turns it into matrices. ``to_dict`` / ``from_dict`` give a
documented, JSON-serialisable schema (see ``SCHEMA``) so that the model can be rebuilt
in another FE program.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

SCHEMA_NAME = "vbi-bridge-model"
SCHEMA_VERSION = 1

SCHEMA = """
JSON schema of BridgeModel.to_dict() (version 1). SI units throughout: m, kg, N, Pa.
Axes: x along the bridge (0 at the A1 joint), y transverse (left when driving +x),
z up. Node DOFs: (ux, uy, uz, rx, ry, rz).

{
  "schema": "vbi-bridge-model", "version": 1, "name": str,
  "units": {"length": "m", "mass": "kg", "force": "N", "stress": "Pa"},
  "gravity": float,                         # [m/s^2], acts along -z
  "nodes": {"names": [str, ...], "xyz": [[x, y, z], ...]},
  "materials": {name: {"E": Pa, "nu": -, "density": kg/m^3}},
  "beam_sections": {name: {"material": str, "area": m^2, "Iy": m^4 (vertical bending),
                           "Iz": m^4 (lateral bending), "J": m^4 (torsion),
                           "shear_area_y": m^2 | null, "shear_area_z": m^2 | null,
                           "extra_mass_per_length": kg/m}},
  "shell_sections": {name: {"material": str, "thickness": m}},
  "beams": [{"name": str, "nodes": [i, j] (0-based node indices), "section": str,
             "offset_i": [dx, dy, dz], "offset_j": [...],   # rigid link node -> beam axis [m]
             "orientation": [vx, vy, vz]}],                 # local y = orientation x axis
  "shells": [{"name": str, "nodes": [i, j, k, l] (counter-clockwise seen from +z),
              "section": str}],
  "lumped_masses": [{"node": i, "mass": kg}],               # on the three translations
  "supports": [{"name": str, "node": i, "offset": [dx, dy, dz],   # bearing point [m]
                "x": k, "y": k, "z": k,      # per direction: spring [N/m] | "fixed" | "free"
                "rx": k, "ry": k, "rz": k}], # rotations: spring [N*m/rad] | "fixed" | "free"
  "node_sets": {name: [i, ...]},
  "restraints": [[i, dof], ...]              # DOFs held at zero (no reaction reported)
}
"""


def _positive(owner: str, name: str, value: float) -> None:
    if not (isinstance(value, (int, float, np.floating)) and math.isfinite(value) and value > 0):
        raise ValueError(f"{owner}.{name} must be a positive finite number, got {value!r}")


@dataclass(frozen=True)
class Material:
    """Linear elastic isotropic material.

    Parameters
    ----------
    E : float
        Young's modulus [Pa].
    nu : float
        Poisson's ratio [-], in (-1, 0.5).
    density : float
        Mass density [kg/m^3]; zero for a massless (stiffness-only) material.
    """

    E: float
    nu: float
    density: float

    def __post_init__(self) -> None:
        _positive("Material", "E", self.E)
        if not -1.0 < self.nu < 0.5:
            raise ValueError(f"Material.nu must lie in (-1, 0.5), got {self.nu!r}")
        if not (math.isfinite(self.density) and self.density >= 0):
            raise ValueError(f"Material.density must be >= 0, got {self.density!r}")

    @property
    def G(self) -> float:
        """Shear modulus [Pa]."""
        return self.E / (2.0 * (1.0 + self.nu))


@dataclass(frozen=True)
class BeamSection:
    """Cross-section of a beam element, about its own centroid.

    ``Iy`` is the second moment for bending in the local x-z plane (vertical bending
    of a beam along x), ``Iz`` for the local x-y plane. ``extra_mass_per_length``
    [kg/m] is carried mass that adds no stiffness (e.g. stiffeners, a concrete block's
    mass when only part of it is structural).
    """

    material: str
    area: float
    Iy: float
    Iz: float
    J: float
    shear_area_y: float | None = None
    shear_area_z: float | None = None
    extra_mass_per_length: float = 0.0

    def __post_init__(self) -> None:
        for name in ("area", "Iy", "Iz", "J"):
            _positive("BeamSection", name, getattr(self, name))
        for name in ("shear_area_y", "shear_area_z"):
            if getattr(self, name) is not None:
                _positive("BeamSection", name, getattr(self, name))
        if self.extra_mass_per_length < 0:
            raise ValueError(f"BeamSection.extra_mass_per_length must be >= 0, got {self.extra_mass_per_length!r}")


@dataclass(frozen=True)
class ShellSection:
    """Homogeneous plate of a given thickness [m]."""

    material: str
    thickness: float

    def __post_init__(self) -> None:
        _positive("ShellSection", "thickness", self.thickness)


FIXED = "fixed"
FREE = "free"
AXES = ("x", "y", "z", "rx", "ry", "rz")


@dataclass(frozen=True)
class Support:
    """A bearing: per global direction a spring [N/m], ``"fixed"`` or ``"free"``.

    The bearing acts at ``node + offset`` (e.g. under a girder's bottom flange), tied to
    the node by a rigid link, so a horizontal bearing force there also exerts a moment.
    """

    name: str
    node: int
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    x: float | str = FREE
    y: float | str = FREE
    z: float | str = FREE
    rx: float | str = FREE
    ry: float | str = FREE
    rz: float | str = FREE

    def __post_init__(self) -> None:
        for axis in AXES:
            value = getattr(self, axis)
            if isinstance(value, str):
                if value not in (FIXED, FREE):
                    raise ValueError(
                        f"Support {self.name!r}: {axis} must be a stiffness [N/m], 'fixed' or 'free', got {value!r}"
                    )
            elif not (math.isfinite(value) and value > 0):
                raise ValueError(f"Support {self.name!r}: stiffness {axis} must be positive, got {value!r}")
        object.__setattr__(self, "offset", tuple(float(v) for v in self.offset))

    def kind(self, dof: int) -> float | str:
        """The support condition of DOF 0..5 (x, y, z, rx, ry, rz)."""
        return getattr(self, AXES[dof])


def _frozen_array(values: Any, dtype: Any, shape_tail: tuple[int, ...], what: str) -> np.ndarray:
    arr = np.array(values, dtype=dtype)
    if arr.size == 0:
        arr = arr.reshape((0,) + shape_tail)
    if arr.ndim != 1 + len(shape_tail) or arr.shape[1:] != shape_tail:
        raise ValueError(f"BridgeModel.{what} must have shape (n, {shape_tail}), got {arr.shape}")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class BridgeModel:
    """A 3-D FE bridge: geometry, elements, sections, masses, supports, node sets.

    Arrays are read-only copies. Element and support node references are 0-based
    indices into ``node_xyz``; users refer to nodes by name (``node_index``).
    """

    name: str
    node_names: tuple[str, ...]
    node_xyz: np.ndarray
    materials: Mapping[str, Material]
    beam_sections: Mapping[str, BeamSection]
    shell_sections: Mapping[str, ShellSection]
    beam_nodes: np.ndarray
    beam_section: tuple[str, ...]
    beam_offsets: np.ndarray  # (n_beams, 2, 3)
    beam_orientation: np.ndarray  # (n_beams, 3)
    beam_names: tuple[str, ...]
    shell_nodes: np.ndarray
    shell_section: tuple[str, ...]
    shell_names: tuple[str, ...]
    lumped_mass_nodes: np.ndarray
    lumped_mass_values: np.ndarray
    supports: tuple[Support, ...]
    node_sets: Mapping[str, tuple[int, ...]] = field(default_factory=dict)
    restraints: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), int))
    gravity: float = 9.80665

    def fingerprint(self) -> str:
        """SHA-256 of the canonical JSON description: equal models, equal keys."""
        import hashlib
        import json

        text = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "node_names", tuple(self.node_names))
        set_(self, "node_xyz", _frozen_array(self.node_xyz, float, (3,), "node_xyz"))
        n = len(self.node_xyz)
        if len(self.node_names) != n:
            raise ValueError(f"BridgeModel.node_names has {len(self.node_names)} names for {n} nodes")
        if len(set(self.node_names)) != n:
            dup = sorted({x for x in self.node_names if self.node_names.count(x) > 1})
            raise ValueError(f"BridgeModel.node_names are not unique: {dup[:5]}")
        set_(self, "beam_nodes", _frozen_array(self.beam_nodes, int, (2,), "beam_nodes"))
        set_(self, "beam_offsets", _frozen_array(self.beam_offsets, float, (2, 3), "beam_offsets"))
        set_(
            self,
            "beam_orientation",
            _frozen_array(self.beam_orientation, float, (3,), "beam_orientation"),
        )
        set_(self, "shell_nodes", _frozen_array(self.shell_nodes, int, (4,), "shell_nodes"))
        set_(self, "restraints", _frozen_array(self.restraints, int, (2,), "restraints"))
        set_(self, "lumped_mass_nodes", _frozen_array(self.lumped_mass_nodes, int, (), "lumped_mass_nodes"))
        set_(
            self,
            "lumped_mass_values",
            _frozen_array(self.lumped_mass_values, float, (), "lumped_mass_values"),
        )
        for attr in ("beam_section", "beam_names", "shell_section", "shell_names", "supports"):
            set_(self, attr, tuple(getattr(self, attr)))
        set_(self, "materials", dict(self.materials))
        set_(self, "beam_sections", dict(self.beam_sections))
        set_(self, "shell_sections", dict(self.shell_sections))
        set_(self, "node_sets", {k: tuple(int(i) for i in v) for k, v in self.node_sets.items()})
        self._validate()

    def _validate(self) -> None:
        n = len(self.node_xyz)
        if not np.all(np.isfinite(self.node_xyz)):
            raise ValueError("BridgeModel.node_xyz contains non-finite coordinates")
        for what, arr in (
            ("beam_nodes", self.beam_nodes),
            ("shell_nodes", self.shell_nodes),
            ("lumped_mass_nodes", self.lumped_mass_nodes),
            ("restraints", self.restraints[:, 0]),
        ):
            if arr.size and (arr.min() < 0 or arr.max() >= n):
                raise ValueError(f"BridgeModel.{what} refers to a node outside 0..{n - 1}")
        nb, ns = len(self.beam_nodes), len(self.shell_nodes)
        for what, seq, count in (
            ("beam_section", self.beam_section, nb),
            ("beam_names", self.beam_names, nb),
            ("beam_offsets", self.beam_offsets, nb),
            ("beam_orientation", self.beam_orientation, nb),
            ("shell_section", self.shell_section, ns),
            ("shell_names", self.shell_names, ns),
        ):
            if len(seq) != count:
                raise ValueError(f"BridgeModel.{what} has {len(seq)} entries for {count} elements")
        if len(self.lumped_mass_values) != len(self.lumped_mass_nodes):
            raise ValueError("BridgeModel.lumped_mass_values and lumped_mass_nodes differ in length")
        if np.any(self.lumped_mass_values < 0) or not np.all(np.isfinite(self.lumped_mass_values)):
            raise ValueError("BridgeModel.lumped_mass_values must be finite and >= 0")
        for name in set(self.beam_section):
            if name not in self.beam_sections:
                raise ValueError(f"unknown beam section {name!r}; known: {sorted(self.beam_sections)}")
        for name in set(self.shell_section):
            if name not in self.shell_sections:
                raise ValueError(f"unknown shell section {name!r}; known: {sorted(self.shell_sections)}")
        for sec_name, sec in list(self.beam_sections.items()) + list(self.shell_sections.items()):
            if sec.material not in self.materials:
                raise ValueError(
                    f"section {sec_name!r} uses unknown material {sec.material!r}; known: {sorted(self.materials)}"
                )
        names = [s.name for s in self.supports]
        if len(set(names)) != len(names):
            raise ValueError(f"support names are not unique: {names}")
        for s in self.supports:
            if not 0 <= s.node < n:
                raise ValueError(f"support {s.name!r} refers to node {s.node} outside 0..{n - 1}")
        for set_name, idx in self.node_sets.items():
            if any(not 0 <= i < n for i in idx):
                raise ValueError(f"node set {set_name!r} refers to a node outside 0..{n - 1}")
        if self.restraints.size and (self.restraints[:, 1].min() < 0 or self.restraints[:, 1].max() > 5):
            raise ValueError("BridgeModel.restraints DOF numbers must lie in 0..5")
        _positive("BridgeModel", "gravity", self.gravity)

    # ------------------------------------------------------------------ lookup
    def node_index(self, name: str) -> int:
        """Index of a node by its name (or of a one-node set such as ``"V1"``)."""
        lookup = self._name_lookup()
        if name in lookup:
            return lookup[name]
        if name in self.node_sets and len(self.node_sets[name]) == 1:
            return self.node_sets[name][0]
        valid = list(lookup) + [k for k, v in self.node_sets.items() if len(v) == 1]
        close = difflib.get_close_matches(name, valid, n=5)
        hint = f"; did you mean {close}?" if close else ""
        raise ValueError(f"unknown node name {name!r}{hint} ({len(valid)} valid names)")

    def _name_lookup(self) -> dict[str, int]:
        cache = self.__dict__.get("_lookup")
        if cache is None:
            cache = {nm: i for i, nm in enumerate(self.node_names)}
            object.__setattr__(self, "_lookup", cache)
        return cache

    def support(self, name: str) -> Support:
        """The support of that name."""
        for s in self.supports:
            if s.name == name:
                return s
        raise ValueError(f"unknown support name {name!r}; known: {[s.name for s in self.supports]}")

    @property
    def n_nodes(self) -> int:
        return len(self.node_xyz)

    @property
    def n_dofs(self) -> int:
        return 6 * len(self.node_xyz)

    def with_supports(self, supports: tuple[Support, ...]) -> BridgeModel:
        """A copy with other supports."""
        return dataclasses.replace(self, supports=tuple(supports))

    # ------------------------------------------------------------------ schema
    def to_dict(self) -> dict[str, Any]:
        """JSON-serialisable description; see ``bridge_ffrf.model.SCHEMA``."""

        def kind(v: float | str) -> float | str:
            return v if isinstance(v, str) else float(v)

        return {
            "schema": SCHEMA_NAME,
            "version": SCHEMA_VERSION,
            "name": self.name,
            "units": {"length": "m", "mass": "kg", "force": "N", "stress": "Pa"},
            "gravity": float(self.gravity),
            "nodes": {"names": list(self.node_names), "xyz": self.node_xyz.tolist()},
            "materials": {k: dataclasses.asdict(v) for k, v in self.materials.items()},
            "beam_sections": {k: dataclasses.asdict(v) for k, v in self.beam_sections.items()},
            "shell_sections": {k: dataclasses.asdict(v) for k, v in self.shell_sections.items()},
            "beams": [
                {
                    "name": self.beam_names[e],
                    "nodes": self.beam_nodes[e].tolist(),
                    "section": self.beam_section[e],
                    "offset_i": self.beam_offsets[e, 0].tolist(),
                    "offset_j": self.beam_offsets[e, 1].tolist(),
                    "orientation": self.beam_orientation[e].tolist(),
                }
                for e in range(len(self.beam_nodes))
            ],
            "shells": [
                {
                    "name": self.shell_names[e],
                    "nodes": self.shell_nodes[e].tolist(),
                    "section": self.shell_section[e],
                }
                for e in range(len(self.shell_nodes))
            ],
            "lumped_masses": [
                {"node": int(i), "mass": float(m)}
                for i, m in zip(self.lumped_mass_nodes, self.lumped_mass_values, strict=False)
            ],
            "supports": [
                {
                    "name": s.name,
                    "node": int(s.node),
                    "offset": list(s.offset),
                    **{a: kind(getattr(s, a)) for a in AXES},
                }
                for s in self.supports
            ],
            "node_sets": {k: list(v) for k, v in self.node_sets.items()},
            "restraints": self.restraints.tolist(),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> BridgeModel:
        """Rebuild a model from ``to_dict`` output (e.g. loaded from JSON)."""
        if data.get("schema") != SCHEMA_NAME:
            raise ValueError(f"schema must be {SCHEMA_NAME!r}, got {data.get('schema')!r}")
        if data.get("version") != SCHEMA_VERSION:
            raise ValueError(f"schema version must be {SCHEMA_VERSION}, got {data.get('version')!r}")
        beams = data["beams"]
        shells = data["shells"]
        masses = data["lumped_masses"]
        return cls(
            name=data["name"],
            node_names=tuple(data["nodes"]["names"]),
            node_xyz=np.array(data["nodes"]["xyz"], float).reshape(-1, 3),
            materials={k: Material(**v) for k, v in data["materials"].items()},
            beam_sections={k: BeamSection(**v) for k, v in data["beam_sections"].items()},
            shell_sections={k: ShellSection(**v) for k, v in data["shell_sections"].items()},
            beam_nodes=np.array([b["nodes"] for b in beams], int).reshape(-1, 2),
            beam_section=tuple(b["section"] for b in beams),
            beam_offsets=np.array([[b["offset_i"], b["offset_j"]] for b in beams], float).reshape(-1, 2, 3),
            beam_orientation=np.array([b["orientation"] for b in beams], float).reshape(-1, 3),
            beam_names=tuple(b["name"] for b in beams),
            shell_nodes=np.array([s["nodes"] for s in shells], int).reshape(-1, 4),
            shell_section=tuple(s["section"] for s in shells),
            shell_names=tuple(s["name"] for s in shells),
            lumped_mass_nodes=np.array([m["node"] for m in masses], int),
            lumped_mass_values=np.array([m["mass"] for m in masses], float),
            supports=tuple(
                Support(
                    name=s["name"],
                    node=s["node"],
                    offset=tuple(s["offset"]),
                    **{a: s.get(a, FREE) for a in AXES},
                )
                for s in data["supports"]
            ),
            node_sets={k: tuple(v) for k, v in data["node_sets"].items()},
            restraints=np.array(data.get("restraints", []), int).reshape(-1, 2),
            gravity=float(data["gravity"]),
        )
