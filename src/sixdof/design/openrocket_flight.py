"""A read OpenRocket design -> a sixdof scenario (``sixdof ork``; docs/openrocket.md).

The scenario holds ``[vehicle.geometry]`` (aerodynamics predicted from it when loaded),
``[vehicle.mass]`` (airframe plus the motor: loaded at ignition, the empty casing at
burnout), ``[vehicle.motor]`` (the motor file, copied or converted to ``.eng``), a
``[launch]`` section from the design's simulation of that motor configuration and
``[vehicle.recovery]`` from its parachutes and streamers (``openrocket_recovery``).

Motor mass model: the propellant a solid cylinder of the motor's diameter and length, the
casing (loaded minus propellant mass) a thin tube of the same size, both centred on the
motor's middle (or on the ``.rse`` file's CG):
I_xx = m_p r^2 / 2 + m_c r^2, I_yy = m_p (3 r^2 + L^2) / 12 + m_c (6 r^2 + L^2) / 12.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path
from typing import Any

from sixdof.design.openrocket import (
    FINISH_ROUGHNESS,
    Design,
    MotorRef,
    nose_model,
    read_ork,
    transition_shape,
)
from sixdof.design.openrocket_mass import MassItem, MassProperties, combine
from sixdof.design.openrocket_recovery import recovery_table
from sixdof.errors import ScenarioError
from sixdof.io.rse import MotorData, find_motor


def geometry_table(d: Design, last_stage: int) -> dict[str, Any]:
    """``[vehicle.geometry]`` of stages 0..last_stage (stations from that stack's base)."""
    parts = [p for p in d.parts if p.stage <= last_stage]
    length = parts[-1].x0 + parts[-1].length
    nose, body = parts[0], parts[1:]
    table: dict[str, Any] = {"nose": nose_model(nose), "body": []}
    for p in body:
        if p.kind == "bodytube":
            table["body"].append({"kind": "tube", "length_m": p.length, "diameter_m": 2 * p.r_aft})
        else:
            table["body"].append(
                {
                    "kind": "transition",
                    "length_m": p.length,
                    "fore_diameter_m": 2 * p.r_fore,
                    "aft_diameter_m": 2 * p.r_aft,
                    **transition_shape(p),
                }
            )
    table["fins"] = [_fin_table(f, length) for f in d.fins if f.stage <= last_stage]
    table["protuberances"] = [
        {"kind": p.kind.replace("launchlug", "launch_lug").replace("railbutton", "rail_button"),
         "count": min(p.count, 16), "length_m": p.length, "height_m": p.height,
         "station_m": length - p.x_front}
        for p in d.protrusions if p.stage <= last_stage
    ]  # fmt: skip
    finishes = [p.finish for p in parts]
    table["roughness_m"] = FINISH_ROUGHNESS.get(max(set(finishes), key=finishes.count), 60e-6)
    return table


def _fin_table(f: Any, length: float) -> dict[str, Any]:
    out: dict[str, Any] = {
        "count": f.count, "planform": f.planform, "root_chord_m": f.root_chord, "span_m": f.span,
        "root_le_station_m": length - f.x_le, "thickness_m": f.thickness, "section": f.section,
        "cant_deg": f.cant_deg,
    }  # fmt: skip
    if f.planform == "trapezoidal":
        out.update(tip_chord_m=f.tip_chord, sweep_m=f.sweep)
    elif f.planform == "free_form":
        out["outline_m"] = [[x, y] for x, y in f.outline]
    return out


def pick_config(d: Design, wanted: str | None) -> str:
    """The configuration id: ``wanted`` as an id (or its first 8+ characters), a name or a
    motor designation; by default the design's default configuration (else the first)."""
    ids = [c["id"] for c in d.configs] or sorted({m.config_id for m in d.motors})
    if wanted is None:
        default = [c["id"] for c in d.configs if c["default"]]
        if default or ids:
            return (default or ids)[0]
        raise ScenarioError(
            d.path, "rocket/motorconfiguration", None, "the design has no motor configuration"
        )
    names = {c["id"]: c["name"] for c in d.configs}
    hits = [
        i
        for i in ids
        if i == wanted or (len(wanted) >= 8 and i.startswith(wanted)) or names.get(i) == wanted
    ]
    if not hits:
        hits = sorted(
            {m.config_id for m in d.motors if m.designation.lower() == wanted.lower()},
            key=ids.index,
        )
    if not hits:
        listing = ", ".join(f"{i[:8]} ({_label(d, i)})" for i in ids)
        raise ScenarioError(
            d.path, "--config", wanted, f"no such motor configuration; expected one of {listing}"
        )
    default = [i for i in hits if any(c["id"] == i and c["default"] for c in d.configs)]
    return (default or hits)[0]  # a designation in several configurations: the default's


def _label(d: Design, config_id: str) -> str:
    return " + ".join(_motor_name(m) for m in d.motors if m.config_id == config_id) or "no motor"


def _motor_name(m: MotorRef) -> str:
    delay = m.delay.removesuffix(".0")
    return f"{m.manufacturer} {m.designation}" + (f"-{delay}" if delay and delay != "none" else "")


def config_motor(d: Design, config_id: str) -> MotorRef:
    """The one motor of a single-stage configuration; multi-stage designs are refused."""
    if len(d.stage_names) > 1:
        names = ", ".join(f"'{n}'" for n in d.stage_names)
        raise ScenarioError(
            d.path, "rocket/stage", len(d.stage_names),
            f"a design of {len(d.stage_names)} stages ({names}) cannot be flown as one vehicle "
            "(staging is the missions issue); each stack's geometry and mass were written instead",
        )  # fmt: skip
    motors = [m for m in d.motors if m.config_id == config_id]
    if len(motors) != 1:
        raise ScenarioError(
            d.path, "motorconfiguration", config_id,
            f"expected one motor in the configuration, found {len(motors)} "
            f"({_label(d, config_id)})",
        )  # fmt: skip
    return motors[0]


def motor_items(ref: MotorRef, motor: MotorData) -> tuple[MassItem, MassItem]:
    """(loaded motor, empty casing) mass items (module docstring's model)."""
    length = motor.length_m or ref.length_m
    radius = 0.5 * (motor.diameter_m or ref.diameter_m)
    x = ref.x_aft - length + (motor.cg_m if motor.cg_m is not None else 0.5 * length)
    mp, mc = motor.propellant_kg, motor.total_kg - motor.propellant_kg
    prop = (0.5 * mp * radius**2, mp * (3 * radius**2 + length**2) / 12)
    case = (mc * radius**2, mc * (6 * radius**2 + length**2) / 12)
    loaded = MassItem("motor", "motor", mp + mc, x, prop[0] + case[0], prop[1] + case[1])
    return loaded, MassItem("casing", "motor", mc, x, case[0], case[1])


def _mass_table(props: MassProperties, length: float) -> dict[str, Any]:
    return {
        "kg": props.mass_kg,
        "cg_m": length - props.x_m,
        "inertia": {"xx": props.ixx, "yy": props.iyy, "zz": props.iyy},
    }


def scenario_table(d: Design, config_id: str, motor: MotorData, motor_file: str) -> dict[str, Any]:
    """The scenario (nested dicts) of a single-stage design with ``motor``."""
    ref = config_motor(d, config_id)
    airframe = d.masses.get(0, [])
    loaded, casing = motor_items(ref, motor)
    length = d.length_m
    ini, end = combine([*airframe, loaded]), combine([*airframe, casing])
    mass = {
        "initial_kg": ini.mass_kg, "propellant_kg": motor.propellant_kg,
        "cg_initial_m": length - ini.x_m, "cg_burnout_m": length - end.x_m,
        "inertia_initial_kg_m2": {"xx": ini.ixx, "yy": ini.iyy, "zz": ini.iyy},
        "inertia_burnout_kg_m2": {"xx": end.ixx, "yy": end.iyy, "zz": end.iyy},
    }  # fmt: skip
    diameter = 2 * max(max(p.r_fore, p.r_aft) for p in d.parts)
    return {
        "name": f"{d.name} ({_motor_name(ref)})",
        "description": f"imported from {d.path.name} by sixdof ork; configuration {config_id}",
        "launch": launch_table(d, config_id),
        "vehicle": {
            "name": d.name, "reference_diameter_m": diameter, "mass": mass,
            "motor": {"file": motor_file, "nozzle_position_m": length - ref.x_aft},
            "geometry": geometry_table(d, 0),
        },
    }  # fmt: skip


def launch_table(d: Design, config_id: str) -> dict[str, Any]:
    """Rail length and angle, site altitude and coordinates from the design's simulation of
    that configuration (else its first simulation, else a 1 m vertical rod)."""
    sims = [s for s in d.simulations if s.get("config_id") == config_id] or d.simulations
    s = sims[0] if sims else {}
    return {
        "rail_length_m": s.get("launchrodlength", 1.0),
        "elevation_deg": 90.0 - s.get("launchrodangle", 0.0),
        "azimuth_deg": s.get("launchroddirection", 0.0) % 360.0,
        "altitude_m": s.get("launchaltitude", 0.0),
        "latitude_deg": s.get("launchlatitude", 0.0),
        "longitude_deg": s.get("launchlongitude", 0.0),
    }


def import_design(
    path: Path, motors: Path | None, out: Path, config: str | None, shown: Path | None = None
) -> tuple[list[Path], list[str]]:
    """Write ``out``/scenario.toml and the motor file (single stage, ``motors`` given), or
    ``out``/stack_K.toml per stack of stages 0..K (always: its geometry, the dry mass of
    stage K alone and of the whole stack, CGs as stations from that stack's base).
    ``shown``: the directory the files are for, named in scenario.toml's ``# fly:`` line
    (default ``out``; ``sixdof fly DESIGN.ork`` imports into a staging directory first).
    Returns (written, notes); a multi-stage design raises the one-line refusal after its
    stack files are written."""
    import tomli_w

    from sixdof.design.geometry import validate_geometry
    from sixdof.io.atomic import write_text_atomic

    d = read_ork(path)
    geometries = [geometry_table(d, k) for k in range(len(d.stage_names))]
    for k, geometry in enumerate(geometries):  # refused here, not when the scenario flies
        key = "geometry" if len(geometries) == 1 else f"stack {k} geometry"
        validate_geometry(geometry, str(path), key=key)
    config_id = pick_config(d, config)
    single = len(d.stage_names) == 1
    ref = config_motor(d, config_id) if single else None
    # found before anything is written: a missing motor leaves no stack file behind that
    # the rerun with the right --motors would have to --overwrite
    found = (
        find_motor(motors, ref.manufacturer, ref.designation, str(path))
        if ref is not None and motors is not None
        else None
    )
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    notes = list(d.notes)
    for k in range(len(d.stage_names)):
        parts = [p for p in d.parts if p.stage <= k]
        length = parts[-1].x0 + parts[-1].length
        table = {
            "stages": d.stage_names[: k + 1],
            "stage_dry_mass": _mass_table(combine(d.masses.get(k, [])), length),
            "airframe_dry_mass": _mass_table(
                combine([i for s in range(k + 1) for i in d.masses.get(s, [])]), length
            ),
            "geometry": geometries[k],
        }
        written.append(write_text_atomic(out / f"stack_{k}.toml", tomli_w.dumps(table)))
    if ref is None:  # a [[stages]] scenario (openrocket_stages)
        from sixdof.design.openrocket_stages import write_stages_scenario

        return write_stages_scenario(d, motors, out, config_id, written, notes, shown)
    if motors is None:
        notes.append(f"motor {_motor_name(ref)}: give --motors DIR to write scenario.toml")
        return written, notes
    motor, motor_path = write_motor_file(ref, motors, out, path, found)
    written.append(motor_path)
    scenario = scenario_table(d, config_id, motor, motor_path.name)
    recovery, recovery_notes = recovery_table(d, config_id, 0)
    notes.extend(recovery_notes)
    if recovery is not None:
        scenario["vehicle"]["recovery"] = recovery
    fly = (shown or out) / "scenario.toml"
    text = f"# {path.name} -> sixdof ({motor.path.name})\n# fly: sixdof fly {fly}\n"
    written.append(
        write_text_atomic(out / "scenario.toml", text + tomli_w.dumps(_finite(scenario)))
    )
    return written, notes


def write_motor_file(
    ref: MotorRef, motors: Path, out: Path, source: Path, motor: MotorData | None = None
) -> tuple[MotorData, Path]:
    """Find ``ref``'s motor in ``motors`` (unless ``motor`` is the one found already) and
    write it into ``out`` as ``.eng`` (an ``.eng`` copied, an ``.rse`` converted); returns
    (motor, written path)."""
    from sixdof.io.thrust_curve import write_eng

    if motor is None:
        motor = find_motor(motors, ref.manufacturer, ref.designation, str(source))
    if motor.path.suffix.lower() == ".eng":
        motor_path = out / motor.path.name
        shutil.copyfile(motor.path, motor_path)
        return motor, motor_path
    motor_path = out / f"{motor.path.stem}.eng"
    maker = motor.manufacturer.replace(" ", "").replace("/", "-") or "unknown"
    write_eng(
        motor_path,
        motor.time_s,
        motor.thrust_n,
        motor.designation.replace(" ", ""),
        motor.diameter_m,
        motor.length_m,
        motor.propellant_kg,
        motor.total_kg,
        maker,
    )
    return motor, motor_path


def _finite(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_finite(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        raise ValueError(f"non-finite value {obj}")
    return float(obj) if isinstance(obj, float) else obj
