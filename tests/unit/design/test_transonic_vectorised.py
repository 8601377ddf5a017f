"""The transonic methods evaluated over many Mach numbers at once (design/transonic_fin.py,
design/transonic_body.py) against their reference forms: numpy's interpolation, scipy's
cubic Hermite spline and one Mach number at a time.

Tolerances: the chart reader and the Hermite curve repeat the reference's operations, so
they are held to bit equality (``interp``, ``chart``) or 1e-14 relative (the spline,
whose summation order is scipy's own and may change with its version); an array
evaluation against the same function one Mach number at a time, 1e-14 relative (each
element is the same float operations; numpy's vector loops of a transcendental function
may differ from its scalar path by an ulp)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.interpolate import CubicHermiteSpline

from sixdof.design import transonic_body as tb
from sixdof.design import transonic_fin as tf
from sixdof.design.geometry import FinSet, VehicleGeometry
from sixdof.design.normal_force import Methods, normal_forces

CHARTS = (
    (tf.FIG_53A_TC, tf.FIG_53A_A, tf.FIG_53A),
    (tf.FIG_53B_SWEEP, tf.FIG_53B_MFB0, tf.FIG_53B),
    (tf.FIG_54A_TC, tf.FIG_54A_A, tf.FIG_54A),
    (tf.FIG_54B_TC, tf.FIG_54B_A, tf.FIG_54B),
    (tb._OGIVE_B, tb._OGIVE_A, tb._OGIVE),
    (tb._CONE_B, tb._CONE_A, tb._CONE),
)


def _reference_chart(xs, ys, table, x, y):  # type: ignore[no-untyped-def]
    """The bilinear reading as it was written first: every row by np.interp, then y."""
    x = min(max(x, xs[0]), xs[-1])
    y = min(max(y, ys[0]), ys[-1])
    rows = np.array([np.interp(x, xs, row) for row in table])
    return float(np.interp(y, ys, rows))


def _points(axis: tuple[float, ...], rng: np.random.Generator) -> list[float]:
    """The nodes, points between them and beyond both ends."""
    lo, hi = axis[0], axis[-1]
    inside = rng.uniform(lo, hi, 40).tolist()
    return [*axis, *inside, lo - 1.0, hi + 1.0, math.inf, np.nextafter(hi, lo)]


def test_interp_is_numpys_bit_for_bit() -> None:
    rng = np.random.default_rng(1)
    for xs, _, table in CHARTS:
        for row in table:
            for x in _points(xs, rng):
                assert tf.interp(x, xs, row) == float(np.interp(x, xs, row))


def test_chart_is_the_row_by_row_reading_bit_for_bit() -> None:
    rng = np.random.default_rng(2)
    for xs, ys, table in CHARTS:
        for x in _points(xs, rng):
            for y in _points(ys, rng)[::3]:
                assert tf.chart(xs, ys, table, x, y) == _reference_chart(xs, ys, table, x, y)


def test_hermite_is_scipys_cubic_hermite_spline() -> None:
    """Random knots, values and slopes; at the knots, between and beyond the ends."""
    rng = np.random.default_rng(3)
    for _ in range(50):
        knots = np.cumsum(rng.uniform(0.01, 0.5, 5))
        values, slopes = rng.normal(size=5), rng.normal(size=5)
        at = np.concatenate([knots, rng.uniform(knots[0] - 0.1, knots[-1] + 0.1, 200)])
        want = CubicHermiteSpline(knots, values, slopes)(at)
        got = tf.hermite(knots, values, slopes, at)
        np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-14 * np.max(np.abs(want)))
        assert tf.hermite(knots, values, slopes, float(at[7])) == pytest.approx(
            float(want[7]), rel=1e-14
        )


def _fin(span: float, root: float, tip: float, sweep: float, t: float, section: str) -> FinSet:
    return FinSet(
        count=4,
        root_chord_m=root,
        tip_chord_m=tip,
        span_m=span,
        sweep_m=sweep,
        root_le_station_m=root,
        thickness_m=t,
        section=section,  # type: ignore[arg-type]
    )


FINS = (  # Arcas-like, Basic-Finner-like, A 4 swept thin, A 0.6, a wedge (Busemann's term)
    _fin(0.0534, 0.0859, 0.0550, 0.0309, 0.0038, "double_wedge"),
    _fin(0.03, 0.03, 0.03, 0.0, 0.0024, "double_wedge"),
    _fin(0.10, 0.06, 0.04, 0.05, 0.0015, "double_wedge"),
    _fin(0.02, 0.07, 0.06, 0.02, 0.004, "double_wedge"),
    _fin(0.05, 0.08, 0.04, 0.03, 0.003, "wedge"),
)
#: every regime of the fairing: subsonic, the five points' intervals, supersonic
MACH = np.concatenate([np.linspace(0.0, 2.5, 251), [0.75, 1.4, 1.5]])


@pytest.mark.parametrize("fin", FINS)
@pytest.mark.parametrize("second", [False, True])
def test_fin_slope_over_mach_is_one_mach_at_a_time(fin: FinSet, second: bool) -> None:
    """The fairing at all Mach numbers at once against each Mach number on its own, and
    against the fairing built as first written (scipy's spline through ``datcom_points``)."""
    from sixdof.design import normal_force as nf

    together = tf.fin_lift_slope_datcom(fin, MACH, second)
    alone = np.array([tf.fin_lift_slope_datcom(fin, float(m), second) for m in MACH])
    np.testing.assert_allclose(together, alone, rtol=1e-14, atol=0.0)
    m_hi = max(tf.MACH_SUPERSONIC, nf.supersonic_start_mach(fin))
    pts = tf.datcom_points(
        fin.thickness_m / fin.mac_m,
        fin.aspect_ratio,
        fin.midchord_sweep_rad,
        lambda m: float(nf.fin_lift_slope_subsonic(fin, m)),
        m_hi,
        lambda m: float(nf.fin_lift_slope_supersonic(fin, m, second)),
    )
    knots, cla, d_lo, d_hi = pts
    s = np.diff(cla) / np.diff(knots)
    inner = np.where(s[:-1] * s[1:] > 0.0, 0.5 * (s[:-1] + s[1:]), 0.0)
    spline = CubicHermiteSpline(knots, cla, np.concatenate([[d_lo], inner, [d_hi]]))
    mid = (knots[0] < MACH) & (knots[-1] > MACH)
    np.testing.assert_allclose(together[mid], spline(MACH[mid]), rtol=1e-14, atol=0.0)


def _bodies() -> list[VehicleGeometry]:
    d = 0.1
    nose = {"shape": "tangent_ogive", "length_m": 3 * d, "diameter_m": d}
    cone = {"shape": "conical", "length_m": 2.5 * d, "diameter_m": d}
    tube = {"kind": "tube", "length_m": 10 * d, "diameter_m": d}
    tail = {"kind": "transition", "length_m": d, "fore_diameter_m": d, "aft_diameter_m": 0.7 * d}
    return [
        VehicleGeometry(nose=nose, body=[tube]),
        VehicleGeometry(nose=cone, body=[tube, tail]),
        VehicleGeometry(nose=nose, body=[tube, {**tail, "shape": "parabolic"}]),
    ]


@pytest.mark.parametrize("g", _bodies())
def test_faired_body_over_mach_is_one_mach_at_a_time(g: VehicleGeometry) -> None:
    """``faired_body`` over an array against each Mach number alone and against DATCOM's
    rule written out (module docstring): w, t (C_21(1.4) - 2), (1 - t) B_slender + t
    B_22(1.4), t = min((M - 0.6)/0.8, 1); w by ``mach_weight`` one Mach at a time."""
    fair = tb.faired_body(g, MACH)
    assert fair is not None
    p = tb.chart_body(g)
    assert p is not None
    nc, bt = tb.chart_cn_alpha(p, 1.4)
    for j, m in enumerate(MACH):
        one = tb.faired_body(g, float(m))
        assert one is not None
        t = min((m - 0.6) / 0.8, 1.0)
        want = (
            float(tb.mach_weight(float(m))),
            t * (nc - 2.0),
            (1 - t) * p["boattail_slender"] + t * bt,
        )
        for k in range(3):
            assert float(fair[k][j]) == pytest.approx(float(one[k]), rel=1e-14, abs=0.0)
            assert float(fair[k][j]) == pytest.approx(want[k], rel=1e-14, abs=1e-300)


def test_mach_weight_pieces() -> None:
    """0 to M 0.6 and from M 1.5, 1 over (0.6, 1.2], the smoothstep 1 - u^2 (3 - 2u) between."""
    m = np.array([0.0, 0.6, 0.61, 1.0, 1.2, 1.35, 1.5, 2.0])
    u = (1.35 - 1.2) / (1.5 - 1.2)
    np.testing.assert_array_equal(
        tb.mach_weight(m), [0.0, 0.0, 1.0, 1.0, 1.0, 1.0 - u * u * (3 - 2 * u), 0.0, 0.0]
    )


def test_normal_forces_over_a_grid_are_one_mach_at_a_time() -> None:
    """The build-up over a table's grid (the fairing and the fins at once) against each
    Mach number on its own: every component, 1e-14."""
    for g in _bodies():
        fins = [FINS[0].model_dump()]
        g = VehicleGeometry.model_validate({**g.model_dump(), "fins": fins})
        mach = tuple(float(m) for m in MACH[::5])
        together = normal_forces(g, mach, 0.01, Methods())
        for m, nf in zip(mach, together, strict=True):
            (alone,) = normal_forces(g, (m,), 0.01, Methods())
            assert [c.name for c in nf.components] == [c.name for c in alone.components]
            for a, b in zip(nf.components, alone.components, strict=True):
                assert a.cn_alpha == pytest.approx(b.cn_alpha, rel=1e-14, abs=1e-300)
                assert a.x_cp == pytest.approx(b.x_cp, rel=1e-14)
