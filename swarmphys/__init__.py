"""swarmphys: bearing-only robot-swarm coverage on a 2D rigid-body physics engine (pymunk).

Entry points: :func:`run` (scenario in, result out, optional video/state), :func:`load_scenario`,
:func:`run_coverage` (the run loop on a validated Scenario), :func:`render_png`,
:func:`load_map` (a ROS map_server map as a Scenario), :func:`sweep` (a grid of runs on Dask, a
pandas DataFrame out; imported on first use, it brings pandas and dask).
"""

from typing import TYPE_CHECKING, Any

from swarmphys.api import render_png, render_rgb, run
from swarmphys.phases.results import CoverageResult
from swarmphys.phases.run import run_coverage
from swarmphys.scenario import Scenario, ScenarioError, bundled_scenarios, load_scenario
from swarmphys.scenario.maps import import_map, load_map
from swarmphys.snapshot import Snapshot
from swarmphys.state import state_dict, write_state

if TYPE_CHECKING:  # pragma: no cover
    from swarmphys.sweeps.runner import sweep as sweep  # typed; loaded by __getattr__

__all__ = [
    "CoverageResult",
    "Scenario",
    "ScenarioError",
    "Snapshot",
    "bundled_scenarios",
    "import_map",
    "load_map",
    "load_scenario",
    "render_png",
    "render_rgb",
    "run",
    "run_coverage",
    "state_dict",
    "write_state",
]  # `sweep` is left out: a star import must not need the sweep extra
__version__ = "0.1.0"


def __getattr__(name: str) -> Any:
    """`swarmphys.sweep` without importing pandas and dask for every other use of the package."""
    if name == "sweep":
        from swarmphys.extras import require

        require("sweep", "swarmphys.sweep")
        from swarmphys.sweeps.runner import sweep

        return sweep
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
