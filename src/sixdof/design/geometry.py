"""Outer geometry of a finned axisymmetric rocket, as strict frozen pydantic models.

Conventions (SI units, as the rest of sixdof):

* the **body stack** (``nose`` then ``body``: tubes and transitions) is listed from the
  nose tip toward the base, each part by its length, so parts cannot overlap or leave
  gaps; its total length is the vehicle length L;
* **placed parts** (fin sets, launch lugs, rail buttons) are located by their
  **station from the base, positive toward the nose** (the sixdof convention of
  ``reference_point_m`` and ``cg_initial_m``): a fin set by the station of its root
  leading edge, a lug by the station of its front end;
* internally the predictors work with x measured aft from the nose tip, x = L - station.

Impossible geometry is refused with one line naming the key (``validate_geometry``).
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from sixdof.config.models import FiniteFloat, NonNegativeFloat, PositiveFloat, StrictModel
from sixdof.design.memo import per_shape, register
from sixdof.errors import FieldProblem

NoseShape = Literal[
    "conical",
    "tangent_ogive",
    "secant_ogive",
    "elliptical",
    "parabolic",
    "power_series",
    "haack",
    "von_karman",
    "lv_haack",
    "tabulated",
]
FinSection = Literal["square", "rounded", "wedge", "double_wedge", "hexagonal", "airfoil"]

#: Samples of a nose profile; 2001 as in examples/generic_122mm/derive_aero.py (its table
#: is reproduced exactly by the library).
PROFILE_SAMPLES = 2001
#: Contours computed, by the shape's values (a campaign predicts many tables of one
#: shape, and each table samples the same contour dozens of times): read-only arrays.
_PROFILES: dict[tuple[object, ...], tuple[np.ndarray, np.ndarray]] = register({})


def _cached(key: tuple[object, ...], compute: object) -> tuple[np.ndarray, np.ndarray]:
    hit = _PROFILES.get(key)
    if hit is None:
        x, r = compute()  # type: ignore[operator]
        x.setflags(write=False)
        r.setflags(write=False)
        if len(_PROFILES) >= 512:
            _PROFILES.pop(next(iter(_PROFILES)))
        hit = _PROFILES[key] = (x, r)
    return hit


class NoseCone(StrictModel):
    """Nose of length ``length_m`` and base diameter ``diameter_m`` (default: the first
    body part's). ``shape_parameter``: secant ogive radius (m, > sqrt(L^2 + R^2)/2,
    default tangent), parabolic K in [0, 1] (default 1), power-series exponent n in
    (0, 1] (default 0.5), Haack C in [0, 2/3] (default 0). A ``tabulated`` nose gives
    ``profile_m``: [x from the tip, radius] points (x from 0 to ``length_m``, radius 0 at
    the tip, linear between points)."""

    shape: NoseShape
    length_m: PositiveFloat
    diameter_m: PositiveFloat | None = None
    shape_parameter: FiniteFloat | None = None
    profile_m: list[tuple[NonNegativeFloat, NonNegativeFloat]] | None = None

    @model_validator(mode="after")
    def _parameter(self) -> NoseCone:
        if (self.shape == "tabulated") != (self.profile_m is not None):
            raise FieldProblem(
                "profile_m", self.profile_m, "give profile_m exactly when shape = 'tabulated'"
            )
        if self.profile_m is not None:
            xs = [x for x, _ in self.profile_m]
            if len(xs) < 2 or any(b <= a for a, b in zip(xs, xs[1:], strict=False)):
                raise FieldProblem("profile_m", self.profile_m, "x must increase, >= 2 points")
            if xs[0] != 0.0 or abs(xs[-1] - self.length_m) > 1e-9 * self.length_m:
                raise FieldProblem(
                    "profile_m", self.profile_m, f"x must run from 0 to length_m = {self.length_m}"
                )
        p = self.shape_parameter
        if p is None:
            return self
        limits = {
            "parabolic": (0.0, 1.0, "a parabolic K in [0, 1]"),
            "power_series": (1e-6, 1.0, "a power-series exponent n in (0, 1]"),
            "haack": (0.0, 2.0 / 3.0, "a Haack C in [0, 2/3]"),
        }
        if self.shape in limits:
            lo, hi, what = limits[self.shape]
            if not lo <= p <= hi:
                raise FieldProblem("shape_parameter", p, f"expected {what}")
        elif self.shape != "secant_ogive":
            raise FieldProblem(
                "shape_parameter", p, f"a {self.shape} nose takes no shape_parameter"
            )
        return self

    def profile(self, radius: float, n: int = PROFILE_SAMPLES) -> tuple[np.ndarray, np.ndarray]:
        """(x from the tip, r) of the nose contour, m (Crowell, "The Descriptive Geometry
        of Nose Cones", 1996); read-only arrays, computed once per shape."""
        table = tuple(map(tuple, self.profile_m)) if self.profile_m else None
        key = ("nose", self.shape, self.length_m, self.shape_parameter, table, radius, n)
        return _cached(key, lambda: self._profile(radius, n))

    def _profile(self, radius: float, n: int) -> tuple[np.ndarray, np.ndarray]:
        length = self.length_m
        x = np.linspace(0.0, length, n)
        u = x / length
        shape, p = self.shape, self.shape_parameter
        if shape in OGIVES and length < radius:  # no ogive arc reaches the tip as r(x)
            x_out, r = NoseCone(shape=shape, length_m=radius, shape_parameter=p)._profile(radius, n)
            return x_out * (length / radius), r  # OpenRocket's rule: the L = R ogive, scaled
        if shape == "tabulated":
            px, pr = zip(*(self.profile_m or []), strict=True)
            r = np.interp(x, px, np.asarray(pr) * radius / pr[-1])
        elif shape == "conical":
            r = radius * u
        elif shape == "tangent_ogive" or (shape == "secant_ogive" and p is None):
            rho = (radius**2 + length**2) / (2.0 * radius)
            r = np.sqrt(np.maximum(rho**2 - (length - x) ** 2, 0.0)) + radius - rho
        elif shape == "secant_ogive":
            assert p is not None
            r = _secant_arc(x, length, radius, p)
        elif shape == "elliptical":
            r = radius * np.sqrt(np.maximum(1.0 - (1.0 - u) ** 2, 0.0))
        elif shape == "parabolic":
            k = 1.0 if p is None else p
            r = radius * (2.0 * u - k * u**2) / (2.0 - k)
        elif shape == "power_series":
            r = radius * u ** (0.5 if p is None else p)
        else:
            c = {"von_karman": 0.0, "lv_haack": 1.0 / 3.0}.get(shape, p or 0.0)
            th = np.arccos(np.clip(1.0 - 2.0 * u, -1.0, 1.0))
            r = (
                radius
                / math.sqrt(math.pi)
                * np.sqrt(np.maximum(th - np.sin(2.0 * th) / 2.0 + c * np.sin(th) ** 3, 0.0))
            )
        return x, np.maximum(r, 0.0)


def _secant_arc(x: np.ndarray, length: float, radius: float, rho: float) -> np.ndarray:
    """r(x) of the arc of radius rho through the tip and (L, R), its centre at
    rho (cos a, sin a), a = atan(R/L) - acos(sqrt(L^2 + R^2)/(2 rho)) <= 0 (Crowell 1996):
    r = yc + sqrt(rho^2 - (xc - x)^2), written as x (2 xc - x) / (sqrt(...) - yc) in units
    of rho, a sum of positive terms, so a large radius (a near-cone) neither cancels nor
    overflows (the direct form lost 1e-4 m at rho = 1e12 m and overflowed at 1e308)."""
    a = math.atan(radius / length) - math.acos(math.hypot(length, radius) / (2.0 * rho))
    u = x / rho
    root = np.sqrt(np.maximum((2.0 * math.sin(0.5 * a) ** 2 + u) * (1.0 + math.cos(a) - u), 0.0))
    den = root - math.sin(a)
    num = x * (2.0 * math.cos(a) - u)
    return np.divide(num, den, out=np.zeros_like(x), where=den > 0.0)


#: The shapes laid as a circular arc from the tip (Crowell 1996).
OGIVES = ("tangent_ogive", "secant_ogive")


def secant_radius_problem(length: float, radius: float, rho: float) -> str | None:
    """Why a secant ogive of arc radius ``rho`` cannot join the tip to (L, R) as a
    contour r(x), or None. The arc's centre must lie on or below the axis (else the tip
    is on its lower branch and the profile folds back): rho >= (L^2 + R^2)/(2 L), with L
    taken as max(L, R) (an ogive shorter than its radius is the L = R one, scaled)."""
    length = max(length, radius)
    least = (length * length + radius * radius) / (2.0 * length)
    if rho >= least:
        return None
    return (
        f"a secant ogive radius must be at least (L^2 + R^2)/(2 L) = {least:.6g} m "
        "(the arc reaching the tip)"
    )


class BodyTube(StrictModel):
    """Cylinder of constant diameter."""

    kind: Literal["tube"] = "tube"
    length_m: PositiveFloat
    diameter_m: PositiveFloat


#: Shapes of a transition: the nose shapes that need no tabulated profile or radius.
TransitionShape = Literal[
    "conical", "tangent_ogive", "elliptical", "parabolic", "power_series", "haack",
    "von_karman", "lv_haack",
]  # fmt: skip


class Transition(StrictModel):
    """Shoulder (aft diameter larger) or boattail (aft diameter smaller). ``shape``
    (default ``conical``) and ``shape_parameter`` as a nose's, laid from the small end
    (the nose's tip) to the large end (its base) on the difference of the radii:
    r = r_small + r_nose(distance from the small end) (OpenRocket's
    Transition.getRadius); a tangent-ogive boattail thus leaves the body tangentially."""

    kind: Literal["transition"] = "transition"
    length_m: PositiveFloat
    fore_diameter_m: PositiveFloat
    aft_diameter_m: PositiveFloat
    shape: TransitionShape = "conical"
    shape_parameter: FiniteFloat | None = None

    @model_validator(mode="after")
    def _shape(self) -> Transition:
        if self.shape != "conical" or self.shape_parameter is not None:
            self._nose()  # the nose's own check of the parameter
        return self

    def _nose(self) -> NoseCone:
        return NoseCone(
            shape=self.shape, length_m=self.length_m, shape_parameter=self.shape_parameter
        )

    def profile(self, n: int = PROFILE_SAMPLES) -> tuple[np.ndarray, np.ndarray]:
        """(x aft of the fore end, r) of the contour, m; read-only arrays, computed once
        per shape."""
        key: tuple[object, ...] = ("transition", self.shape, self.shape_parameter)
        key += (self.length_m, self.fore_diameter_m, self.aft_diameter_m, n)
        return _cached(key, lambda: self._profile(n))

    def _profile(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        r0, r1 = 0.5 * self.fore_diameter_m, 0.5 * self.aft_diameter_m
        if self.shape == "conical":
            x = np.linspace(0.0, self.length_m, n)
            return x, r0 + (r1 - r0) * x / self.length_m
        small, big = min(r0, r1), max(r0, r1)
        xn, rn = self._nose().profile(big - small, n)
        if r1 >= r0:  # shoulder: the small end is the fore end
            return xn, small + rn
        return self.length_m - xn[::-1], small + rn[::-1]

    def volume_m3(self) -> float:
        """pi int r^2 dx (the frustum's pi L (d0^2 + d0 d1 + d1^2)/12 when conical)."""
        d0, d1 = self.fore_diameter_m, self.aft_diameter_m
        if self.shape == "conical":
            return math.pi * self.length_m * (d0 * d0 + d0 * d1 + d1 * d1) / 12.0
        x, r = self.profile()
        return float(np.trapezoid(np.pi * r * r, x))

    def wetted_m2(self) -> float:
        """Lateral area 2 pi int r sqrt(1 + r'^2) dx (the frustum's when conical)."""
        d0, d1 = self.fore_diameter_m, self.aft_diameter_m
        if self.shape == "conical":
            return math.pi * 0.5 * (d0 + d1) * math.hypot(self.length_m, 0.5 * (d1 - d0))
        x, r = self.profile()
        return float(np.trapezoid(2.0 * np.pi * r * np.sqrt(1.0 + np.gradient(r, x) ** 2), x))


BodyPart = Annotated[BodyTube | Transition, Field(discriminator="kind")]


class FinSet(StrictModel):
    """``count`` identical fins equally spaced in roll.

    Planform ``trapezoidal`` (root/tip chord, exposed span from the body surface at the
    root leading edge, leading-edge sweep distance ``sweep_m``), ``elliptical`` (root
    chord, span) or ``free_form`` (``outline_m``: [x aft of the root LE, y out from the
    root] points, from the root LE around to the root TE). Section: ``square``,
    ``rounded`` (edges), ``wedge`` (sharp LE, blunt TE of full thickness),
    ``double_wedge``, ``hexagonal`` (bevels ``le_bevel_fraction``/``te_bevel_fraction``
    of the chord) or ``airfoil``. ``leading_edge_radius_m``: the nose radius of a sharp
    section's leading edge (0: sharp; ``square`` and ``rounded`` edges are the full
    thickness). ``cant_deg`` > 0 drives a positive roll rate."""

    count: Annotated[int, Field(ge=1, le=8)]
    planform: Literal["trapezoidal", "elliptical", "free_form"] = "trapezoidal"
    root_chord_m: PositiveFloat
    tip_chord_m: NonNegativeFloat = 0.0
    span_m: PositiveFloat
    sweep_m: FiniteFloat = 0.0
    outline_m: list[tuple[FiniteFloat, FiniteFloat]] | None = None
    root_le_station_m: FiniteFloat
    thickness_m: PositiveFloat
    section: FinSection = "hexagonal"
    le_bevel_fraction: Annotated[float, Field(gt=0.0, le=1.0)] = 0.25
    te_bevel_fraction: Annotated[float, Field(gt=0.0, le=1.0)] = 0.25
    leading_edge_radius_m: NonNegativeFloat = 0.0
    cant_deg: Annotated[float, Field(ge=-15.0, le=15.0)] = 0.0

    @model_validator(mode="after")
    def _planform(self) -> FinSet:
        if self.planform == "free_form":
            pts = self.outline_m or []
            if len(pts) < 3:
                raise FieldProblem("outline_m", pts, "a free-form fin needs >= 3 outline points")
            if any(y < 0.0 for _, y in pts):
                raise FieldProblem("outline_m", pts, "outline y must be >= 0 (out from the root)")
        elif self.outline_m is not None:
            raise FieldProblem("outline_m", self.outline_m, "only a free_form fin takes an outline")
        if self.planform == "trapezoidal":
            te_tip = self.sweep_m + self.tip_chord_m
            if (
                self.tip_chord_m > self.root_chord_m
                and self.sweep_m < 0
                and te_tip > self.root_chord_m
            ):
                raise FieldProblem(
                    "tip_chord_m",
                    self.tip_chord_m,
                    "the tip chord overhangs the root chord at both ends (negative sweep beyond "
                    "the tip); expected a tip inside one of the root's edges",
                )
        if 2.0 * self.leading_edge_radius_m > self.thickness_m:
            raise FieldProblem(
                "leading_edge_radius_m",
                self.leading_edge_radius_m,
                f"expected at most half the thickness (thickness_m = {self.thickness_m})",
            )
        if self.section in ("hexagonal",) and self.le_bevel_fraction + self.te_bevel_fraction > 1.0:
            raise FieldProblem(
                "te_bevel_fraction", self.te_bevel_fraction, "the two bevels overlap (sum > 1)"
            )
        return self

    def chord_at(self, eta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(leading-edge x aft of the root LE, chord) at fractions ``eta`` of the span, m."""
        eta = np.asarray(eta, dtype=float)
        if self.planform == "trapezoidal":
            le = self.sweep_m * eta
            return le, self.root_chord_m + (self.tip_chord_m - self.root_chord_m) * eta
        if self.planform == "elliptical":
            c = self.root_chord_m * np.sqrt(np.maximum(1.0 - eta**2, 0.0))
            return 0.5 * (self.root_chord_m - c), c
        return _outline_chords(self.outline_m or [], eta * self.span_m)

    @property
    def area_m2(self) -> float:
        """Planform area of one exposed fin."""
        if self.planform == "trapezoidal":
            return 0.5 * (self.root_chord_m + self.tip_chord_m) * self.span_m
        if self.planform == "elliptical":
            return math.pi * self.root_chord_m * self.span_m / 4.0
        eta = np.linspace(0.0, 1.0, 801)
        return float(np.trapezoid(self.chord_at(eta)[1], eta) * self.span_m)

    @property
    def mac_m(self) -> float:
        """Mean aerodynamic chord, int c^2 dy / int c dy."""
        if self.planform == "trapezoidal":
            cr, ct = self.root_chord_m, self.tip_chord_m
            return (2.0 / 3.0) * (cr + ct - cr * ct / (cr + ct))
        eta = np.linspace(0.0, 1.0, 801)
        c = self.chord_at(eta)[1]
        return float(np.trapezoid(c * c, eta) / np.trapezoid(c, eta))

    @property
    def aspect_ratio(self) -> float:
        """Aspect ratio of two fins joined at the root, 2 s^2 / A_fin (Barrowman 1967)."""
        return 2.0 * self.span_m**2 / self.area_m2

    @property
    def midchord_sweep_rad(self) -> float:
        """Sweep of the mid-chord line, Gamma_c (Barrowman 1967), root to tip."""
        le, c = self.chord_at(np.array([0.0, 1.0]))
        dx = (le[1] + 0.5 * c[1]) - (le[0] + 0.5 * c[0])
        return math.atan2(dx, self.span_m)


def _outline_chords(pts: list[tuple[float, float]], y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(LE x, chord) of a closed outline at spanwise positions y (min and max x of the
    outline's crossings of each y)."""
    closed = [*pts, pts[0]]
    le = np.full(y.shape, np.inf)
    te = np.full(y.shape, -np.inf)
    for (x0, y0), (x1, y1) in zip(closed, closed[1:], strict=False):
        lo, hi = min(y0, y1), max(y0, y1)
        inside = (y >= lo) & (y <= hi)
        if not inside.any():
            continue
        t = (y[inside] - y0) / (y1 - y0) if y1 != y0 else np.zeros(int(inside.sum()))
        x = x0 + t * (x1 - x0)
        le[inside] = np.minimum(le[inside], x)
        te[inside] = np.maximum(te[inside], x)
    ok = np.isfinite(le)
    return np.where(ok, le, 0.0), np.where(ok, np.maximum(te - le, 0.0), 0.0)


class Protuberance(StrictModel):
    """Launch lug (a tube along the body) or rail button, ``count`` of them, front end at
    ``station_m`` from the base; ``height_m`` above the body surface."""

    kind: Literal["launch_lug", "rail_button"]
    count: Annotated[int, Field(ge=1, le=16)] = 1
    length_m: PositiveFloat
    height_m: PositiveFloat
    station_m: FiniteFloat


class VehicleGeometry(StrictModel):
    """Whole outer geometry. ``length_m`` (optional) is checked against the body stack.
    ``nozzle_exit_diameter_m``: the jet fills that part of the base while the motor
    burns. ``roughness_m``: equivalent sand roughness of the surface. ``excrescence_factor``:
    extra drag of joints and small protuberances as a fraction of the friction drag.
    ``reynolds_altitude_m``: ISA altitude at which Reynolds numbers are evaluated, or
    ``reynolds_per_m`` a fixed unit Reynolds number (a wind tunnel's)."""

    nose: NoseCone
    body: list[BodyPart] = Field(default_factory=list)
    fins: list[FinSet] = Field(default_factory=list)
    protuberances: list[Protuberance] = Field(default_factory=list)
    length_m: PositiveFloat | None = None
    nozzle_exit_diameter_m: NonNegativeFloat = 0.0
    roughness_m: PositiveFloat = 20e-6
    excrescence_factor: NonNegativeFloat = 0.0
    reynolds_altitude_m: Annotated[float, Field(ge=-500.0, le=11000.0)] = 0.0
    reynolds_per_m: PositiveFloat | None = None

    @model_validator(mode="after")
    def _consistent(self) -> VehicleGeometry:
        _check_stack(self)
        n = self.nose
        if n.shape == "secant_ogive" and n.shape_parameter is not None:
            why = secant_radius_problem(n.length_m, 0.5 * self.nose_diameter_m, n.shape_parameter)
            if why:
                raise FieldProblem("nose.shape_parameter", n.shape_parameter, why)
        total = self.total_length_m
        if self.length_m is not None and abs(self.length_m - total) > 1e-9 * total:
            if self.nose.length_m >= self.length_m:
                raise FieldProblem(
                    "nose.length_m",
                    self.nose.length_m,
                    f"the nose is longer than the body (length_m = {self.length_m})",
                )
            raise FieldProblem(
                "length_m", self.length_m, f"the body stack adds up to {total:.6g} m"
            )
        if self.nozzle_exit_diameter_m > self.base_diameter_m:
            raise FieldProblem(
                "nozzle_exit_diameter_m",
                self.nozzle_exit_diameter_m,
                f"wider than the base ({self.base_diameter_m} m)",
            )
        _check_fins(self)
        for i, p in enumerate(self.protuberances):
            if not p.length_m <= p.station_m <= total - self.nose.length_m:
                raise FieldProblem(
                    f"protuberances[{i}].station_m",
                    p.station_m,
                    f"expected the part on the body behind the nose, "
                    f"{p.length_m:g} to {total - self.nose.length_m:.6g} m from the base",
                )
        return self

    # -------------------------------------------------------------- derived shape
    @property
    def nose_diameter_m(self) -> float:
        if self.nose.diameter_m is not None:
            return self.nose.diameter_m
        if self.body:
            first = self.body[0]
            return first.diameter_m if isinstance(first, BodyTube) else first.fore_diameter_m
        raise FieldProblem("nose.diameter_m", None, "give the nose diameter (no body parts)")

    @property
    def total_length_m(self) -> float:
        """Nose and body parts, m, summed in the order of ``sections`` (so the last part
        ends exactly here: nose + sum(parts) can be an ulp short of it, and the body's
        radius read 0 at its own end)."""
        x = self.nose.length_m
        for p in self.body:
            x += p.length_m
        return x

    @property
    def base_diameter_m(self) -> float:
        if not self.body:
            return self.nose_diameter_m
        last = self.body[-1]
        return last.diameter_m if isinstance(last, BodyTube) else last.aft_diameter_m

    @property
    def max_diameter_m(self) -> float:
        ds = [self.nose_diameter_m]
        for p in self.body:
            ds += (
                [p.diameter_m] if isinstance(p, BodyTube) else [p.fore_diameter_m, p.aft_diameter_m]
            )
        return max(ds)

    def sections(self) -> list[tuple[float, float, float, float]]:
        """Body parts behind the nose as (x_fore, x_aft, d_fore, d_aft) from the tip, m."""
        out, x = [], self.nose.length_m
        for p in self.body:
            d0, d1 = (
                (p.diameter_m, p.diameter_m)
                if isinstance(p, BodyTube)
                else (p.fore_diameter_m, p.aft_diameter_m)
            )
            out.append((x, x + p.length_m, d0, d1))
            x += p.length_m
        return out

    def radius_at(self, x: np.ndarray | float) -> np.ndarray:
        """Body radius at x aft of the nose tip (m); 0 outside the body. Remembered per
        shape and stations (a table asks at every Mach number); the caller's own copy."""
        return _radius_at(self, np.atleast_1d(np.asarray(x, dtype=float))).copy()


@per_shape
def _radius_at(g: VehicleGeometry, xa: np.ndarray) -> np.ndarray:
    xn, rn = g.nose.profile(0.5 * g.nose_diameter_m)
    r = np.where(xa <= g.nose.length_m, np.interp(xa, xn, rn), 0.0)
    for p, (x0, x1, d0, d1) in zip(g.body, g.sections(), strict=True):
        inside = (xa > x0) & (xa <= x1)
        if isinstance(p, Transition) and p.shape != "conical":
            xp, rp = p.profile()
            r = np.where(inside, np.interp(xa - x0, xp, rp), r)
            continue
        r = np.where(inside, 0.5 * (d0 + (d1 - d0) * (xa - x0) / (x1 - x0)), r)
    return np.where((xa < 0.0) | (xa > g.total_length_m), 0.0, r)


def _sizes(g: VehicleGeometry) -> list[tuple[str, float]]:
    """(key, value) of every length, diameter and station of the geometry, m."""
    parts: list[tuple[str, StrictModel]] = [("nose", g.nose)]
    parts += [(f"body[{i}]", p) for i, p in enumerate(g.body)]
    parts += [(f"fins[{i}]", f) for i, f in enumerate(g.fins)]
    parts += [(f"protuberances[{i}]", p) for i, p in enumerate(g.protuberances)]
    top = {"length_m": g.length_m, "nozzle_exit_diameter_m": g.nozzle_exit_diameter_m}
    out = [(k, v) for k, v in (top | {"roughness_m": g.roughness_m}).items() if v is not None]
    for name, part in parts:
        for key, value in part:
            if key.endswith("_m") and isinstance(value, float):
                out.append((f"{name}.{key}", value))
            elif key in ("profile_m", "outline_m") and value:
                out += [(f"{name}.{key}", v) for point in value for v in point]
    return out


def _check_sizes(g: VehicleGeometry) -> None:
    """Every size within what a rocket has (``config.preflight``: diameters to 15 m,
    lengths and stations to 200 m); beyond them, most often a unit slip, the methods'
    arithmetic overflows (a span of 1e308 m raised OverflowError, a traceback). Checked
    on the files' way in (:func:`validate_geometry`); a model built in Python may be in
    any unit (the coefficients do not depend on it)."""
    from sixdof.config.preflight import MAX_DIAMETER_M, MAX_STATION_M

    for key, value in _sizes(g):
        bound, why = (
            (MAX_DIAMETER_M, "Saturn V is 10.1 m; is it in millimetres?")
            if key.endswith("diameter_m")
            else (MAX_STATION_M, "Starship is 121 m long; is it in millimetres?")
        )
        if abs(value) > bound:
            raise FieldProblem(key, value, f"expected at most {bound:g} m ({why})")
    if g.total_length_m > MAX_STATION_M:
        raise FieldProblem(
            "nose.length_m",
            g.nose.length_m,
            f"the body stack adds up to {g.total_length_m:.6g} m; expected at most "
            f"{MAX_STATION_M:g} m (Starship is 121 m long)",
        )


def _check_stack(g: VehicleGeometry) -> None:
    """Neighbouring parts must meet at the same diameter."""
    d_prev, key = g.nose_diameter_m, "nose.diameter_m"
    for i, p in enumerate(g.body):
        d_fore = p.diameter_m if isinstance(p, BodyTube) else p.fore_diameter_m
        if abs(d_fore - d_prev) > 1e-9 * d_prev:
            name = "diameter_m" if isinstance(p, BodyTube) else "fore_diameter_m"
            raise FieldProblem(
                f"body[{i}].{name}",
                d_fore,
                f"does not meet the part ahead ({key} = {d_prev:g}); expected {d_prev:g} "
                "or a transition between them",
            )
        d_prev = p.diameter_m if isinstance(p, BodyTube) else p.aft_diameter_m
        key = f"body[{i}]"


def _check_fins(g: VehicleGeometry) -> None:
    """Fin roots on the body behind the nose; fin sets do not overlap."""
    total = g.total_length_m
    spans: list[tuple[float, float]] = []
    for i, f in enumerate(g.fins):
        front, back = f.root_le_station_m, f.root_le_station_m - f.root_chord_m
        if front > total - g.nose.length_m + 1e-12:
            raise FieldProblem(
                f"fins[{i}].root_le_station_m",
                front,
                f"the fin root reaches onto the nose; expected <= {total - g.nose.length_m:.6g} m "
                "from the base",
            )
        if back < -1e-12:
            raise FieldProblem(
                f"fins[{i}].root_le_station_m",
                front,
                f"the root chord ({f.root_chord_m} m) runs past the base; expected >= "
                f"{f.root_chord_m:g} m",
            )
        _check_fin_roots(g, i, f)
        for j, (a, b) in enumerate(spans):
            if back < a and front > b:
                raise FieldProblem(
                    f"fins[{i}].root_le_station_m",
                    front,
                    f"overlaps fins[{j}] (stations {b:g} to {a:g} m)",
                )
        spans.append((front, back))


def _check_fin_roots(g: VehicleGeometry, i: int, f: FinSet) -> None:
    """The fins' root sections side by side fit around the body: count x thickness
    below the circumference 2 pi r at the narrowest point of the root chord (a fin
    thicker than that overlaps its neighbours: no such rocket)."""
    x_le = g.total_length_m - f.root_le_station_m
    # the root's ends, a hair inside: a root ending at the base would read the radius
    # beyond it (0) by an ulp of the stations
    ends = x_le + f.root_chord_m * np.array([1e-9, 1.0 - 1e-9])
    r = float(np.min(g.radius_at(ends)))
    if f.count * f.thickness_m >= 2.0 * math.pi * r:
        raise FieldProblem(
            f"fins[{i}].thickness_m",
            f.thickness_m,
            f"{f.count} fin roots of that thickness do not fit around the body "
            f"(circumference {2.0 * math.pi * r:.6g} m at the root); expected less than "
            f"{2.0 * math.pi * r / f.count:.6g} m",
        )


def validate_geometry(
    raw: dict, path: str | None = None, key: str = "vehicle.geometry"
) -> VehicleGeometry:
    """A VehicleGeometry from nested dicts; bad input raises ScenarioErrors whose lines
    read ``FILE: vehicle.geometry.KEY = VALUE: expected``."""
    from sixdof.config.load import validate_model
    from sixdof.errors import ScenarioError, ScenarioErrors

    try:
        g = validate_model(VehicleGeometry, raw, path)
        _check_sizes(g)  # here, not in the model: the verification cases are in inches
    except ScenarioErrors as exc:
        errors = [
            ScenarioError(path, f"{key}.{e.key}" if e.key else key, e.value, e.expected)
            for e in exc.errors
        ]
        raise ScenarioErrors(errors) from None
    except FieldProblem as exc:
        raise ScenarioErrors(
            [ScenarioError(path, f"{key}.{exc.key}", exc.value, exc.expected)]
        ) from None
    return g
