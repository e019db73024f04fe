"""Integrators compared for real: orders measured by a converging error on a smooth problem,
explicit schemes on the modal form chosen for them, and their stability limits predicted."""

import warnings

import numpy as np
import pytest

from scenarios import ExudynOptions, run
from scenarios.engines.integrators import stability_limit
from scenarios.studies.orders import order_study, smooth_problem, stability_study

H = 4e-3  # [s], the coarsest step and the common grid


@pytest.fixture(scope="module")
def study():
    ladders = {
        "newmark": [H, H / 2, H / 4, H / 8],
        "generalized-alpha": [H, H / 2, H / 4, H / 8],
        "trapezoidal-index2": [H, H / 2, H / 4, H / 8],
        "rk44": [H, H / 2, H / 4, H / 8],
        "explicit-euler": [H / 32, H / 64, H / 128],  # its limit 2 zeta / omega is 0.12 ms here
    }
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return order_study(smooth_problem(), ladders, reference=("rk67", H / 64), progress=lambda *_: None)


def test_measured_orders_match_the_nominal_ones(study):
    """Measured: Newmark 1.89, 1.98, 2.00; RK44 3.90, 4.00, 4.00; explicit Euler 1.04, 1.02. The
    issue's +-0.2 holds over every pair of steps, and the errors fall monotonically."""
    for row in study["rows"]:
        assert all(a > b for a, b in zip(row["errors"], row["errors"][1:], strict=False)), row["integrator"]
        assert np.allclose(row["orders"], row["nominal"], atol=0.2), (row["integrator"], row["orders"])


def test_explicit_schemes_run_on_the_modal_form_and_implicit_ones_on_the_ffrf_body():
    assert ExudynOptions(integrator="rk44").resolved_form() == "modal"
    assert ExudynOptions(integrator="newmark").resolved_form() == "ffrf-modal"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = run(smooth_problem().with_(step_size=1e-3), options=ExudynOptions(integrator="rk33"))
    assert r.metadata["engine_options"]["bridge_form"] == "modal" and np.isfinite(r["span1_mid.displacement"]).all()


def test_stability_polynomials_give_the_textbook_limits():
    # undamped oscillator, omega = 1: RK4 on the imaginary axis to 2 sqrt(2), RK3 to sqrt(3)
    # (Hairer & Wanner, Solving ODEs II, Sec. IV.2); explicit Euler needs damping: h < 2 zeta / omega
    assert stability_limit("rk44", 1.0, 0.0) == pytest.approx(2 * np.sqrt(2), rel=1e-12)
    assert stability_limit("rk33", 1.0, 0.0) == pytest.approx(np.sqrt(3), rel=1e-12)
    assert stability_limit("explicit-euler", 10.0, 0.05) == pytest.approx(2 * 0.05 / 10.0, rel=1e-9)
    assert stability_limit("newmark", 1e6, 0.0) == np.inf


def test_the_predicted_rk44_limit_is_what_the_runs_show():
    """Runs at 0.7 ... 1.5 x the predicted limit: the largest stable and the smallest diverged
    step bracket the prediction within the issue's factor 1.5 (measured: stable at 1.02 x,
    diverged at 1.1 x)."""
    s = stability_study(smooth_problem().with_(duration=1.0), "rk44", factors=(0.7, 0.95, 1.05, 1.3, 1.5))
    assert s["largest_stable"] is not None and s["smallest_diverged"] is not None
    assert s["predicted"] / 1.5 <= s["largest_stable"] < s["smallest_diverged"] <= 1.5 * s["predicted"]
    with pytest.warns(UserWarning, match=r"rk44: step_size .* exceeds its predicted stability limit"):
        run(
            smooth_problem().with_(step_size=1.2 * s["predicted"], duration=0.2),
            options=ExudynOptions(integrator="rk44"),
        )


def test_adaptive_schemes_meet_their_tolerance_on_the_grid():
    """DOPRI5 and ODE23 choose their own steps and are resampled onto the scenario's grid (cubic
    Hermite); their trajectory error falls with the tolerance (measured DOPRI5 1.2e-8 at 1e-4,
    1.4e-9 at 1e-8; ODE23 2.3e-5 at 1e-4, 4.5e-7 at 1e-6)."""
    from scenarios.studies.orders import state_history

    sc = smooth_problem().with_(step_size=1e-3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ref = state_history(run(sc.with_(step_size=6.25e-5), options=ExudynOptions(integrator="rk67")))[::16]
    errors = {}
    for name, tols in (("dopri5", (1e-4, 1e-8)), ("ode23", (1e-4, 1e-6))):
        for tol in tols:
            r = run(sc, options=ExudynOptions(integrator=name, relative_tolerance=tol, absolute_tolerance=tol * 1e-3))
            assert r.metadata["engine_options"]["bridge_form"] == "modal" and r.metadata["accepted_steps"] >= 400
            np.testing.assert_allclose(r.time, sc.step_size * np.arange(len(r.time)))  # on the grid
            errors[name, tol] = np.sqrt(np.mean((state_history(r) - ref) ** 2) / np.mean(ref**2))
        assert errors[name, tols[1]] < 0.2 * errors[name, tols[0]]
        assert errors[name, tols[1]] < 1e-6
