"""The change to non-rolling integration axes (``sixdof.core.axes``) against independent
constructions: the body rotation rebuilt from the quaternion product (scipy), the inverse
rotation, and the body-axis equations of motion differentiated through the map from the
integration state to the body state (central differences)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation
from tests.conftest import REPO

from sixdof.config.load import load_scenario
from sixdof.core import layout as L
from sixdof.core.axes import body_kinematics, body_quaternion, to_body, to_integration_axes
from sixdof.core.dynamics import flight_derivative
from sixdof.core.params import pack
from sixdof.lower import lower

angles = st.floats(-3.0 * math.pi, 3.0 * math.pi, allow_nan=False)
components = st.floats(-100.0, 100.0, allow_nan=False)
unit_quaternions = st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(
    lambda q: np.linalg.norm(q) > 0.1
)


def _state(q, phi: float, rng: np.random.Generator) -> np.ndarray:
    z = np.empty(L.N_STATE)
    z[:9] = rng.normal(0.0, 50.0, 9)
    z[L.QUAT : L.QUAT + 4] = np.asarray(q) / np.linalg.norm(q)
    z[L.ROLL] = phi
    return z


@settings(max_examples=200, deadline=None)
@given(unit_quaternions, angles)
def test_body_rotation_is_integration_axes_then_roll(q, phi):
    """Lambda_body = Lambda_axes R_x(phi) (a turn by phi about the shared x axis), from both
    the DCM columns and the quaternion product."""
    z = _state(q, phi, np.random.default_rng(1))
    axes = Rotation.from_quat(z[[10, 11, 12, 9]])
    expected = (axes * Rotation.from_rotvec([phi, 0.0, 0.0])).as_matrix()
    lam = np.array(body_kinematics(z)[0])
    e = body_quaternion(z)
    from_quaternion = Rotation.from_quat([e[1], e[2], e[3], e[0]]).as_matrix()
    np.testing.assert_allclose(lam, expected, atol=1e-12)
    np.testing.assert_allclose(from_quaternion, expected, atol=1e-12)
    assert abs(math.fsum(x * x for x in e) - 1.0) < 1e-12


@settings(max_examples=200, deadline=None)
@given(angles, components, components)
def test_to_body_inverts_to_integration_axes(phi, a, b):
    c, s = math.cos(phi), math.sin(phi)
    back = to_body(c, s, *to_integration_axes(c, s, a, b))
    np.testing.assert_allclose(back, (a, b), atol=1e-12)


def _body_state(z: np.ndarray) -> np.ndarray:
    """The same physical state in body axes (phi = 0)."""
    _, v_b, rate, _, _ = body_kinematics(z)
    y = z.copy()
    y[L.VEL : L.VEL + 3] = v_b
    y[L.RATE : L.RATE + 3] = rate
    y[L.QUAT : L.QUAT + 4] = body_quaternion(z)
    y[L.ROLL] = 0.0
    return y


def test_derivative_in_integration_axes_is_the_body_axis_derivative():
    """For states of the generic 122 mm rocket in powered flight (thrust, aerodynamics,
    wind, spin): d/dt of the body state implied by the non-rolling derivative, by central
    differences with step 1e-6 s, equals the body-axis derivative of seed 001 eq. 7, 14, 19.
    Central differences err by ~(1e-6)^2 |y'''| << 1e-6 of the derivative's scale."""
    params, _ = lower(load_scenario(REPO / "examples" / "generic_122mm" / "scenario.toml"))
    rolling = pack(params)
    body = rolling.copy()
    rolling[L.NON_ROLLING], body[L.NON_ROLLING] = 1.0, 0.0
    aux, coeff = np.zeros(L.N_AUX), np.zeros(L.N_AERO)
    rng = np.random.default_rng(7)
    for _ in range(50):
        q = rng.normal(size=4)
        z = _state(q, rng.uniform(-math.pi, math.pi), rng)
        z[L.VEL] = rng.uniform(100.0, 600.0)  # flying forwards at Mach 0.3-1.8
        z[L.RATE] = rng.uniform(-90.0, 90.0)  # spin
        z[L.POS + 2] = -rng.uniform(10.0, 3000.0)  # above the ground (flat Earth, z down)
        f_z, f_y = np.empty(L.N_STATE), np.empty(L.N_STATE)
        flight_derivative(1.0, z, L.MODE_FREE, False, rolling, f_z, aux, coeff)
        flight_derivative(1.0, _body_state(z), L.MODE_FREE, False, body, f_y, aux, coeff)
        eps = 1e-6
        numeric = (_body_state(z + eps * f_z) - _body_state(z - eps * f_z)) / (2.0 * eps)
        np.testing.assert_allclose(numeric[:13], f_y[:13], rtol=1e-6, atol=1e-6 * np.abs(f_y).max())
        assert f_z[L.ROLL] == z[L.RATE]  # d(phi)/dt = P
        assert f_y[L.ROLL] == 0.0
