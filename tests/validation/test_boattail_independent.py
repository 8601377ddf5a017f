"""The supersonic boattail term against boattails that are not the Arcas Robin
(verification/aero/measured_boattails.py, docs/aerodynamics.md §6.7 *Fins off, the
boattail term on other boattails*): Van Dyke's second-order theory (NACA TN 2972) for the
inviscid method of characteristics (the default) and TR 1328's march (the former
default), measured boattail pressure drag (NACA RM E51F26, RM L54C16, RM E54B11,
RM L57B21; NASA TN D-6789) for the build-up with either. Nothing here is read from the
TN D-4013/4014 data; the figures asserted are those §6.7 states."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "verification" / "aero"))
import measured_boattails as mb  # noqa: E402

from sixdof.design.normal_force import Methods  # noqa: E402

MARCH = Methods(boattail="second_order")
#: Van Dyke readings' uncertainty by Mach number (NACA TN 2972 Fig. 3, as read)
READING = {1.5: 0.001, 2.5: 0.0007, 3.5: 0.0005, 4.5: 0.0005}


def _van_dyke_errors() -> list[tuple[float, float]]:
    """(length in calibres, march / Van Dyke - 1) of every Van Dyke row."""
    return [
        (mb.van_dyke_length_cal(a, t), mb.march_drag(m, a, t) / cd - 1.0)
        for m, a, t, cd in mb.VAN_DYKE
    ]


def test_characteristics_against_van_dyke_second_order() -> None:
    """Inviscid against inviscid (no layer), 69 boattails of 3-11 deg, area ratio
    0.25-0.7, 0.4-4.8 calibres, M 1.5-4.5: the method of characteristics within 5 % of
    Van Dyke's second-order theory plus twice the reading's uncertainty (seen -4.0 % to
    +5.3 %; +11 % on one 0.0085 value, M 2.5, 3 deg, whose reading is +-8 %); no trend
    with the length (the mean error of boattails longer than 1.5 calibres within 1.5 %
    of the shorter ones', seen 1.2 %; the march's 4.9 %)."""
    errs = []
    for m, a, t, cd in mb.VAN_DYKE:
        c = mb.characteristics_drag(m, a, t)
        assert abs(c - cd) <= 0.05 * cd + 2.0 * READING[m], (m, a, t, c, cd)
        errs.append((mb.van_dyke_length_cal(a, t), c / cd - 1.0))
    assert len(errs) == 69
    long_ = [e for length, e in errs if length > 1.5]
    short = [e for length, e in errs if length <= 1.5]
    assert abs(sum(long_) / len(long_) - sum(short) / len(short)) < 0.015


def test_march_against_van_dyke_second_order() -> None:
    """TR 1328's march (``Methods(boattail="second_order")``, the former default) on the
    same 69: up to 1 calibre long (the Arcas Robin's is 0.78) within 8 % of Van Dyke
    (seen -3.0 % to +7.2 %); longer ones it reads high, by up to +20 % (M 1.5, area
    ratio 0.25, 7 deg, 2 calibres), the excess growing with the length (its exponential
    relaxation toward the free stream's pressure, TR 1328's assumption for a converging
    element; the characteristics have no such trend, above)."""
    errs = _van_dyke_errors()
    assert len(errs) == 69
    short = [e for length, e in errs if length <= 1.0]
    long_ = [e for length, e in errs if length > 1.5]
    assert max(abs(e) for e in short) <= 0.08
    assert min(e for _, e in errs) >= -0.035 and max(e for _, e in errs) <= 0.21
    assert sum(long_) / len(long_) > sum(short) / len(short) + 0.04


def test_default_boattail_against_measured_attached() -> None:
    """The default boattail term (the characteristics on the displacement body) against
    the 24 measured attached boattails (M 1.2-3.12, 5-16 deg, layers 0.06-0.2 d): within
    15 % at all but Cubbage's Arcas-like one (below), seen -9 % to +13 %; rms 9 %
    (7 % without that one) against TR 1328's march's 16 % (13 %), -3 % to +42 %;
    Compton's (transition fixed) and Moskowitz's within 10 % (the reference README's
    forebody-C_A gate at M >= 1.5; seen -9 % to 0 %, reading +-0.003, 4-7 %)."""
    rows = [b for b in mb.MEASURED if b.attached]
    assert len(rows) == 24
    new = {b: mb.predicted(b) / b.cd - 1.0 for b in rows}
    old = {b: mb.predicted(b, MARCH) / b.cd - 1.0 for b in rows}
    for b, e in new.items():
        if b.source.startswith(("Compton", "Moskowitz")):
            assert abs(e) <= 0.10, b
        elif b.length_cal != 0.78:
            assert abs(e) <= 0.15, b
    rms = {
        k: math.sqrt(sum(e * e for e in v.values()) / len(v))
        for k, v in (("new", new), ("old", old))
    }
    assert rms["new"] < 0.6 * rms["old"], rms


@pytest.mark.xfail(strict=True, reason="steep boattail under a thick layer: §6.7")
def test_arcas_like_boattail_under_a_thick_layer() -> None:
    """Cubbage's 16 deg boattail of 0.78 calibre to d_b/d 0.55 (RM L57B21, delta about
    0.2 d, attached) is the Arcas Robin's (15 deg, 0.78, 0.58, delta 0.21 d short,
    0.26 d long, from the build-up's friction) all but in name: within 20 % (the
    README's C_A gate at M 0.95-1.2) at M 1.2 and 1.28 would be the fix of the fins-off
    misses' cause. Predicted +25 % and +17 % (+42 % and +31 % by TR 1328's march; the
    Arcas Robin's fins-off excess at M 1.2 is 24 % and 54 % of its boattail term,
    short and long)."""
    rows = [b for b in mb.MEASURED if b.source.startswith("Cubbage") and b.length_cal == 0.78]
    assert len(rows) == 2
    for b in rows:
        assert abs(mb.predicted(b) / b.cd - 1.0) <= 0.20, b
