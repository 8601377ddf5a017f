"""`sixdof mc run | stats | replay` on a small campaign."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pandas as pd
import pytest
import tomli_w
from typer.testing import CliRunner

from sixdof.cli import app

runner = CliRunner()


@pytest.fixture
def campaign(tmp_path: Path, rocket_dict: dict[str, Any]) -> Path:
    (tmp_path / "rocket.toml").write_text(tomli_w.dumps(rocket_dict), encoding="utf-8")
    spec = {
        "name": "cli",
        "scenario": "rocket.toml",
        "seed": 11,
        "runs": 6,
        "chunk_size": 3,
        "uncertainty": [
            {"path": "launch.elevation_deg", "sigma": 2.0},
            {"path": "vehicle.motor.thrust_n", "mode": "scale", "sigma": 0.05},
        ],
    }
    path = tmp_path / "campaign.toml"
    path.write_text(tomli_w.dumps(spec), encoding="utf-8")
    return path


def test_run_stats_replay(campaign: Path, tmp_path: Path) -> None:
    out = tmp_path / "mc"
    result = runner.invoke(app, ["mc", "run", str(campaign), "--out", str(out), "--workers", "1"])
    assert result.exit_code == 0, result.output
    results = pd.read_parquet(out / "results.parquet")
    assert list(results["run"]) == list(range(6)) and (results["status"] == "ok").all()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["runs"] == 6 and summary["cep_m"]["about_aim"]["value"] > 0.0
    assert (out / "impact_map.png").stat().st_size > 1000
    assert (out / "sensitivity.png").stat().st_size > 1000
    sampled = {r["input"] for r in summary["sensitivity"]["impact_x_m"]["inputs"]}
    assert sampled == {"launch.elevation_deg", "vehicle.motor.thrust_n"}

    stats = runner.invoke(app, ["mc", "stats", str(out)])
    assert stats.exit_code == 0, stats.output
    assert json.loads(stats.output)["ok"] == 6
    assert json.loads(stats.output)["sensitivity"] == summary["sensitivity"]

    replay_dir = tmp_path / "run4"
    replay = runner.invoke(
        app, ["mc", "replay", str(campaign), "--run", "4", "--out", str(replay_dir)]
    )
    assert replay.exit_code == 0, replay.output
    alone = json.loads((replay_dir / "summary.json").read_text())
    row = results.set_index("run").loc[4]
    # the same run flown alone lands where the campaign recorded it (same inputs, same loop)
    assert alone["impact"]["x_m"] == pytest.approx(row["impact_x_m"], abs=1e-9)
    assert alone["impact"]["y_m"] == pytest.approx(row["impact_y_m"], abs=1e-9)
    inputs = json.loads((replay_dir / "inputs.json").read_text())
    assert inputs["launch.elevation_deg"] == pytest.approx(row["launch.elevation_deg"])
    assert (replay_dir / "scenario.toml").is_file()


def test_rerun_into_existing_results_is_refused(campaign: Path, tmp_path: Path) -> None:
    out = tmp_path / "mc"
    assert (
        runner.invoke(
            app, ["mc", "run", str(campaign), "--out", str(out), "--workers", "1", "--no-plots"]
        ).exit_code
        == 0
    )
    again = runner.invoke(app, ["mc", "run", str(campaign), "--out", str(out), "--workers", "1"])
    assert again.exit_code == 2 and "--resume" in again.output


def test_bad_campaign_path_is_reported(tmp_path: Path, campaign: Path) -> None:
    text = campaign.read_text().replace("launch.elevation_deg", "launch.elevation")
    campaign.write_text(text)
    result = runner.invoke(app, ["mc", "run", str(campaign), "--out", str(tmp_path / "x")])
    assert result.exit_code == 2
    assert "uncertainty[0].path" in result.output and "launch.elevation" in result.output
