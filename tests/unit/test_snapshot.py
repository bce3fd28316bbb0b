"""Tests of swarmphys.snapshot: what a frame shows of the kinds, fields and defaults it carries."""

from __future__ import annotations

import math

import numpy as np
import pytest

from swarmphys.algorithms.fence import edge_kinds
from swarmphys.algorithms.items import EdgeItem
from swarmphys.render import FrameRenderer
from swarmphys.scenario.spec import RobotSpec, Scenario
from swarmphys.snapshot import DispatchView, Snapshot

SIZE = (640, 480)
ROOM = Scenario(
    name="t", boundary=((0, 0), (10, 0), (10, 8), (0, 8)), base_stations=((2, 2),), robot=RobotSpec(0.2, 2.5)
)
# two lone links, 2 m long: slots 1-2 along y = 2, slots 3-4 along y = 6
SLOTS = {1: (2.0, 2.0), 2: (4.0, 2.0), 3: (2.0, 6.0), 4: (4.0, 6.0)}
BEARINGS = {1: {2: 0.0}, 2: {1: math.pi}, 3: {4: 0.0}, 4: {3: math.pi}}


def _snap(**kw: object) -> Snapshot:
    """The four slots as robots 0..3 (robot id = slot - 1), no edges unless given."""
    fields: dict[str, object] = dict(
        time=1.0,
        step=60,
        cycle=2,
        ids=np.arange(4),
        positions=np.array(list(SLOTS.values())),
        angles=np.zeros(4),
        alive=np.ones(4, dtype=bool),
        base=np.array([True, False, False, False]),
        moving=np.zeros(4, dtype=bool),
        edges=np.zeros((0, 2), dtype=int),
        edge_kinds=np.zeros(0, dtype=int),
        just_placed=-1,
        radius=0.2,
        visibility=2.5,
        coverage=0.5,
    )
    fields.update(kw)
    return Snapshot(**fields)  # type: ignore[arg-type]


@pytest.fixture(scope="module")
def renderer() -> FrameRenderer:
    return FrameRenderer(ROOM, size=SIZE)


def _rgb(surf: object, xy: tuple[int, int]) -> tuple[int, int, int]:
    c = surf.get_at(xy)  # type: ignore[attr-defined]
    return (c.r, c.g, c.b)


def test_a_fence_edge_is_drawn_red_and_an_obstacle_edge_blue(renderer: FrameRenderer) -> None:
    """Catches two edge kinds sharing a number (fence = obstacle, or obstacle = frozen), so the
    thesis figures' colours mix up: link 1-2 has both sides open (fence, red); link 3-4 had
    both sides tried and found blocked (obstacle, blue), as the planner classifies them."""
    closed = {EdgeItem(3, 4, 1), EdgeItem(3, 4, -1)}
    kinds = edge_kinds(BEARINGS, {}, closed, {}, 0, 1e-9)
    edges = [(1, 2), (3, 4)]
    snap = _snap(edges=np.array(edges) - 1, edge_kinds=np.array([kinds[e] for e in edges]))
    surf = renderer.render(snap)
    r, g, b = _rgb(surf, renderer.world_to_screen(3.0, 2.0))  # the middle of 1-2
    assert r > 180 and g < 60 and b < 60, (r, g, b)
    r, g, b = _rgb(surf, renderer.world_to_screen(3.0, 6.0))  # the middle of 3-4
    assert b > 150 and r < 60 and g < 100, (r, g, b)


def test_a_dispatch_view_with_no_leader_rings_no_robot(renderer: FrameRenderer) -> None:
    """Catches the dispatch view's "no leader yet" default naming a real robot (id 1 gets the
    leader's red ring while the event is still being detected): the frame equals one whose
    leader is a robot that is not there."""
    view = DispatchView(event=(8.0, 4.0), lam=1.0, support=1.0, phase="detect")
    nobody = DispatchView(event=(8.0, 4.0), lam=1.0, support=1.0, phase="detect", leader=99)
    shown = renderer.render(_snap(dispatch=view))
    blank = renderer.render(_snap(dispatch=nobody))
    px, py = renderer.world_to_screen(*SLOTS[2])  # robot 1
    around = [(px + dx, py + dy) for dx in range(-15, 16) for dy in range(-15, 16)]
    assert [_rgb(shown, p) for p in around] == [_rgb(blank, p) for p in around]


def test_a_frame_that_reports_no_computing_count_shows_none(renderer: FrameRenderer) -> None:
    """Catches the "not reported" default of a frame's computing robots being a real count: a
    frame built without it (the dispatch phase, the viewer) says nothing of computing robots,
    one that reports 3 says so."""
    assert "computing" not in renderer.caption_text(_snap())
    assert "computing 3" in renderer.caption_text(_snap(computing=3))
