"""Input sensitivities of a campaign table against closed forms for a linear model with
normal inputs: y = 3 a + b + e, a, b, e independent N(0, 1), so
SRC_a = 3/sqrt(11), SRC_b = 1/sqrt(11), R^2 = 10/11, and the Spearman correlation of a
bivariate normal pair with Pearson r is (6/pi) asin(r/2) (Kendall & Gibbons 1990, §9.3)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from sixdof.dispersion.sensitivity import input_sensitivity

N = 4000
# Sampling standard errors at n = 4000 are ~0.005 (SRC, R^2) and ~0.003 (Spearman);
# the tolerances are about five of them.
TOL_SRC, TOL_RHO = 0.025, 0.015


def _table(n: int = N, seed: int = 3) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    a, b, e = rng.normal(size=(3, n))
    return pd.DataFrame(
        {
            "run": np.arange(n),
            "status": "ok",
            "reason": "",
            "a": a,
            "b": b,
            "constant": np.full(n, 2.0),
            "impact_x_m": 3.0 * a + b + e,
            "impact_y_m": rng.normal(size=n),  # depends on nothing
            "apogee_m": rng.normal(size=n),  # an output, never an input
        }
    )


def test_linear_model_closed_forms():
    report = input_sensitivity(_table())["impact_x_m"]
    rows = {r["input"]: r for r in report["inputs"]}
    assert set(rows) == {"a", "b"}  # no bookkeeping, output or constant column
    assert [r["input"] for r in report["inputs"]] == ["a", "b"]  # by |SRC|
    assert rows["a"]["src"] == pytest.approx(3.0 / math.sqrt(11.0), abs=TOL_SRC)
    assert rows["b"]["src"] == pytest.approx(1.0 / math.sqrt(11.0), abs=TOL_SRC)
    assert report["r2"] == pytest.approx(10.0 / 11.0, abs=TOL_SRC)
    for name, r in (("a", 3.0 / math.sqrt(11.0)), ("b", 1.0 / math.sqrt(11.0))):
        expected = 6.0 / math.pi * math.asin(r / 2.0)
        assert rows[name]["spearman"] == pytest.approx(expected, abs=TOL_RHO)
    shares = sum(r["variance_share"] for r in report["inputs"])
    assert shares == pytest.approx(report["r2"], abs=TOL_SRC)  # independent inputs


def test_output_that_depends_on_nothing_has_no_share():
    report = input_sensitivity(_table())["impact_y_m"]
    assert report["r2"] < 20 * 2 / (N - 1)  # E[R^2] = k/(n-1) for k inputs and pure noise
    for row in report["inputs"]:
        assert abs(row["src"]) < 4.0 / math.sqrt(N)
        assert abs(row["spearman"]) < 4.0 / math.sqrt(N)


def test_failed_and_non_finite_runs_are_left_out():
    table = _table(n=400)
    table.loc[:49, "status"] = "failed"
    table.loc[50:59, "impact_x_m"] = np.nan
    table.loc[:49, "a"] = 1e9  # a failed run's inputs must not count
    report = input_sensitivity(table)["impact_x_m"]
    assert report["runs"] == 340
    rows = {r["input"]: r for r in report["inputs"]}
    assert rows["a"]["src"] == pytest.approx(3.0 / math.sqrt(11.0), abs=0.08)


def test_input_constant_among_the_usable_runs_is_left_out():
    """An input that varies only in runs that are dropped (failed, non-finite) is constant
    among the rest: it is not reported (no NaN correlation in summary.json)."""
    table = _table(n=200)
    table["c"] = 1.0
    table.loc[:9, "c"] = np.linspace(2.0, 3.0, 10)
    table.loc[:9, "impact_x_m"] = np.nan
    report = input_sensitivity(table)["impact_x_m"]
    assert {r["input"] for r in report["inputs"]} == {"a", "b"}
    assert report["runs"] == 190


def test_adjusted_r2_removes_the_chance_fit_of_few_runs():
    """Pure noise on 2 inputs with 12 runs: R^2 is high by chance (E = k/(n-1) = 0.18), the
    adjusted R^2 is not (E = 0). Averaged over 200 tables, within 4 standard errors."""
    r2, adjusted = [], []
    for seed in range(200):
        table = _table(n=12, seed=seed)
        block = input_sensitivity(table)["impact_y_m"]
        r2.append(block["r2"])
        adjusted.append(block["r2_adjusted"])
    assert np.mean(r2) == pytest.approx(2.0 / 11.0, abs=4 * np.std(r2) / math.sqrt(200))
    assert np.mean(adjusted) == pytest.approx(0.0, abs=4 * np.std(adjusted) / math.sqrt(200))


def test_nothing_sampled_gives_an_empty_report():
    table = _table(n=50).drop(columns=["a", "b"])
    assert input_sensitivity(table) == {}


def test_too_few_runs_for_the_regression():
    report = input_sensitivity(_table(n=3))["impact_x_m"]
    assert report["r2"] is None and report["r2_adjusted"] is None
    assert all(r["src"] is None and r["variance_share"] is None for r in report["inputs"])
