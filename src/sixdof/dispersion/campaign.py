"""Monte Carlo campaign files: a base scenario, a seed, a number of runs, and uncertainties
addressed by parameter path (seed 001 §3.3).

```toml
name = "aerodynamics"
scenario = "scenario.toml"        # relative to this file
seed = 1
runs = 1000
aim_m = [9296.54, -7.29]          # optional; default: the nominal impact point

[[uncertainty]]                    # seed 001 §3.3.1: each coefficient its own N(1, 0.2)
path = "vehicle.aerodynamics.coefficients.*"
mode = "scale"
distribution = "normal"
sigma = 0.2
```
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    Field,
    ValidationError,
    ValidatorFunctionWrapHandler,
    WrapValidator,
    model_validator,
)

from sixdof.config.models import FiniteFloat, PositiveFloat, StrictModel, as_tuple
from sixdof.errors import FieldProblem

NonNegative = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
#: Four values (one per quadrilateral point); a TOML array is a list, hence ``as_tuple``.
Four = Annotated[tuple[NonNegative, NonNegative, NonNegative, NonNegative], as_tuple(4)]


#: Largest size of a ``mode = "sigma"`` draw's mean, sigma, min or max (predicted 1-sigmas).
SIGMA_DRAW_MAX = 5.0


class Uncertainty(StrictModel):
    """One uncertain parameter (or, with a trailing ``*``, each parameter of a table,
    drawn independently).

    ``mode``: ``offset`` adds the draw to the nominal value, ``scale`` multiplies it
    (``relative = true`` on a normal offset is the same as a scale about 1), ``value``
    replaces it, ``sigma`` adds the draw times the coefficient's predicted 1-sigma
    (``design.predict.table_sigma``, per Mach and incidence; a whole coefficient of a
    scenario whose table is predicted from ``[vehicle.geometry]``; a pitch-plane
    coefficient and its yaw counterpart share one deviate, ``dispersion.sigma_draws``).
    A list-valued parameter (a table over Mach, a thrust curve) is scaled or offset as a
    whole by one draw. ``path`` is a dotted path into the scenario, with ``[i]`` for list
    items (``launch.body_rates_deg_s[0]``), or one of the wind
    pseudo-parameters ``wind.speed_scale`` and ``wind.direction_offset_deg`` (the whole
    profile scaled / turned).
    """

    path: str
    distribution: Literal["normal", "uniform", "truncated_normal"] = "normal"
    mode: Literal["offset", "scale", "value", "sigma"] = "offset"
    mean: FiniteFloat | None = None
    sigma: NonNegative | None = None
    relative: bool = False
    min: FiniteFloat | None = None
    max: FiniteFloat | None = None

    @model_validator(mode="after")
    def _parameters(self) -> Uncertainty:
        if self.mode == "sigma":
            self._within_sigma_draw_range()
        if self.distribution in ("normal", "truncated_normal") and self.sigma is None:
            raise FieldProblem("sigma", None, f"required for a {self.distribution} distribution")
        if self.distribution in ("uniform", "truncated_normal"):
            if self.min is None or self.max is None:
                raise FieldProblem("min", self.min, f"{self.distribution} needs min and max")
            if self.min > self.max:
                raise FieldProblem("min", self.min, f"must not exceed max = {self.max}")
        if self.distribution == "truncated_normal":
            lo, hi = self.min, self.max
            assert lo is not None and hi is not None
            if not lo <= self.center <= hi:
                raise FieldProblem(
                    "mean", self.center, f"must lie within [min, max] = [{lo}, {hi}]"
                )
        if self.relative and not (self.mode == "offset" and self.distribution == "normal"):
            raise FieldProblem("relative", True, 'applies to a normal "offset" only')
        return self

    def _within_sigma_draw_range(self) -> None:
        """A ``mode = "sigma"`` draw is in units of the predicted 1-sigma: beyond
        ``SIGMA_DRAW_MAX`` of them the drawn table is outside what that sigma describes
        (and 1e308 of them is no table at all)."""
        for key in ("mean", "sigma", "min", "max"):
            value = getattr(self, key)
            if value is not None and abs(value) > SIGMA_DRAW_MAX:
                raise FieldProblem(
                    key,
                    value,
                    f'at most {SIGMA_DRAW_MAX:g} in size for mode = "sigma" '
                    "(units of the predicted 1-sigma)",
                )

    @property
    def center(self) -> float:
        """Mean of a normal draw: ``mean`` or 0 for an offset, 1 for a scale."""
        if self.mean is not None:
            return self.mean
        return 1.0 if self.mode == "scale" else 0.0


class ThrustQuadrilateral(StrictModel):
    """The random thrust curve of seed 001 §3.3.2 / Table 3: four (time, thrust) points,
    each uniform within its bounds, redrawn until t1 < t2 < t3 < t4 and the total impulse
    lies within [impulse_min_n_s, impulse_max_n_s]."""

    time_min_s: Four
    time_max_s: Four
    thrust_min_n: Four
    thrust_max_n: Four
    impulse_min_n_s: NonNegative = 0.0
    impulse_max_n_s: PositiveFloat = 1e12
    max_draws: Annotated[int, Field(ge=1)] = 10_000

    @model_validator(mode="after")
    def _bounds(self) -> ThrustQuadrilateral:
        for name, lo, hi in (
            ("time_min_s", self.time_min_s, self.time_max_s),
            ("thrust_min_n", self.thrust_min_n, self.thrust_max_n),
        ):
            for i, (a, b) in enumerate(zip(lo, hi, strict=True)):
                if a > b:
                    raise FieldProblem(f"{name}[{i}]", a, f"must not exceed the max {b}")
        if self.impulse_min_n_s > self.impulse_max_n_s:
            raise FieldProblem(
                "impulse_min_n_s",
                self.impulse_min_n_s,
                f"must not exceed impulse_max_n_s = {self.impulse_max_n_s}",
            )
        return self


class WeatherSource(StrictModel):
    """One file of a ``[weather]`` set, read as ``[atmosphere] file`` reads it
    (docs/weather.md). ``time``/``times`` (UTC, ``"YYYY-MM-DDTHH"``) pick soundings of an
    IGRA 2 file or times of an ERA5 or GRIB file (between the file's times: interpolated;
    ``times = "all"``: every time of the file), one source each; ``members`` (indices, or
    ``"all"``) the members of an ERA5 ensemble file along its dimension ``member_dim``, or
    of a GRIB ensemble file (its key ``number``), one source each (times x members)."""

    file: str
    format: Literal["csv", "rocketpy", "wyoming", "igra2", "era5", "grib"] = "csv"
    time: str | None = None
    times: list[str] | Literal["all"] | None = None
    members: list[Annotated[int, Field(ge=0)]] | Literal["all"] | None = None
    member_dim: str = "number"
    hydrostatic_check: bool = True

    @model_validator(mode="after")
    def _keys(self) -> WeatherSource:
        if self.time is not None and self.times is not None:
            raise FieldProblem("times", self.times, "time or times, not both")
        if (self.time is not None or self.times is not None) and self.format not in (
            "igra2",
            "era5",
            "grib",
        ):
            raise FieldProblem(
                "time", self.time or self.times, 'only for format "igra2", "era5" or "grib"'
            )
        if self.times == "all" and self.format not in ("era5", "grib"):
            raise FieldProblem(
                "times", "all", 'only for format "era5" or "grib" (list the igra2 times)'
            )
        if self.members is not None and self.format not in ("era5", "grib"):
            raise FieldProblem("members", self.members, 'only for format "era5" or "grib"')
        return self


class WeatherDraw(StrictModel):
    """``[weather]``: the set of atmospheres a campaign draws from, one per run
    (``sixdof.dispersion.weather_draw``). ``draw = "uniform"``: each run picks source k
    with probability weights[k] / sum(weights) (equal without weights) from its own
    generator; ``"cycle"``: run i takes source i mod n."""

    draw: Literal["uniform", "cycle"] = "uniform"
    weights: list[NonNegative] | None = None
    #: how far (m) a profile's lowest level may lie above the launch altitude (the
    #: atmosphere below it is the standard lapse continued: docs/weather.md)
    extend_below_m: NonNegative = 0.0
    source: Annotated[list[WeatherSource], Field(min_length=1)]

    @model_validator(mode="after")
    def _weights(self) -> WeatherDraw:
        if self.weights is not None:
            if self.draw != "uniform":
                raise FieldProblem("weights", self.weights, 'only with draw = "uniform"')
            if not sum(self.weights) > 0.0:
                raise FieldProblem("weights", self.weights, "weights >= 0 with a positive sum")
        return self


def _one_chunk_message(value: Any, handler: ValidatorFunctionWrapHandler) -> Any:
    """One message for a bad ``chunk_size`` (the union would give one per alternative)."""
    try:
        return handler(value)
    except ValidationError:
        raise ValueError('expected a whole number of runs >= 1, or "auto"') from None


#: Runs per chunk, or "auto" (``dispersion.chunking``).
ChunkSize = Annotated[
    Annotated[int, Field(ge=1)] | Literal["auto"], WrapValidator(_one_chunk_message)
]


class Campaign(StrictModel):
    """A validated campaign; ``scenario`` is resolved relative to the campaign file."""

    name: str = "campaign"
    scenario: str
    seed: Annotated[int, Field(ge=0)] = 0
    runs: Annotated[int, Field(ge=1, le=100_000_000)]
    #: runs per task and per results file; "auto": about CHUNK_S of one worker's CPU time
    #: (``chunking``), recorded in campaign.json for --resume
    chunk_size: ChunkSize = 50
    aim_m: Annotated[tuple[FiniteFloat, FiniteFloat], as_tuple(2)] | None = None
    uncertainty: list[Uncertainty] = Field(default_factory=list)
    thrust_quadrilateral: ThrustQuadrilateral | None = None
    #: overrides of the base scenario's [simulation] table for the campaign's runs
    simulation: dict[str, Any] = Field(default_factory=dict)
    #: overrides of the base scenario's [launch] table (e.g. the site of a weather set)
    launch: dict[str, Any] = Field(default_factory=dict)
    weather: WeatherDraw | None = None

    def scenario_path(self, base: Path) -> Path:
        return (base / self.scenario).resolve()
