"""The compiled characteristic net (design/boattail_characteristics.py, numba) against the
pure-Python net it replaced: values of the Python ``_Point`` version (branch fobca, commit
56297ae, ``boattail_cp_characteristics`` with its lru_cache cleared; CPython 3.11.7,
printed with repr on 2026-12-15), the NetError it raised where its net folded, and the
compiled Prandtl-Meyer function against ``drag.prandtl_meyer``."""

from __future__ import annotations

import numpy as np
import pytest

from sixdof.design import boattail_characteristics as moc
from sixdof.design.drag import prandtl_meyer

#: (mach, r0, r1, length, n_fan, n_lines, mean C_p or the NetError's message) of the
#: Python net: the Arcas Robin's boattail (1.125 to 0.654 in over 1.757 in) at M 1.2, 2.3,
#: 4.63 and on a 16 x 80 net at M 1.5; 7 and 30 deg cones; a body of radius 1e5 (the
#: planar limit); M 1.05; walls at 0.6 and 0.7 of the vacuum turn (boattail_limits.
#: turn_limit) at M 2 and 4.5, and at 0.94 at M 4.5 (the characteristics turn parallel);
#: the 15 deg cone to 0.1 calibre at M 1.2 (the recompression turns sonic).
PYTHON_NET = [
    (1.2, 1.125, 0.654, 1.757, 8, 40, -0.38274000578394485),
    (2.3, 1.125, 0.654, 1.757, 8, 40, -0.15248514256517676),
    (4.63, 1.125, 0.654, 1.757, 8, 40, -0.055787824000799464),
    (1.5, 1.125, 0.654, 1.757, 16, 80, -0.27168516268287357),
    (3.0, 0.5, 0.4017723512776763, 0.8, 8, 40, -0.06182015505483822),
    (2.0, 0.5, 0.35566243270259357, 0.25, 8, 40, -0.3043437490882813),
    (2.5, 100000.0, 99999.91961524227, 0.3, 8, 40, -0.15373084797529105),
    (1.05, 0.5, 0.3, 1.0, 8, 40, -0.35804278626667585),
    (2.0, 0.5, 0.11670905977038909, 0.2, 8, 40, -0.35498759407559194),
    (4.5, 0.5, 0.3259241390868554, 0.2, 8, 40, -0.07051984028615077),
    (4.5, 0.5, 0.21325342524371138, 0.2, 8, 40, "the characteristics of the net are parallel"),
    (
        1.2,
        0.028575,
        0.0028575000000000002,
        0.0959790166436526,
        8,
        40,
        "the flow recompresses to sonic speed: a shock forms",
    ),
]


@pytest.mark.parametrize("case", PYTHON_NET, ids=lambda c: f"M{c[0]}-{c[2]:.4g}")
def test_compiled_net_is_the_python_net(case: tuple) -> None:
    """The same mean C_p to 1e-12 relative (the same operations in the same order; only
    math.hypot, libm's in numba against CPython's own, may differ in the last ulp: 4e-16
    at most over 361 random nets), and the same NetError where the Python net folded."""
    *args, want = case
    moc.boattail_cp_characteristics.cache_clear()  # the compiled net, not a remembered value
    if isinstance(want, str):
        with pytest.raises(moc.NetError, match=want):
            moc.boattail_cp_characteristics(*args)
    else:
        assert moc.boattail_cp_characteristics(*args) == pytest.approx(want, rel=1e-12, abs=0)


def test_compiled_prandtl_meyer_is_drag_s() -> None:
    """The net's compiled nu(M) is ``drag.prandtl_meyer`` bit for bit (the same closed
    form, duplicated so that drag.py stays free of numba): M 1.0001 to 50."""
    for m in np.geomspace(1.0001, 50.0, 200):
        assert moc._prandtl_meyer(float(m)) == prandtl_meyer(float(m))


def test_bad_input_is_a_value_error_not_a_net_error() -> None:
    """A flare (r1 > r0), a subsonic stream or no length is refused before the net
    (a ValueError that the build-up's NetError fallback does not swallow)."""
    for args in ((2.0, 0.5, 0.6, 0.2), (0.9, 0.5, 0.4, 0.2), (2.0, 0.5, 0.4, 0.0)):
        with pytest.raises(ValueError, match="expected M > 1") as err:
            moc.boattail_cp_characteristics(*args)
        assert not isinstance(err.value, moc.NetError)


def _fixed_point(nu: float, m: float) -> float:
    """Newton's method on drag.prandtl_meyer run until M no longer moves (or cycles at
    round-off): the inverse that the net's Newton converges to."""
    for _ in range(60):
        b = np.sqrt(m * m - 1.0)
        m_new = m - (prandtl_meyer(m) - nu) * m * (1.0 + 0.2 * m * m) / b
        if m_new == m:
            break
        m = m_new
    return m


def test_mach_from_a_neighbour_is_newtons_inverse() -> None:
    """``_mach_near`` (second-order Taylor start from a neighbouring state, Newton only
    where that start's step exceeds 1e-6 min(1, M^2 - 1)) against Newton's fixed point,
    M 1.001 to 50 and steps of 1e-9 to 0.3 in M either way (nu > 1e-9, as in the net):
    within the fixed point's own round-off, 8 ulp of nu times dM/dnu (the Mach number a
    rounding of nu moves) plus 4 ulp of M. A flat 1e-6 rule fails it (1.6e-13 at M 1.001)."""
    eps = np.finfo(float).eps
    for m0 in np.geomspace(1.001, 50.0, 120):
        m0 = float(m0)
        nu0, slope = moc._prandtl_meyer(m0), moc._slope(m0)
        for step in (1e-9, 1e-7, 9.9e-7 * min(1.0, m0 * m0 - 1.0), 9.9e-7, 1e-4, 1e-2, 0.3):
            for sign in (1.0, -1.0):
                nu = nu0 + sign * step / slope
                if nu <= 1e-9:  # outside the net's flow
                    continue
                got = moc._mach_near(nu, m0, nu0, slope)
                want = _fixed_point(nu, got)
                tol = 8.0 * eps * nu * moc._slope(want) + 4.0 * eps * want
                assert abs(got - want) <= tol, (m0, step, sign, got, want)
