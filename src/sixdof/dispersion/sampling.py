"""Sampling of campaign runs: run i's inputs depend only on (seed, i).

Each run draws from its own generator, ``PCG64(SeedSequence(seed, spawn_key=(i,)))``, in
the fixed order of the expanded uncertainty list, then the thrust quadrilateral, then the
weather source (``weather_draw``), so a run can be flown again alone and a campaign gives
the same results however it is split among workers. The draws are applied to the drawn
weather's base scenario (the base itself without ``[weather]``).
"""

from __future__ import annotations

import math
import re
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from scipy.special import ndtr, ndtri

from sixdof.config.load import load_scenario, read_toml, validate_model, validate_scenario
from sixdof.config.models import Scenario, curve_impulse
from sixdof.dispersion.campaign import Campaign, ThrustQuadrilateral, Uncertainty
from sixdof.dispersion.fingerprint import data_files
from sixdof.dispersion.geometry_draws import GEOMETRY, read_geometry, with_geometry
from sixdof.dispersion.sigma_draws import SIGMA_PATH, apply_sigma_draws, check_tied, tied_paths
from sixdof.dispersion.weather_draw import WEATHER_COLUMNS, WeatherSet, as_lists, prepare_weather
from sixdof.errors import ScenarioError

WIND_PSEUDO = ("wind.speed_scale", "wind.direction_offset_deg")
_TOKEN = re.compile(r"([^.\[\]]+)|\[(\d+)\]")


@dataclass(frozen=True)
class PreparedCampaign:
    """A campaign checked against its base scenario, ready to sample.

    ``base`` is the validated base scenario as plain data; ``draws`` the uncertainties
    with wildcards expanded into concrete paths, in draw order; ``files`` every file read
    to make it (campaign, base scenario, the scenario's data files, the weather files),
    for ``campaign.json``; ``weather`` the sources of a ``[weather]`` table, read;
    ``geometry`` the scenario's raw ``[vehicle.geometry]`` when a draw perturbs it
    (``geometry_draws``: each such run predicts its aerodynamic table again).
    ``key`` names this preparation in the processes that fly it (a copy sent to a worker
    keeps it), for the per-process plans of ``fast_runs``. ``chunks``: the runs per chunk
    when the campaign's ``chunk_size`` is "auto", once resolved (``chunking.resolved``).
    """

    campaign: Campaign
    source: Path
    base: dict[str, Any]
    draws: tuple[tuple[Uncertainty, str], ...]
    files: tuple[Path, ...] = ()
    weather: WeatherSet | None = None
    geometry: dict[str, Any] | None = None
    chunks: int | None = None
    key: str = field(default_factory=lambda: uuid.uuid4().hex, init=False, compare=False)

    @property
    def input_columns(self) -> list[str]:
        columns = [path for _, path in self.draws]
        if self.campaign.thrust_quadrilateral is not None:
            columns += [f"thrust_t{k}_s" for k in range(1, 5)]
            columns += [f"thrust_f{k}_n" for k in range(1, 5)]
            columns += ["thrust_impulse_n_s"]
        if self.weather is not None:
            columns += list(WEATHER_COLUMNS)
        return columns

    @property
    def text_columns(self) -> tuple[str, ...]:
        """Input columns that hold text (the others are floats)."""
        return WEATHER_COLUMNS[1:] if self.weather is not None else ()


def load_campaign(path: str | Path) -> PreparedCampaign:
    """Read, validate and prepare a campaign file; every problem is reported before any
    run, naming the file, the key and the value."""
    path = Path(path)
    campaign = validate_model(Campaign, read_toml(path, what="a TOML campaign"), path)
    return prepare(campaign, path)


def prepare(campaign: Campaign, source: Path) -> PreparedCampaign:
    """Resolve the base scenario, expand wildcards, check paths and constraints."""
    scenario_path = campaign.scenario_path(source.parent)
    scenario = load_scenario(scenario_path)
    base = as_lists(scenario.model_dump(mode="python"))
    for name in ("simulation", "launch"):
        if getattr(campaign, name):
            base[name] = {**base[name], **getattr(campaign, name)}
            base = as_lists(validate_scenario(base, source).model_dump(mode="python"))
    weather = prepare_weather(campaign.weather, source, base) if campaign.weather else None
    geometry = (
        read_geometry(scenario_path)
        if any(u.path.startswith(GEOMETRY) for u in campaign.uncertainty)
        else None
    )
    _check_sigma_draws(campaign, scenario_path, source)
    bases = weather.bases if weather else (base,)
    draws = _expand_all(campaign, bases, source, weather, geometry)
    check_tied(campaign, draws, source)
    _check_gridded(bases, draws, source)
    files = (source.resolve(), scenario_path, *data_files(scenario_path))
    if weather is not None:
        files += tuple(f for f in dict.fromkeys(weather.files) if f not in files)
    prepared = PreparedCampaign(campaign, source, base, draws, files, weather, geometry)
    if campaign.thrust_quadrilateral is not None:
        _check_feasible(campaign.thrust_quadrilateral, source)
    return prepared


def _check_sigma_draws(campaign: Campaign, scenario_path: Path, source: Path) -> None:
    """``mode = "sigma"`` adds the draw times the predicted 1-sigma of a coefficient
    (``design.predict.table_sigma``): only on whole coefficients of a scenario whose table
    is predicted from its ``[vehicle.geometry]``."""
    for k, unc in enumerate(campaign.uncertainty):
        if unc.mode != "sigma":
            continue
        name = unc.path.removeprefix(SIGMA_PATH)
        if not unc.path.startswith(SIGMA_PATH) or "[" in name or "." in name:
            raise ScenarioError(
                source,
                f"uncertainty[{k}].path",
                unc.path,
                f'mode = "sigma" takes a whole coefficient, {SIGMA_PATH}NAME or {SIGMA_PATH}*',
            )
        if read_geometry(scenario_path) is None:
            raise ScenarioError(
                source,
                f"uncertainty[{k}].mode",
                "sigma",
                f"needs a table predicted from [vehicle.geometry]; {scenario_path} has none",
            )


def _check_gridded(
    bases: tuple[dict[str, Any], ...], draws: tuple[tuple[Uncertainty, str], ...], source: Path
) -> None:
    """A gridded field taken along the trajectory (``[atmosphere] grid``) is not perturbed
    by the ``wind.*`` and ``atmosphere.*`` parameters (they change the launch-site column
    alone): refused rather than silently left out."""
    if all((b.get("atmosphere") or {}).get("grid") is None for b in bases):
        return
    for unc, path in draws:
        if path.startswith(("wind.", "atmosphere.")):
            raise ScenarioError(
                source,
                "uncertainty.path",
                unc.path,
                "a parameter of a scenario flown in gridded weather along the trajectory: "
                "set [atmosphere] along_trajectory = false to perturb its launch-site column",
            )


def _expand_all(
    campaign: Campaign,
    bases: tuple[dict[str, Any], ...],
    source: Path,
    weather: WeatherSet | None,
    geometry: dict[str, Any] | None = None,
) -> tuple[tuple[Uncertainty, str], ...]:
    """The uncertainties with wildcards expanded, checked against every weather base (all
    must give the same parameters); ``vehicle.geometry.*`` paths against ``geometry``."""
    shape = {"vehicle": {"geometry": geometry}} if geometry is not None else {"vehicle": {}}
    names = weather.names if weather is not None else ("",)
    first: list[tuple[Uncertainty, str]] = []
    for j, base in enumerate(bases):
        where = Path(f"{source} (weather {names[j]})") if weather is not None else source
        expanded = [
            (k, path)
            for k, unc in enumerate(campaign.uncertainty)
            for path in tied_paths(
                unc.mode,
                _expand(shape if unc.path.startswith(GEOMETRY) else base, unc.path, where, k),
            )
        ]
        _check_drawn_once(campaign, expanded, where)
        draws = [(campaign.uncertainty[k], path) for k, path in expanded]
        if j and [p for _, p in draws] != [p for _, p in first]:
            raise ScenarioError(
                where, "uncertainty", [p for _, p in draws], f"the parameters of {names[0]}"
            )
        first = first or draws
    return tuple(first)


def _check_drawn_once(campaign: Campaign, expanded: list[tuple[int, str]], source: Path) -> None:
    """Each parameter drawn by one uncertainty only: a wildcard and an explicit path on
    it, or one path twice, would give two result columns of one name."""
    owner: dict[str, int] = {}
    for k, path in expanded:
        first = owner.setdefault(path, k)
        if first != k:
            raise ScenarioError(
                source,
                f"uncertainty[{k}].path",
                campaign.uncertainty[k].path,
                f"{path} is already drawn by uncertainty[{first}] "
                f"({campaign.uncertainty[first].path!r}); draw each parameter once",
            )


def run_generator(seed: int, run: int) -> np.random.Generator:
    """The random generator of run ``run`` of a campaign with ``seed``."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(run,))))


@dataclass(frozen=True)
class RunDraws:
    """The random draws of one run: one value per expanded uncertainty (draw order), the
    thrust quadrilateral's points (``times`` None if no admissible curve was found, both
    None without a quadrilateral) and the weather source (0 without ``[weather]``)."""

    values: tuple[float, ...]
    times: np.ndarray | None
    thrusts: np.ndarray | None
    source: int


def draw_run(prepared: PreparedCampaign, run: int) -> RunDraws:
    """The draws of run ``run`` in order: uncertainties, thrust quadrilateral, weather."""
    rng = run_generator(prepared.campaign.seed, run)
    values = tuple(draw(unc, rng) for unc, _ in prepared.draws)
    quad = prepared.campaign.thrust_quadrilateral
    times, thrusts = draw_quadrilateral(quad, rng) if quad is not None else (None, None)
    weather = prepared.weather
    source = weather.pick(run, rng) if weather is not None else 0
    return RunDraws(values, times, thrusts, source)


def run_inputs(prepared: PreparedCampaign, draws: RunDraws) -> dict[str, Any]:
    """The sampled-input columns of a run (``PreparedCampaign.input_columns``)."""
    inputs: dict[str, Any] = {
        path: x for (_, path), x in zip(prepared.draws, draws.values, strict=True)
    }
    if draws.times is not None and draws.thrusts is not None:
        times, thrusts = draws.times, draws.thrusts
        for k in range(4):
            inputs[f"thrust_t{k + 1}_s"] = float(times[k])
            inputs[f"thrust_f{k + 1}_n"] = float(thrusts[k])
        inputs["thrust_impulse_n_s"] = curve_impulse(times.tolist(), thrusts.tolist())
    if prepared.weather is not None:
        inputs["weather.source"] = float(draws.source)
        inputs["weather.name"] = prepared.weather.names[draws.source]
    return inputs


def apply_draws(
    prepared: PreparedCampaign, run: int, draws: RunDraws, skip: frozenset[int] = frozenset()
) -> dict[str, Any]:
    """The scenario data of a run: the draws applied to its base (the drawn weather's),
    in order, but the uncertainties whose index is in ``skip``; the base is not modified
    (``_set`` copies the containers along each path)."""
    weather = prepared.weather
    raw = weather.bases[draws.source] if weather is not None else prepared.base
    pairs = [
        (unc, path, x)
        for k, ((unc, path), x) in enumerate(zip(prepared.draws, draws.values, strict=True))
        if k not in skip
    ]
    if prepared.geometry is not None and any(p.startswith(GEOMETRY) for _, p, _ in pairs):
        shape: dict[str, Any] = {"vehicle": {"geometry": prepared.geometry}}
        for unc, path, x in pairs:
            if path.startswith(GEOMETRY):  # first: the run's table is predicted again
                shape = apply_parameter(shape, path, unc.mode, x)
        raw = with_geometry(raw, shape["vehicle"]["geometry"], f"{prepared.source} (run {run})")
    deviates = {path: x for unc, path, x in pairs if unc.mode == "sigma"}
    table = raw["vehicle"]["aerodynamics"] if deviates else {}  # before any draw
    for unc, path, x in pairs:
        if unc.mode != "sigma" and not path.startswith(GEOMETRY):
            raw = apply_parameter(raw, path, unc.mode, x)
    if deviates:  # after the others: they change other coefficients (check_tied)
        raw = apply_sigma_draws(raw, table, deviates)
    quad = prepared.campaign.thrust_quadrilateral
    if quad is not None:
        times, thrusts = draws.times, draws.thrusts
        if times is None or thrusts is None:
            raise ScenarioError(
                prepared.source,
                "thrust_quadrilateral",
                None,
                f"no admissible curve in {quad.max_draws} draws for run {run}",
            )
        raw = _set(raw, ["vehicle", "motor", "time_s"], lambda _: times.tolist())
        raw = _set(raw, ["vehicle", "motor", "thrust_n"], lambda _: thrusts.tolist())
    return raw


def sample_run(prepared: PreparedCampaign, run: int) -> tuple[dict[str, Any], dict[str, Any]]:
    """(scenario data, sampled inputs) of run ``run``: the draws in order (uncertainties,
    thrust quadrilateral, weather source), applied to the drawn weather's base."""
    draws = draw_run(prepared, run)
    return apply_draws(prepared, run, draws), run_inputs(prepared, draws)


def run_scenario(prepared: PreparedCampaign, run: int) -> tuple[Scenario, dict[str, Any]]:
    """The validated scenario of run ``run`` and its sampled inputs."""
    raw, inputs = sample_run(prepared, run)
    if prepared.weather is not None:
        raw = prepared.weather.validated(raw, int(inputs["weather.source"]))
    return validate_scenario(raw, f"{prepared.source} (run {run})"), inputs


def draw(unc: Uncertainty, rng: np.random.Generator) -> float:
    """One draw of an uncertainty (the factor, offset or value it applies)."""
    if unc.distribution == "uniform":
        assert unc.min is not None and unc.max is not None
        return float(rng.uniform(unc.min, unc.max))
    assert unc.sigma is not None
    if unc.distribution == "truncated_normal":
        assert unc.min is not None and unc.max is not None
        if unc.sigma == 0.0:
            return unc.center
        lo = ndtr((unc.min - unc.center) / unc.sigma)
        hi = ndtr((unc.max - unc.center) / unc.sigma)
        x = unc.center + unc.sigma * float(ndtri(lo + (hi - lo) * rng.random()))
        return min(max(x, unc.min), unc.max)
    x = float(rng.normal(unc.center, unc.sigma))
    return 1.0 + x if unc.relative else x


def draw_quadrilateral(
    quad: ThrustQuadrilateral, rng: np.random.Generator
) -> tuple[np.ndarray | None, np.ndarray]:
    """Four uniform (time, thrust) points redrawn until times increase and the impulse is
    within bounds (seed 001 §3.3.2); (None, ...) if max_draws is exhausted."""
    t_lo, t_hi = np.array(quad.time_min_s), np.array(quad.time_max_s)
    f_lo, f_hi = np.array(quad.thrust_min_n), np.array(quad.thrust_max_n)
    thrusts = f_lo
    for _ in range(quad.max_draws):
        times = rng.uniform(t_lo, t_hi)
        thrusts = rng.uniform(f_lo, f_hi)
        t = times.tolist()  # the same comparisons as np.diff(times) > 0, cheaper
        if all(a < b for a, b in zip(t, t[1:], strict=False)):
            impulse = curve_impulse(t, thrusts.tolist())
            if quad.impulse_min_n_s <= impulse <= quad.impulse_max_n_s and impulse > 0.0:
                return times, thrusts
    return None, thrusts


def _check_feasible(quad: ThrustQuadrilateral, source: Path) -> None:
    times, _ = draw_quadrilateral(quad, np.random.default_rng(12345))
    if times is None:
        raise ScenarioError(
            source,
            "thrust_quadrilateral",
            quad.model_dump(),
            f"no sample met t1 < t2 < t3 < t4 and the impulse bounds in {quad.max_draws} "
            "draws; widen the bounds",
        )


def _tokens(path: str) -> list[str | int]:
    return [int(i) if i else name for name, i in _TOKEN.findall(path)]


def _expand(base: dict[str, Any], pattern: str, source: Path, index: int) -> list[str]:
    key = f"uncertainty[{index}].path"
    if pattern in WIND_PSEUDO:
        if base["wind"]["model"] == "none":
            raise ScenarioError(source, key, pattern, "the base scenario has no wind")
        return [pattern]
    if pattern.endswith(".*"):
        prefix = pattern[:-2]
        table = _get(base, prefix, source, key)
        if not isinstance(table, dict) or not table:
            raise ScenarioError(source, key, pattern, f"{prefix} is not a non-empty table")
        return [f"{prefix}.{name}" for name in table]
    value = _get(base, pattern, source, key)
    if not _numeric(value):
        raise ScenarioError(source, key, pattern, f"is {value!r}; expected a number or table")
    return [pattern]


def _get(data: Any, path: str, source: Path, key: str) -> Any:
    node = data
    for token in _tokens(path):
        try:
            node = node[token]
        except (KeyError, IndexError, TypeError):
            options = sorted(node) if isinstance(node, dict) else None
            hint = f"; keys here: {options}" if options else ""
            raise ScenarioError(
                source, key, path, f"no such parameter in the scenario ({token!r}){hint}"
            ) from None
    return node


def _numeric(value: Any) -> bool:
    if isinstance(value, bool) or value is None:
        return False
    if isinstance(value, (int, float)):
        return True
    return isinstance(value, (list, tuple)) and all(_numeric(v) for v in value)


def _perturb(value: Any, mode: str, x: float) -> Any:
    if isinstance(value, (list, tuple)):
        return [_perturb(v, mode, x) for v in value]
    if mode == "scale":
        return value * x
    if mode == "offset":
        return value + x
    return x


def _set(node: Any, tokens: list[str | int], change: Any) -> Any:
    """A copy of ``node`` with the item at ``tokens`` replaced by change(item); only the
    containers along the path are copied, the rest is shared."""
    if not tokens:
        return change(node)
    head, rest = tokens[0], tokens[1:]
    copied = dict(node) if isinstance(node, dict) else list(node)
    copied[head] = _set(node[head], rest, change)  # type: ignore[index]
    return copied


def apply_parameter(raw: dict[str, Any], path: str, mode: str, x: float) -> dict[str, Any]:
    """The scenario data (``Scenario.model_dump()`` with tuples as lists, see
    ``as_lists``) with x applied at ``path``: ``scale`` multiplies, ``offset`` adds,
    ``value`` replaces (a list as a whole); the wind pseudo-paths ``wind.speed_scale`` and
    ``wind.direction_offset_deg`` scale or turn the profile. ``raw`` is not modified."""
    if path == "wind.speed_scale":
        factor = x if mode != "offset" else 1.0 + x
        return _set(raw, ["wind"], lambda wind: _scale_wind(dict(wind), factor))
    if path == "wind.direction_offset_deg":
        return _set(raw, ["wind"], lambda wind: _turn_wind(dict(wind), x))
    return _set(raw, _tokens(path), lambda value: _perturb(value, mode, x))


def _scale_wind(wind: dict[str, Any], factor: float) -> dict[str, Any]:
    for name in ("north_m_s", "east_m_s", "speed_m_s"):
        if wind.get(name) is not None:
            wind[name] = _perturb(wind[name], "scale", factor)
    return wind


def _turn_wind(wind: dict[str, Any], degrees: float) -> dict[str, Any]:
    """Turn the whole profile clockwise (seen from above) by ``degrees``."""
    if wind.get("from_direction_deg") is not None:
        wind["from_direction_deg"] = _perturb(wind["from_direction_deg"], "offset", degrees)
        return wind
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    north = np.atleast_1d(np.asarray(wind.get("north_m_s") or 0.0, dtype=float))
    east = np.atleast_1d(np.asarray(wind.get("east_m_s") or 0.0, dtype=float))
    n2, e2 = c * north - s * east, s * north + c * east
    scalar = not isinstance(wind.get("north_m_s"), list) and not isinstance(
        wind.get("east_m_s"), list
    )
    wind["north_m_s"] = float(n2[0]) if scalar else n2.tolist()
    wind["east_m_s"] = float(e2[0]) if scalar else e2.tolist()
    return wind
