"""``Reuse``: what consecutive runs of one process share, made once (a sweep's batch holds one).

Cases of a sweep that differ only in their road seed cross the same bridge with the same
wheels at the same times: the deck interpolation rows of every wheel and step, and the
quasi-static response to the static wheel loads, are the same; cases that differ only in speed
still share the deck interpolation and the vehicles' matrices. An engine that takes a
``Reuse`` (``run(..., reuse=...)``) finds them here by value: arrays by a digest of their bytes,
frozen descriptions by equality, a bridge by identity (kept alive while it is remembered). A
result never depends on whether something came from here: the entries are the very values a
fresh run computes.
"""

from __future__ import annotations

import hashlib
from collections import OrderedDict
from collections.abc import Callable
from typing import Any

import numpy as np

from bridge_ffrf import validation as v

#: The kinds of entry ``Reuse.keeps`` answers for: ``"geometry"``, what depends on the wheels'
#: positions at every step; ``"bridge"``, what depends on the bridge, the vehicles and the step
#: only (always kept).
KINDS = ("geometry", "bridge")


def digest(array: np.ndarray) -> tuple:
    """A key for an array's value: dtype, shape and a 128-bit BLAKE2 digest of its bytes."""
    a = np.ascontiguousarray(array)
    return a.dtype.str, a.shape, hashlib.blake2b(memoryview(a).cast("B"), digest_size=16).digest()


class Reuse:
    """The last ``size`` values made by ``get`` (least recently used dropped first).

    Parameters
    ----------
    size : int
        Entries kept; a sweep batch of a few speeds keeps one entry per speed of each kind.
    geometry : bool
        Keep what depends on the wheels' positions at every step (the contact tables' deck rows,
        the loop's rows and the static response made from them; ``keeps``): default True. A
        traffic stream's windows never repeat their wheels' positions, so it gives False, and no
        run digests its positions or holds its rows for a key that never comes back.
    """

    def __init__(self, size: int = 48, geometry: bool = True):
        self.size = int(size)
        self.geometry = bool(geometry)
        self._entries: OrderedDict = OrderedDict()
        self.hits = self.misses = 0

    def keeps(self, kind: str) -> bool:
        """Whether entries of ``kind`` (one of ``KINDS``) are kept: ``"geometry"`` (per-step wheel
        positions) only with ``geometry``, ``"bridge"`` always; any other kind is refused (a
        misspelt kind must not keep geometry silently)."""
        v.choice("Reuse.keeps", "kind", kind, KINDS)
        return self.geometry or kind != "geometry"

    def get(self, key: tuple, make: Callable[[], Any], anchors: tuple = ()) -> Any:
        """The value for ``key``, made by ``make()`` if it is not remembered. ``anchors``: the
        objects whose ``id`` is part of ``key``, held so that their ids stay theirs."""
        if key in self._entries:
            self._entries.move_to_end(key)
            self.hits += 1
            return self._entries[key][1]
        self.misses += 1
        value = make()
        self._entries[key] = (anchors, value)
        while len(self._entries) > self.size:
            self._entries.popitem(last=False)
        return value
