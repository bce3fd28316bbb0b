"""swarmphys: bearing-only robot-swarm coverage on a 2D rigid-body physics engine (pymunk).

Entry points: :func:`run` (scenario in, result out, optional video/state), :func:`load_scenario`,
:func:`run_coverage` (the run loop on a validated Scenario), :func:`render_png`,
:func:`load_map` (a ROS map_server map as a Scenario).
"""

from .api import render_png, run
from .maps import import_map, load_map
from .scenario import Scenario, ScenarioError, bundled_scenarios, load_scenario
from .simulation import CoverageResult, run_coverage
from .snapshot import Snapshot
from .state import state_dict, write_state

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
    "run",
    "run_coverage",
    "state_dict",
    "write_state",
]
__version__ = "0.1.0"
