"""USAF DATCOM's transonic fin slope (design/transonic_fin.py, the default since it was
measured against DATCOM's transonic body) against the linear bridge it replaced
(``Methods(fin_transonic="bridge")``), on the measured data (docs/aerodynamics.md §6.7):
why it is the default. Tolerances are the reference README's (the same ``cases`` checks
as tests/validation/test_aero_reference.py); the moved figures are those §6.7 states, to
the third decimal it prints."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "verification" / "aero"))
import cases  # noqa: E402

from sixdof.design.normal_force import Methods  # noqa: E402

pytestmark = pytest.mark.skipif(
    not cases.REFERENCE.is_dir(), reason="needs ../shared/aero/reference (the data)"
)
BRIDGE = Methods(fin_transonic="bridge")
SHORT, LONG = "Arcas Robin short, fins on", "Arcas Robin long, fins on"


def _gated(checks: list[cases.Check]) -> dict[tuple[str, str, float], cases.Check]:
    return {(c.case, c.quantity[:2], c.mach): c for c in checks if c.gated}


def test_arcas_with_datcom_slope_against_the_bridge() -> None:
    """Arcas gated points: 82 of 106 with DATCOM's slope against the bridge's 81; the one
    that moves is short fins-on M 1.0 C_N (-0.214 -> -0.174, tolerance 0.186), none out;
    short M 1.2 stays in (-0.070 -> -0.149 against 0.176), long M 1.0 stays out
    (-0.277 -> -0.238), long M 1.2 -0.004 -> -0.084; CP 13 of 18 either way."""
    old, new = _gated(cases.arcas_checks(BRIDGE)), _gated(cases.arcas_checks())
    assert sum(c.passes for c in old.values()) == 81
    assert sum(c.passes for c in new.values()) == 82
    changed = {k for k in old if old[k].passes != new[k].passes}
    assert changed == {(SHORT, "CN", 1.0)}
    assert not old[(SHORT, "CN", 1.0)].passes and new[(SHORT, "CN", 1.0)].passes
    for case, mach, before, after in (
        (SHORT, 1.0, -0.214, -0.174),
        (SHORT, 1.2, -0.070, -0.149),
        (LONG, 1.0, -0.277, -0.238),
        (LONG, 1.2, -0.004, -0.084),
    ):
        assert old[(case, "CN", mach)].error == pytest.approx(before, abs=5e-4)
        assert new[(case, "CN", mach)].error == pytest.approx(after, abs=5e-4)
    assert new[(SHORT, "CN", 1.0)].tolerance == pytest.approx(0.186, abs=5e-4)
    assert new[(SHORT, "CN", 1.2)].tolerance == pytest.approx(0.176, abs=5e-4)
    for checks in (old, new):
        assert sum(c.passes for k, c in checks.items() if k[1] == "CP") == 13


def test_basic_finner_with_datcom_slope_against_the_bridge() -> None:
    """Every gated Basic Finner point passes with either; at the rms yaw C_N_alpha M 1.077
    -1.1 % -> -4.5 %, M 1.293 +3.2 % -> -9.9 % (gate 15 %), XCP +0.037 -> +0.004 and
    +0.221 -> +0.086 calibre (gate 0.25); Cmq + Cm_alphadot (reported, not gated)
    +65 % -> +60 % and +21 % -> +5.6 %."""
    old, new = cases.basic_finner_checks(BRIDGE), cases.basic_finner_checks()
    assert all(c.passes for c in old if c.gated) and all(c.passes for c in new if c.gated)

    def pick(checks: list[cases.Check], quantity: str) -> dict[float, float]:
        return {c.mach: c.error for c in checks if c.quantity == quantity}

    for quantity, figures in (
        ("CN_alpha", {1.077: (-0.011, -0.045), 1.293: (0.032, -0.099)}),
        ("XCP", {1.077: (0.037, 0.004), 1.293: (0.221, 0.086)}),
        ("Cmq+Cmalphadot", {1.077: (0.653, 0.596), 1.293: (0.209, 0.056)}),
    ):
        before, after = pick(old, quantity), pick(new, quantity)
        for mach, (b, a) in figures.items():
            assert before[mach] == pytest.approx(b, abs=5e-4)
            assert after[mach] == pytest.approx(a, abs=5e-4)
