"""Bad multi-stage input (docs/stages.md): one named line each, before anything flies."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from sixdof.config.load import load_scenario
from sixdof.errors import ScenarioError, ScenarioErrors
from sixdof.mission.stack import stack_mass

REPO = Path(__file__).resolve().parents[3]
EXAMPLE = REPO / "examples" / "two_stage"
TEXT = (EXAMPLE / "scenario.toml").read_text(encoding="utf-8")


def _write(tmp_path: Path, text: str) -> Path:
    for motor in ("booster_motor.csv", "sustainer_motor.csv"):
        shutil.copy(EXAMPLE / motor, tmp_path / motor)
    path = tmp_path / "scenario.toml"
    path.write_text(text, encoding="utf-8")
    return path


def _error(tmp_path: Path, old: str, new: str) -> str:
    assert old in TEXT
    path = _write(tmp_path, TEXT.replace(old, new, 1))
    with pytest.raises((ScenarioError, ScenarioErrors)) as info:
        load_scenario(path)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{path}: ")
    return message


def test_the_example_loads_and_its_stack_is_composed(tmp_path: Path) -> None:
    sc = load_scenario(_write(tmp_path, TEXT))
    assert sc.stages is not None and [s.name for s in sc.stages] == ["booster", "sustainer"]
    m = sc.vehicle.mass
    assert m.initial_kg == pytest.approx(88.0, rel=1e-15)
    assert m.propellant_kg == 22.0
    # CG of 54 kg at 0.80 m and 34 kg at 2.90 m; at burnout 32 kg at 0.75 m
    assert m.cg_initial_m == pytest.approx((54 * 0.80 + 34 * 2.90) / 88, rel=1e-14)
    assert m.cg_burnout_m == pytest.approx((32 * 0.75 + 34 * 2.90) / 66, rel=1e-14)
    assert sc.vehicle.motor is not None and sc.vehicle.motor.time_s[-1] == 3.3
    assert sc.vehicle.aerodynamics.reference_point_m == 1.60  # the stack's table


def test_stack_inertia_is_the_parallel_axis_sum(tmp_path: Path) -> None:
    """I_yy = sum (I_yy,i + m_i (x_i - x_G)^2); I_xx = sum I_xx,i (axial offsets only)."""
    sc = load_scenario(_write(tmp_path, TEXT))
    assert sc.stages is not None
    mass = stack_mass(sc.stages)
    x_g = (54 * 0.80 + 34 * 2.90) / 88
    yy = 12.0 + 54 * (0.80 - x_g) ** 2 + 22.0 + 34 * (2.90 - x_g) ** 2
    assert mass.inertia_initial_kg_m2.yy == pytest.approx(yy, rel=1e-14)
    assert mass.inertia_initial_kg_m2.zz == pytest.approx(yy, rel=1e-14)
    assert mass.inertia_initial_kg_m2.xx == pytest.approx(0.25 + 0.12, rel=1e-14)
    x_k = (32 * 0.75 + 34 * 2.90) / 66
    yy_k = 7.5 + 32 * (0.75 - x_k) ** 2 + 22.0 + 34 * (2.90 - x_k) ** 2
    assert mass.inertia_burnout_kg_m2 is not None
    assert mass.inertia_burnout_kg_m2.yy == pytest.approx(yy_k, rel=1e-14)


def test_the_stack_of_the_same_mass_models_is_composed_once(tmp_path: Path) -> None:
    """``stack_mass`` keeps its composition per mass models (frozen, compared by
    identity): the same object again for the same ones, a new one when a stage's mass
    is another model (a campaign's mass draw), equal to it composed afresh."""
    sc = load_scenario(_write(tmp_path, TEXT))
    assert sc.stages is not None
    first = stack_mass(sc.stages)
    assert stack_mass(list(sc.stages)) is first
    heavier = sc.stages[1].mass.model_copy(update={"initial_kg": 35.0})
    stages = [sc.stages[0], sc.stages[1].model_copy(update={"mass": heavier})]
    other = stack_mass(stages)
    assert other is not first and other.initial_kg == 54.0 + 35.0
    again = stack_mass([sc.stages[0], sc.stages[1].model_copy()])  # the same mass model
    assert again is first


@pytest.mark.parametrize(
    ("old", "new", "key", "expected"),
    [
        ("total_mass_kg = 88.0", "total_mass_kg = 90.0", "stack.total_mass_kg = 90.0",
         "add up to 88 kg (54 + 34)"),
        ('trigger = "burnout"', 'trigger = "staging"', "stages[0].separation.trigger = 'staging'",
         "'burnout', 'time' or 'apogee'"),
        ('trigger = "burnout"      #', 'trigger = "time"\ntime_s = 3.0 #',
         "stages[0].separation.delay_s = 0.5", 'not with trigger = "time"'),
        ('nozzle_position_m = 0.0', 'nozzle_position_m = 0.0\nignition_time_s = 1.0',
         "stages[0].separation.time_s = 0.5", "before the stage's motor ignites at 1 s"),
        ("max_time_s = 600.0", "max_time_s = 3.0", "stages[0].separation = 3.8",
         "at or after simulation.max_time_s = 3"),
        ("[stages.stack_aerodynamics]", "[stages.spare]", "stages[0].spare", "unknown key"),
        ("ignition_delay_s = 2.0 ", "ignition_delay_s = 2.0\n[stages.separation]\n"
         'trigger = "apogee"\n#', "stages[1].separation = 'apogee'", "nothing to separate from"),
        ('nozzle_position_m = 1.60', 'nozzle_position_m = 1.60\nignition_time_s = 1.0',
         "stages[1].motor.ignition_time_s = 1.0", "give stages[1].ignition_delay_s"),
        ('name = "booster"', 'name = "booster"\nignition_delay_s = 1.0',
         "stages[0].ignition_delay_s = 1.0", "not for the first stage"),
        ('name = "sustainer"', 'name = "booster"', "stages = ['booster', 'booster']",
         "stage names must differ"),
        ('file = "sustainer_motor.csv"', 'file = "missing.csv"', "file = 'missing.csv'",
         "no such file"),
        ("[stack]", "[vehicle]\nreference_diameter_m = 0.1\n[stack]", "vehicle = '(table)'",
         "give either [vehicle] or [[stages]]"),
        ("initial_kg = 34.0", "initial_kg = 34000.0", "stages[1].mass.initial_kg = 34000.0",
         "weighs"),  # grams: a plausibility bound of the stage alone
    ],
)  # fmt: skip
def test_bad_stage_input_is_one_named_line(
    tmp_path: Path, old: str, new: str, key: str, expected: str
) -> None:
    if "ignites at 1 s" in expected:  # a time trigger before the booster's ignition
        new_text = TEXT.replace('trigger = "burnout"      #', 'trigger = "time"\ntime_s = 0.5 #')
        new_text = new_text.replace("delay_s = 0.5\n", "", 1).replace(old, new, 1)
        path = _write(tmp_path, new_text)
        with pytest.raises((ScenarioError, ScenarioErrors)) as info:
            load_scenario(path)
        message = str(info.value)
        assert "\n" not in message
    else:
        message = _error(tmp_path, old, new)
    assert key in message
    assert expected in message


def test_missing_stack_aerodynamics_is_named(tmp_path: Path) -> None:
    start = TEXT.index("[stages.stack_aerodynamics]")
    end = TEXT.index("# ------", start)
    path = _write(tmp_path, TEXT[:start] + TEXT[end:])
    with pytest.raises((ScenarioError, ScenarioErrors)) as info:
        load_scenario(path)
    assert "stages[0].stack_aerodynamics = None: required below the top stage" in str(info.value)
