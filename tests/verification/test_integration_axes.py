"""Whole flights integrated in body axes and in non-rolling axes are the same flight.

The change of integration axes (``sixdof.core.axes``) changes only the coordinates the
integrator works in, not the equations. So body-axis runs must converge to the
non-rolling solution as the tolerance shrinks; a modelling difference would instead level
off at its own size. Reference: non-rolling axes at rtol = atol = 1e-12. Body-axis runs
at 1e-8 and 1e-11: the largest CG position error over the trajectory falls by more than
30 times (DP5's global error goes roughly as rtol^0.7-1 here; the wind and atmosphere
tables have kinks) and at 1e-11 is below 1e-8 of the distance flown; roll angle and
output quaternion (sign included: a flip at each turn would be a jump in the output)
agree to 1e-3 deg and 1e-6. Measured: generic 122 mm (spin to 75 rad/s, rail, thrust)
1.0e-4 -> 1.1e-6 m (1.2e-10 of 9.3 km), roll 5.8e-6 deg, quaternion 5.0e-8; RX-450 on the
rotating WGS-84 Earth with a wind profile 1.7e-2 -> 7.0e-5 m (8.7e-10 of 80 km).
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
POSITION = ["x_m", "y_m", "z_m"]
QUATERNION = ["quat_e0", "quat_e1", "quat_e2", "quat_e3"]


def _fly(base: Scenario, axes: str, rtol: float):
    sim = base.simulation.model_copy(update={"rtol": rtol, "atol": rtol, "integration_axes": axes})
    return sixdof.fly(base.model_copy(update={"simulation": sim})).to_dataframe()


def _errors(run, ref) -> tuple[float, float, float]:
    """(largest CG position difference m, roll-angle difference deg, quaternion-component
    difference) over the output samples two flights share (not the last: each one's
    impact)."""
    n = min(len(run), len(ref)) - 1
    dpos = np.linalg.norm(run[POSITION].to_numpy()[:n] - ref[POSITION].to_numpy()[:n], axis=1)
    droll = np.abs(run["roll_deg"].to_numpy()[:n] - ref["roll_deg"].to_numpy()[:n])
    dquat = np.abs(run[QUATERNION].to_numpy()[:n] - ref[QUATERNION].to_numpy()[:n])
    return float(dpos.max()), float(np.minimum(droll, 360.0 - droll).max()), float(dquat.max())


@pytest.mark.parametrize("example", EXAMPLES)
def test_body_axis_runs_converge_to_the_non_rolling_solution(example):
    base = load_scenario(REPO / "examples" / example / "scenario.toml")
    ref = _fly(base, "non_rolling", 1e-12)
    distance = float(np.linalg.norm(ref[POSITION].to_numpy(), axis=1).max())
    coarse = _errors(_fly(base, "body", 1e-8), ref)
    fine_pos, fine_roll, fine_quat = _errors(_fly(base, "body", 1e-11), ref)
    assert fine_pos < coarse[0] / 30.0, (coarse[0], fine_pos)
    assert fine_pos < 1e-8 * distance, f"position difference {fine_pos:.2e} m at rtol 1e-11"
    assert fine_roll < 1e-3, f"roll difference {fine_roll:.2e} deg"
    assert fine_quat < 1e-6, f"quaternion difference {fine_quat:.2e}"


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
