"""examples/two_stage/mission_scenario.toml (issue 12 "done when"): a two-stage rocket
and its payload section land at three points under their own canopies in the weather of
a real sounding, to the figures its README prints; a reduced campaign over four real
soundings draws three ellipses in summary.json, the bodies' impact map and the KML."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from tests.conftest import REPO
from typer.testing import CliRunner

import sixdof
from sixdof.cli import app
from sixdof.mission import fly_mission

EXAMPLE = REPO / "examples" / "two_stage"
#: README.md "Mission" table: landing downrange, cross-range (0.1 m), time (0.01 s),
#: speed (0.01 m/s), apogee (0.1 m), as printed.
README = {
    "booster": (1068.0, 1901.1, 130.30, 46.85, 6120.2, "streamer"),
    "sustainer": (3724.8, 18528.7, 838.31, 6.00, 28726.1, "main"),
    "payload": (4179.4, 15904.0, 751.33, 6.87, 28726.1, "main"),
}
BODIES = tuple(README)


def test_mission_example_lands_three_bodies_at_its_readme_figures() -> None:
    mission = fly_mission(sixdof.load_scenario(EXAMPLE / "mission_scenario.toml"), record=False)
    assert [s["trigger"] for s in mission.separations] == ["burnout", "apogee"]
    assert mission.separations[1]["time_s"] == pytest.approx(71.154, abs=5e-4)
    for name, (x, y, t, v, apogee, last) in README.items():
        s = mission.bodies[name].summary
        assert s["status"] == "landing" and s["status_message"] == f"landing under {last}"
        assert s["recovery"]["warnings"] == []
        landing = s["landing"]
        assert landing["x_m"] == pytest.approx(x, abs=0.06)
        assert landing["y_m"] == pytest.approx(y, abs=0.06)
        assert landing["time_s"] == pytest.approx(t, abs=0.006)
        assert landing["speed_m_s"] == pytest.approx(v, abs=0.006)
        assert s["apogee_m"] == pytest.approx(apogee, abs=0.06)
    # the payload and the sustainer open their drogues at the separation (apogee passed)
    t_sep = mission.separations[1]["time_s"]
    for name, lag in (("sustainer", 2.0), ("payload", 1.0)):
        drogue = mission.bodies[name].summary["recovery"]["devices"][0]
        assert drogue["fired"]["time_s"] == pytest.approx(t_sep, abs=1e-9)
        assert drogue["deployment"]["time_s"] == pytest.approx(t_sep + lag, abs=1e-9)


def test_reduced_mission_campaign_draws_three_ellipses(tmp_path: Path) -> None:
    """20 runs over the four soundings: every run lands all three bodies; one dispersion
    block with 1/2/3-sigma ellipses per body, three body ellipse sets in impacts.kml,
    the bodies' impact map written, landing columns filled."""
    import pandas as pd

    folder = tmp_path / "examples" / "two_stage"
    shutil.copytree(EXAMPLE, folder)
    (tmp_path / "tests").symlink_to(REPO / "tests")  # the soundings, ../../tests/data
    campaign = folder / "mission_campaign.toml"
    text = campaign.read_text().replace("runs = 200", "runs = 20")
    campaign.write_text(text.replace('chunk_size = "auto"', "chunk_size = 10"))
    out = tmp_path / "out"
    args = ["mc", "run", str(campaign), "--out", str(out), "--workers", "1", "--export", "kml"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["ok"] == 20
    assert set(summary["bodies"]) == set(BODIES)
    for block in summary["bodies"].values():
        assert [e["n_sigma"] for e in block["ellipses"]] == [1.0, 2.0, 3.0]
        assert all(e["semi_major_m"] > e["semi_minor_m"] > 0.0 for e in block["ellipses"])
    kml = (out / "impacts.kml").read_text()
    for name in BODIES:
        assert f"<name>{name} 3 sigma ellipse</name>" in kml
    assert (out / "impact_map_bodies.png").stat().st_size > 10_000
    results = pd.read_parquet(out / "results.parquet")
    for name in BODIES:
        assert results[f"body.{name}.landing_speed_m_s"].between(1.0, 80.0).all()
        assert (results[f"body.{name}.landing_drift_m"] > 0.0).all()
        # the descent rate is the vertical part of the speed over the ground
        rate = results[f"body.{name}.landing_descent_rate_m_s"]
        assert ((rate > 0.0) & (rate <= results[f"body.{name}.landing_speed_m_s"])).all()
    top = results["landing_descent_rate_m_s"]  # the top stage's, as its other columns
    assert (top == results["body.payload.landing_descent_rate_m_s"]).all()
    assert results["weather.source"].nunique() > 1
