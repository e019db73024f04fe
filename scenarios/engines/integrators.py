"""The Exudyn engine's time integrators by name (a registry; the engine's ``integrator`` option).

Contract of an entry: ``solver`` names the Exudyn ``DynamicSolverType``; ``configure``
sets its options on a ``SimulationSettings``; ``implicit`` says whether Newton
iterations (and hence the contact Jacobian) are used; ``order`` is the nominal order of
accuracy in the step size.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Integrator:
    name: str
    solver: str
    implicit: bool
    order: int
    spectral_radius: float | None = None
    description: str = ""
    newmark: tuple[float, float] | None = None  # (beta, gamma): Exudyn's own Newmark scheme

    def configure(self, settings) -> None:
        ga = settings.timeIntegration.generalizedAlpha
        if self.solver == "GeneralizedAlpha":
            ga.computeInitialAccelerations = True
            if self.newmark is not None:
                ga.useNewmark = True
                ga.newmarkBeta, ga.newmarkGamma = self.newmark
            else:
                ga.useNewmark = False
                ga.spectralRadius = self.spectral_radius


INTEGRATORS: dict[str, Integrator] = {
    "newmark": Integrator(
        "newmark",
        "GeneralizedAlpha",
        True,
        2,
        1.0,
        "Newmark beta = 1/4, gamma = 1/2 (average acceleration): generalized-alpha with rho_inf = 1",
    ),
    "generalized-alpha": Integrator(
        "generalized-alpha",
        "GeneralizedAlpha",
        True,
        2,
        0.9,
        "Chung-Hulbert generalized-alpha, rho_inf = 0.9 (mild numerical damping)",
    ),
    "generalized-alpha-0.6": Integrator(
        "generalized-alpha-0.6", "GeneralizedAlpha", True, 2, 0.6, "generalized-alpha, rho_inf = 0.6"
    ),
    "trapezoidal-index2": Integrator(
        "trapezoidal-index2", "TrapezoidalIndex2", True, 2, None, "Exudyn's trapezoidal rule with index-2 constraints"
    ),
    "newmark-exudyn": Integrator(
        "newmark-exudyn",
        "GeneralizedAlpha",
        True,
        2,
        None,
        "Exudyn's own Newmark implementation, beta = 1/4, gamma = 1/2",
        (0.25, 0.5),
    ),
    "newmark-damped": Integrator(
        "newmark-damped",
        "GeneralizedAlpha",
        True,
        1,
        None,
        "Newmark beta = 0.3025, gamma = 0.6: numerically damped, first order (gamma > 1/2)",
        (0.3025, 0.6),
    ),
    "rk44": Integrator("rk44", "RK44", False, 4, None, "classical explicit Runge-Kutta 4"),
    "rk67": Integrator("rk67", "RK67", False, 6, None, "explicit Runge-Kutta 6(7)"),
    "explicit-euler": Integrator("explicit-euler", "ExplicitEuler", False, 1, None, "explicit Euler"),
}


def get_integrator(name: str | Integrator) -> Integrator:
    if isinstance(name, Integrator):
        return name
    if name not in INTEGRATORS:
        raise ValueError(f"unknown integrator {name!r}; valid: {sorted(INTEGRATORS)}")
    return INTEGRATORS[name]


def generalized_alpha(spectral_radius: float) -> Integrator:
    """A generalized-alpha integrator with any rho_inf in [0, 1]."""
    if not 0.0 <= spectral_radius <= 1.0:
        raise ValueError(f"spectral_radius must lie in [0, 1], got {spectral_radius!r}")
    return Integrator(f"generalized-alpha-{spectral_radius:g}", "GeneralizedAlpha", True, 2, float(spectral_radius))
