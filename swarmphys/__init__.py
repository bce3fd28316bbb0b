"""swarmphys: bearing-only robot-swarm coverage on a 2D rigid-body physics engine."""
from .scenario import Scenario, ScenarioError, load_scenario
from .simulation import CoverageResult, run_coverage

__all__ = ["Scenario", "ScenarioError", "load_scenario", "CoverageResult", "run_coverage"]
__version__ = "0.1.0"
