"""The state at launch, computed from the packed launch parameters."""

from __future__ import annotations

import numpy as np

from sixdof.core import layout as L
from sixdof.core.constants import EARTH_RATE
from sixdof.core.frames import (
    dcm_from_quaternion,
    nav_from_ned,
    ned_from_ecef,
    quaternion_from_dcm,
    quaternion_from_euler,
)
from sixdof.core.jit import jit
from sixdof.core.vec import add, cross, matmul, matvec, sub, tmatvec, transpose


@jit
def initial_state(P):
    """State at t = 0: CG at the launch point, body axes at (yaw offset, elevation, roll)
    in the launch level frame, Earth-relative velocity (along the body axis, or the given
    NED vector) and body rates (relative to the Earth or to inertial space).

    Also stores the rail's direction and origin (Earth-fixed) in P."""
    s = P
    e = quaternion_from_euler(s[L.LAUNCH_YAW], s[L.LAUNCH_PITCH], s[L.LAUNCH_ROLL])
    c_nav_body = dcm_from_quaternion(e[0], e[1], e[2], e[3])
    c_ned_nav = transpose(nav_from_ned(s[L.AZIMUTH]))
    if s[L.EARTH] == L.EARTH_FLAT:
        c_i_nav = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
        r_cg = (0.0, 0.0, 0.0)
        w_e = (0.0, 0.0, 0.0)
    else:
        c_i_nav = matmul(transpose(ned_from_ecef(s[L.LAUNCH_LAT], s[L.LAUNCH_LON])), c_ned_nav)
        r_cg = (s[L.LAUNCH_ECEF], s[L.LAUNCH_ECEF + 1], s[L.LAUNCH_ECEF + 2])
        w_e = (0.0, 0.0, EARTH_RATE)
    lam = matmul(c_i_nav, c_nav_body)
    r_c = (s[L.CG0] - s[L.BODY_ORIGIN], 0.0, 0.0)
    r_origin = sub(r_cg, matvec(lam, r_c))
    if s[L.LAUNCH_USE_VNED] != 0.0:
        v_ned = (s[L.LAUNCH_VNED], s[L.LAUNCH_VNED + 1], s[L.LAUNCH_VNED + 2])
        v_rel = matvec(c_i_nav, tmatvec(c_ned_nav, v_ned))
    else:
        v_rel = matvec(lam, (s[L.LAUNCH_SPEED], 0.0, 0.0))
    rates = (s[L.LAUNCH_RATES], s[L.LAUNCH_RATES + 1], s[L.LAUNCH_RATES + 2])
    if s[L.LAUNCH_RATES_EARTH] != 0.0:
        rates = add(rates, tmatvec(lam, w_e))
    v_origin_i = sub(add(v_rel, cross(w_e, r_cg)), cross(matvec(lam, rates), matvec(lam, r_c)))
    v_b = tmatvec(lam, v_origin_i)
    axis = matvec(lam, (1.0, 0.0, 0.0))
    q = quaternion_from_dcm(np.array(lam))
    y0 = np.empty(L.N_STATE)
    for i in range(3):
        s[L.RAIL_DIR + i] = axis[i]
        s[L.RAIL_ORIGIN + i] = r_origin[i]
        y0[L.POS + i] = r_origin[i]
        y0[L.VEL + i] = v_b[i]
        y0[L.RATE + i] = rates[i]
    for i in range(4):
        y0[L.QUAT + i] = q[i]
    y0[L.ROLL] = 0.0  # the integration axes start as the body axes
    return y0
