"""Which sampled inputs drive the impact dispersion of a campaign.

Two standard sampling-based measures, from the results table alone (no extra runs;
Saltelli et al., *Global Sensitivity Analysis: The Primer*, 2008, §1.2.5 and §6.2):

* the **Spearman rank correlation** of each input with the output (monotonic
  dependence, insensitive to non-linear but monotonic responses);
* the **standardised regression coefficient** SRC_i = b_i sigma_i / sigma_y of a linear
  least-squares fit of the output on all inputs together, with its R^2. For independent
  inputs and R^2 near 1, SRC_i^2 is the share of the output variance due to input i, and
  the shares add up to R^2. Inputs derived from others (e.g. ``thrust_impulse_n_s`` of the
  thrust quadrilateral) are correlated with them, and their SRCs share the effect.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd
from scipy.stats import spearmanr

#: Columns of a results table that are not sampled inputs.
BOOKKEEPING = ("run", "status", "reason")
#: The outputs whose sensitivity is reported by default: downrange and cross-range impact.
OUTPUTS = ("impact_x_m", "impact_y_m")


def sampled_inputs(results: pd.DataFrame, outputs: Sequence[str]) -> list[str]:
    """The numeric input columns of a results table that vary between the ok runs."""
    from sixdof.dispersion.runner import OUTPUT_COLUMNS

    ok = results[results["status"].astype(str) == "ok"]
    skip = set(BOOKKEEPING) | set(OUTPUT_COLUMNS) | set(outputs)
    return [
        c
        for c in results.columns
        if c not in skip
        and pd.api.types.is_numeric_dtype(results[c])
        and np.nanstd(ok[c].to_numpy(float)) > 0.0
    ]


def output_sensitivity(inputs: np.ndarray, output: np.ndarray) -> dict[str, Any]:
    """Spearman rho and SRC of each column of ``inputs`` [n, k] for ``output`` [n], and R^2
    of the linear fit (None where the output does not vary)."""
    n, k = inputs.shape
    if n < k + 2 or np.std(output) == 0.0:
        return {"r2": None, "spearman": [None] * k, "src": [None] * k}
    rho = [float(spearmanr(inputs[:, j], output).statistic) for j in range(k)]
    design = np.column_stack([np.ones(n), inputs])
    coef, *_ = np.linalg.lstsq(design, output, rcond=None)
    residual = output - design @ coef
    r2 = 1.0 - float(residual @ residual) / float(((output - output.mean()) ** 2).sum())
    src = coef[1:] * inputs.std(axis=0, ddof=1) / output.std(ddof=1)
    return {"r2": r2, "spearman": rho, "src": [float(s) for s in src]}


def input_sensitivity(
    results: pd.DataFrame, outputs: Sequence[str] = OUTPUTS
) -> dict[str, dict[str, Any]]:
    """For each output: ``r2`` and ``inputs``, a list of ``{input, spearman, src,
    variance_share}`` (variance_share = SRC^2) sorted by |SRC|, largest first, from the ok
    runs with every value finite. Empty when nothing was sampled."""
    names = sampled_inputs(results, outputs)
    if not names:
        return {}
    ok = results[results["status"].astype(str) == "ok"][[*names, *outputs]]
    ok = ok[np.isfinite(ok.to_numpy(float)).all(axis=1)]
    x = ok[names].to_numpy(float)
    report: dict[str, dict[str, Any]] = {}
    for output in outputs:
        found = output_sensitivity(x, ok[output].to_numpy(float))
        rows = [
            {
                "input": name,
                "spearman": rho,
                "src": src,
                "variance_share": None if src is None else src * src,
            }
            for name, rho, src in zip(names, found["spearman"], found["src"], strict=True)
        ]
        rows.sort(key=lambda row: -abs(row["src"] or 0.0))
        report[output] = {"r2": found["r2"], "runs": len(ok), "inputs": rows}
    return report
