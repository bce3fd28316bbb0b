"""Detection (8.3.1) on a hand-built network, localisation (8.3.2) against the true poses, and
the targets of 7.6.2."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmphys.algorithms.detection import EventReading, choose_group, detect
from swarmphys.algorithms.localisation import Pose, compose, invert, localise
from swarmphys.algorithms.targets import circle_search, min_radius, polygon_targets
from swarmphys.world.events import Event

EVENT = Event((0.0, 0.0), lam=0.1, threshold=0.0005)  # R_E = 8.32


def _bearing(frm: tuple[float, float, float], to: tuple[float, float]) -> float:
    return math.remainder(math.atan2(to[1] - frm[1], to[0] - frm[0]) - frm[2], 2 * math.pi)


def readings_of(
    poses: dict[int, tuple[float, float, float]],
    event: Event,
    blind: set[int] = frozenset(),
    sees: dict[int, set[int]] | None = None,
) -> dict[int, EventReading]:
    """What each robot senses, computed from the true geometry (the oracle the algorithms never see)."""
    out = {}
    for i, p in poses.items():
        others = sees[i] if sees is not None else set(poses) - {i}
        out[i] = EventReading(
            i,
            event.intensity(p[:2]),
            None if i in blind else _bearing(p, event.at),
            {j: _bearing(p, poses[j][:2]) for j in others},
        )
    return out


def test_detection_on_a_hand_built_network() -> None:
    """r_v = 5, k = 1/2. Robot 2 is nearest but behind a screen (no bearing of the event), so the
    leader is robot 1 (d_0 = 1); d_0 + k d_l <= r_v keeps d_l <= 8: robot 6 at 7.9 stays, robot 7
    at 8.2 goes (it still senses the event: R_E = 8.32), robot 5 at 8.49 senses nothing."""
    poses = {
        1: (1.0, 0.0, 0.3),
        2: (0.0, 0.6, 1.0),
        3: (0.0, 3.0, -2.0),
        4: (-5.0, 0.0, 0.0),
        5: (6.0, 6.0, 0.0),
        6: (0.0, -7.9, 0.5),
        7: (0.0, 8.2, 0.0),
    }
    det = detect(readings_of(poses, EVENT, blind={2}), EVENT.lam, 5.0, 0.5)
    assert det.leader == 1 and det.d0 == pytest.approx(1.0)
    assert det.kept == (2, 3, 4, 6)
    assert det.dropped == {5: "no intensity", 7: "d_0 + k d_l > r_v"}
    assert det.distances[6] == pytest.approx(7.9)
    assert choose_group(det, {1, 2, 3, 4, 6}, 3) == (1, 2, 3)
    assert choose_group(det, {1, 3, 4, 6}, 3) == (1, 3, 4)  # robot 2 could not be localised
    assert choose_group(det, {1, 2, 3, 4, 6}, 6) == (1, 2, 3, 4, 6)


def test_nobody_senses_or_sees_it() -> None:
    far = {1: (9.0, 0.0, 0.0), 2: (0.0, 9.5, 0.0)}
    det = detect(readings_of(far, EVENT), EVENT.lam, 5.0, 0.5)
    assert det.leader is None and det.dropped == {1: "no intensity", 2: "no intensity"}
    near_but_blind = {1: (1.0, 0.0, 0.0), 2: (0.0, 2.0, 0.0)}
    det = detect(readings_of(near_but_blind, EVENT, blind={1, 2}), EVENT.lam, 5.0, 0.5)
    assert det.leader is None and choose_group(det, {1, 2}, 6) == ()


def _in_leader_frame(poses: dict[int, tuple[float, float, float]], leader: int) -> dict[int, Pose]:
    frame = invert(Pose(*poses[leader]))
    return {i: compose(frame, Pose(*p)) for i, p in poses.items()}


def _assert_exact(loc_poses: dict[int, Pose], truth: dict[int, Pose]) -> None:
    for i, p in loc_poses.items():
        t = truth[i]
        assert math.hypot(p.x - t.x, p.y - t.y) < 1e-9, (i, p, t)
        assert abs(math.remainder(p.theta - t.theta, 2 * math.pi)) < 1e-9, (i, p, t)


coords = st.floats(-4.0, 4.0)
pose_st = st.tuples(coords, coords, st.floats(-math.pi, math.pi))


@settings(max_examples=150, deadline=None)
@given(st.lists(pose_st, min_size=2, max_size=7), st.lists(st.booleans(), min_size=7, max_size=7))
def test_localisation_is_exact_without_noise(raw: list, blind_flags: list[bool]) -> None:
    poses = {i + 1: p for i, p in enumerate(raw)}
    dist = {i: math.hypot(p[0], p[1]) for i, p in poses.items()}
    if min(dist.values()) < 0.2 or any(
        math.dist(a[:2], b[:2]) < 0.2 for i, a in poses.items() for j, b in poses.items() if i < j
    ):
        return  # robots are bodies: apart from each other and from the fire
    leader = min(poses, key=lambda i: dist[i])  # nearest the event and sees it
    blind = {i for i in poses if i != leader and blind_flags[i - 1]}
    loc = localise(readings_of(poses, EVENT, blind), EVENT.lam, leader)
    truth = _in_leader_frame(poses, leader)
    _assert_exact(dict(loc.poses), truth)
    assert set(loc.poses) == set(poses)  # all see the leader, which is nearest: all are found
    e0 = compose(invert(Pose(*poses[leader])), Pose(0.0, 0.0, 0.0))
    assert loc.event == pytest.approx((e0.x, e0.y), abs=1e-9)
    assert {how for _, how in loc.via.values()} <= {"carnot", "distances"}
    assert all(loc.via[i][1] == "distances" for i in blind)


def test_localisation_through_a_chain_of_robots() -> None:
    """Robot 3 sees neither the leader nor the event: it is placed through robot 2."""
    poses = {1: (1.0, 0.0, 2.0), 2: (3.0, 2.0, -0.7), 3: (6.5, 3.0, 1.2)}
    sees = {1: {2}, 2: {1, 3}, 3: {2}}
    loc = localise(readings_of(poses, EVENT, blind={3}, sees=sees), EVENT.lam, 1)
    assert loc.via == {2: (1, "carnot"), 3: (2, "distances")}
    _assert_exact(dict(loc.poses), _in_leader_frame(poses, 1))


def test_a_blind_robot_nearer_than_its_neighbour_is_not_guessed() -> None:
    """With d_i < d_j the triangle has two solutions: such a robot stays unlocalised."""
    poses = {1: (2.0, 0.0, 0.0), 2: (-1.5, 0.5, 0.0)}
    loc = localise(readings_of(poses, EVENT, blind={2}), EVENT.lam, 1)
    assert set(loc.poses) == {1}


@settings(max_examples=100, deadline=None)
@given(
    ex=st.floats(-5, 5),
    ey=st.floats(-5, 5),
    n=st.integers(2, 8),
    grow=st.floats(1.0, 2.0),
)
def test_targets_form_a_regular_polygon_round_the_event(ex: float, ey: float, n: int, grow: float) -> None:
    d0 = math.hypot(ex, ey)
    if d0 < 0.1:
        return
    corners = polygon_targets((ex, ey), n)
    assert corners[0] == pytest.approx((0.0, 0.0), abs=1e-9)  # corner 0: the leader's place
    side = 2 * d0 * math.sin(math.pi / n)
    for k in range(n):
        assert math.dist(corners[k], (ex, ey)) == pytest.approx(d0)
        assert math.dist(corners[k], corners[(k + 1) % n]) == pytest.approx(side)
    cx = sum(c[0] for c in corners) / n
    cy = sum(c[1] for c in corners) / n
    assert (cx, cy) == pytest.approx((ex, ey), abs=1e-9)  # the event is the barycentre (Fig. 10.2)
    bigger = polygon_targets((ex, ey), n, grow * d0)
    assert all(math.dist(c, (ex, ey)) == pytest.approx(grow * d0) for c in bigger)
    # corner 0 of a bigger polygon lies on the ray from the event through the leader
    ux, uy = -ex / d0, -ey / d0
    assert bigger[0] == pytest.approx((ex + grow * d0 * ux, ey + grow * d0 * uy), abs=1e-9)


def test_min_radius_spaces_the_corners() -> None:
    assert min_radius(6, 1.0) == pytest.approx(1.0)  # a hexagon's side is its radius
    assert min_radius(3, 1.0) == pytest.approx(1 / math.sqrt(3))


def test_circle_search_takes_the_nearest_free_angle() -> None:
    """All within 50 degrees of the start is refused: the answer is 50 degrees away (2-degree steps)."""

    def ok(p: tuple[float, float]) -> bool:
        return abs(math.degrees(math.atan2(p[1], p[0]))) > 49.0

    p = circle_search((0.0, 0.0), 2.0, (2.0, 0.0), ok)
    assert p is not None and math.hypot(*p) == pytest.approx(2.0)
    assert abs(math.degrees(math.atan2(p[1], p[0]))) == pytest.approx(50.0)
    assert circle_search((0.0, 0.0), 2.0, (2.0, 0.0), lambda p: False) is None
