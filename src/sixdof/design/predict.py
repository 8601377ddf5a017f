"""Geometry -> the aerodynamic table sixdof reads (``AerodynamicsConfig``), with each
coefficient's validity range and 1-sigma uncertainty (docs/aerodynamics.md).

Conventions of the table (README "Frames and sign conventions"): body axes, per radian;
``cz_alpha = cy_beta = -C_N/alpha`` (secant over |alpha|), moments about
``reference_point_m`` (station from the base); ``cx0`` motor on, ``cx0_coast`` the
increment after burnout; ``cmq``/``cnr``/``clp`` multiply rate d/(2V).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from sixdof.design import boattail_limits, fin_limits
from sixdof.design.damping import (
    alpha_dot_damping,
    body_pitch_rate_terms,
    pitch_damping,
    pitch_rate_normal_force,
    roll_coefficients,
)
from sixdof.design.drag import axial_force, incidence_factor
from sixdof.design.geometry import VehicleGeometry
from sixdof.design.normal_force import (
    Methods,
    NormalForce,
    crossflow_normal_force,
    normal_force,
    normal_forces,
    planform,
)

#: Default Mach grid: 30 points, 0 to 4.5, dense through the transonic range.
MACH_GRID = (
    0.0, 0.2, 0.4, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.3,
    1.4, 1.5, 1.65, 1.8, 2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5,
)  # fmt: skip
#: Default incidence grid (deg): 8 points to 20 deg.
ALPHA_GRID_DEG = (0.0, 1.0, 2.0, 4.0, 6.0, 10.0, 15.0, 20.0)
#: Envelope of the methods (refused outside): Mach and incidence.
MACH_MAX = 4.5
ALPHA_MAX_DEG = 20.0

#: 1-sigma relative uncertainty by coefficient and regime (subsonic M < 0.8, transonic
#: 0.8-1.2, supersonic > 1.2), derived from the errors of the comparisons with published
#: data (docs/aerodynamics.md §5-6) by verification/aero/uncertainty.py: the RMS error per
#: regime (each data set weighted alike), never below the data's own 1-sigma, rounded up
#: to 1 %; regimes with fewer than 3 points take a conservative value, coefficients
#: without data a stated one. Re-derive (``python verification/aero/uncertainty.py``)
#: when the methods change: tests/validation/test_aero_uncertainty.py fails until then.
SIGMA_REL = {
    "cz_alpha": (0.13, 0.12, 0.06),
    "cx0": (0.19, 0.18, 0.06),
    "cx0_coast": (0.19, 0.2, 0.15),
    "cmq": (0.08, 0.6, 0.08),
    "clp": (0.21, 0.3, 0.21),
    "cl0": (0.28, 0.69, 0.28),
}
_SIGMA_ALIAS = {"cy_beta": "cz_alpha", "cnr": "cmq", "czq": "cmq", "cyr": "cmq"}
#: 1-sigma of the centre of pressure in calibres, same regimes and rule (rounded up to
#: 0.05 calibre).
SIGMA_CP_CAL = (1.0, 1.0, 0.25)


class PredictionError(ValueError):
    """A request outside the methods' envelope (one line, names the key and value)."""


@dataclass(frozen=True)
class Prediction:
    """``aerodynamics``: the dict for ``[vehicle.aerodynamics]`` (AerodynamicsConfig);
    ``sigma``: 1-sigma per coefficient, same shape as its table (absolute, same units;
    worked out and laid out on first use: a campaign run that only flies the table never
    needs it); ``validity``: per coefficient the Mach and incidence range it holds over;
    ``rows``: per Mach the build-up (normal force components, drag terms);
    ``warnings``: where a method was stretched (also issued as UserWarning)."""

    aerodynamics: dict[str, Any]
    per_mach: dict[str, list[Any]]
    regimes: tuple[int, ...]
    validity: dict[str, dict[str, tuple[float, float]]]
    rows: list[dict[str, Any]]
    warnings: list[str] = field(default_factory=list)

    @cached_property
    def sigma_per_mach(self) -> dict[str, list[Any]]:
        return _sigma_per_mach(self.per_mach, self.regimes)

    @cached_property
    def sigma(self) -> dict[str, list[Any]]:
        na = len(self.aerodynamics.get("alpha_deg", [0.0]))
        return {k: _shape(v, na, k) for k, v in self.sigma_per_mach.items()}


#: The coefficients a geometry prediction tabulates, in the order of its tables.
PREDICTED_COEFFICIENTS = (
    "cx0",
    "cx0_coast",
    "cz_alpha",
    "cy_beta",
    "cm_alpha",
    "cn_beta",
    "cmq",
    "cnr",
    "cl0",
    "clp",
    "czq",
    "cyr",
)


def _regime(mach: float) -> int:
    return 0 if mach < 0.8 else (1 if mach <= 1.2 else 2)


def _check_grid(mach: tuple[float, ...], alpha: tuple[float, ...]) -> None:
    if any(m < 0.0 or m > MACH_MAX for m in mach):
        raise PredictionError(f"mach = {list(mach)}: expected values in [0, {MACH_MAX}]")
    if any(a < 0.0 or a > ALPHA_MAX_DEG for a in alpha):
        raise PredictionError(
            f"alpha_deg = {list(alpha)}: expected values in [0, {ALPHA_MAX_DEG}] deg"
        )


def static_normal_force(
    g: VehicleGeometry,
    nf: NormalForce,
    mach: float,
    alpha: float,
    a_ref: float,
    m: Methods,
    plan: tuple[float, float] | None = None,
) -> tuple[float, float]:
    """(C_N, CP m from the tip) at incidence alpha (rad): ``static_normal_forces`` at one
    Mach number and incidence."""
    cn, x_cp = static_normal_forces(g, [nf], (mach,), (alpha,), a_ref, m, plan)
    return float(cn[0, 0]), float(x_cp[0, 0])


def static_normal_forces(
    g: VehicleGeometry,
    nfs: list[NormalForce],
    mach: tuple[float, ...],
    alphas: tuple[float, ...],
    a_ref: float,
    m: Methods,
    plan: tuple[float, float] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """(C_N, CP m from the tip), each (Mach, incidence), of the build-ups ``nfs`` (one per
    Mach number) at the incidences ``alphas`` (rad): linear body terms as Jorgensen's
    sin(2a) cos(a/2)/2, fin terms (and their carry-over onto the body) sin(a), plus the
    viscous crossflow; (0, the build-up's CP) at alpha = 0. ``plan`` = ``planform(g)``
    when the caller has it."""
    al = np.asarray(alphas, dtype=float)
    cna, x_c, on_fins = _component_arrays(nfs)
    f_fins, f_body = np.sin(al), 0.5 * np.sin(2 * al) * np.cos(al / 2)
    cn = np.zeros((len(nfs), len(al)))
    mom = np.zeros_like(cn)
    for k in range(cna.shape[1]):  # component by component, as the scalar sums ran
        t = cna[:, k, None] * np.where(on_fins[:, k, None], f_fins, f_body)
        cn += t
        mom += t * x_c[:, k, None]
    if m.crossflow:
        cn_v, x_v = crossflow_normal_force(g, np.asarray(mach)[:, None], al, a_ref, plan)
        cn += cn_v
        mom += cn_v * x_v
    zero = al == 0.0
    with np.errstate(invalid="ignore", divide="ignore"):
        x_cp = np.where(zero, np.array([nf.x_cp for nf in nfs])[:, None], mom / cn)
    return np.where(zero, 0.0, cn), x_cp


def _component_arrays(nfs: list[NormalForce]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(C_N_alpha, CP, on the fins?) of each build-up's components, (Mach, component),
    padded with zero-lift components (they add nothing to a sum)."""
    k = max(len(nf.components) for nf in nfs)
    cna, x_c = np.zeros((len(nfs), k)), np.zeros((len(nfs), k))
    on_fins = np.zeros((len(nfs), k), dtype=bool)
    for i, nf in enumerate(nfs):
        for j, c in enumerate(nf.components):
            cna[i, j], x_c[i, j] = c.cn_alpha, c.x_cp
            on_fins[i, j] = c.name.startswith(("fins", "body_by_fins"))
    return cna, x_c, on_fins


@dataclass(frozen=True)
class Tables:
    """The per-Mach values of a prediction before they are laid out as tables:
    ``per_mach[name][i]`` is coefficient ``name`` at ``mach[i]``, a float (rate and roll
    terms) or a list over ``alpha_deg``; ``regimes[i]`` the sigma regime of ``mach[i]``."""

    mach: tuple[float, ...]
    alpha_deg: tuple[float, ...]
    reference_point_m: float
    per_mach: dict[str, list[Any]]
    regimes: tuple[int, ...]
    rows: list[dict[str, Any]]
    notes: list[str]


def predict(
    g: VehicleGeometry,
    reference_point_m: float,
    *,
    mach: tuple[float, ...] = MACH_GRID,
    alpha_deg: tuple[float, ...] = ALPHA_GRID_DEG,
    reference_diameter_m: float | None = None,
    damping_station_m: float | None = None,
    methods: Methods | None = None,
    drag_scale: float = 1.0,
) -> Prediction:
    """Predict the table on ``mach`` x ``alpha_deg`` (the beta grid equals the alpha grid;
    side-force and yaw terms depend on |beta| as the pitch terms on |alpha|; axial force
    on the total incidence). ``alpha_deg = (0,)`` gives tables in Mach only.
    ``damping_station_m`` (default the reference point): station of ``cmq``/``cnr``."""
    t = predict_tables(
        g,
        reference_point_m,
        mach=mach,
        alpha_deg=alpha_deg,
        reference_diameter_m=reference_diameter_m,
        damping_station_m=damping_station_m,
        methods=methods,
        drag_scale=drag_scale,
    )
    aero = _assemble(t.per_mach, t.mach, t.alpha_deg, reference_point_m, len(t.alpha_deg))
    names = PREDICTED_COEFFICIENTS
    validity = {k: {"mach": (0.0, MACH_MAX), "alpha_deg": (0.0, ALPHA_MAX_DEG)} for k in names}
    return Prediction(aero, t.per_mach, t.regimes, validity, t.rows, t.notes)


def predict_tables(
    g: VehicleGeometry,
    reference_point_m: float,
    *,
    mach: tuple[float, ...] = MACH_GRID,
    alpha_deg: tuple[float, ...] = ALPHA_GRID_DEG,
    reference_diameter_m: float | None = None,
    damping_station_m: float | None = None,
    methods: Methods | None = None,
    drag_scale: float = 1.0,
) -> Tables:
    """The per-Mach values of :func:`predict` (same arguments), its notes issued as
    UserWarning; a campaign run lays them out as its packed table (``coefficient_arrays``)."""
    m = methods or Methods()
    mach, alpha_deg = tuple(float(v) for v in mach), tuple(float(v) for v in alpha_deg)
    _check_grid(mach, alpha_deg)
    d = reference_diameter_m or g.max_diameter_m
    a_ref = math.pi * d * d / 4.0
    length = g.total_length_m
    x_ref_tip = length - reference_point_m
    x_damp = length - (reference_point_m if damping_station_m is None else damping_station_m)
    notes: list[str] = []
    plan = planform(g)
    # the alpha-dot term goes with the library's method set; it does not depend on Mach
    cmq_ad = alpha_dot_damping(g, x_damp, a_ref, d) if m.crossflow else 0.0
    alphas = tuple(math.radians(a_deg) for a_deg in alpha_deg)
    factors = np.array([incidence_factor(a) for a in alphas])
    nfs = normal_forces(g, mach, a_ref, m)
    steep = [mc for mc, nf in zip(mach, nfs, strict=True) if nf.slope > 0.02]
    axial = axial_force(g, np.array(mach), a_ref, m)
    axes = [{k: float(v[i]) for k, v in axial.items()} for i in range(len(mach))]
    cmq, czq, cl0, clp = _rate_terms(g, nfs, mach, x_damp, a_ref, d, m)
    if m.crossflow:
        cmq = [c + cmq_ad for c in cmq]
    cn, x_cp = static_normal_forces(g, nfs, mach, alphas, a_ref, m, plan)
    al = np.array(alphas)
    with np.errstate(invalid="ignore", divide="ignore"):
        cn_a = np.where(al == 0.0, np.array([nf.cn_alpha for nf in nfs])[:, None], cn / al)
    # moments about the tip, moved to the reference point (exact transfer)
    arm = (length - (length - x_cp)) / d
    cm_ref = -cn_a * arm - ((length - reference_point_m) / d) * (-cn_a)
    cd0_on = axial["cd0_on"][:, None]
    coast = (axial["base_off"] - axial["base_on"])[:, None]
    secant = (-cn_a).tolist()
    tab: dict[str, list[Any]] = {
        "cx0": (-cd0_on * drag_scale * factors).tolist(),
        "cx0_coast": (-coast * drag_scale * factors).tolist(),
        "cz_alpha": secant,
        "cy_beta": secant,
        "cm_alpha": cm_ref.tolist(),
        "cn_beta": (-cm_ref).tolist(),
        "cmq": cmq,
        "cnr": cmq,
        "cl0": cl0,
        "clp": clp,
        "czq": czq,
        "cyr": [-v for v in czq],
    }
    rows = [
        {
            "mach": mc,
            "normal_force": nf,
            "axial": ax,
            "x_cp_tip_m": nf.x_cp,
            "x_ref_tip_m": x_ref_tip,
        }
        for mc, nf, ax in zip(mach, nfs, axes, strict=True)
    ]
    if steep:
        notes.append(
            f"mach = {steep}: parts of the body steeper than the Mach cone (a blunt "
            "tip, a flare) change its radius by > 2 %; the supersonic afterbody lift is that "
            "of the sharpened body"
        )
    notes.extend(boattail_limits.notes(g, mach))
    notes.extend(boattail_limits.closing_notes(g, mach, a_ref))
    notes.extend(fin_limits.notes(g))
    for note in notes:
        warnings.warn(note, UserWarning, stacklevel=3)
    regimes = tuple(_regime(mc) for mc in mach)
    return Tables(mach, alpha_deg, reference_point_m, tab, regimes, rows, notes)


def _rate_terms(
    g: VehicleGeometry,
    nfs: list[NormalForce],
    mach: tuple[float, ...],
    x_damp: float,
    a_ref: float,
    d: float,
    m: Methods,
) -> tuple[list[float], list[float], list[float], list[float]]:
    """(C_mq, C_Zq, C_l0, C_lp) per Mach number: the components' quasi-steady terms about
    ``x_damp`` (m from the tip), the body's own pitch-rate loading, the fins' roll."""
    cmq = [pitch_damping(nf, x_damp, d) for nf in nfs]
    czq = [pitch_rate_normal_force(nf, x_damp, d) for nf in nfs]
    if m.body_pitch_rate:
        dcmq, dczq = body_pitch_rate_terms(g, np.array(mach), x_damp, a_ref, d)
        cmq = (np.array(cmq) + dcmq).tolist()
        czq = (np.array(czq) + dczq).tolist()
    cl0, clp = roll_coefficients(
        g, np.array(mach), a_ref, d, m.fin_second_order, m.fin_roll, m.fin_transonic
    )
    n = len(mach)  # a float per Mach number (0.0 without fins)
    return cmq, czq, np.broadcast_to(cl0, n).tolist(), np.broadcast_to(clp, n).tolist()


def _sigma_per_mach(
    per_mach: dict[str, list[Any]], regimes: tuple[int, ...]
) -> dict[str, list[Any]]:
    """1-sigma of each per-Mach value (``SIGMA_REL``; the moment terms also carry the
    centre-of-pressure sigma ``SIGMA_CP_CAL`` times the secant slope)."""
    sig: dict[str, list[Any]] = {k: [] for k in per_mach}
    for i, r in enumerate(regimes):
        secant, cm_sec = per_mach["cz_alpha"][i], per_mach["cm_alpha"][i]
        cp_sig = SIGMA_CP_CAL[r]
        for k, values in per_mach.items():
            v = values[i]
            if k in ("cm_alpha", "cn_beta"):
                sig[k].append(
                    [
                        math.hypot(cp_sig * s, SIGMA_REL["cz_alpha"][r] * c)
                        for s, c in zip(secant, cm_sec, strict=True)
                    ]
                )
            else:
                rel = SIGMA_REL[_SIGMA_ALIAS.get(k, k)][r]
                sig[k].append([abs(x) * rel for x in v] if isinstance(v, list) else abs(v) * rel)
    return sig


def table_sigma(aerodynamics: dict[str, Any], name: str) -> np.ndarray:
    """1-sigma of coefficient ``name`` of a predicted table laid out as
    ``Prediction.aerodynamics`` (``mach`` and ``coefficients``), element by element: the
    values of :attr:`Prediction.sigma` (``SIGMA_REL`` of each Mach number's regime times
    |value|; ``cm_alpha``/``cn_beta`` hypot(``SIGMA_CP_CAL`` x the secant slope of the
    same element, the ``cz_alpha`` sigma x the moment)). A campaign's ``mode = "sigma"``
    draw adds z times this to the run's table (docs/campaign.md)."""
    coefficients = aerodynamics["coefficients"]
    value = np.asarray(coefficients[name], dtype=float)
    regimes = [_regime(float(m)) for m in aerodynamics["mach"]]
    expand = (slice(None),) + (None,) * (value.ndim - 1)
    if name in ("cm_alpha", "cn_beta"):
        secant = np.asarray(coefficients["cz_alpha" if name == "cm_alpha" else "cy_beta"])
        cp = np.array([SIGMA_CP_CAL[r] for r in regimes])[expand]
        rel = np.array([SIGMA_REL["cz_alpha"][r] for r in regimes])[expand]
        return np.hypot(cp * secant, rel * value)
    key = _SIGMA_ALIAS.get(name, name)
    if key not in SIGMA_REL:
        raise KeyError(f"{name}: not a coefficient of a predicted table")
    rel = np.array([SIGMA_REL[key][r] for r in regimes])[expand]
    return np.abs(value) * rel


def moment_sigma_parts(aerodynamics: dict[str, Any], name: str) -> tuple[np.ndarray, np.ndarray]:
    """The two parts of the 1-sigma of ``cm_alpha`` (or ``cn_beta``) of a predicted table,
    signed, with ``table_sigma = hypot(normal, cp)``: ``normal = SIGMA_REL["cz_alpha"] x
    sign(secant) x moment`` (the moment of the drawn normal force at the same arm: the
    change of cm when the secant moves by +1 sigma) and ``cp = SIGMA_CP_CAL x secant``
    (the change of cm when the centre of pressure moves 1 sigma aft, cm = secant x arm)."""
    coefficients = aerodynamics["coefficients"]
    value = np.asarray(coefficients[name], dtype=float)
    secant = np.asarray(coefficients["cz_alpha" if name == "cm_alpha" else "cy_beta"])
    regimes = [_regime(float(m)) for m in aerodynamics["mach"]]
    expand = (slice(None),) + (None,) * (value.ndim - 1)
    cp = np.array([SIGMA_CP_CAL[r] for r in regimes])[expand]
    rel = np.array([SIGMA_REL["cz_alpha"][r] for r in regimes])[expand]
    return rel * np.sign(secant) * value, cp * secant


def _shape(values: list[Any], na: int, name: str) -> list[Any]:
    """Per-Mach values -> the table layout: Mach only if na == 1, else [mach][alpha][beta]
    (pitch and axial terms repeated over beta, rate terms over both; side terms vary with
    beta): ``_layout``'s array at full size, as nested lists of the same floats."""
    full = (len(values),) if na == 1 else (len(values), na, na)
    return np.broadcast_to(_layout(values, na, name), full).tolist()


def _layout(values: list[Any], na: int, name: str) -> np.ndarray:
    """Per-Mach values (a float or a list over alpha each) as an array: [mach] (Mach only,
    na == 1), else [mach][alpha] broadcast over beta (pitch terms; rate and roll terms
    also over alpha), [mach][alpha][beta] for the side terms (varying with beta) and the
    axial terms (at index ``_total(i, j)``)."""
    if na == 1:
        return np.array([v[0] if isinstance(v, list) else v for v in values], dtype=float)
    rows = np.array([v if isinstance(v, list) else [v] * na for v in values], dtype=float)
    if name in ("cy_beta", "cn_beta"):
        return np.broadcast_to(rows[:, None, :], (rows.shape[0], na, na))
    if name in ("cx0", "cx0_coast"):
        return rows[:, np.maximum.outer(np.arange(na), np.arange(na))]  # _total(i, j, na)
    return rows[:, :, None]


def coefficient_arrays(tables: Tables) -> dict[str, np.ndarray]:
    """The coefficients of ``tables`` as arrays holding the values of :func:`_shape`'s
    tables (``_layout``, broadcast where a table repeats a value): the same floats, laid
    out without nested lists (a campaign run's packed table, ``geometry_runs``)."""
    na = len(tables.alpha_deg)
    return {name: _layout(values, na, name) for name, values in tables.per_mach.items()}


def _total(i: int, j: int, na: int) -> int:
    """Grid index nearest below the total incidence of (alpha_i, beta_j): the axial table
    uses max(i, j), exact on the axes (alpha or beta zero)."""
    return max(i, j)


def _assemble(
    tab: dict[str, list[Any]],
    mach: tuple[float, ...],
    alpha: tuple[float, ...],
    x_ref: float,
    na: int,
) -> dict[str, Any]:
    coeffs = {k: _shape(v, na, k) for k, v in tab.items()}
    out: dict[str, Any] = {"reference_point_m": x_ref, "mach": list(mach)}
    if na > 1:
        out["alpha_deg"] = list(alpha)
        out["beta_deg"] = list(alpha)
    out["coefficients"] = coeffs
    return out


def predict_static_margin(
    g: VehicleGeometry,
    mach: float,
    cg_station_m: float,
    methods: Methods | None = None,
    reference_diameter_m: float | None = None,
) -> float:
    """Static margin (calibres, positive = stable) at ``mach``: (x_cp - x_cg)/d with both
    measured from the nose tip, at alpha -> 0."""
    _check_grid((mach,), (0.0,))
    d = reference_diameter_m or g.max_diameter_m
    nf = normal_force(g, mach, math.pi * d * d / 4.0, methods or Methods())
    return (nf.x_cp - (g.total_length_m - cg_station_m)) / d


def write_aero_csv(prediction: Prediction, path: str) -> None:
    """The table as the long-format aero CSV that ``[vehicle.aerodynamics] file`` reads
    (``sixdof.io.tables.read_aero_csv``): columns mach, alpha_deg, beta_deg, one per
    coefficient."""
    from sixdof.io.atomic import write_text_atomic

    a = prediction.aerodynamics
    c = a["coefficients"]
    names = list(c)
    mach, alpha, beta = a["mach"], a.get("alpha_deg", [0.0]), a.get("beta_deg", [0.0])
    lines = [",".join(["mach", "alpha_deg", "beta_deg", *names])]
    for i, mc in enumerate(mach):
        for j, al in enumerate(alpha):
            for k, be in enumerate(beta):
                vals = []
                for n in names:
                    v = np.asarray(c[n], dtype=float)
                    vals.append(v[i] if v.ndim == 1 else (v[i, j] if v.ndim == 2 else v[i, j, k]))
                lines.append(",".join(f"{x:.10g}" for x in (mc, al, be, *vals)))
    write_text_atomic(path, "\n".join(lines) + "\n")


#: The slowest speed of sound of the standard atmosphere to 86 km (186.87 K), m/s.
SLOWEST_SOUND_M_S = 274.1


def _number(value: Any) -> float | None:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    return float(value) if ok else None


def _largest(value: Any) -> float:
    """Largest |number| in a number or list of numbers (0 if none)."""
    values = value if isinstance(value, list) else [value]
    return max([abs(v) for v in map(_number, values) if v is not None], default=0.0)


def flight_mach_bound(raw: dict[str, Any]) -> float | None:
    """An upper bound of the Mach number a scenario's vehicle reaches while climbing, or
    None without a motor (or an unreadable one): with no drag and no gravity
    m dv/dt = F, so v <= I / m_burnout (I the total impulse, trapezoidal as the engine
    integrates the curve), plus the launch speed and the largest wind speed given, over
    the slowest speed of sound of the standard atmosphere (:data:`SLOWEST_SOUND_M_S`)."""
    vehicle = raw.get("vehicle", {})
    motor, mass = vehicle.get("motor"), vehicle.get("mass")
    if not isinstance(motor, dict) or not isinstance(mass, dict):
        return None
    t, f = motor.get("time_s"), motor.get("thrust_n")
    m0, mp = _number(mass.get("initial_kg")), _number(mass.get("propellant_kg", 0.0))
    if not isinstance(t, list) or not isinstance(f, list) or m0 is None or mp is None:
        return None
    try:
        impulse = float(np.trapezoid(np.asarray(f, dtype=float), np.asarray(t, dtype=float)))
    except (TypeError, ValueError):
        return None
    impulse *= _number(motor.get("thrust_scale", 1.0)) or 1.0
    if not (m0 > mp >= 0.0) or not math.isfinite(impulse):
        return None
    launch, wind = raw.get("launch", {}), raw.get("wind", {})
    speed = impulse / (m0 - mp)
    if isinstance(launch, dict):
        along = _number(launch.get("speed_m_s", 0.0)) or 0.0
        speed += max(along, _largest(launch.get("velocity_ned_m_s", [])) * math.sqrt(3.0))
    if isinstance(wind, dict):
        north, east = _largest(wind.get("north_m_s")), _largest(wind.get("east_m_s"))
        speed += max(_largest(wind.get("speed_m_s")), math.hypot(north, east))
    return speed / SLOWEST_SOUND_M_S


def design_mach_grid(bound: float | None) -> tuple[float, ...]:
    """:data:`MACH_GRID` up to the first point at or above ``bound`` (the whole grid
    when None or beyond its end): the table covers the flight, not Mach 4.5 for all."""
    if bound is None:
        return MACH_GRID
    top = next((i for i, m in enumerate(MACH_GRID) if m >= bound), len(MACH_GRID) - 1)
    return MACH_GRID[: max(top, 1) + 1]


def prediction_request(raw: dict[str, Any], path: str | Path | None) -> dict[str, Any]:
    """The arguments of :func:`predict` for scenario data ``raw`` (its vehicle's
    geometry taken out, see :func:`lower_geometry`): ``reference_point_m`` (default
    ``mass.cg_initial_m``), ``reference_diameter_m`` and the grid (``aerodynamics.mach``/
    ``alpha_deg``, the Mach grid by default up to ``flight_mach_bound``)."""
    from sixdof.errors import ScenarioError

    vehicle = raw["vehicle"]
    aero, mass = vehicle["aerodynamics"], vehicle.get("mass", {})
    ref = aero.get(
        "reference_point_m", mass.get("cg_initial_m") if isinstance(mass, dict) else None
    )
    key = "vehicle.aerodynamics.reference_point_m"
    if not isinstance(ref, (int, float)) or isinstance(ref, bool):
        raise ScenarioError(
            path,
            key,
            ref,
            "expected a number: the station the predicted moments are about (default "
            "mass.cg_initial_m, which a [vehicle.mass.bates] motor computes only later)",
        )
    from sixdof.config.preflight import MAX_STATION_M

    # the table is built about it before the scenario's check: NaN or 1e308 gave NaN or
    # infinite damping tables (four lines naming derived coefficients)
    if not abs(ref) <= MAX_STATION_M:
        raise ScenarioError(
            path,
            key,
            ref,
            f"expected a station within +-{MAX_STATION_M:g} m (Starship is 121 m long)",
        )
    diameter = vehicle.get("reference_diameter_m")
    grid = {k: tuple(aero[k]) for k in ("mach", "alpha_deg") if isinstance(aero.get(k), list)}
    if "mach" not in grid:
        grid["mach"] = design_mach_grid(flight_mach_bound(raw))
    return {
        "reference_point_m": float(ref),
        "reference_diameter_m": float(diameter) if isinstance(diameter, (int, float)) else None,
        **grid,
    }


def prediction_error(exc: PredictionError, path: str | Path | None) -> Exception:
    """A PredictionError (``KEY = VALUE: expected``) as the scenario's one-line error."""
    from sixdof.errors import ScenarioError

    key, _, rest = str(exc).partition(" = ")
    value, _, expected = rest.partition(": ")
    return ScenarioError(path, f"vehicle.aerodynamics.{key}", value, expected)


def lower_geometry(raw: dict[str, Any], path: str | Path | None) -> None:
    """Scenario inline step: a ``[vehicle.geometry]`` table becomes the predicted
    ``[vehicle.aerodynamics]`` coefficients (in place) when the aerodynamics gives none.
    Moments are about ``aerodynamics.reference_point_m`` (default ``mass.cg_initial_m``),
    on the scenario's ``reference_diameter_m``; ``aerodynamics.mach``/``alpha_deg``
    (optional) choose the grid. Bad input raises one-line ScenarioErrors."""
    from sixdof.design.geometry import validate_geometry
    from sixdof.errors import ScenarioError

    vehicle = raw.get("vehicle")
    if not isinstance(vehicle, dict) or "geometry" not in vehicle:
        return
    geometry = vehicle.pop("geometry")
    aero = vehicle.setdefault("aerodynamics", {})
    if not isinstance(geometry, dict) or not isinstance(aero, dict):
        raise ScenarioError(path, "vehicle.geometry", geometry, "expected a table")
    if aero.get("coefficients"):
        raise ScenarioError(
            path,
            "vehicle.geometry",
            "{...}",
            "[vehicle.aerodynamics] already gives coefficients; remove one of the two",
        )
    g = validate_geometry(geometry, str(path) if path is not None else None)
    try:
        pred = predict(g, **prediction_request(raw, path))
    except PredictionError as exc:
        raise prediction_error(exc, path) from None
    aero.pop("beta_deg", None)
    aero.update(pred.aerodynamics)
