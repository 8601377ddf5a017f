"""A geometry prediction's warnings (``Prediction.warnings``: here ``design.fin_limits``'
thick fin) reach the user of ``sixdof fly`` and ``sixdof check`` as one ``warning: ...``
line each on stderr, as ``sixdof aero`` and a flight's own warnings print them. Before,
they were Python's ``.../predict.py:NNN: UserWarning: ...`` lines (and, under a caller
that records warnings, nothing at all)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from tests.unit.design.test_geometry_scenario import SCENARIO
from typer.testing import CliRunner

from sixdof.cli import app

REPO = Path(__file__).resolve().parents[3]

#: The geometry rocket with t = 0.05 m fins on its 0.1 m body: t/c = 0.05 / 0.15556 = 0.321 > 0.14
#: (fin_limits).
THICK = SCENARIO.replace("thickness_m = 0.004", "thickness_m = 0.05")
assert THICK != SCENARIO


PREFIX = "warning: fins[0]: thickness ratio t/c = 0.321 (thickness_m = 0.05 over"


def _scenario(tmp_path: Path) -> Path:
    path = tmp_path / "thick.toml"
    path.write_text(THICK)
    return path


def test_fly_prints_the_prediction_warning_once(tmp_path: Path) -> None:
    r = CliRunner().invoke(app, ["fly", str(_scenario(tmp_path)), "--out", str(tmp_path / "o")])
    assert r.exit_code == 0, r.output
    lines = r.stderr.splitlines()
    assert sum(x.startswith(PREFIX) for x in lines) == 1, r.stderr
    assert "UserWarning" not in r.stderr and "predict.py" not in r.stderr
    assert all(x.startswith(("warning: ", "compiling")) for x in lines), r.stderr


def test_check_in_a_shell_prints_warning_lines_only(tmp_path: Path) -> None:
    """The console command (Python's own warning display not replaced by a test runner)."""
    env = {**os.environ, "PYTHONPATH": str(REPO / "src")}
    command = [sys.executable, "-m", "sixdof.cli", "check", str(_scenario(tmp_path))]
    done = subprocess.run(command, capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr
    lines = done.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(PREFIX), done.stderr
    assert "t/c <= 0.14" in lines[0]


def test_mc_run_in_a_shell_prints_the_nominal_prediction_warning_line(tmp_path: Path) -> None:
    """A campaign on the same design: the nominal prediction's note, not Python's display."""
    campaign = tmp_path / "campaign.toml"
    campaign.write_text(
        f'name = "thick"\nscenario = "{_scenario(tmp_path).name}"\nseed = 1\nruns = 2\n'
        "chunk_size = 2\n"
    )
    env = {**os.environ, "PYTHONPATH": str(REPO / "src")}
    command = [sys.executable, "-m", "sixdof.cli", "mc", "run", str(campaign)]
    command += ["--out", str(tmp_path / "mc")]
    done = subprocess.run(command, capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr
    lines = [x for x in done.stderr.splitlines() if x.startswith("warning: ")]
    assert len(lines) == 1 and lines[0].startswith(PREFIX), done.stderr
    assert "UserWarning" not in done.stderr and "predict.py" not in done.stderr
