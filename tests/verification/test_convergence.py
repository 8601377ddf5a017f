"""Observed order of accuracy of the integrators on a smooth 6-DOF problem.

The problem: a 122 mm-like rocket after burnout (16.3 kg, Ixx 0.0326, Iyy = Izz 9.513
kg m^2) coasting at Mach 0.9 from 1 km, spinning at 1000 deg/s with initial pitch and yaw
rates, so that it nutates and precesses (pitch frequency ~12 rad/s) under constant
aerodynamic derivatives (cm_alpha, cmq, clp, ...). Everything on the right-hand side is
smooth: constant coefficients (no Mach table kinks), the seed's analytic troposphere
(the US 1976 table is piecewise linear every 10 m, whose kinks would cap the observed
order), no motor, no wind, no ground impact (stop_at_impact = false), fixed end time 2 s.

Errors are taken at t = 2 s against an adaptive run at rtol = atol = 1e-13, whose own
error (estimated against rtol 1e-12: < 1e-10) is far below the finest fixed-step error.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

import sixdof
from sixdof.config.load import validate_scenario

T_END = 2.0
SMOOTH = {
    "atmosphere": {"model": "seed_troposphere"},
    "launch": {
        "altitude_m": 1000.0,
        "elevation_deg": 30.0,
        "speed_m_s": 300.0,
        "body_rates_deg_s": [1000.0, 20.0, -10.0],
    },
    "vehicle": {
        "reference_diameter_m": 0.122,
        "mass": {
            "initial_kg": 16.3,
            "inertia_initial_kg_m2": {"xx": 0.0326, "yy": 9.513, "zz": 9.513},
        },
        "aerodynamics": {
            "coefficients": {
                "cx0": -0.4,
                "cx_alpha2": -3.0,
                "cz_alpha": -12.0,
                "cy_beta": -12.0,
                "cm_alpha": -20.0,
                "cn_beta": 20.0,
                "cmq": -300.0,
                "cnr": -300.0,
                "clp": -5.0,
                "cl0": 0.01,
            }
        },
    },
    "simulation": {"max_time_s": T_END, "stop_at_impact": False, "output_interval_s": 0.5},
}
GROUPS = {
    "position": ["x_m", "y_m", "z_m"],
    "velocity": ["vx_m_s", "vy_m_s", "vz_m_s"],
    "rates": ["p_deg_s", "q_deg_s", "r_deg_s"],
    "quaternion": ["quat_e0", "quat_e1", "quat_e2", "quat_e3"],
}
DTS = (0.02, 0.01, 0.005, 0.0025)


def _end_state(settings: dict) -> tuple[dict[str, np.ndarray], float]:
    raw = copy.deepcopy(SMOOTH)
    raw["simulation"].update(settings)
    end = sixdof.fly(validate_scenario(raw)).event("end")
    return {g: np.array([end[c] for c in cols]) for g, cols in GROUPS.items()}, end["time_s"]


@pytest.fixture(scope="module")
def reference() -> dict[str, np.ndarray]:
    ref, t = _end_state({"integrator": "adaptive", "rtol": 1e-13, "atol": 1e-13})
    assert t == pytest.approx(T_END, abs=1e-12)
    return ref


def _errors(ref, settings) -> dict[str, float]:
    state, t = _end_state(settings)
    # Fixed-step runs may stop a few ulps short of T_END (see test_fixed_step_runs_reach_
    # max_time); 1e-9 s of state drift is far below the errors measured here (>= 1e-9).
    assert t == pytest.approx(T_END, abs=1e-9)
    return {g: float(np.linalg.norm(state[g] - ref[g])) for g in GROUPS}


def test_reference_is_converged(reference):
    """The rtol 1e-13 reference differs from an rtol 1e-12 run by < 1e-9 in every group,
    i.e. < 1e-3 of the smallest fixed-step error measured below (RK4 at dt 0.0025:
    ~1e-6 m, ~1e-6 m/s, ~1e-5 deg/s, ~1e-8)."""
    errors = _errors(reference, {"integrator": "adaptive", "rtol": 1e-12, "atol": 1e-12})
    assert max(errors.values()) < 1e-9, errors


@pytest.mark.parametrize("axes", ["non_rolling", "body"])
@pytest.mark.parametrize(("integrator", "order"), [("bs3", 3.0), ("rk4", 4.0)])
def test_fixed_step_observed_order(reference, integrator, order, axes):
    """Halving dt from 0.02 to 0.0025 s divides the error by 2^p, in either integration
    axes: the observed order log2(e(dt)/e(dt/2)) of every state group (position, velocity,
    rates, quaternion) tends to p = 3 (Bogacki-Shampine) and p = 4 (classical RK4).

    e(h) = C h^p (1 + O(h)), so the observed order of a pair is p + O(h): the finest pair
    must be within +-0.1 of p, every pair within +-0.25. Measured: body axes 2.89-3.03 and
    3.97-4.004 (finest 2.99-3.008, 3.993-4.002); non-rolling axes 2.85-3.21 and 3.93-4.22
    (finest 2.97-3.07, 3.986-4.069), whose errors are 10-1500 times smaller (the spin
    need not be resolved) and approach p from further out."""
    errors = [
        _errors(reference, {"integrator": integrator, "dt_s": dt, "integration_axes": axes})
        for dt in DTS
    ]
    for group in GROUPS:
        e = np.array([err[group] for err in errors])
        observed = np.log2(e[:-1] / e[1:])
        message = f"{integrator} {axes} {group}: errors {e}, observed orders {observed}"
        assert abs(observed[-1] - order) < 0.1, message
        assert np.all(np.abs(observed - order) < 0.25), message


def test_adaptive_error_decreases_with_rtol(reference):
    """Dormand-Prince 5(4) with rtol = atol from 1e-6 to 1e-11: the global error decreases
    monotonically and is proportional to the tolerance (log-log slope of the position
    and velocity errors against rtol within 1 +- 0.2; measured 0.99-1.0) and stays below
    1e3 rtol in metres, m/s (positions ~1 km: the error is ~4 rtol m)."""
    rtols = np.array([1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11])
    errors = [_errors(reference, {"integrator": "adaptive", "rtol": r, "atol": r}) for r in rtols]
    for group in ("position", "velocity", "rates", "quaternion"):
        e = np.array([err[group] for err in errors])
        assert np.all(np.diff(e) < 0.0), f"{group}: errors {e} do not decrease with rtol"
        slope = np.polyfit(np.log(rtols), np.log(e), 1)[0]
        assert abs(slope - 1.0) < 0.2, f"{group}: slope {slope:.3f}, errors {e}"
    for group in ("position", "velocity"):
        e = np.array([err[group] for err in errors])
        assert np.all(e < 1e3 * rtols), f"{group}: errors {e}"


@pytest.mark.parametrize("integrator", ["bs3", "rk4"])
@pytest.mark.parametrize("dt", DTS)
def test_fixed_step_runs_reach_max_time(integrator, dt):
    """A fixed-step flight with stop_at_impact = false ends at max_time_s with status
    "max_time": T_END is a whole number of steps, so the loop must land on it (or absorb
    the round-off of t += dt) rather than try a step of a few ulps and report
    "step size underflow" a few ulps short of max_time_s."""
    raw = copy.deepcopy(SMOOTH)
    raw["simulation"].update({"integrator": integrator, "dt_s": dt})
    tr = sixdof.fly(validate_scenario(raw))
    end = tr.event("end")
    assert tr.summary["status"] == "max_time", (
        f"{tr.summary['status_message']} at t = {end['time_s']!r} (T_END - t = "
        f"{T_END - end['time_s']:.3e} s)"
    )
    assert end["time_s"] == pytest.approx(T_END, abs=1e-12)
