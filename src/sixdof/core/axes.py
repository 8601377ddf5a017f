"""The axes the state is integrated in: the body axes, or non-rolling axes.

A spinning rocket's body-axis V, W, Q, R and its quaternion oscillate at the roll rate
(80 rad/s for the generic 122 mm rocket), and an adaptive integrator must resolve every
turn. The non-rolling axes share the body x axis but do not turn about it (their angular
velocity is (0, Q_f, R_f)); the body is at roll angle phi about x relative to them, with
d(phi)/dt = P. In these axes V, W, Q, R vary only as fast as the vehicle's pitch and yaw
motion, which allows steps several times longer (McCoy, *Modern Exterior Ballistics*,
1999, ch. 9; Zipfel, *Modeling and Simulation of Aerospace Vehicle Dynamics*, 2014, §10).

This is a change of coordinates only: the equations of motion are still the body-axis
ones of seed 001 (eq. 7, 14, 19), evaluated in body axes (``dynamics.flight_derivative``)
and rotated back. With ``NON_ROLLING = 0`` phi stays 0 and the state is the body state.

State components 4-5 (V, W) and 7-8 (Q, R) and the quaternion (9-12) are those of the
integration axes; component 13 is phi (rad). With c = cos phi, s = sin phi, body
components follow from integration-axis ones by (v_b, w_b) = (c v + s w, -s v + c w).
"""

from __future__ import annotations

import math

from sixdof.core import layout as L
from sixdof.core.frames import dcm_from_quaternion
from sixdof.core.jit import jit_inline


@jit_inline
def to_body(c, s, a, b):
    """Body (y, z) components of the integration-axis (y, z) components (a, b)."""
    return c * a + s * b, -s * a + c * b


@jit_inline
def to_integration_axes(c, s, a, b):
    """Integration-axis (y, z) components of the body (y, z) components (a, b)."""
    return c * a - s * b, s * a + c * b


@jit_inline
def body_kinematics(z):
    """(Lambda body -> inertial, V_b, Omega_b, cos phi, sin phi) of the state z."""
    phi = z[L.ROLL]
    c, s = math.cos(phi), math.sin(phi)
    lam_i = dcm_from_quaternion(z[9], z[10], z[11], z[12])
    # Lambda_b = Lambda_i R_x(phi)^T: the y and z columns turn by phi
    lam = (
        (lam_i[0][0], c * lam_i[0][1] + s * lam_i[0][2], -s * lam_i[0][1] + c * lam_i[0][2]),
        (lam_i[1][0], c * lam_i[1][1] + s * lam_i[1][2], -s * lam_i[1][1] + c * lam_i[1][2]),
        (lam_i[2][0], c * lam_i[2][1] + s * lam_i[2][2], -s * lam_i[2][1] + c * lam_i[2][2]),
    )
    v, w = to_body(c, s, z[4], z[5])
    q, r = to_body(c, s, z[7], z[8])
    return lam, (z[3], v, w), (z[6], q, r), c, s


@jit_inline
def body_quaternion(z):
    """Quaternion body -> inertial (scalar first): the integration axes' quaternion times
    the rotation by phi about x."""
    ch, sh = math.cos(0.5 * z[L.ROLL]), math.sin(0.5 * z[L.ROLL])
    e0, e1, e2, e3 = z[9], z[10], z[11], z[12]
    return (e0 * ch - e1 * sh, e1 * ch + e0 * sh, e2 * ch + e3 * sh, e3 * ch - e2 * sh)


@jit_inline
def integration_rates(z, rate_b, P):
    """(d(phi)/dt, angular velocity of the integration axes in their own components)."""
    phi_dot = P[L.NON_ROLLING] * rate_b[0]
    return phi_dot, (rate_b[0] - phi_dot, z[7], z[8])


@jit_inline
def rotating_derivative(c, s, phi_dot, x_b, x_dot_b):
    """d/dt of the integration-axis components of a vector whose body components are x_b
    with body-axis rate of change x_dot_b."""
    a, b = to_integration_axes(c, s, x_dot_b[1], x_dot_b[2])
    return (
        x_dot_b[0],
        a + phi_dot * (-s * x_b[1] - c * x_b[2]),
        b + phi_dot * (c * x_b[1] - s * x_b[2]),
    )


@jit_inline
def wrap_roll(z):
    """Keep phi in [-2 pi, 2 pi] between steps, so its error is scaled like the other
    angles'. The period is 4 pi, not 2 pi: the body quaternion holds phi / 2, and a turn of
    2 pi would flip its sign (the same rotation, but a jump in the output)."""
    turns = math.floor(z[L.ROLL] / (4.0 * math.pi) + 0.5)
    if turns != 0.0:
        z[L.ROLL] -= turns * 4.0 * math.pi
