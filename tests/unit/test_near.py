"""The one proximity query a robot makes per step (swarmphys.world.near): the wall normal, the
neck test, the resting sensors and the swept velocity it gives are exactly those of pymunk
queries of their own, on random walls and crowds, and it is never read after anything moved."""

from __future__ import annotations

import math

import pymunk
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmphys.bodies.disc import DiscRobot
from swarmphys.world.physics import WALL, World

R = 0.25
_WALLS = pymunk.ShapeFilter(mask=WALL)

coord = st.floats(-1.5, 1.5, allow_nan=False)
walls = st.lists(st.tuples(st.tuples(coord, coord), st.tuples(coord, coord)), min_size=1, max_size=6).filter(
    lambda ws: all(math.dist(a, b) > 1e-3 for a, b in ws)
)
others = st.lists(st.tuples(coord, coord), max_size=4)
velocity = st.tuples(st.floats(-3.0, 3.0), st.floats(-3.0, 3.0))


def _world(ws, crowd) -> World:
    w = World(ws, R)
    w.add_robot(1, *DiscRobot(R).build((0.0, 0.0), 0.0))
    for k, p in enumerate(crowd, start=2):
        w.add_robot(k, *DiscRobot(R).build(p, 0.0))
    w.set_driven(1, True)
    return w


def _own(w: World, reach: float, flt: pymunk.ShapeFilter) -> list[pymunk.PointQueryInfo]:
    return w.space.point_query(w.body(1).position, reach, flt)


def _normal_sum(w: World, hits) -> tuple[float, float] | None:
    p = w.body(1).position
    nx = ny = 0.0
    for h in hits:
        n = w._away(h.shape, p)
        nx, ny = nx + n[0], ny + n[1]
    length = math.hypot(nx, ny)
    return (nx / length, ny / length) if length > 1e-12 else None


@settings(max_examples=150, deadline=None)
@given(walls, others)
def test_wall_queries_match_queries_of_their_own(ws, crowd) -> None:
    w = _world(ws, crowd)
    for margin in (0.05, 0.5, 2.0):  # 2.0 reaches beyond the shared query: a query of its own
        own = _own(w, R * (1.0 + margin), _WALLS)
        assert w.wall_normal(1, margin) == _normal_sum(w, own)
        assert [t.other for t in w.touching_walls(1, margin)] == [h.shape.wall_index for h in own]
        p = w.body(1).position
        ns = [w._away(h.shape, p) for h in own]
        opposite = any(a[0] * b[0] + a[1] * b[1] < -0.5 for k, a in enumerate(ns) for b in ns[k + 1 :])
        assert w.squeezed(1, margin) == opposite


@settings(max_examples=200, deadline=None)
@given(walls, others, velocity)
def test_a_swept_velocity_is_the_one_a_full_sweep_gives(ws, crowd, v) -> None:
    """Mistake caught: skipping the swept query when something the robot does not yet touch
    lies within the step's reach (it would drive into it)."""
    w = _world(ws, crowd)
    body = w.body(1)
    flt = next(iter(body.shapes)).filter
    p = body.position
    vx, vy = v
    touching = w.space.point_query(p, w._contact_distance, flt)
    if touching:
        vx, vy = w._slide(1, body, [(h.shape, w._away(h.shape, p)) for h in touching], vx, vy)
    end = (p.x + vx * w.dt, p.y + vy * w.dt)
    if end == (p.x, p.y):
        want = (0.0, 0.0)
    else:
        hits = w.space.segment_query(p, end, w._sweep_radius, flt)
        if not touching:
            first = w.space.segment_query_first(p, end, w._sweep_radius, flt)
            hits = [first] if first is not None else []
        best = None
        for hit in hits:
            n = w._away(hit.shape, p)
            if n[0] * vx + n[1] * vy < -1e-12 and (best is None or hit.alpha < best.alpha):
                best = hit
        want = (vx, vy) if best is None else (vx * best.alpha, vy * best.alpha)
    w.set_velocity(1, *v)
    assert w.velocity(1) == want


def _pair() -> World:
    """Robot 1 driven at the origin, standing still, with its query made; robot 2 driven 1.0 to
    its left, out of the query's reach (1.5 R)."""
    w = World([], R)
    w.add_robot(1, *DiscRobot(R).build((0.0, 0.0), 0.0))
    w.add_robot(2, *DiscRobot(R).build((-1.0, 0.0), 0.0))
    w.set_driven(1, True)
    w.set_driven(2, True)
    w.set_velocity(1, 0.0, 0.0)
    return w


def _gap_after_a_short_step_left(w: World) -> float:
    """Robot 1 commanded 0.1 to the left (its sweep within the query's reach): the gap to robot
    2 the step would leave, were it carried out."""
    w.set_velocity(1, -0.1 / w.dt, 0.0)
    x1, x2 = w.position(1)[0] + w.velocity(1)[0] * w.dt, w.position(2)[0]
    return abs(x1 - x2) - 2 * R


def test_the_query_is_made_again_after_a_step() -> None:
    """Mistake caught: a robot that stood still reading where the others were before a step."""
    w = _pair()
    w.set_velocity(2, 0.45 / w.dt, 0.0)
    w.step()  # robot 2 now 0.55 away, a gap of 0.05
    assert w.position(1) == (0.0, 0.0)
    assert _gap_after_a_short_step_left(w) > -0.01  # stopped at robot 2, not 0.05 into it


def test_the_query_is_made_again_after_a_body_is_put_back_or_appears() -> None:
    """Mistake caught: a query kept past another body put back beside it, or a new body."""
    w = _pair()
    w.move_back(2, (-0.55, 0.0))
    assert _gap_after_a_short_step_left(w) > -0.01
    w = _pair()
    w.remove_robot(2)
    w.set_velocity(1, 0.0, 0.0)
    w.add_robot(3, *DiscRobot(R).build((-0.55, 0.0), 0.0))
    w.set_velocity(1, -0.1 / w.dt, 0.0)
    assert w.position(1)[0] + w.velocity(1)[0] * w.dt > -0.06


def test_the_query_is_made_again_after_a_body_is_placed_by_hand() -> None:
    """Mistake caught: a parked robot placed beside a driven one, unseen by its kept query."""
    w = _pair()
    w.place(2, (-0.55, 0.0))
    assert _gap_after_a_short_step_left(w) > -0.01


def test_the_query_is_made_again_when_a_robot_leaving_a_base_is_released() -> None:
    """Mistake caught: a base robot's query kept from while a robot beside it still passed
    through base robots; once that robot is released, the base robot must stop at it."""
    w = World([], R)
    w.add_robot(1, *DiscRobot(R).build((0.0, 0.0), 0.0), base=True)
    w.add_robot(2, *DiscRobot(R).build((-0.55, 0.0), 0.0))
    w.set_passes_bases(2, True)
    w.set_driven(1, True)
    w.set_velocity(1, 0.0, 0.0)  # its query: robot 2 passes through it, so it is not there
    w.set_passes_bases(2, False)
    w.set_velocity(1, -0.1 / w.dt, 0.0)
    x1 = w.position(1)[0] + w.velocity(1)[0] * w.dt
    assert x1 > -0.06  # stopped at robot 2's edge (0.05 away), not 0.1 on into it
    assert w.pressed(1) is not None and w.pressed(1).other == 2
