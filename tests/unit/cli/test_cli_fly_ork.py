"""``sixdof fly DESIGN.ork --motors DIR``: an OpenRocket design to a flight in one command
(issue 10: each starting point to a flight with one documented command). The import is
``sixdof ork``'s, written into OUT/scenario/, and the flight that of
``sixdof fly OUT/scenario/scenario.toml``; before, ``fly`` read the .ork as a TOML file."""

from __future__ import annotations

import zipfile
from pathlib import Path

import pytest
from typer.testing import CliRunner

from sixdof.cli import app

REPO = Path(__file__).resolve().parents[3]
DESIGNS = REPO.parent / "shared" / "designs" / "openrocket"
SIMPLE = DESIGNS / "A simple model rocket.ork"
TWO = DESIGNS / "Two stage high power rocket.ork"
MOTORS = REPO / "tests" / "data" / "motors"

runner = CliRunner()


def _files(directory: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(directory)): p.read_bytes()
        for p in sorted(directory.rglob("*"))
        if p.is_file()
    }


@pytest.mark.parametrize(
    ("design", "config"), [(SIMPLE, ["--config", "B4"]), (TWO, [])], ids=["simple", "two_stage"]
)
def test_one_command_flies_as_the_two_commands(tmp_path: Path, design: Path, config: list[str]):
    """The results (every summary and table, bit for bit) of ``fly DESIGN.ork`` are those of
    ``ork`` + ``fly scenario.toml``; its OUT/scenario/ holds the files ``ork`` writes (the
    scenario's ``# fly:`` comment naming where it is) and flies to the same results again."""
    imported, two, one, again = (tmp_path / n for n in ("imported", "two", "one", "again"))
    motors = ["--motors", str(MOTORS)]
    r = runner.invoke(app, ["ork", str(design), *motors, *config, "--out", str(imported)])
    assert r.exit_code == 0, r.output
    r = runner.invoke(app, ["fly", str(imported / "scenario.toml"), "--out", str(two)])
    assert r.exit_code == 0, r.output
    r = runner.invoke(app, ["fly", str(design), *motors, *config, "--out", str(one)])
    assert r.exit_code == 0, r.output
    scenario = one / "scenario" / "scenario.toml"
    assert f"to edit it and fly it again: sixdof fly {scenario} --out DIR" in r.stdout
    results = _files(one)
    imported_here = {k.removeprefix("scenario/"): results.pop(k) for k in list(results)
                     if k.startswith("scenario/")}  # fmt: skip
    assert results == _files(two)  # summary.json, trajectories: bit for bit
    expected = _files(imported)
    comment = f"# fly: sixdof fly {imported / 'scenario.toml'}\n".encode()
    assert comment in expected["scenario.toml"]
    expected["scenario.toml"] = expected["scenario.toml"].replace(
        comment, f"# fly: sixdof fly {scenario}\n".encode()
    )
    assert imported_here == expected
    r = runner.invoke(app, ["fly", str(scenario), "--out", str(again)])
    assert r.exit_code == 0, r.output
    assert _files(again) == results


def _one_error(args: list[str]) -> str:
    r = runner.invoke(app, args)
    assert r.exit_code == 2, r.output
    lines = r.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), r.stderr
    return lines[0]


def test_ork_options_with_a_scenario_and_an_ork_without_motors(tmp_path: Path) -> None:
    scenario = REPO / "examples" / "generic_122mm" / "scenario.toml"
    out = tmp_path / "out"
    line = _one_error(["fly", str(scenario), "--motors", str(MOTORS), "--out", str(out)])
    assert line == (
        f"error: {scenario}: --motors = '{MOTORS}': only for an OpenRocket .ork design; "
        "a scenario names its motor in [vehicle.motor]"
    )
    line = _one_error(["fly", str(scenario), "--config", "B4", "--out", str(out)])
    assert line.startswith(f"error: {scenario}: --config = 'B4': only for an OpenRocket .ork")
    line = _one_error(["fly", str(SIMPLE), "--out", str(out)])
    assert line == (
        f"error: {SIMPLE}: --motors = None: expected the directory of the design's motor "
        "files (.eng/.rse) to fly it: sixdof fly DESIGN.ork --motors DIR --out OUT"
    )
    assert not out.exists()


def _edited_two_stage(tmp_path: Path) -> Path:
    """The two-stage design separating at the I357T-14's charge, 14 s after its burnout,
    with the sustainer lit at burnout (hot staging): refused after the stack files of the
    import are written (``openrocket_stages.staging_times``)."""
    with zipfile.ZipFile(TWO) as z:
        text = z.read("rocket.ork").decode()
    old = "<separationevent>upperignition</separationevent>"
    assert old in text
    path = tmp_path / "hot.ork"
    path.write_text(text.replace(old, "<separationevent>ejection</separationevent>"))
    return path


def test_a_failed_import_leaves_nothing(tmp_path: Path) -> None:
    hot = _edited_two_stage(tmp_path)
    out = tmp_path / "new" / "out"
    line = _one_error(["fly", str(hot), "--motors", str(MOTORS), "--config", "I357T",
                       "--out", str(out)])  # fmt: skip
    assert "(hot staging)" in line
    assert not (tmp_path / "new").exists()  # the directories it made, removed
    empty = tmp_path / "empty"
    empty.mkdir()
    line = _one_error(["fly", str(SIMPLE), "--motors", str(empty), "--out", str(out)])
    assert "not found in" in line
    assert not (tmp_path / "new").exists()
    # an earlier import kept whole when the new one (--overwrite) fails
    kept = tmp_path / "kept"
    r = runner.invoke(app, ["ork", str(SIMPLE), "--motors", str(MOTORS), "--config", "B4",
                            "--out", str(kept / "scenario")])  # fmt: skip
    assert r.exit_code == 0, r.output
    before = _files(kept)
    _one_error(["fly", str(hot), "--motors", str(MOTORS), "--config", "I357T", "--out",
                str(kept), "--overwrite"])  # fmt: skip
    assert _files(kept) == before
    assert [p.name for p in kept.iterdir()] == ["scenario"]  # no staging directory left


def test_an_earlier_import_needs_overwrite(tmp_path: Path) -> None:
    out = tmp_path / "out"
    (out / "scenario").mkdir(parents=True)
    (out / "scenario" / "scenario.toml").write_text("# mine\n")
    args = ["fly", str(SIMPLE), "--motors", str(MOTORS), "--config", "A8", "--out", str(out)]
    line = _one_error(args)
    assert line == (
        f"error: {out}: holds earlier results (scenario/scenario.toml); expected a new or "
        "empty directory, or --overwrite to replace them"
    )
    assert (out / "scenario" / "scenario.toml").read_text() == "# mine\n"
    r = runner.invoke(app, [*args, "--overwrite"])
    assert r.exit_code == 0, r.output
    assert "Estes_A8.eng" in (out / "scenario" / "scenario.toml").read_text()


def test_ctrl_c_during_the_import_leaves_nothing(tmp_path: Path, monkeypatch) -> None:
    """A Ctrl-C while the import writes: ``interrupted``, exit 130, its files removed."""
    import sixdof.design.openrocket_flight as flight

    real = flight.import_design

    def interrupted(*args, **kw):
        real(*args, **kw)  # the files written, then the Ctrl-C
        raise KeyboardInterrupt

    monkeypatch.setattr(flight, "import_design", interrupted)
    out = tmp_path / "a" / "out"
    args = ["fly", str(SIMPLE), "--motors", str(MOTORS), "--config", "B4", "--out", str(out)]
    r = runner.invoke(app, args)
    assert r.exit_code == 130 and r.stderr.strip() == "interrupted", r.output
    assert not (tmp_path / "a").exists()
