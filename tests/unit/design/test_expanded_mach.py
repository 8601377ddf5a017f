"""The Mach number after a Prandtl-Meyer turn (``design.drag.expanded_mach``: Newton's
method from Hall's closed form) against a bracketing root finder of the same equation.

nu(M2) = nu(M) + theta is solved on the same floating-point nu (``drag.prandtl_meyer``)
by scipy's ``brentq`` to its tightest tolerance (xtol ~ 0, rtol 4 eps): the two roots
may differ by the noise of nu near the root, a few units in its last place times
dM/dnu = M (1 + (g-1)/2 M^2)/beta (largest near the vacuum limit, M ~ 50: ~2e4), so
1e-13 relative is the bound: 2e-15 is what it shows over the grid below.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from sixdof.design import body_supersonic as bs
from sixdof.design.drag import MACH_EXPANDED_MAX, expanded_mach, prandtl_meyer

MACHS = (1.0, 1.0 + 1e-9, 1.0001, 1.01, 1.1, 1.5, 2.0, 3.0, 4.5, 8.0, 20.0, 49.0, 49.99)
TURNS = (0.0, 1e-12, 1e-6, 0.01, 0.1, 0.3, 0.5, 1.0, 1.5, 2.0, 2.2, 2.3)
TURNS = TURNS + tuple(-t for t in TURNS[1:]) + (-0.6, -1.5)


def _reference(mach: float, theta: float) -> float:
    nu = prandtl_meyer(mach) + theta
    lo, hi = (mach, MACH_EXPANDED_MAX) if theta >= 0.0 else (1.0, mach)
    f = lambda m: prandtl_meyer(m) - nu  # noqa: E731
    if f(hi) <= 0.0:
        return hi  # beyond the vacuum limit of the march (or a zero turn at M 50)
    if f(lo) >= 0.0:
        return lo  # a compression past sonic, or a zero turn
    return brentq(f, lo, hi, xtol=1e-300, rtol=4.0 * np.finfo(float).eps, maxiter=1000)


def test_against_brentq_over_mach_and_turn() -> None:
    for mach in MACHS:
        for theta in TURNS:
            got, want = expanded_mach(mach, theta), _reference(mach, theta)
            assert got == pytest.approx(want, rel=1e-13), (mach, theta)


def test_ends_and_zero_turn() -> None:
    """A zero turn returns M itself; a compression past sonic 1; an expansion past the
    march's M 50 (nu_max - nu(50) = 0.0999 rad) 50; just inside, the root below 50."""
    for mach in MACHS:
        assert expanded_mach(mach, 0.0) == mach
        assert expanded_mach(mach, -2.5) == 1.0
        assert expanded_mach(mach, 2.5) == MACH_EXPANDED_MAX
    near = prandtl_meyer(50.0) - prandtl_meyer(2.0) - 1e-6
    m = expanded_mach(2.0, near)
    assert 49.0 < m < 50.0
    assert prandtl_meyer(m) == pytest.approx(prandtl_meyer(2.0) + near, abs=1e-15)
    assert bs.NU_MAX - prandtl_meyer(50.0) == pytest.approx(0.0999, abs=1e-4)


def test_hall_start_and_newton_converge_in_a_few_steps() -> None:
    """Hall's closed form is within 0.06 % of M over M 1-50 (0.055 % the largest on this
    grid), so Newton starts inside its quadratic range; the result satisfies nu to a few
    units in the last place of nu."""
    from sixdof.design.drag import _HALL

    a, b, c, d, e = _HALL
    for mach in np.linspace(1.001, 49.0, 400):
        nu = prandtl_meyer(float(mach))
        y = (nu / bs.NU_MAX) ** (2.0 / 3.0)
        hall = (1.0 + y * (a + y * (b + y * c))) / (1.0 + y * (d + y * e))
        assert hall == pytest.approx(mach, rel=6e-4)
        m = expanded_mach(1.0 + 1e-12, nu - prandtl_meyer(1.0 + 1e-12))
        assert prandtl_meyer(m) == pytest.approx(nu, rel=1e-15, abs=8 * math.ulp(nu))
