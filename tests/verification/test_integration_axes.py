"""Whole flights integrated in body axes and in non-rolling axes are the same flight.

The change of integration axes (``sixdof.core.axes``) changes only the coordinates the
integrator works in, not the equations. So the two runs may differ by integration error
alone, and the difference must shrink with the tolerance: from rtol = atol = 1e-8 to 1e-10
it falls by more than 10 times (a modelling difference would not shrink), and at 1e-10 it
is below 1 mm over the whole trajectory. Measured: generic 122 mm (spin to 75 rad/s, rail,
thrust, wind) 6.9e-4 -> 4.1e-5 m, roll angle 5.6e-3 -> 2.5e-4 deg; RX-450 on the rotating
WGS-84 Earth 1.1e-2 -> 1.8e-4 m.
"""

from __future__ import annotations

import numpy as np
import pytest
from tests.conftest import REPO

import sixdof
from sixdof.config.load import load_scenario
from sixdof.config.models import Scenario
from sixdof.core.flight_loop import ST_STEPS

EXAMPLES = ["generic_122mm", "rx450"]


def _fly(base: Scenario, axes: str, rtol: float):
    sim = base.simulation.model_copy(update={"rtol": rtol, "atol": rtol, "integration_axes": axes})
    return sixdof.fly(base.model_copy(update={"simulation": sim})).to_dataframe()


def _differences(base: Scenario, rtol: float) -> tuple[float, float]:
    """(largest CG position difference m, largest roll-angle difference deg) over the
    output samples the two flights share."""
    body, rolling = _fly(base, "body", rtol), _fly(base, "non_rolling", rtol)
    n = min(len(body), len(rolling)) - 1  # the last sample is the impact of each
    pos = ["x_m", "y_m", "z_m"]
    dpos = np.linalg.norm(body[pos].to_numpy()[:n] - rolling[pos].to_numpy()[:n], axis=1)
    droll = np.abs(body["roll_deg"].to_numpy()[:n] - rolling["roll_deg"].to_numpy()[:n])
    return float(dpos.max()), float(np.minimum(droll, 360.0 - droll).max())


@pytest.mark.parametrize("example", EXAMPLES)
def test_body_and_non_rolling_axes_fly_the_same_trajectory(example):
    base = load_scenario(REPO / "examples" / example / "scenario.toml")
    coarse_pos, coarse_roll = _differences(base, 1e-8)
    fine_pos, fine_roll = _differences(base, 1e-10)
    assert fine_pos < 1e-3, f"position difference {fine_pos:.2e} m at rtol 1e-10"
    assert fine_pos < coarse_pos / 10.0, (coarse_pos, fine_pos)
    assert fine_roll < 1e-2, f"roll difference {fine_roll:.2e} deg at rtol 1e-10"
    if coarse_roll > 1e-4:  # the RX-450 barely rolls: its roll agrees to round-off
        assert fine_roll < coarse_roll / 10.0, (coarse_roll, fine_roll)


def test_non_rolling_axes_need_fewer_steps_for_a_spinning_rocket():
    """The point of the non-rolling axes: the 122 mm rocket spins at up to 75 rad/s, and
    in body axes the default tolerance needs ~8 times more steps (measured 1874 vs 236)."""
    base = load_scenario(REPO / "examples" / "generic_122mm" / "scenario.toml")
    steps = {}
    for axes in ("body", "non_rolling"):
        sim = base.simulation.model_copy(update={"integration_axes": axes})
        steps[axes] = sixdof.fly(base.model_copy(update={"simulation": sim}), record=False)
    ratio = steps["body"].stats[ST_STEPS] / steps["non_rolling"].stats[ST_STEPS]
    assert ratio > 4.0, ratio
