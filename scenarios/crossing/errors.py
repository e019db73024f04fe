"""Errors every engine raises the same way."""


class SolverError(RuntimeError):
    """The time integration failed: Newton or the staggered iteration did not converge, or
    an explicit method blew up. The message names the time [s], the step and the step size."""
