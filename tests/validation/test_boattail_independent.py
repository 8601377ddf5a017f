"""The supersonic boattail term against boattails that are not the Arcas Robin
(verification/aero/measured_boattails.py, docs/aerodynamics.md §6.7 *Fins off, the
boattail term on other boattails*): Van Dyke's second-order theory (NACA TN 2972) for the
inviscid march, measured boattail pressure drag (NACA RM E51F26, RM L54C16, RM E54B11,
RM L57B21; NASA TN D-6789) for the default build-up. Nothing here is read from the
TN D-4013/4014 data; the figures asserted are those §6.7 states."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "verification" / "aero"))
import measured_boattails as mb  # noqa: E402


def _van_dyke_errors() -> list[tuple[float, float]]:
    """(length in calibres, march / Van Dyke - 1) of every Van Dyke row."""
    return [
        (mb.van_dyke_length_cal(a, t), mb.march_drag(m, a, t) / cd - 1.0)
        for m, a, t, cd in mb.VAN_DYKE
    ]


def test_march_against_van_dyke_second_order() -> None:
    """Inviscid against inviscid (no layer), 69 boattails of 3-11 deg, area ratio
    0.25-0.7, M 1.5-4.5: up to 1 calibre long (the Arcas Robin's is 0.78) the march is
    within 8 % of Van Dyke's second-order theory (seen -3.0 % to +7.2 %; second-order
    theory itself is a few percent from characteristics at these angles, the readings
    +-0.001 at M 1.5); longer ones it reads high, by up to +20 % (M 1.5, area ratio 0.25,
    7 deg, 2 calibres), the excess growing with the length (the exponential relaxation
    toward the free stream's pressure, TR 1328's assumption for a converging element)."""
    errs = _van_dyke_errors()
    assert len(errs) == 69
    short = [e for length, e in errs if length <= 1.0]
    long_ = [e for length, e in errs if length > 1.5]
    assert max(abs(e) for e in short) <= 0.08
    assert min(e for _, e in errs) >= -0.035 and max(e for _, e in errs) <= 0.21
    assert sum(long_) / len(long_) > sum(short) / len(short) + 0.04


def test_default_boattail_against_measured_thin_layers() -> None:
    """The default boattail term (the march on the displacement body) against measured
    attached boattails with a layer 0.1 d thick: Compton's 10 deg boattails (NASA
    TN D-6789, transition fixed, l/d 0.6-1, M 1.83 and 2.2) and Moskowitz's 7 deg one
    (RM E54B11, M 3.12): within 10 % (the reference README's forebody-C_A gate at
    M >= 1.5; seen -3 % to +5 %, reading +-0.003, 4-7 %)."""
    rows = [b for b in mb.MEASURED if b.source.startswith(("Compton", "Moskowitz"))]
    assert len(rows) == 7
    for b in rows:
        assert abs(mb.predicted(b) / b.cd - 1.0) <= 0.10, b


def test_long_boattails_read_high_as_the_inviscid_march() -> None:
    """Cortright's (RM E51F26, M 1.91, 5.6-9.4 deg, 0.9-2.5 calibres, thin natural
    layer) and de Moraes's (RM L54C16, M 1.59) attached boattails: predicted +10 % to
    +22 %, all high, as the inviscid march is on long boattails against Van Dyke (above):
    not a viscous effect (their layers are 0.06-0.1 d)."""
    rows = [b for b in mb.MEASURED if b.source.startswith(("Cortright", "de Moraes"))]
    assert len(rows) == 8
    errs = [mb.predicted(b) / b.cd - 1.0 for b in rows]
    assert all(0.09 <= e <= 0.23 for e in errs), errs


@pytest.mark.xfail(strict=True, reason="steep boattail under a thick layer: §6.7")
def test_arcas_like_boattail_under_a_thick_layer() -> None:
    """Cubbage's 16 deg boattail of 0.78 calibre to d_b/d 0.55 (RM L57B21, delta about
    0.2 d, attached) is the Arcas Robin's (15 deg, 0.78, 0.58, delta 0.21 d short,
    0.26 d long, from the build-up's friction) all but in name: within 20 % (the
    README's C_A gate at M 0.95-1.2) at M 1.2 and 1.28 would be the fix of the fins-off
    misses' cause. Predicted +42 % and +31 % (the Arcas Robin's fins-off excess at M 1.2
    is 32 % and 59 % of its boattail term, short and long)."""
    rows = [b for b in mb.MEASURED if b.source.startswith("Cubbage") and b.length_cal == 0.78]
    assert len(rows) == 2
    for b in rows:
        assert abs(mb.predicted(b) / b.cd - 1.0) <= 0.20, b
