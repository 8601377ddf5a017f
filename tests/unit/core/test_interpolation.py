"""The interpolants between steps (``sixdof.core.integrators.interpolate``): DP5's quartic
continuous extension (Shampine 1986) and the cubic Hermite one, against the exact solution
of y' = A y (a rotation plus decay, solved by the matrix exponential)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

from sixdof.core import layout as L
from sixdof.core.integrators import DP_A, DP_C, DP_DENSE, interpolate

A = np.array([[-0.3, 2.0], [-2.0, -0.3]])
Y0 = np.array([1.0, 0.5])


def _dp5_stages(h: float) -> np.ndarray:
    """The seven stage derivatives of one DP5 step of y' = A y from Y0 (last = f(y1))."""
    work = np.zeros((7, 2))
    for k in range(7):
        y = Y0 + h * (DP_A[k, :k] @ work[:k]) if k else Y0
        work[k] = A @ y
    return work


def _interpolation_error(method: int, h: float) -> float:
    work = _dp5_stages(h)
    y1 = Y0 + h * (DP_A[6, :6] @ work[:6])
    worst = 0.0
    for theta in np.linspace(0.05, 0.95, 19):
        out = np.empty(2)
        interpolate(method, Y0, work[0], y1, work[6], work, h, theta, out)
        worst = max(worst, float(np.abs(out - expm(A * theta * h) @ Y0).max()))
    return worst


def test_dense_output_weights_reduce_to_the_step_weights():
    """At theta = 1 the continuous extension is the step itself (weights of DP_A[6]);
    DP5's nodes end at c = 1."""
    np.testing.assert_allclose(DP_DENSE.sum(axis=1), DP_A[6], atol=1e-15)
    assert DP_C[-1] == 1.0


@pytest.mark.parametrize(
    ("method", "order"),
    [(L.INTEGRATOR_ADAPTIVE, 5.0), (L.INTEGRATOR_RK4, 4.0)],
    ids=["dp5-quartic", "cubic-hermite"],
)
def test_interpolation_error_order(method, order):
    """Local interpolation error inside a step: O(h^5) for the quartic extension (order 4),
    O(h^4) for cubic Hermite. Observed log2 ratio from h = 0.1 to 0.05 within 0.3 of it
    (measured 5.06 and 3.98; the y1 and f1 that Hermite uses come from the DP5 step,
    O(h^6), so they do not spoil its order)."""
    e1, e2 = _interpolation_error(method, 0.1), _interpolation_error(method, 0.05)
    assert abs(np.log2(e1 / e2) - order) < 0.3, (e1, e2)


def test_dense_output_beats_hermite_at_long_steps():
    """What the adaptive loop relies on: at the same step the quartic extension is more
    accurate than the cubic Hermite interpolant (measured 80 times at h = 0.05)."""
    assert _interpolation_error(L.INTEGRATOR_ADAPTIVE, 0.05) * 10 < _interpolation_error(
        L.INTEGRATOR_RK4, 0.05
    )
