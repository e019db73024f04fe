"""Roads, scenario composition, running, studies and the ``vbi`` command line."""

from .road import Bump, Road, paper_bumps

__all__ = ["Bump", "Road", "paper_bumps"]
