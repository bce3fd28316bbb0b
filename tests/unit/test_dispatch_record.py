"""An event's state-file entry (phases/dispatch_record.py) against values worked out by hand:
the event's place as the scenario gives it, and the localisation errors of a leader-frame pose
that is off by a known shift and turn."""

from __future__ import annotations

import math

import pytest

from swarmphys.algorithms.localisation import Localisation, Pose
from swarmphys.phases.dispatch_record import new_entry, record_localisation
from swarmphys.scenario.spec import DispatchParams, EventSpec
from swarmphys.world.events import Event


def test_a_new_entry_holds_the_event_as_the_scenario_gives_it() -> None:
    """Catches the event's x and y swapped or a run time that does not start at zero."""
    spec = EventSpec(at=(20.0, 10.5), lam=2.0, threshold=0.1, after=3.0)
    entry = new_entry(0, spec, Event(spec.at, spec.lam, spec.threshold), 1.25, 4.5, DispatchParams())
    assert entry["at"] == [20.0, 10.5]
    assert (entry["appeared_s"], entry["started_s"], entry["time_s"]) == (1.25, 4.5, 0.0)
    assert entry["status"] == "" and entry["reached"] == {} and entry["leader"] is None


def test_localisation_errors_are_the_distance_and_the_turn_from_the_truth() -> None:
    """Catches a heading error that is not wrapped to half a turn (a pose turned by 350 degrees
    is 10 degrees off) or computed with the wrong sign: the leader stands at (1, 2) facing 90
    degrees; robot 2 truly stands 1 m ahead of it (world (1, 3)) facing 80 degrees, i.e. at
    (1, 0) in the leader's frame, turned -10 degrees; it localised itself at (1.3, 0.4),
    turned +340 degrees."""
    truth = {1: Pose(1.0, 2.0, math.pi / 2), 2: Pose(1.0, 3.0, math.radians(80.0))}
    loc = Localisation(1, (0.0, 0.0), {1: Pose(0.0, 0.0, 0.0), 2: Pose(1.3, 0.4, math.radians(340.0))}, {})
    entry: dict = {}
    record_localisation(entry, loc, [1, 2], truth)
    assert entry["localisation_errors"]["1"] == pytest.approx([0.0, 0.0], abs=1e-12)
    dist, turn = entry["localisation_errors"]["2"]
    assert dist == pytest.approx(0.5, abs=1e-4)  # (0.3, 0.4) off
    assert turn == pytest.approx(math.radians(10.0), abs=1e-4)  # 340 against -10: 10 degrees
    assert entry["localisation_error"] == pytest.approx(0.5, abs=1e-4)
    assert entry["heading_error"] == pytest.approx(math.radians(10.0), abs=1e-4)
    assert entry["true"]["2"] == [1.0, 3.0, round(math.radians(80.0), 6)]
