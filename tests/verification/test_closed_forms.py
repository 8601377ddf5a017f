"""Flights with exact closed-form (or independently integrated) answers.

Each test builds a scenario in Python, flies it with :func:`sixdof.fly` and compares the
sampled trajectory / the located events with a solution derived by hand here:

* vacuum flight over a flat Earth with constant g (a parabola), for every integrator;
* the same parabola for a tumbling body whose body origin is not the centre of mass
  (the CG must not care how the body turns nor where the body frame is put);
* a vertical constant-thrust rocket in vacuum with the seed's mass model
  (seed 001 eq. 43: m(t) = m0 - mp I(t)/Ic = m0 - mp t/tb for constant thrust), whose
  velocity is the rocket equation v(t) = (F tb/mp) ln(m0/m(t)) - g t;
* a body with wind-axis drag ``cd`` falling through the US 1976 atmosphere, against an
  independent 3-DOF point-mass integration (scipy DOP853) with ambiance's density
  (the atmosphere varies with height, so there is no closed form; the reference ODE is
  exact physics with independent code and data);
* a launch rail of 5 m with constant thrust: the rail-exit time and speed of the 1-D
  motion along the rail (thrust, the seed's mass model, gravity component along the rail)
  in closed form.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
from ambiance import Atmosphere
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import sixdof
from sixdof.config.load import validate_scenario

G = 9.80665  # m/s^2, the default earth.gravity_m_s2 (seed 001 §2.1.7)


def _merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


def _fly(raw: dict) -> sixdof.Trajectory:
    return sixdof.fly(validate_scenario(raw))


#: (integrator, its settings) exercised by the closed-form tests.
INTEGRATORS = [
    pytest.param("adaptive", {"rtol": 1e-10, "atol": 1e-10}, id="adaptive"),
    pytest.param("bs3", {"dt_s": 1e-3}, id="bs3-dt1e-3"),
    pytest.param("rk4", {"dt_s": 1e-3}, id="rk4-dt1e-3"),
]

BODY = {
    "reference_diameter_m": 0.1,
    "mass": {"initial_kg": 10.0, "inertia_initial_kg_m2": {"xx": 0.1, "yy": 1.0, "zz": 1.0}},
}


# --------------------------------------------------------------------------- vacuum parabola
V0, ELEV = 150.0, 60.0
PARABOLA = {
    "launch": {"elevation_deg": ELEV, "speed_m_s": V0, "azimuth_deg": 0.0},
    "vehicle": BODY,  # no aerodynamic coefficients: zero aerodynamic force and moment
}


def _parabola(t):
    th = math.radians(ELEV)
    return V0 * math.cos(th) * t, -V0 * math.sin(th) * t + 0.5 * G * t * t


@pytest.mark.parametrize(("integrator", "settings"), INTEGRATORS)
def test_vacuum_parabola(integrator, settings):
    """Range, apogee, time of flight and x(t), z(t) at every sample of a flat-Earth vacuum
    flight vs the parabola: T = 2 v sin(th)/g, R = v^2 sin(2 th)/g, H = (v sin th)^2/(2 g).

    Tolerance: the body does not rotate, so V_b is linear and the position quadratic in t;
    RK4, BS3 and DP5 are exact on such polynomials and so are the output interpolants
    (cubic Hermite for fixed steps, DP5's quartic continuous extension for adaptive ones).
    Only round-off remains: ~N eps |x| = 26 500 steps * 1.1e-16 * 2 km
    ~ 6e-9 m for the fixed-step runs -> 1e-7 m; events are located to |dt| < 1e-10 s
    (flight_loop._find_crossing) -> 1e-9 s and v_x * 1e-9 s ~ 1e-7 m.
    """
    raw = _merge(PARABOLA, {"simulation": {"integrator": integrator, **settings}})
    tr = _fly(raw)
    s = tr.summary
    th = math.radians(ELEV)
    t_flight = 2.0 * V0 * math.sin(th) / G
    assert s["status"] == "impact"
    assert s["flight_time_s"] == pytest.approx(t_flight, abs=1e-9)
    assert s["range_m"] == pytest.approx(V0**2 * math.sin(2.0 * th) / G, abs=1e-7)
    assert s["apogee_m"] == pytest.approx((V0 * math.sin(th)) ** 2 / (2.0 * G), abs=1e-7)
    assert s["apogee"]["time_s"] == pytest.approx(0.5 * t_flight, abs=1e-9)
    assert s["impact"]["speed_m_s"] == pytest.approx(V0, abs=1e-8)  # energy conservation
    df = tr.to_dataframe()
    x, z = _parabola(df["time_s"].to_numpy())
    assert len(df) == math.floor(t_flight / 0.01) + 1
    np.testing.assert_allclose(df["x_m"], x, rtol=0, atol=1e-7)
    np.testing.assert_allclose(df["z_m"], z, rtol=0, atol=1e-7)
    np.testing.assert_allclose(df["y_m"], 0.0, rtol=0, atol=1e-12)


TUMBLER = {
    "launch": {
        "elevation_deg": 45.0,
        "speed_m_s": 100.0,
        "body_rates_deg_s": [40.0, 30.0, -20.0],
    },
    "vehicle": {
        "reference_diameter_m": 0.122,
        "mass": {
            "initial_kg": 22.14,
            "cg_initial_m": 0.85,
            "inertia_initial_kg_m2": {"xx": 2.5, "yy": 11.223, "zz": 10.0, "xz": 0.3},
        },
    },
    "simulation": {"rtol": 1e-11, "atol": 1e-11},
}
ORIGINS = [
    pytest.param(None, id="origin-at-cg"),
    pytest.param(0.0, id="origin-at-base"),
    pytest.param(1.58, id="origin-at-nose"),
]


def _tumbler(origin):
    raw = copy.deepcopy(TUMBLER)
    if origin is not None:
        raw["vehicle"]["body_origin_m"] = origin
    return _fly(raw)


@pytest.mark.parametrize("origin", ORIGINS)
def test_tumbling_body_cg_follows_parabola(origin):
    """A torque-free tumbling body in vacuum: gravity acts at the CG and produces no moment,
    so the CG follows the same parabola whatever the rotation and the body origin
    (seed 001 eq. 5-7 with S = m r_C != 0 when the origin is off the CG).

    Tolerance: adaptive rtol = atol = 1e-11, ~100 m/s and ~500 m -> local errors
    ~1e-9 m accumulated over ~300 steps, plus the interpolation of the rotating body's
    velocity components between steps -> 1e-6 m at the samples, 1e-6 s for the impact.
    """
    tr = _tumbler(origin)
    vz = 100.0 * math.sin(math.radians(45.0))
    vx = 100.0 * math.cos(math.radians(45.0))
    df = tr.to_dataframe()
    t = df["time_s"].to_numpy()
    np.testing.assert_allclose(df["x_m"], vx * t, rtol=0, atol=1e-6)
    np.testing.assert_allclose(df["z_m"], -vz * t + 0.5 * G * t * t, rtol=0, atol=1e-6)
    np.testing.assert_allclose(df["y_m"], 0.0, rtol=0, atol=1e-6)
    np.testing.assert_allclose(df["vz_m_s"], -vz + G * t, rtol=0, atol=1e-6)
    assert tr.summary["flight_time_s"] == pytest.approx(2.0 * vz / G, abs=1e-6)
    assert tr.summary["range_m"] == pytest.approx(100.0**2 / G, abs=1e-6)


@pytest.mark.parametrize("origin", ORIGINS)
def test_tumbling_body_apogee_event(origin):
    """Apogee of the tumbling body: t = v_z0/g, h = v_z0^2/(2 g), whatever the body origin.

    The apogee event must be located on the CG's vertical velocity (the altitude reported
    is the CG's). Tolerance: event location |dt| < 1e-10 s, integration ~1e-9 -> 1e-6 s
    and 1e-6 m.
    """
    tr = _tumbler(origin)
    vz = 100.0 * math.sin(math.radians(45.0))
    apogee = tr.summary["apogee"]
    assert apogee["time_s"] == pytest.approx(vz / G, abs=1e-6), (
        f"apogee found {apogee['time_s'] - vz / G:+.3e} s from v_z0/g"
    )
    assert tr.summary["apogee_m"] == pytest.approx(vz * vz / (2.0 * G), abs=1e-6)


# ------------------------------------------------------------- constant-thrust rocket equation
F_THRUST, T_BURN, M0, MP = 2000.0, 3.0, 20.0, 6.0
T_END = 5.0
ROCKET = {
    "launch": {"elevation_deg": 90.0, "speed_m_s": 0.0},
    "vehicle": {
        "reference_diameter_m": 0.1,
        "mass": {
            "initial_kg": M0,
            "propellant_kg": MP,
            "inertia_initial_kg_m2": {"xx": 0.1, "yy": 1.0, "zz": 1.0},
        },
        "motor": {"time_s": [0.0, T_BURN], "thrust_n": [F_THRUST, F_THRUST]},
    },
    "simulation": {"max_time_s": T_END, "stop_at_impact": False, "output_interval_s": 0.01},
}
#: Adaptive steps are capped so that the output interpolation error stays below 1e-8 at the
#: samples: a cubic Hermite interpolant errs by h^4/384 max|v''''| (v'''' = 6 F k^3/m^4 <=
#: 2.5 m/s^5); DP5's quartic continuous extension, used for adaptive steps, is one order
#: more accurate.
ROCKET_INTEGRATORS = [
    pytest.param("adaptive", {"rtol": 1e-10, "atol": 1e-10, "max_step_s": 0.01}, id="adaptive"),
    pytest.param("bs3", {"dt_s": 1e-3}, id="bs3-dt1e-3"),
    pytest.param("rk4", {"dt_s": 1e-3}, id="rk4-dt1e-3"),
]


def _rocket_exact(t):
    """(mass, upward speed, altitude) of the vertical constant-thrust rocket in vacuum.

    m(t) = m0 - k t with k = mp/tb (seed eq. 43 with I(t) = F t, Ic = F tb);
    m dv/dt = F - m g  ->  v = (F/k) ln(m0/m) - g t;
    h = (F/k) [t ln m0 - (m0 (ln m0 - 1) - m (ln m - 1))/k] - g t^2/2
    (from the integral of ln(m0 - k t)); ballistic after burnout.
    """
    t = np.asarray(t, dtype=float)
    k = MP / T_BURN
    tp = np.minimum(t, T_BURN)
    m = M0 - k * tp
    v = F_THRUST / k * np.log(M0 / m) - G * tp
    h = (
        F_THRUST / k * (tp * math.log(M0) - (M0 * (math.log(M0) - 1.0) - m * (np.log(m) - 1.0)) / k)
        - 0.5 * G * tp**2
    )
    tc = np.maximum(t - T_BURN, 0.0)  # coast: v(tb) - g (t - tb), h(tb) + v(tb) (t - tb) - ...
    return m, v - G * tc, h + v * tc - 0.5 * G * tc**2


@pytest.mark.parametrize(("integrator", "settings"), ROCKET_INTEGRATORS)
def test_constant_thrust_rocket_equation_powered_phase(integrator, settings):
    """Vertical constant-thrust rocket in vacuum, powered phase: mass, upward velocity and
    altitude at every sample vs the closed form of :func:`_rocket_exact`.

    Tolerance: the solution is smooth (analytic) inside the burn; RK4/BS3 at dt = 1e-3
    have global errors ~h^4 |v^(5)| t ~ 1e-12 and ~h^3 |v^(4)| t ~ 1e-8 m/s, DP5 at
    rtol 1e-10 ~ 1e-10 * 300 m/s -> 1e-6 m/s and 1e-6 m. The mass is an exact function
    of time (exact impulse integral) -> 1e-12 kg.
    """
    raw = _merge(ROCKET, {"simulation": {"integrator": integrator, **settings}})
    df = _fly(raw).to_dataframe()
    powered = df[df["time_s"] < T_BURN - 1e-9]
    assert powered["time_s"].iloc[-1] == pytest.approx(T_BURN - 0.01)
    m, v, h = _rocket_exact(powered["time_s"].to_numpy())
    np.testing.assert_allclose(powered["mass_kg"], m, rtol=0, atol=1e-12)
    err_v = np.abs(-powered["v_down_m_s"].to_numpy() - v)
    err_h = np.abs(powered["altitude_m"].to_numpy() - h)
    assert err_v.max() < 1e-6, (
        f"max |v - v_exact| = {err_v.max():.3e} m/s (at t = "
        f"{powered['time_s'].iloc[err_v.argmax()]:.3f} s; first sample after t = 0: "
        f"{err_v[1]:.3e} m/s)"
    )
    assert err_h.max() < 1e-6, f"max |h - h_exact| = {err_h.max():.3e} m"


@pytest.mark.parametrize(("integrator", "settings"), ROCKET_INTEGRATORS)
def test_constant_thrust_rocket_burnout_and_coast(integrator, settings):
    """The same rocket at burnout (event) and through the ballistic coast to t = 5 s:
    v(tb) = (F tb/mp) ln(m0/(m0 - mp)) - g tb, then v = v(tb) - g (t - tb).

    The flight must reach max_time_s (status "max_time") and record the burnout event at
    tb exactly (tb is a scheduled stop). Tolerances as in the powered-phase test: 1e-6.
    """
    raw = _merge(ROCKET, {"simulation": {"integrator": integrator, **settings}})
    tr = _fly(raw)
    assert tr.summary["status"] == "max_time", tr.summary["status_message"]
    burnout = tr.event("burnout")
    assert burnout is not None, "no burnout event"
    assert burnout["time_s"] == pytest.approx(T_BURN, abs=1e-12)
    m, v, h = _rocket_exact(np.array([T_BURN, T_END]))
    assert -burnout["v_down_m_s"] == pytest.approx(v[0], abs=1e-6)
    assert burnout["altitude_m"] == pytest.approx(h[0], abs=1e-6)
    assert burnout["mass_kg"] == pytest.approx(M0 - MP, abs=1e-12)
    end = tr.event("end")
    assert end["time_s"] == pytest.approx(T_END, abs=1e-9)
    assert -end["v_down_m_s"] == pytest.approx(v[1], abs=1e-6)
    assert end["altitude_m"] == pytest.approx(h[1], abs=1e-6)


# --------------------------------------------------------------- wind-axis drag in US 1976 air
DROP_MASS, DROP_D, DROP_CD, DROP_H0 = 5.0, 0.1, 0.5, 3000.0
DROP = {
    "launch": {"altitude_m": DROP_H0, "elevation_deg": 0.0, "speed_m_s": 50.0},
    "vehicle": {
        "reference_diameter_m": DROP_D,
        "mass": {
            "initial_kg": DROP_MASS,
            "inertia_initial_kg_m2": {"xx": 0.01, "yy": 0.1, "zz": 0.1},
        },
        "aerodynamics": {"coefficients": {"cd": DROP_CD}},
    },
    "simulation": {
        "rtol": 1e-11,
        "atol": 1e-11,
        "ground_altitude_m": 0.0,
        "output_interval_s": 0.1,
    },
}


def _point_mass_reference(wind_nav: np.ndarray):
    """Independent 3-DOF solution: dv/dt = g z - rho(h) S cd |v - w| (v - w) / (2 m) with
    ambiance's US 1976 density, scipy DOP853 at rtol 1e-12, ground impact as event."""
    area = math.pi * DROP_D**2 / 4.0
    k = area * DROP_CD / (2.0 * DROP_MASS)

    def rhs(_t, y):
        rho = float(Atmosphere(DROP_H0 - y[2]).density[0])
        v_rel = y[3:] - wind_nav
        return np.concatenate([y[3:], [0.0, 0.0, G] - k * rho * np.linalg.norm(v_rel) * v_rel])

    def ground(_t, y):
        return DROP_H0 - y[2]

    ground.terminal, ground.direction = True, -1
    return solve_ivp(
        rhs,
        (0.0, 100.0),
        [0, 0, 0, 50.0, 0, 0],
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
        dense_output=True,
        events=ground,
    )


@pytest.mark.parametrize(
    ("wind", "wind_nav"),
    [
        pytest.param(None, (0.0, 0.0, 0.0), id="calm"),
        # a wind *from* the north (0 deg) blows towards the south: -10 m/s along x = north
        pytest.param(
            {"model": "constant", "speed_m_s": 10.0, "from_direction_deg": 0.0},
            (-10.0, 0.0, 0.0),
            id="wind-from-north",
        ),
    ],
)
def test_wind_axis_drag_fall_vs_point_mass_integration(wind, wind_nav):
    """A body thrown horizontally (50 m/s north) from 3 km with only a wind-axis drag
    coefficient: its CG trajectory equals the independent point-mass integration (no
    moments arise: the drag acts at the moment reference point = CG).

    Tolerance: the engine's table (from ``fluids``) and ambiance agree to < 1e-6 in density
    (measured 7e-7) and the table interpolates within 4e-7, so the drag differs by ~1e-6
    relative; over the ~1.4 km that drag takes off the free-fall distance this is ~1.5e-3
    m -> 2e-3 m in position, 1e-4 m/s in velocity, 1e-5 s in the impact time (both
    integrations at rtol <= 1e-11 contribute far less).
    """
    raw = copy.deepcopy(DROP)
    if wind is not None:
        raw["wind"] = wind
    tr = _fly(raw)
    ref = _point_mass_reference(np.asarray(wind_nav))
    df = tr.to_dataframe()
    y = ref.sol(df["time_s"].to_numpy())
    for k, col in enumerate(("x_m", "y_m", "z_m")):
        np.testing.assert_allclose(df[col], y[k], rtol=0, atol=2e-3, err_msg=col)
    for k, col in enumerate(("vx_m_s", "vy_m_s", "vz_m_s")):
        np.testing.assert_allclose(df[col], y[3 + k], rtol=0, atol=1e-4, err_msg=col)
    assert tr.summary["flight_time_s"] == pytest.approx(ref.t_events[0][0], abs=1e-5)
    assert tr.summary["impact"]["x_m"] == pytest.approx(ref.y_events[0][0][0], abs=2e-3)


# ------------------------------------------------------------------------------- launch rail
RAIL_L, RAIL_ELEV, RAIL_F, RAIL_TB, RAIL_M0, RAIL_MP = 5.0, 60.0, 600.0, 2.0, 10.0, 1.0
RAIL = {
    "launch": {
        "elevation_deg": RAIL_ELEV,
        "azimuth_deg": 30.0,
        "rail_length_m": RAIL_L,
        "roll_deg": 10.0,
        "body_rates_deg_s": [90.0, 0.0, 0.0],  # a spin on the rail is allowed
    },
    "vehicle": {
        "reference_diameter_m": 0.1,
        "mass": {
            "initial_kg": RAIL_M0,
            "propellant_kg": RAIL_MP,
            "inertia_initial_kg_m2": {"xx": 0.1, "yy": 1.0, "zz": 1.0},
        },
        "motor": {"time_s": [0.0, RAIL_TB], "thrust_n": [RAIL_F, RAIL_F]},
    },
    "simulation": {"max_time_s": 1.0, "stop_at_impact": False, "output_interval_s": 0.005},
}


def _rail_exact():
    """(exit time, exit speed, s(t)) of the motion along the rail: m(t) dv/dt = F - m g sin(th),
    m = m0 - k t (seed eq. 43): v = (F/k) ln(m0/m) - g sin(th) t and s = integral of v
    (closed form as for the vertical rocket); t_exit solves s(t) = L."""
    k = RAIL_MP / RAIL_TB
    gs = G * math.sin(math.radians(RAIL_ELEV))

    def dist(t):
        m = RAIL_M0 - k * t
        return (
            RAIL_F
            / k
            * (
                t * math.log(RAIL_M0)
                - (RAIL_M0 * (math.log(RAIL_M0) - 1.0) - m * (np.log(m) - 1.0)) / k
            )
            - 0.5 * gs * t**2
        )

    t_exit = brentq(lambda t: dist(t) - RAIL_L, 1e-6, 1.0, xtol=1e-15)
    v_exit = RAIL_F / k * math.log(RAIL_M0 / (RAIL_M0 - k * t_exit)) - gs * t_exit
    return t_exit, v_exit, dist


@pytest.mark.parametrize(
    ("integrator", "settings"),
    [
        pytest.param("adaptive", {"rtol": 1e-11, "atol": 1e-11}, id="adaptive"),
        pytest.param("bs3", {"dt_s": 1e-3}, id="bs3-dt1e-3"),
    ],
)
def test_rail_exit_speed_and_time(integrator, settings):
    """Rail exit after 5 m: time and speed vs the exact 1-D motion along the rail, i.e.
    v^2 = 2 * integral of a ds with a = F/m(t) - g sin(elevation).

    Tolerance: smooth 1-D motion; adaptive rtol 1e-11 -> ~1e-9 m/s, BS3 dt = 1e-3 has a
    global error ~h^3 |v''''| t ~ 1e-9; the rail-exit crossing is located to 1e-10 s
    (x a ~ 6e-9 m/s) -> 1e-7 s and 1e-7 m/s.
    """
    t_exit, v_exit, _ = _rail_exact()
    tr = _fly(_merge(RAIL, {"simulation": {"integrator": integrator, **settings}}))
    exit_ = tr.event("rail_exit")
    assert exit_ is not None, "no rail exit"
    assert exit_["time_s"] == pytest.approx(t_exit, abs=1e-7)
    assert exit_["speed_m_s"] == pytest.approx(v_exit, abs=1e-7)
    assert tr.summary["rail_exit"]["range_m"] == pytest.approx(
        RAIL_L * math.cos(math.radians(RAIL_ELEV)), abs=1e-7
    )


def test_rail_phase_keeps_body_on_the_rail():
    """While on the rail: no lateral displacement (y = 0, the CG stays on the line
    z = -x tan(elevation)), pitch and yaw fixed at the launcher's, pitch/yaw rates 0, roll
    advancing at the initial spin rate (the rail does not constrain the roll), and the
    distance along the rail equals the closed-form s(t).

    Tolerance: geometric constraints hold to round-off (1e-9); attitude to the integration
    of the quaternion at rtol 1e-11 over < 0.5 s (1e-6 deg); s(t) to 1e-7 m.
    """
    t_exit, _, dist = _rail_exact()
    tr = _fly(_merge(RAIL, {"simulation": {"rtol": 1e-11, "atol": 1e-11}}))
    df = tr.to_dataframe()
    rail = df[df["time_s"] < t_exit]
    assert len(rail) > 50
    th = math.radians(RAIL_ELEV)
    np.testing.assert_allclose(rail["y_m"], 0.0, atol=1e-9)
    np.testing.assert_allclose(rail["z_m"], -math.tan(th) * rail["x_m"], atol=1e-9)
    np.testing.assert_allclose(rail["pitch_deg"], RAIL_ELEV, atol=1e-6)
    np.testing.assert_allclose(rail["yaw_deg"], 0.0, atol=1e-6)
    np.testing.assert_allclose(rail["heading_deg"], 30.0, atol=1e-6)
    np.testing.assert_allclose(rail["q_deg_s"], 0.0, atol=1e-12)
    np.testing.assert_allclose(rail["r_deg_s"], 0.0, atol=1e-12)
    np.testing.assert_allclose(rail["roll_deg"], 10.0 + 90.0 * rail["time_s"], atol=1e-6)
    along = np.hypot(rail["x_m"], rail["z_m"]).to_numpy()
    np.testing.assert_allclose(along, dist(rail["time_s"].to_numpy()), rtol=0, atol=1e-7)
