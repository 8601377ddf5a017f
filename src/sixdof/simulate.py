"""fly(scenario) -> Trajectory."""

from __future__ import annotations

from sixdof.config.models import Scenario
from sixdof.core import layout as L
from sixdof.core.flight_loop import fly_one
from sixdof.core.params import pack
from sixdof.lower import lower
from sixdof.trajectory import Trajectory


def fly(scenario: Scenario, record: bool = True) -> Trajectory:
    """Fly one scenario to impact (or max_time_s). With ``record=False`` only events and
    statistics are kept (what Monte Carlo needs)."""
    params, y0 = lower(scenario)
    packed = pack(params)
    packed[L.RECORD] = 1.0 if record else 0.0
    rows, events, stats = fly_one(packed, y0, 0.0)
    meta = {
        "name": scenario.name,
        "earth": scenario.earth.model,
        "integrator": scenario.simulation.integrator,
        "integration_axes": scenario.simulation.integration_axes,
        "launch_latitude_deg": scenario.launch.latitude_deg,
        "launch_longitude_deg": scenario.launch.longitude_deg,
        "launch_azimuth_deg": scenario.launch.azimuth_deg,
        "launch_elevation_deg": scenario.launch.elevation_deg,
    }
    return Trajectory(rows, events, stats, meta)
