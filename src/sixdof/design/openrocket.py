"""OpenRocket ``.ork`` designs -> sixdof geometry, airframe mass properties and the
motor reference (docs/openrocket.md).

An ``.ork`` is a zip archive holding ``rocket.ork`` (XML), or that XML bare. Read:

* the **body stack** of every stage, in order: nose cone (shape and shape parameter),
  body tubes, transitions with their shape (a secant-ogive transition is flown as a
  cone, with a note); ``auto`` radii resolved from the neighbouring parts as OpenRocket does;
* on the stack parts: trapezoidal, elliptical and free-form **fin sets** (count, cant,
  thickness, cross-section; tabs and fillets count in the mass only), launch lugs and
  rail buttons;
* **internal** parts as masses: inner tubes, tube couplers, centering rings, bulkheads,
  engine blocks, mass components, parachutes, streamers, shock cords;
* mass and CG **overrides** (``overridemass``, ``overridecg``, with or without the
  subcomponents);
* the **motor mounts** and the motor of each configuration (maker, designation, delay,
  size, overhang), the launch conditions of the simulations and OpenRocket's own results.

Positions are OpenRocket's: x aft of the nose tip, m. Anything else (pods, parallel
boosters, tube fins, clusters, flipped noses) is refused, naming it.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sixdof.design import openrocket_mass as om
from sixdof.design.openrocket_mass import MassItem
from sixdof.errors import ScenarioError

ORK_FILE = "an OpenRocket .ork design (a zip archive holding rocket.ork, or its XML)"
STACK = ("nosecone", "bodytube", "transition")
FINSETS = ("trapezoidfinset", "ellipticalfinset", "freeformfinset")
INTERNAL = (
    "innertube", "tubecoupler", "centeringring", "bulkhead", "engineblock",
    "masscomponent", "parachute", "streamer", "shockcord",
)  # fmt: skip
EXTERNAL = ("launchlug", "railbutton")
#: OpenRocket nose/transition shape -> sixdof NoseCone.shape.
NOSE_SHAPES = {
    "conical": "conical", "ogive": "tangent_ogive", "ellipsoid": "elliptical",
    "power": "power_series", "parabolic": "parabolic", "haack": "haack",
}  # fmt: skip
#: OpenRocket surface finish -> equivalent sand roughness, m (ExternalComponent.Finish).
FINISH_ROUGHNESS = {
    "rough": 500e-6, "unfinished": 150e-6, "normal": 60e-6, "regular": 60e-6,
    "smooth": 20e-6, "finishpolished": 2e-6, "polished": 2e-6, "mirror": 0.5e-6,
}  # fmt: skip
FIN_SECTIONS = {"square": "square", "rounded": "rounded", "airfoil": "airfoil"}


@dataclass
class StackPart:
    """One body-stack part: ``kind`` nosecone/bodytube/transition, fore end ``x0`` and
    ``length``, fore and aft radii (m), nose shape and parameter."""

    kind: str
    name: str
    where: str
    stage: int
    x0: float
    length: float
    r_fore: float
    r_aft: float
    shape: str = "conical"
    shape_parameter: float | None = None
    finish: str = "normal"


@dataclass
class FinData:
    """A fin set on the stack: planform outline (x aft of the root LE, y out), root LE x."""

    name: str
    stage: int
    count: int
    planform: str
    root_chord: float
    tip_chord: float
    span: float
    sweep: float
    outline: list[tuple[float, float]]
    x_le: float
    thickness: float
    section: str
    cant_deg: float


@dataclass
class Protrusion:
    kind: str
    name: str
    stage: int
    count: int
    length: float
    height: float
    x_front: float


@dataclass
class MotorRef:
    """The motor a configuration puts in a mount: aft end ``x_aft`` aft of the nose tip."""

    config_id: str
    manufacturer: str
    designation: str
    delay: str
    diameter_m: float
    length_m: float
    x_aft: float
    stage: int
    mount: str


@dataclass
class Design:
    path: Path
    name: str
    stage_names: list[str]
    parts: list[StackPart] = field(default_factory=list)
    fins: list[FinData] = field(default_factory=list)
    protrusions: list[Protrusion] = field(default_factory=list)
    masses: dict[int, list[MassItem]] = field(default_factory=dict)
    motors: list[MotorRef] = field(default_factory=list)
    configs: list[dict[str, Any]] = field(default_factory=list)
    simulations: list[dict[str, Any]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def length_m(self) -> float:
        return self.parts[-1].x0 + self.parts[-1].length


# ----------------------------------------------------------------------- reading
def load_xml(path: str | Path) -> ET.Element:
    """The ``<openrocket>`` element of a zipped or bare ``.ork``; one-line errors."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ScenarioError(
            path, None, None, f"cannot read ({exc.strerror}); expected {ORK_FILE}"
        ) from None
    if data.startswith(b"PK\x03\x04") and not zipfile.is_zipfile(path):
        raise ScenarioError(
            path,
            None,
            None,
            f"a damaged or truncated zip archive (no central directory); expected {ORK_FILE}",
        )
    if zipfile.is_zipfile(path):
        with zipfile.ZipFile(path) as z:
            names = [n for n in z.namelist() if n.lower().endswith((".ork", ".xml"))]
            if not names:
                raise ScenarioError(
                    path,
                    "rocket.ork",
                    None,
                    f"the archive holds no rocket.ork; expected {ORK_FILE}",
                )
            member = "rocket.ork" if "rocket.ork" in names else names[0]
            try:
                data = z.read(member)
            except (zipfile.BadZipFile, zlib.error, EOFError, OSError) as exc:
                why = f"the archive's {member} is damaged ({exc}); expected {ORK_FILE}"
                raise ScenarioError(path, None, None, why) from None
    try:
        root = ET.fromstring(data)
    except ET.ParseError as exc:
        raise ScenarioError(
            path, None, None, f"neither a zip archive nor XML ({exc}); expected {ORK_FILE}"
        ) from None
    if root.tag != "openrocket":
        raise ScenarioError(
            path, root.tag, None, "the XML root is not <openrocket>; expected " + ORK_FILE
        )
    return root


class _Reader:
    def __init__(self, path: Path):
        self.path = path

    def fail(self, where: str, value: Any, expected: str) -> ScenarioError:
        return ScenarioError(self.path, where, value, expected)

    def num(
        self,
        el: ET.Element,
        tag: str,
        where: str,
        default: float | None = None,
        positive: bool = False,
    ) -> float:
        """A number element (``auto X`` reads X); refused negative (zero if ``positive``)."""
        text = el.findtext(tag)
        if text is None:
            if default is None:
                raise self.fail(f"{where}/{tag}", None, "required element is missing")
            return default
        raw = text.strip().removeprefix("auto").strip()
        if not raw and text.strip() == "auto":
            return math.nan  # an automatic value with none stored: resolved by the caller
        try:
            value = float(raw)
        except ValueError:
            raise self.fail(f"{where}/{tag}", text, "expected a number") from None
        if not math.isfinite(value) or value < 0 or (positive and value == 0):
            raise self.fail(
                f"{where}/{tag}",
                text,
                "expected a finite number " + ("> 0" if positive else ">= 0"),
            )
        _check_size(self, f"{where}/{tag}", text, value, _SIZE_BOUNDS.get(tag, "length"))
        return value

    def signed(self, el: ET.Element, tag: str, where: str, default: float = 0.0) -> float:
        text = el.findtext(tag)
        if text is None:
            return default
        try:
            value = float(text)
        except ValueError:
            raise self.fail(f"{where}/{tag}", text, "expected a number") from None
        if not math.isfinite(value):
            raise self.fail(f"{where}/{tag}", text, "expected a finite number")
        _check_size(self, f"{where}/{tag}", text, value, "length")
        return value

    def auto(self, el: ET.Element, tag: str) -> bool:
        return (el.findtext(tag) or "").strip().startswith("auto")

    def density(self, el: ET.Element, where: str, tag: str = "material") -> float:
        m = el.find(tag)
        if m is None:
            return 0.0
        try:
            d = float(m.get("density", "0"))
        except ValueError:
            raise self.fail(
                f"{where}/{tag}.density", m.get("density"), "expected a number"
            ) from None
        if not math.isfinite(d) or d < 0:
            raise self.fail(f"{where}/{tag}.density", d, "expected a finite density >= 0")
        _check_size(self, f"{where}/{tag}.density", m.get("density"), d, "density")
        return d


#: The kind of bound of a number element by tag (others are lengths, stations, angles).
_SIZE_BOUNDS = {"mass": "mass", "overridemass": "mass"}
_SIZE_BOUNDS |= dict.fromkeys(("fincount", "instancecount", "linecount"), "count")


def _check_size(r: _Reader, key: str, text: Any, value: float, kind: str) -> None:
    """Refuse a value beyond what any rocket has (``config.preflight``'s bounds; counts to
    1000): the mass roll-up overflowed on a length of 1e308 (OverflowError, a traceback)
    or wrote NaN into the scenario."""
    from sixdof.config import preflight as pf

    bound, why = {
        "length": pf.STATION_BOUND,
        "mass": pf.MASS_BOUND,
        "density": (pf.MAX_MATERIAL_DENSITY_KG_M3, "(osmium is 22590 kg/m^3)"),
        "count": (1000.0, ""),
    }[kind]
    if abs(value) > bound:
        raise r.fail(key, text, f"expected at most {bound:g} {why}".rstrip())


def read_ork(path: str | Path) -> Design:
    """Read a design (see the module docstring); every problem is one ScenarioError line
    ``FILE: element/path = VALUE: expected``."""
    path = Path(path)
    root = load_xml(path)
    rocket = root.find("rocket")
    if rocket is None:
        raise ScenarioError(path, "openrocket/rocket", None, "missing <rocket> element")
    r = _Reader(path)
    stages = [(c.tag, c) for c in rocket.findall("subcomponents/*")]
    for i, (tag, el) in enumerate(stages):
        if tag != "stage":
            raise r.fail(
                f"rocket/subcomponents/{tag}[{i}]",
                el.findtext("name"),
                "only <stage> is supported here",
            )
    if not stages:
        raise r.fail("rocket/subcomponents/stage", None, "the design has no stage")
    design = Design(
        path,
        rocket.findtext("name") or path.stem,
        [s.findtext("name") or f"stage {i}" for i, (_, s) in enumerate(stages)],
    )
    design.configs = [
        {
            "id": c.get("configid", ""),
            "default": c.get("default") == "true",
            "name": c.findtext("name") or "",
        }
        for c in rocket.findall("motorconfiguration")
    ]
    _read_stack(r, design, [s for _, s in stages])
    for si, (_, stage) in enumerate(stages):  # stage-level overrides act on the whole stage
        where = f"rocket/stage[{si}]'{design.stage_names[si]}'"
        design.masses[si] = _overrides(
            r, stage, where, 0.0, [], design.masses.get(si, []), stage=True
        )
    design.simulations = _simulations(root)
    return design


def _read_stack(r: _Reader, d: Design, stages: list[ET.Element]) -> None:
    """Stack parts of every stage in order, then their attached parts."""
    elements: list[tuple[ET.Element, str, int]] = []
    for si, stage in enumerate(stages):
        sname = d.stage_names[si]
        for j, c in enumerate(stage.findall("subcomponents/*")):
            where = f"rocket/stage[{si}]'{sname}'/{c.tag}[{j}]'{c.findtext('name') or ''}'"
            if c.tag not in STACK:
                raise r.fail(
                    where,
                    c.tag,
                    f"{c.tag} (stage '{sname}') is not supported; expected one of "
                    + ", ".join(STACK),
                )
            elements.append((c, where, si))
    if not elements or elements[0][0].tag != "nosecone":
        raise r.fail("rocket/stage[0]/nosecone", None, "the stack must start with a nose cone")
    x = 0.0
    for k, (c, where, si) in enumerate(elements):
        if c.tag == "nosecone" and k > 0:
            raise r.fail(where, c.tag, "a nose cone only at the front of the stack is supported")
        if (c.findtext("isflipped") or "false").strip() == "true":
            raise r.fail(
                f"{where}/isflipped", "true", "a flipped nose cone (tail cone) is not supported"
            )
        length = r.num(c, "length", where, positive=True)
        if c.tag == "bodytube":
            rad = r.num(c, "radius", where, positive=True)
            part = StackPart("bodytube", c.findtext("name") or "", where, si, x, length, rad, rad)
        else:
            fore = 0.0 if c.tag == "nosecone" else r.num(c, "foreradius", where)
            aft = r.num(c, "aftradius", where)
            shape = (c.findtext("shape") or "conical").strip()
            if shape not in NOSE_SHAPES:
                raise r.fail(
                    f"{where}/shape",
                    shape,
                    f"unknown shape; expected one of {', '.join(NOSE_SHAPES)}",
                )
            param = r.signed(c, "shapeparameter", where, default=float("nan"))
            part = StackPart(
                c.tag,
                c.findtext("name") or "",
                where,
                si,
                x,
                length,
                fore,
                aft,
                shape,
                None if math.isnan(param) else param,
            )
        part.finish = (c.findtext("finish") or "normal").strip().lower()
        d.parts.append(part)
        x += length
    _resolve_auto(r, d, [e for e, _, _ in elements])
    for (c, _, si), part in zip(elements, d.parts, strict=True):
        items = _stack_masses(r, d, c, part)
        d.masses.setdefault(si, []).extend(items)


def _resolve_auto(r: _Reader, d: Design, els: list[ET.Element]) -> None:
    """``auto`` radii: a tube takes the part ahead's aft radius, else the part behind's
    fore radius; a transition's fore end the part ahead, its aft end the part behind;
    a nose the part behind. Auto tubes pass the search on."""
    parts = d.parts
    auto_fore = [r.auto(e, "radius" if e.tag == "bodytube" else "foreradius") for e in els]
    auto_aft = [r.auto(e, "radius" if e.tag == "bodytube" else "aftradius") for e in els]

    def back(i: int) -> float | None:
        for j in range(i - 1, -1, -1):
            if not auto_aft[j]:
                return parts[j].r_aft
            if parts[j].kind != "bodytube":
                return None
        return None

    def ahead(i: int) -> float | None:
        for j in range(i + 1, len(parts)):
            if not auto_fore[j]:
                return parts[j].r_fore
            if parts[j].kind != "bodytube":
                return None
        return None

    resolved = []
    for i, p in enumerate(parts):
        fore, aft = p.r_fore, p.r_aft
        if p.kind == "bodytube" and auto_fore[i]:
            fore = aft = next((v for v in (back(i), ahead(i)) if v is not None), fore)
        else:
            if auto_fore[i] and p.kind == "transition":
                fore = _first(back(i), fore)
            if auto_aft[i]:
                aft = _first(ahead(i), aft)
        resolved.append((fore, aft))
    for p, (fore, aft) in zip(parts, resolved, strict=True):
        p.r_fore, p.r_aft = fore, aft
        if not p.r_aft > 0 or (p.kind != "nosecone" and not p.r_fore > 0):
            raise r.fail(f"{p.where}/aftradius", p.r_aft, "expected a radius > 0")


def _first(value: float | None, fallback: float) -> float:
    return fallback if value is None else value


def nose_profile(part: StackPart, n: int = om.DIVISIONS + 1) -> tuple[Any, Any]:
    """(x from the tip, r) of a nose or transition, through the sixdof NoseCone shapes."""
    import numpy as np

    from sixdof.design.geometry import NoseCone, Transition

    if part.kind == "transition":
        return Transition.model_validate(
            {"length_m": part.length, "fore_diameter_m": 2 * part.r_fore,
             "aft_diameter_m": 2 * part.r_aft, **transition_shape(part)}
        ).profile(n)  # fmt: skip
    if part.shape == "conical":
        x = np.linspace(0.0, part.length, n)
        return x, part.r_fore + (part.r_aft - part.r_fore) * x / part.length
    return NoseCone.model_validate(nose_model(part)).profile(part.r_aft, n)


def transition_shape(part: StackPart) -> dict[str, Any]:
    """``shape`` (and ``shape_parameter``) of a transition as the nose's mapping gives
    them; a secant ogive (OpenRocket ogive parameter 0.001 < p < 0.999), which a sixdof
    transition does not take, is a cone (``_stack_masses`` notes it)."""
    nose = nose_model(part)
    if nose["shape"] == "secant_ogive":
        return {"shape": "conical"}
    return {k: nose[k] for k in ("shape", "shape_parameter") if k in nose}


def nose_model(part: StackPart) -> dict[str, Any]:
    """The ``[vehicle.geometry.nose]`` table of a nose cone: OpenRocket's ogive parameter
    p (1 tangent, 0 cone) becomes a secant ogive radius
    rho = sqrt((L^2 + R^2)((2 - p)^2 L^2 + p^2 R^2) / (4 p^2 R^2))
    (OpenRocket Transition.Shape.OGIVE), L no less than R (a shorter ogive is the L = R
    one scaled in x, as OpenRocket and ``NoseCone.profile`` lay it)."""
    shape, p = NOSE_SHAPES[part.shape], part.shape_parameter
    out: dict[str, Any] = {"shape": shape, "length_m": part.length, "diameter_m": 2 * part.r_aft}
    length, radius = max(part.length, part.r_aft), part.r_aft
    if shape == "tangent_ogive" and p is not None and p < 0.999:
        if p < 0.001:
            out["shape"] = "conical"
        else:
            rho = math.sqrt(
                (length**2 + radius**2)
                * (((2 - p) * length) ** 2 + (p * radius) ** 2)
                / (4 * (p * radius) ** 2)
            )
            out.update(shape="secant_ogive", shape_parameter=rho)
    elif shape in ("power_series", "parabolic", "haack") and p is not None:
        out["shape_parameter"] = p
    return out


def _stack_masses(r: _Reader, d: Design, c: ET.Element, part: StackPart) -> list[MassItem]:
    """The stack part's own shell (plus shoulders) and everything attached to it."""
    where, name = part.where, part.name
    rho = r.density(c, where)
    thick = r.num(c, "thickness", where, default=0.0)
    filled = (c.findtext("filled") or "false").strip() == "true"
    if part.kind == "bodytube":
        inner = 0.0 if filled else part.r_aft - thick
        own = [om.tube(name, "bodytube", rho, part.r_aft, inner, part.length, part.x0)]
        inner_radius = inner
    else:
        as_cone = transition_shape(part)["shape"] == "conical" and part.shape != "conical"
        if part.kind == "transition" and as_cone:
            d.notes.append(
                f"{where}: a {part.shape} transition with shape parameter "
                f"{part.shape_parameter} (a secant ogive) is flown and weighed as a cone"
            )
        xs, rs = nose_profile(part)
        own = [om.shell(name, part.kind, rho, xs, rs, thick, filled, part.x0)]
        for end in ("fore", "aft"):
            own += _shoulder(r, c, where, name, rho, end, part)
        inner_radius = part.r_aft - thick
    mount = c.find("motormount")
    if mount is not None:  # a body tube can be the motor mount itself
        d.motors += _motors(r, c, mount, where, part.x0 + part.length, part.stage)
    ctx = _Ctx(part.x0, part.length, inner_radius, part.r_aft, part.stage)
    sub = _children(r, d, c, where, ctx, on_stack=part)
    return _overrides(r, c, where, part.x0, own, sub)


def _shoulder(
    r: _Reader, c: ET.Element, where: str, name: str, rho: float, end: str, part: StackPart
) -> list[MassItem]:
    """A nose or transition shoulder: a tube behind (aft) or ahead of (fore) the part, with
    an end cap when ``...shouldercapped`` (OpenRocket Transition.getComponentVolume)."""
    length = r.num(c, f"{end}shoulderlength", where, default=0.0)
    radius = r.num(c, f"{end}shoulderradius", where, default=0.0)
    thick = r.num(c, f"{end}shoulderthickness", where, default=0.0)
    if length <= 0 or radius <= 0:
        return []
    x0 = part.x0 + part.length if end == "aft" else part.x0 - length
    items = [om.tube(f"{name} {end} shoulder", "shoulder", rho, radius, radius - thick, length, x0)]
    if (c.findtext(f"{end}shouldercapped") or "false").strip() == "true":
        xc = x0 + length - thick if end == "aft" else x0
        items.append(
            om.tube(f"{name} {end} shoulder cap", "shoulder", rho, radius - thick, 0.0, thick, xc)
        )
    return items


@dataclass
class _Ctx:
    """Parent of attached parts: fore end, length, inner and outer radius, stage."""

    x0: float
    length: float
    r_in: float
    r_out: float
    stage: int


def _position(r: _Reader, c: ET.Element, where: str, ctx: _Ctx, length: float) -> float:
    """x of the part's fore end from its ``axialoffset`` (top, middle, bottom, absolute)."""
    pos = c.find("axialoffset")
    if pos is None:
        pos = c.find("position")
    if pos is None:
        return ctx.x0
    method = pos.get("method") or pos.get("type") or "top"
    off = r.signed(c, pos.tag, where)
    base = {
        "top": ctx.x0,
        "middle": ctx.x0 + 0.5 * (ctx.length - length),
        "bottom": ctx.x0 + ctx.length - length,
        "absolute": 0.0,
    }
    if method not in base:
        raise r.fail(
            f"{where}/{pos.tag}.method", method, "expected top, middle, bottom or absolute"
        )
    return base[method] + off


def _children(
    r: _Reader, d: Design, el: ET.Element, where: str, ctx: _Ctx, on_stack: StackPart | None
) -> list[MassItem]:
    items: list[MassItem] = []
    kids = el.findall("subcomponents/*")
    sname = d.stage_names[ctx.stage]
    for j, c in enumerate(kids):
        w = f"{where}/{c.tag}[{j}]'{c.findtext('name') or ''}'"
        if c.tag in INTERNAL:
            items += _internal(r, d, c, w, ctx, kids)
        elif c.tag in FINSETS + EXTERNAL and on_stack is not None:
            items += _external(r, d, c, w, ctx, on_stack)
        else:
            raise ScenarioError(
                r.path,
                None,
                None,
                f"{c.tag} '{c.findtext('name') or ''}' (stage '{sname}') is not supported; "
                f"expected {', '.join(INTERNAL)} inside a part, or "
                f"{', '.join(FINSETS + EXTERNAL)} on the body ({w})",
            )
    return items


def _overrides(
    r: _Reader,
    c: ET.Element,
    where: str,
    x0: float,
    own: list[MassItem],
    sub: list[MassItem],
    stage: bool = False,
) -> list[MassItem]:
    """``overridemass`` scales the part's own mass (or, with ``overridesubcomponentsmass``
    or the older ``overridesubcomponents``, its whole subtree) to the given total;
    ``overridecg`` (from the part's fore end) moves the same items' CG there."""
    # a stage has no mass of its own: its override is for everything in it
    both = stage or (c.findtext("overridesubcomponents") or "false").strip() == "true"
    if c.find("overridemass") is not None:
        target = r.num(c, "overridemass", where)
        whole = both or (c.findtext("overridesubcomponentsmass") or "false").strip() == "true"
        group = own + sub if whole else own
        m = sum(i.mass_kg for i in group)
        scaled = [i.scaled(target / m) if m > 0 else i for i in group]
        if m <= 0 and group:
            scaled[0] = MassItem(group[0].name, group[0].kind, target, group[0].x_m, 0.0, 0.0)
        own, sub = (scaled, []) if whole else (scaled, sub)
    if c.find("overridecg") is not None:
        x_cg = x0 + r.signed(c, "overridecg", where)
        whole = both or (c.findtext("overridesubcomponentscg") or "false").strip() == "true"
        group = own + sub if whole else own
        m = sum(i.mass_kg for i in group)
        if m > 0:
            dx = x_cg - sum(i.mass_kg * i.x_m for i in group) / m
            group = [i.shifted(dx) for i in group]
            own, sub = (group, []) if whole else (group, sub)
    return own + sub


def _internal(
    r: _Reader, d: Design, c: ET.Element, w: str, ctx: _Ctx, siblings: list[ET.Element]
) -> list[MassItem]:
    """Mass of an internal part (and its children), with its overrides."""
    name, tag, rho = c.findtext("name") or c.tag, c.tag, r.density(c, w)
    if tag in ("innertube", "tubecoupler", "centeringring", "bulkhead", "engineblock"):
        length = r.num(c, "length", w, positive=True)
        x0 = _position(r, c, w, ctx, length)
        if tag in ("innertube", "tubecoupler"):
            if (c.findtext("clusterconfiguration") or "single").strip() != "single":
                raise r.fail(
                    f"{w}/clusterconfiguration",
                    c.findtext("clusterconfiguration"),
                    "a motor cluster is not supported; expected single",
                )
            r_out = (
                ctx.r_in if r.auto(c, "outerradius") else r.num(c, "outerradius", w, positive=True)
            )
            r_in = r_out - r.num(c, "thickness", w)
        else:
            r_out = (
                ctx.r_in if r.auto(c, "outerradius") else r.num(c, "outerradius", w, positive=True)
            )
            if tag == "engineblock":
                r_in = r_out - r.num(c, "thickness", w)
            elif tag == "bulkhead":
                r_in = 0.0
            elif r.auto(c, "innerradius"):
                r_in = _auto_inner(r, ctx, siblings, x0, length)
            else:
                r_in = r.num(c, "innerradius", w)
        count = int(r.num(c, "instancecount", w, default=1.0))
        sep = r.signed(c, "instanceseparation", w)
        own = [
            om.tube(name, tag, rho, r_out, r_in, length, x0 + k * sep) for k in range(max(count, 1))
        ]
        mount = c.find("motormount")
        if mount is not None:
            d.motors += _motors(r, c, mount, w, x0 + length, ctx.stage)
        sub = _children(r, d, c, w, _Ctx(x0, length, r_in, r_out, ctx.stage), None)
        return _overrides(r, c, w, x0, own, sub)
    length = r.num(c, "packedlength", w, default=0.0)
    radius = r.num(c, "packedradius", w, default=0.0)
    x0 = _position(r, c, w, ctx, length)
    if tag == "masscomponent":
        m = r.num(c, "mass", w)
    elif tag == "parachute":
        diameter = r.num(c, "diameter", w)
        line_rho = r.density(c, w, "linematerial")
        m = (
            rho * math.pi * diameter**2 / 4
            + r.num(c, "linecount", w, 0.0) * r.num(c, "linelength", w, 0.0) * line_rho
        )
    elif tag == "streamer":
        m = rho * r.num(c, "striplength", w) * r.num(c, "stripwidth", w)
    else:
        m = rho * r.num(c, "cordlength", w)
    own = [om.packed(name, tag, m, x0, length, radius)]
    return _overrides(r, c, w, x0, own, [])


def _auto_inner(
    r: _Reader, ctx: _Ctx, siblings: list[ET.Element], x0: float, length: float
) -> float:
    """A centering ring's automatic inner radius: the widest inner tube beside it."""
    best = 0.0
    for s in siblings:
        if s.tag != "innertube":
            continue
        sl = r.num(s, "length", "innertube", default=0.0)
        sx = _position(r, s, "innertube", ctx, sl)
        if sx - 1e-9 <= x0 + length and x0 - 1e-9 <= sx + sl:
            best = max(best, r.num(s, "outerradius", "innertube", default=0.0))
    return best


def _motors(
    r: _Reader, c: ET.Element, mount: ET.Element, w: str, x_aft: float, stage: int
) -> list[MotorRef]:
    overhang = r.signed(mount, "overhang", f"{w}/motormount")
    out = []
    for k, m in enumerate(mount.findall("motor")):
        mw = f"{w}/motormount/motor[{k}]"
        out.append(
            MotorRef(
                m.get("configid", ""),
                (m.findtext("manufacturer") or "").strip(),
                (m.findtext("designation") or "").strip(),
                (m.findtext("delay") or "").strip(),
                r.num(m, "diameter", mw, 0.0),
                r.num(m, "length", mw, 0.0),
                x_aft + overhang, stage, c.findtext("name") or c.tag,
            )
        )  # fmt: skip
    return out


def _external(
    r: _Reader, d: Design, c: ET.Element, w: str, ctx: _Ctx, part: StackPart
) -> list[MassItem]:
    """Fin sets, launch lugs and rail buttons: geometry and mass."""
    name, rho = c.findtext("name") or c.tag, r.density(c, w)
    if c.tag in FINSETS:
        return _finset(r, d, c, w, ctx, part, name, rho)
    count = int(r.num(c, "instancecount", w, default=1.0))
    sep = r.signed(c, "instanceseparation", w)
    if c.tag == "launchlug":
        length = r.num(c, "length", w, positive=True)
        radius = r.num(c, "radius", w, positive=True)
        x0 = _position(r, c, w, ctx, length)
        one = om.tube(name, "launchlug", rho, radius, radius - r.num(c, "thickness", w), length, x0)
        height = 2 * radius
    else:
        od = r.num(c, "outerdiameter", w, positive=True)
        height = r.num(c, "height", w, positive=True)
        vol = om.ring_volume_button(
            od, r.num(c, "innerdiameter", w), height, r.num(c, "baseheight", w, 0.0),
            r.num(c, "flangeheight", w, 0.0), r.num(c, "screwheight", w, 0.0),
        )  # fmt: skip
        length = od
        x0 = _position(r, c, w, ctx, length)
        one = MassItem(name, "railbutton", rho * vol, x0 + 0.5 * od)
    radial = ctx.r_out + 0.5 * height
    own = [
        om.off_axis(name, c.tag, one.mass_kg, one.x_m + k * sep, radial, length)
        for k in range(max(count, 1))
    ]
    d.protrusions.append(Protrusion(c.tag, name, ctx.stage, max(count, 1), length, height, x0))
    return _overrides(r, c, w, x0, own, _children(r, d, c, w, ctx, None))


def _finset(
    r: _Reader, d: Design, c: ET.Element, w: str, ctx: _Ctx, part: StackPart, name: str, rho: float
) -> list[MassItem]:
    count = int(
        r.num(c, "fincount", w, default=r.num(c, "instancecount", w, default=3.0), positive=True)
    )
    thick = r.num(c, "thickness", w, positive=True)
    if c.tag == "freeformfinset":
        pts = []
        for k, p in enumerate(c.findall("finpoints/point")):
            try:
                pts.append((float(p.get("x", "")), float(p.get("y", ""))))
            except ValueError:
                raise r.fail(
                    f"{w}/finpoints/point[{k}]", dict(p.attrib), "expected numbers x and y"
                ) from None
        if len(pts) < 3:
            raise r.fail(f"{w}/finpoints", len(pts), "a free-form fin needs >= 3 points")
        root = pts[-1][0] - pts[0][0]
        span = max(y for _, y in pts)
        fin = ("free_form", root, 0.0, span, 0.0, pts)
    else:
        root = r.num(c, "rootchord", w, positive=True)
        span = r.num(c, "height", w, positive=True)
        if c.tag == "trapezoidfinset":
            tip, sweep = r.num(c, "tipchord", w), r.signed(c, "sweeplength", w)
            outline = [(0.0, 0.0), (sweep, span), (sweep + tip, span), (root, 0.0)]
            fin = ("trapezoidal", root, tip, span, sweep, outline)
        else:
            t = [math.pi * k / 32 for k in range(33)]
            outline = [(0.5 * root * (1 - math.cos(a)), span * math.sin(a)) for a in t]
            fin = ("elliptical", root, 0.0, span, 0.0, outline)
    planform, root, tip, span, sweep, outline = fin
    x_le = _position(r, c, w, ctx, root)
    section = (c.findtext("crosssection") or "square").strip()
    if section not in FIN_SECTIONS:
        raise r.fail(f"{w}/crosssection", section, f"expected one of {', '.join(FIN_SECTIONS)}")
    radius = part.r_fore + (part.r_aft - part.r_fore) * min(
        max((x_le - part.x0) / part.length, 0), 1
    )
    d.fins.append(
        FinData(name, ctx.stage, count, planform, root, tip, span, sweep, outline, x_le, thick,
                FIN_SECTIONS[section], r.signed(c, "cant", w))
    )  # fmt: skip
    # OpenRocket FinSet.CrossSection volume factors: square 1, rounded 0.99, airfoil 0.85
    rho_eff = rho * {"square": 1.0, "rounded": 0.99, "airfoil": 0.85}[section]
    own = [om.fins(name, rho_eff, count, thick, outline, x_le, radius)]
    tab_h, tab_l = r.num(c, "tabheight", w, 0.0), r.num(c, "tablength", w, 0.0)
    if tab_h > 0 and tab_l > 0:
        tab = [(0.0, -tab_h), (tab_l, -tab_h), (tab_l, 0.0), (0.0, 0.0)]
        x_tab = x_le + 0.5 * (root - tab_l) + r.signed(c, "tabposition", w)
        own.append(om.fins(f"{name} tabs", rho_eff, count, thick, tab, x_tab, radius))
        d.notes.append(
            f"{w}: fin tabs ({tab_h * 1000:g} x {tab_l * 1000:g} mm) count in the mass, "
            "not in the aerodynamics"
        )
    fillet = r.num(c, "filletradius", w, 0.0)
    if fillet > 0:
        area = om.fillet_area(fillet, radius) * root * count
        m = area * r.density(c, w, "filletmaterial")
        own.append(om.off_axis(f"{name} fillets", "fillet", m, x_le + 0.5 * root, radius, root))
        d.notes.append(
            f"{w}: fin fillets (r = {fillet * 1000:g} mm) count in the mass, "
            "not in the aerodynamics"
        )
    return _overrides(r, c, w, x_le, own, _children(r, d, c, w, ctx, None))


def _simulations(root: ET.Element) -> list[dict[str, Any]]:
    """Launch conditions and OpenRocket's results of each stored simulation, with the
    first data point's mass, motor mass and CG where recorded."""
    out = []
    for s in root.findall("simulations/simulation"):
        c = s.find("conditions")
        fd = s.find("flightdata")
        rec: dict[str, Any] = {"name": s.findtext("name") or "", "config_id": ""}
        if c is not None:
            rec["config_id"] = (c.findtext("configid") or "").strip()
            for key in (
                "launchrodlength",
                "launchrodangle",
                "launchroddirection",
                "launchaltitude",
                "launchlatitude",
                "launchlongitude",
            ):
                text = c.findtext(key)
                if text is not None and _is_float(text):
                    rec[key] = float(text)
        if fd is not None:
            rec["flightdata"] = {k: float(v) for k, v in fd.attrib.items() if _is_float(v)}
            branch = fd.find("databranch")
            first = branch.find("datapoint") if branch is not None else None
            if branch is not None and first is not None and first.text:
                types = (branch.get("types") or "").split(",")
                values = [float(v) if _is_float(v) else math.nan for v in first.text.split(",")]
                rec["first_point"] = dict(zip(types, values, strict=False))
        out.append(rec)
    return out


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
