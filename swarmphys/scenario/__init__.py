"""Scenario files: the spec (frozen dataclasses and the modes they take), loading, the bundled
library; writing (`scenario.write`) and the ROS map import (`scenario.maps`) are imported apart."""

from swarmphys.scenario.library import DEFAULT_SCENARIO, bundled_scenarios
from swarmphys.scenario.load import load_scenario
from swarmphys.scenario.spec import (
    LAWS,
    MOTIONS,
    RULES,
    SOURCE_PROTOCOLS,
    CoverageParams,
    DispatchParams,
    EventSpec,
    Law,
    Motion,
    Point,
    RobotSpec,
    Rules,
    Scenario,
    ScenarioError,
    SourceProtocol,
    validate,
)

__all__ = [
    "DEFAULT_SCENARIO",
    "LAWS",
    "MOTIONS",
    "RULES",
    "SOURCE_PROTOCOLS",
    "CoverageParams",
    "DispatchParams",
    "EventSpec",
    "Law",
    "Motion",
    "Point",
    "RobotSpec",
    "Rules",
    "Scenario",
    "ScenarioError",
    "SourceProtocol",
    "bundled_scenarios",
    "load_scenario",
    "validate",
]
