"""``python -m scenarios.paper``: the paper's study (``vbi paper``)."""

from .study import main

raise SystemExit(main())
