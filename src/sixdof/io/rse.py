"""RockSim ``.rse`` motor files (XML) and a motor directory lookup for ``.eng``/``.rse``.

An ``.rse`` file is ``<engine-database><engine-list><engine ...><data><eng-data .../>``.
Each ``<engine>`` gives ``code`` (designation), ``mfg``, ``dia`` and ``len`` (mm),
``initWt`` and ``propWt`` (g, loaded motor and propellant) and ``delays``; each
``<eng-data>`` a time ``t`` (s), thrust ``f`` (N) and, when present, the propellant mass
``m`` (g) and the motor's centre of mass ``cg`` (mm from the motor's front end).

Points sharing a time (RockSim writes ``t=0`` twice, at zero and at the first thrust) keep
the larger thrust, so times increase strictly; a curve starting after 0 gets a (0, 0)
point in front, as the ``.eng`` reader does.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sixdof.config.models import check_thrust_curve
from sixdof.errors import FieldProblem, ScenarioError
from sixdof.io.tables import read_text
from sixdof.io.thrust_curve import read_eng_header, read_thrust_curve

RSE_FILE = "a RockSim .rse motor file (XML)"


@dataclass(frozen=True)
class MotorData:
    """A motor as sixdof needs it: curve (s, N), sizes (m), masses (kg), its file and, when
    the file gives one, the loaded motor's centre of mass ``cg_m`` from its front end."""

    designation: str
    manufacturer: str
    diameter_m: float
    length_m: float
    total_kg: float
    propellant_kg: float
    delays: str
    time_s: np.ndarray
    thrust_n: np.ndarray
    path: Path
    cg_m: float | None = None


def read_rse(path: str | Path) -> list[MotorData]:
    """Every ``<engine>`` of a RockSim ``.rse`` file; bad content is one ScenarioError."""
    path = Path(path)
    text = read_text(path, what=RSE_FILE)
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise ScenarioError(
            path, None, None, f"not valid XML ({exc}); expected {RSE_FILE}"
        ) from None
    engines = root.findall(".//engine")
    if not engines:
        raise ScenarioError(path, "engine-database/engine-list/engine", None, "no <engine> element")
    return [_engine(path, i, e) for i, e in enumerate(engines)]


def _number(path: Path, key: str, text: str | None, default: float | None = None) -> float:
    if text is None:
        if default is None:
            raise ScenarioError(path, key, None, "required attribute is missing")
        return default
    try:
        value = float(text)
    except ValueError:
        raise ScenarioError(path, key, text, "expected a number") from None
    if not np.isfinite(value) or value < 0.0:
        raise ScenarioError(path, key, text, "expected a finite number >= 0")
    return value


def _engine(path: Path, index: int, e: ET.Element) -> MotorData:
    where = f"engine[{index}]"
    points: dict[float, float] = {}
    cgs: list[tuple[float, float]] = []
    for j, d in enumerate(e.findall("./data/eng-data")):
        t = _number(path, f"{where}/eng-data[{j}].t", d.get("t"))
        f = _number(path, f"{where}/eng-data[{j}].f", d.get("f"))
        points[t] = max(f, points.get(t, 0.0))
        if d.get("cg") is not None:
            cgs.append((t, _number(path, f"{where}/eng-data[{j}].cg", d.get("cg"))))
    times = sorted(points)
    if times and times[0] > 0.0:
        points[0.0] = 0.0
        times.insert(0, 0.0)
    thrusts = [points[t] for t in times]
    try:
        check_thrust_curve(times, thrusts)
    except FieldProblem as exc:
        raise ScenarioError(path, f"{where}/data", exc.value, exc.expected) from None
    total = _number(path, f"{where}.initWt", e.get("initWt")) / 1000.0
    prop = _number(path, f"{where}.propWt", e.get("propWt")) / 1000.0
    if prop > total:
        raise ScenarioError(
            path, f"{where}.propWt", e.get("propWt"), f"<= initWt ({e.get('initWt')} g)"
        )
    return MotorData(
        designation=(e.get("code") or "").strip(),
        manufacturer=(e.get("mfg") or "").strip(),
        diameter_m=_number(path, f"{where}.dia", e.get("dia")) / 1000.0,
        length_m=_number(path, f"{where}.len", e.get("len")) / 1000.0,
        total_kg=total,
        propellant_kg=prop,
        delays=(e.get("delays") or "P").strip(),
        time_s=np.asarray(times),
        thrust_n=np.asarray(thrusts),
        path=path,
        cg_m=cgs[0][1] / 1000.0 if cgs else None,
    )


def read_eng_motor(path: str | Path) -> MotorData:
    """The first motor of a RASP ``.eng`` file as MotorData (no CG: the motor's middle)."""
    h = read_eng_header(path)
    t, f = read_thrust_curve(path)
    return MotorData(
        h.name, h.manufacturer, h.diameter_m, h.length_m, h.total_kg, h.propellant_kg,
        h.delays, t, f, Path(path),
    )  # fmt: skip


# ------------------------------------------------------------------ lookup by name
_MAKERS = {
    "a": "aerotech", "at": "aerotech", "aerotech": "aerotech", "rcsaerotech": "aerotech",
    "aerotechrcs": "aerotech", "rcs": "aerotech", "isp": "aerotech",
    "c": "cesaroni", "cti": "cesaroni", "ces": "cesaroni", "cesaroni": "cesaroni",
    "cesaronitechnology": "cesaroni", "e": "estes", "es": "estes", "estes": "estes",
    "h": "hypertek", "hypertek": "hypertek", "amw": "animalmotorworks",
    "animalmotorworks": "animalmotorworks", "q": "quest", "quest": "quest",
    "apogee": "apogee", "loki": "loki", "lokiresearch": "loki",
}  # fmt: skip


def normal_maker(name: str) -> str:
    """``"AeroTech"``, ``"Aerotech"``, ``"RCS/Aerotech"``, ``"A"`` -> ``"aerotech"``."""
    key = re.sub(r"[^a-z0-9]", "", name.lower())
    return _MAKERS.get(key, key)


def normal_designation(code: str) -> str:
    """Upper case, no spaces, delay suffix dropped: ``"J350W-L"`` -> ``"J350W"``,
    ``"C6-5"`` -> ``"C6"``, ``"H242T-14A"`` -> ``"H242T"``."""
    text = re.sub(r"\s+", "", code.upper())
    return text.split("-")[0]


def _core(code: str) -> str:
    """Impulse class and average thrust only (``"H242T"`` -> ``"H242"``)."""
    m = re.match(r"^(\d*[A-Z]+\d+)", code)
    return m.group(1) if m else code


def motor_candidates(directory: Path) -> list[MotorData]:
    """Every motor of the ``.eng``/``.rse`` files under ``directory`` (recursively); a file
    that cannot be read is skipped (the lookup error lists what was searched)."""
    return _scan(directory)[0]


def _scan(directory: Path) -> tuple[list[MotorData], list[str]]:
    """(motors, one line per file that could not be read) under ``directory``."""
    found: list[MotorData] = []
    skipped: list[str] = []
    for p in sorted(directory.rglob("*")):
        suffix = p.suffix.lower()
        try:
            if suffix == ".eng":
                found.append(read_eng_motor(p))
            elif suffix == ".rse":
                found.extend(read_rse(p))
        except ScenarioError as exc:
            skipped.append(str(exc))
        except (OSError, UnicodeDecodeError) as exc:
            skipped.append(f"{p}: cannot read ({exc})")
    return found, skipped


def find_motor(directory: Path, manufacturer: str, designation: str, source: str) -> MotorData:
    """The motor named (maker normalised; designation exact after normalising, else the
    same class and average thrust with or without the propellant letters); ScenarioError
    naming what was searched when none matches."""
    if not directory.is_dir():
        raise ScenarioError(
            source, "--motors", str(directory), "expected a directory of .eng/.rse files"
        )
    maker, code = normal_maker(manufacturer), normal_designation(designation)
    found, skipped = _scan(directory)
    motors = [m for m in found if normal_maker(m.manufacturer) == maker]
    exact = [m for m in motors if normal_designation(m.designation) == code]
    near = [m for m in motors if _core(normal_designation(m.designation)) == _core(code)]
    if exact or near:
        return (exact or near)[0]
    files = sorted({m.path.name for m in found})
    # a file that could not be read may be the motor: say why, or the cause is lost
    unread = f"; {len(skipped)} file(s) could not be read, first: {skipped[0]}" if skipped else ""
    raise ScenarioError(
        source,
        "motor",
        f"{manufacturer} {designation}",
        f"not found in {directory} (searched {len(files)} .eng/.rse files for maker "
        f"'{maker}', designation '{code}' or '{_core(code)}*'{unread})",
    )
