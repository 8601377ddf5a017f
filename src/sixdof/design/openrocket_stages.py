"""A multi-stage OpenRocket design -> a ``[[stages]]`` scenario (``sixdof ork``;
docs/openrocket.md, "Two-stage design").

OpenRocket lists its stages top first (stage 0 holds the nose); sixdof's ``[[stages]]``
run bottom to top, so sixdof stage j is OpenRocket stage N-1-j. Every stage gets its own
``[stages.geometry]`` (its parts, fin and lug stations from the base of the whole stack;
the aerodynamics of each stage alone and of each stack are predicted from them when the
scenario is loaded, ``mission.geometry``), its mass with its motor (airframe + loaded
motor at ignition, + empty casing at burnout: ``openrocket_flight.motor_items``), its
motor, its recovery devices (``openrocket_recovery``) and, below the top, its separation.

Events of a configuration (``<ignitionconfiguration>`` and ``<separationconfiguration>``
by ``configid``, else the mount's/stage's defaults), all relative to the burnout t_b of
the motor of the stage below (OpenRocket's ``burnout`` event is the motor's last thrust
point, as sixdof's):

* upper motor ignition: ``burnout`` + delay; ``automatic`` or ``ejection`` (the stage
  below's ejection charge) at t_b + the motor's delay + delay;
* separation: ``burnout`` + delay; ``upperignition`` (the upper motor's ignition) +
  delay; ``ejection`` t_b + the motor's delay + delay.

sixdof separates at burnout + ``delay_s`` and ignites the stage above
``ignition_delay_s`` after it; an upper motor lit before the separation (hot staging), an
upper-stage motor that is not lit from the stage below, and other events are refused in
one line. The bottom motor ignites at launch (``automatic``/``launch`` + delay).
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

from sixdof.design.openrocket import Design, MotorRef, load_xml, nose_model, transition_shape
from sixdof.design.openrocket_flight import (
    FINISH_ROUGHNESS,
    _fin_table,
    _finite,
    _motor_name,
    launch_table,
    motor_items,
    write_motor_file,
)
from sixdof.design.openrocket_mass import combine
from sixdof.design.openrocket_recovery import recovery_table
from sixdof.errors import ScenarioError
from sixdof.io.rse import MotorData


def stage_geometry(d: Design, s: int) -> dict[str, Any]:
    """``[stages.geometry]`` of OpenRocket stage ``s`` alone: its nose (stage 0) and body
    parts, fins and protuberances at stations from the base of the whole stack."""
    length = d.length_m
    parts = [p for p in d.parts if p.stage == s]
    table: dict[str, Any] = {"body": []}
    for p in parts:
        if p.kind == "nosecone":
            table["nose"] = nose_model(p)
        elif p.kind == "bodytube":
            table["body"].append({"kind": "tube", "length_m": p.length, "diameter_m": 2 * p.r_aft})
        else:
            table["body"].append(
                {"kind": "transition", "length_m": p.length, "fore_diameter_m": 2 * p.r_fore,
                 "aft_diameter_m": 2 * p.r_aft, **transition_shape(p)}
            )  # fmt: skip
    table["fins"] = [_fin_table(f, length) for f in d.fins if f.stage == s]
    table["protuberances"] = [
        {"kind": p.kind.replace("launchlug", "launch_lug").replace("railbutton", "rail_button"),
         "count": min(p.count, 16), "length_m": p.length, "height_m": p.height,
         "station_m": length - p.x_front}
        for p in d.protrusions if p.stage == s
    ]  # fmt: skip
    finishes = [p.finish for p in parts]
    table["roughness_m"] = FINISH_ROUGHNESS.get(max(set(finishes), key=finishes.count), 60e-6)
    return table


def _events(d: Design, config_id: str) -> list[dict[str, Any]]:
    """Per OpenRocket stage: (ignition event, delay) of its motor mount and (separation
    event, delay), the configuration's overrides applied."""
    root = load_xml(d.path)
    out = []
    for el in root.findall("rocket/subcomponents/stage"):
        ignition = ("automatic", 0.0)
        for mount in el.iter("motormount"):
            if any(m.get("configid") == config_id for m in mount.findall("motor")):
                ignition = _configured(mount, "ignitionconfiguration", "ignition", config_id)
        separation = _configured(el, "separationconfiguration", "separation", config_id)
        out.append({"ignition": ignition, "separation": separation})
    return out


def _configured(el: ET.Element, tag: str, prefix: str, config_id: str) -> tuple[str, float]:
    chosen = next((c for c in el.findall(tag) if c.get("configid") == config_id), el)
    event = (chosen.findtext(f"{prefix}event") or el.findtext(f"{prefix}event") or "").strip()
    delay = chosen.findtext(f"{prefix}delay") or el.findtext(f"{prefix}delay") or "0"
    return event.lower(), float(delay)


def _motor_delay(ref: MotorRef, where: str, d: Design) -> float:
    try:
        return float(ref.delay)
    except ValueError:
        raise ScenarioError(
            d.path, where, ref.delay,
            f"the {_motor_name(ref)} is plugged (no ejection charge); expected an ignition or "
            "separation event that does not need its charge",
        ) from None  # fmt: skip


def staging_times(
    d: Design, events: list[dict[str, Any]], refs: dict[int, MotorRef], s: int
) -> tuple[float, float]:
    """(separation delay after the burnout of OpenRocket stage ``s``'s motor, ignition
    delay of the stage above after that separation), s > 0 (module docstring)."""
    where = f"rocket/stage[{s}]'{d.stage_names[s]}'"
    ref = refs[s]
    ign_event, ign_delay = events[s - 1]["ignition"]
    if ign_event == "burnout":
        ignition = ign_delay
    elif ign_event in ("automatic", "ejection"):
        ignition = _motor_delay(ref, f"{where}/motor/delay", d) + ign_delay
    else:
        raise ScenarioError(
            d.path, f"rocket/stage[{s - 1}]'{d.stage_names[s - 1]}'/ignitionevent", ign_event,
            "an upper-stage motor lit at the burnout or ejection of the stage below "
            "(expected burnout, ejection or automatic)",
        )  # fmt: skip
    sep_event, sep_delay = events[s]["separation"]
    if sep_event == "burnout":
        separation = sep_delay
    elif sep_event == "upperignition":
        separation = ignition + sep_delay
    elif sep_event == "ejection":
        separation = _motor_delay(ref, f"{where}/motor/delay", d) + sep_delay
    else:
        raise ScenarioError(
            d.path, f"{where}/separationevent", sep_event,
            "expected burnout, upperignition or ejection (sixdof separates at burnout + a delay)",
        )  # fmt: skip
    if ignition < separation - 1e-12:
        raise ScenarioError(
            d.path, f"{where}/separationevent", sep_event,
            f"the stage above ignites {separation - ignition:g} s before this separation "
            "(hot staging); expected a separation at or before the upper ignition",
        )  # fmt: skip
    return separation, ignition - separation


def _stage_mass(d: Design, s: int, ref: MotorRef | None, motor: MotorData | None) -> dict:
    """The stage alone with its motor: loaded at ignition, its casing at burnout."""
    length, airframe = d.length_m, d.masses.get(s, [])
    if ref is None or motor is None:
        p = combine(airframe)
        inertia = {"xx": p.ixx, "yy": p.iyy, "zz": p.iyy}
        return {"initial_kg": p.mass_kg, "cg_initial_m": length - p.x_m,
                "inertia_initial_kg_m2": inertia}  # fmt: skip
    loaded, casing = motor_items(ref, motor)
    ini, end = combine([*airframe, loaded]), combine([*airframe, casing])
    return {
        "initial_kg": ini.mass_kg, "propellant_kg": motor.propellant_kg,
        "cg_initial_m": length - ini.x_m, "cg_burnout_m": length - end.x_m,
        "inertia_initial_kg_m2": {"xx": ini.ixx, "yy": ini.iyy, "zz": ini.iyy},
        "inertia_burnout_kg_m2": {"xx": end.ixx, "yy": end.iyy, "zz": end.iyy},
    }  # fmt: skip


def _names(d: Design) -> list[str]:
    """Stage names as sixdof body names (letters, digits, _), distinct."""
    out: list[str] = []
    for k, name in enumerate(d.stage_names):
        text = re.sub(r"[^A-Za-z0-9_]", "_", name.strip()) or f"stage{k}"
        text = text if text[0].isalpha() else f"stage_{text}"
        while text in out:
            text += f"_{k}"
        out.append(text)
    return out


def stages_table(
    d: Design, config_id: str, motors: dict[int, tuple[MotorRef, MotorData, str]]
) -> tuple[dict[str, Any], list[str]]:
    """(scenario as nested dicts, notes) of a multi-stage design; ``motors``: per
    OpenRocket stage with a motor in the configuration, (reference, data, file name)."""
    events = _events(d, config_id)
    refs = {s: m[0] for s, m in motors.items()}
    names, n = _names(d), len(d.stage_names)
    notes: list[str] = []
    diameter = 2 * max(max(p.r_fore, p.r_aft) for p in d.parts)
    for s in range(1, n):
        if s not in refs:
            where = f"rocket/stage[{s}]'{d.stage_names[s]}'/motor"
            raise ScenarioError(
                d.path, where, None, "a lower stage needs a motor to separate at its burnout"
            )
    staging = {s: staging_times(d, events, refs, s) for s in range(1, n)}
    stages = []
    for j in range(n):  # sixdof order, bottom first
        s = n - 1 - j
        ref, motor, file = motors.get(s, (None, None, None))
        stage: dict[str, Any] = {"name": names[s], "reference_diameter_m": diameter,
                                 "mass": _stage_mass(d, s, ref, motor)}  # fmt: skip
        if ref is not None:
            stage["motor"] = {"file": file, "nozzle_position_m": d.length_m - ref.x_aft}
        if j == 0:
            event, delay = events[s]["ignition"]
            if event not in ("automatic", "launch"):
                raise ScenarioError(
                    d.path, f"rocket/stage[{s}]'{d.stage_names[s]}'/ignitionevent", event,
                    "the bottom stage's motor lights at launch (automatic or launch)",
                )  # fmt: skip
            if "motor" in stage:
                stage["motor"]["ignition_time_s"] = delay
        if j < n - 1:
            stage["separation"] = {"trigger": "burnout", "delay_s": staging[s][0]}
        if j > 0:
            stage["ignition_delay_s"] = staging[s + 1][1]
        stage["geometry"] = stage_geometry(d, s)
        recovery, rec_notes = recovery_table(d, config_id, s)
        notes.extend(f"{names[s]}: {x}" for x in rec_notes)
        if recovery is not None:
            stage["recovery"] = recovery
        stages.append(stage)
    label = " + ".join(_motor_name(refs[s]) for s in sorted(refs, reverse=True))
    scenario = {
        "name": f"{d.name} ({label})",
        "description": f"imported from {d.path.name} by sixdof ork; configuration {config_id}",
        "launch": launch_table(d, config_id),
        "stages": stages,
    }
    return scenario, notes


def write_stages_scenario(
    d: Design, motors: Path | None, out: Path, config_id: str, written: list[Path],
    notes: list[str], shown: Path | None = None,
) -> tuple[list[Path], list[str]]:  # fmt: skip
    """Write ``out``/scenario.toml ([[stages]]) and each stage's motor file (``motors``
    given; without it a note names the motors); ``shown`` as for ``import_design``.
    Returns (written, notes)."""
    import tomli_w

    from sixdof.io.atomic import write_text_atomic

    refs = {m.stage: m for m in d.motors if m.config_id == config_id}
    if motors is None:
        names = ", ".join(_motor_name(refs[s]) for s in sorted(refs, reverse=True))
        notes.append(f"motors {names}: give --motors DIR to write scenario.toml")
        return written, notes
    found = {}
    for s, ref in refs.items():
        motor, motor_path = write_motor_file(ref, motors, out, d.path)
        if motor_path not in written:
            written.append(motor_path)
        found[s] = (ref, motor, motor_path.name)
    scenario, more = stages_table(d, config_id, found)
    notes.extend(more)
    fly = (shown or out) / "scenario.toml"
    text = f"# {d.path.name} -> sixdof ([[stages]])\n# fly: sixdof fly {fly}\n"
    written.append(
        write_text_atomic(out / "scenario.toml", text + tomli_w.dumps(_finite(scenario)))
    )
    return written, notes


def flight_branches(path: Path, simulation: str) -> dict[str, dict[str, Any]]:
    """OpenRocket's recorded flight of every body in the stored simulation named
    ``simulation``: per ``<databranch>`` (by name) its ``events`` (type -> list of times,
    s) and its columns (``types`` -> list of floats, NaN where not a number)."""
    root = load_xml(path)
    sim = next((s for s in root.findall("simulations/simulation")
                if (s.findtext("name") or "") == simulation), None)  # fmt: skip
    if sim is None:
        raise ScenarioError(path, "simulation", simulation, "no stored simulation of that name")
    out: dict[str, dict[str, Any]] = {}
    for branch in sim.iter("databranch"):
        types = (branch.get("types") or "").split(",")
        rows = [_floats(p.text or "") for p in branch.findall("datapoint")]
        events: dict[str, list[float]] = {}
        for e in branch.findall("event"):
            events.setdefault(e.get("type", ""), []).append(float(e.get("time", "nan")))
        columns = {t: [r[i] for r in rows if i < len(r)] for i, t in enumerate(types)}
        out[branch.get("name", "")] = {"events": events, "columns": columns}
    return out


def _floats(text: str) -> list[float]:
    out = []
    for v in text.split(","):
        try:
            out.append(float(v))
        except ValueError:
            out.append(float("nan"))
    return out
