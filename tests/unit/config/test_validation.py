"""Scenario validation: bad input stops with the file, key, value and what was expected."""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any

import pytest
import tomli_w
from hypothesis import given
from hypothesis import strategies as st
from tests.conftest import MINIMAL_ROCKET

from sixdof import ScenarioError, ScenarioErrors, load_scenario
from sixdof.config.load import validate_scenario


def _write(tmp_path: Path, raw: dict[str, Any], name: str = "scenario.toml") -> Path:
    path = tmp_path / name
    path.write_text(tomli_w.dumps(raw), encoding="utf-8")
    return path


def _message(tmp_path: Path, raw: dict[str, Any]) -> str:
    path = _write(tmp_path, raw)
    with pytest.raises((ScenarioError, ScenarioErrors)) as info:
        load_scenario(path)
    text = str(info.value)
    assert str(path) in text, text
    return text


def test_valid_scenario_loads(tmp_path: Path, rocket_dict: dict[str, Any]) -> None:
    scenario = load_scenario(_write(tmp_path, rocket_dict))
    assert scenario.vehicle.mass.initial_kg == 10.0
    assert scenario.simulation.integrator == "adaptive"


def test_negative_mass_names_key_and_value(tmp_path: Path, rocket_dict: dict[str, Any]) -> None:
    rocket_dict["vehicle"]["mass"]["initial_kg"] = -3.0
    text = _message(tmp_path, rocket_dict)
    assert "vehicle.mass.initial_kg = -3.0" in text and "greater than 0" in text


def test_unknown_key_is_rejected(tmp_path: Path, rocket_dict: dict[str, Any]) -> None:
    rocket_dict["launch"]["elevaton_deg"] = 45.0
    text = _message(tmp_path, rocket_dict)
    assert "launch.elevaton_deg = 45.0" in text and "unknown key" in text


@pytest.mark.parametrize(
    ("key", "value", "expected"),
    [
        ("integrator", "rk45", "'adaptive', 'bs3' or 'rk4'"),
        ("integration_axes", "rolling", "'non_rolling' or 'body'"),
    ],
)
def test_choice_keys_are_named_in_full(
    tmp_path: Path, rocket_dict: dict[str, Any], key: str, value: str, expected: str
) -> None:
    """Keys starting like a type name ("int...") keep their place in the message."""
    rocket_dict["simulation"] = {key: value}
    text = _message(tmp_path, rocket_dict)
    assert f"simulation.{key} = '{value}'" in text and expected in text, text


def test_missing_key_is_named(tmp_path: Path, rocket_dict: dict[str, Any]) -> None:
    del rocket_dict["vehicle"]["reference_diameter_m"]
    assert "vehicle.reference_diameter_m" in _message(tmp_path, rocket_dict)


def test_thrust_times_not_increasing(tmp_path: Path, rocket_dict: dict[str, Any]) -> None:
    rocket_dict["vehicle"]["motor"]["time_s"] = [0.0, 1.0, 0.5, 2.0]
    text = _message(tmp_path, rocket_dict)
    assert "vehicle.motor.time_s" in text and "time_s[2] = 0.5 follows 1.0" in text


def test_nan_in_table(tmp_path: Path, rocket_dict: dict[str, Any]) -> None:
    rocket_dict["vehicle"]["aerodynamics"]["coefficients"]["cx0"] = [-0.4, float("nan"), -0.4]
    assert "vehicle.aerodynamics.coefficients.cx0" in _message(tmp_path, rocket_dict)


def test_table_of_wrong_shape(tmp_path: Path, rocket_dict: dict[str, Any]) -> None:
    rocket_dict["vehicle"]["aerodynamics"]["coefficients"]["cm_alpha"] = [1.0, 2.0]
    text = _message(tmp_path, rocket_dict)
    assert "coefficients.cm_alpha = [1.0, 2.0]" in text and "shape (2,)" in text


def test_unknown_coefficient(tmp_path: Path, rocket_dict: dict[str, Any]) -> None:
    rocket_dict["vehicle"]["aerodynamics"]["coefficients"]["cm_q"] = -100.0
    assert "cm_q" in _message(tmp_path, rocket_dict)


def test_propellant_not_below_mass(tmp_path: Path, rocket_dict: dict[str, Any]) -> None:
    rocket_dict["vehicle"]["mass"]["propellant_kg"] = 12.0
    text = _message(tmp_path, rocket_dict)
    assert "vehicle.mass.propellant_kg = 12.0" in text


def test_inertia_not_physical(tmp_path: Path, rocket_dict: dict[str, Any]) -> None:
    rocket_dict["vehicle"]["mass"]["inertia_initial_kg_m2"] = {"xx": 5.0, "yy": 1.0, "zz": 1.0}
    assert "triangle inequality" in _message(tmp_path, rocket_dict)


def test_unreadable_file(tmp_path: Path) -> None:
    missing = tmp_path / "nope.toml"
    with pytest.raises(ScenarioError, match="cannot read"):
        load_scenario(missing)


def test_invalid_toml(tmp_path: Path) -> None:
    path = tmp_path / "broken.toml"
    path.write_text("[vehicle\n", encoding="utf-8")
    with pytest.raises(ScenarioError, match="not valid TOML"):
        load_scenario(path)


def test_missing_data_file(tmp_path: Path, rocket_dict: dict[str, Any]) -> None:
    rocket_dict["vehicle"]["motor"] = {"file": "missing.eng"}
    text = _message(tmp_path, rocket_dict)
    assert "missing.eng" in text and "no such file" in text


def test_motor_file_is_inlined(tmp_path: Path, rocket_dict: dict[str, Any]) -> None:
    (tmp_path / "m.csv").write_text("time_s,thrust_n\n0,0\n0.5,100\n1.0,0\n", encoding="utf-8")
    rocket_dict["vehicle"]["motor"] = {"file": "m.csv", "thrust_scale": 2.0}
    scenario = load_scenario(_write(tmp_path, rocket_dict))
    assert scenario.vehicle.motor is not None
    assert scenario.vehicle.motor.thrust_n == [0.0, 100.0, 0.0]


def test_wind_pairs_must_be_complete(rocket_dict: dict[str, Any]) -> None:
    rocket_dict["wind"] = {"model": "table", "altitude_m": [0.0, 1000.0], "speed_m_s": [1, 2]}
    with pytest.raises(ScenarioErrors, match="wind.from_direction_deg"):
        validate_scenario(rocket_dict)


def test_wind_column_length(rocket_dict: dict[str, Any]) -> None:
    rocket_dict["wind"] = {
        "model": "table",
        "altitude_m": [0.0, 1000.0],
        "north_m_s": [1.0],
        "east_m_s": [0.0, 1.0],
    }
    with pytest.raises(ScenarioErrors, match="wind.north_m_s"):
        validate_scenario(rocket_dict)


@given(st.floats(allow_nan=True, allow_infinity=True).filter(lambda x: not 0.0 < x < math.inf))
def test_any_non_positive_or_non_finite_diameter_is_rejected(value: float) -> None:
    """Property: reference_diameter_m must be a positive finite number, nothing else loads."""
    raw = copy.deepcopy(MINIMAL_ROCKET)
    raw["vehicle"]["reference_diameter_m"] = value
    with pytest.raises(ScenarioErrors) as info:
        validate_scenario(raw)
    assert "vehicle.reference_diameter_m" in str(info.value)


@given(st.lists(st.floats(min_value=0.0, max_value=100.0), min_size=2, max_size=8))
def test_thrust_times_accepted_iff_strictly_increasing(times: list[float]) -> None:
    """Property: a thrust curve validates exactly when its times strictly increase."""
    raw = copy.deepcopy(MINIMAL_ROCKET)
    raw["vehicle"]["motor"] = {"time_s": times, "thrust_n": [10.0] * len(times)}
    increasing = all(b > a for a, b in zip(times, times[1:], strict=False))
    if increasing:
        validate_scenario(raw)
    else:
        with pytest.raises(ScenarioErrors, match="strictly increasing"):
            validate_scenario(raw)
