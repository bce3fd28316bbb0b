"""Scenario validation (scenario/spec.py): the dispatch gains at the edge of their ranges."""

from __future__ import annotations

from dataclasses import replace

import pytest

from swarmphys.scenario import ScenarioError, load_scenario, validate
from swarmphys.scenario.spec import Scenario

ROOM = load_scenario("rect-25x20")


def with_k_v(k_v: float) -> Scenario:
    return replace(ROOM, dispatch=replace(ROOM.dispatch, k_v=k_v))


def test_a_zero_velocity_gain_is_refused() -> None:
    """Catches k_v = 0 accepted: a proportional velocity gain of 0 never moves a dispatched
    robot, so the range of k_v is open at 0."""
    with pytest.raises(ScenarioError) as info:
        validate(with_k_v(0.0))
    assert info.value.key == "dispatch.k_v" and "greater than 0" in info.value.problem


def test_a_small_positive_velocity_gain_is_accepted() -> None:
    """Catches the lower bound of k_v raised above 0: any positive gain, however small, is valid."""
    assert validate(with_k_v(1e-3)).dispatch.k_v == 1e-3
