"""The physics world: a pymunk space of static wall segments and circular robot bodies.

The world knows nothing of coverage. It holds bodies, steps the physics, answers
line-of-sight and proximity queries, and turns every new contact into a touch event.
Resting robots are parked as STATIC bodies, so only the robots being driven cost solver work.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import pymunk

from swarmphys.world.near import Near

__all__ = ["DT", "ROBOT", "WALL", "TouchEvent", "World", "sensor_index"]

Point = tuple[float, float]

WALL = 1  # collision type and filter category of wall segments
ROBOT = 2  # collision type and filter category of robot bodies
BASE = 4  # filter category of base-station robots (robots leaving a base pass through it)
_ALL = WALL | ROBOT | BASE
DT = 1.0 / 30.0  # simulated seconds per physics step (the default of every run)
_WALLS_ONLY = pymunk.ShapeFilter(mask=WALL)
_ROBOTS_ONLY = pymunk.ShapeFilter(mask=ROBOT | BASE)
_ANYTHING = pymunk.ShapeFilter(mask=_ALL)
# (R) how far round a robot its one proximity query of a step reaches: the widest touch query a
# wall follower makes (its wall normal, WALL_REACH = 0.5 R beyond contact) and the sweep of a step
# at wall-following speed both lie within it.
_NEAR = 1.5


@dataclass(frozen=True)
class TouchEvent:
    """One touch sensor firing (7.2.3): which robot, which of its N_s sensors, what it hit."""

    time: float
    robot: int
    sensor: int
    kind: str  # "wall" or "robot"
    other: int  # wall index (into the wall list) or robot id


def _body(shape: pymunk.Shape) -> pymunk.Body:
    """The body a shape in the space is attached to (pymunk types it as optional)."""
    body = shape.body
    assert body is not None, "a shape in the space always has a body"
    return body


def sensor_index(direction: float, heading: float, n_sensors: int) -> int:
    """The sensor of a ring of n_sensors (sensor 0 facing the heading) that faces `direction`."""
    width = 2.0 * math.pi / n_sensors
    return math.floor(((direction - heading) / width) + 0.5) % n_sensors


class World:
    """A pymunk space with walls and robots; slop and solver set relative to the robot radius R."""

    def __init__(
        self,
        walls: Sequence[tuple[Point, Point]],
        radius: float,
        *,
        touch_sensors: int = 8,
        dt: float = DT,
    ) -> None:
        self.radius = float(radius)
        self.dt = float(dt)
        self.touch_sensors = int(touch_sensors)
        self.time = 0.0
        self.steps = 0
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        space.iterations = 20
        # pymunk's default slop (0.1 length units) lets a pushed body tunnel through a wall
        # when R is small; 2 % of R keeps penetration invisible at any scale.
        space.collision_slop = 0.02 * self.radius
        space.collision_bias = pow(1.0 - 0.3, 60.0)
        self.space = space
        self._sweep_radius = 0.98 * self.radius  # a touch (within slop) still begins a contact
        self._contact_distance = 0.99 * self.radius  # closer than this to a shape: in contact (overlapping)
        self._wall_shapes: list[pymunk.Segment] = []
        for k, (a, b) in enumerate(walls):
            seg = pymunk.Segment(space.static_body, a, b, 0.0)
            seg.collision_type = WALL
            seg.filter = pymunk.ShapeFilter(categories=WALL)
            seg.friction = 0.0
            seg.wall_index = k
            self._wall_shapes.append(seg)
        space.add(*self._wall_shapes)
        self._ends = [(s.a.x, s.a.y, s.b.x, s.b.y) for s in self._wall_shapes]
        self._bodies: dict[int, pymunk.Body] = {}
        self._touches: list[TouchEvent] = []
        # every touch event of the run, kept when a caller asks for the record (trajectories)
        self.touch_log: list[TouchEvent] | None = None
        self._pressed: dict[int, TouchEvent] = {}
        # the last proximity query of each robot, by (position, filter), until anything moves
        self._near: dict[int, Near] = {}
        self._filters: dict[int, pymunk.ShapeFilter] = {}  # each robot's (pymunk rebuilds it per read)
        self._near_reach = _NEAR * self.radius
        space.on_collision(ROBOT, WALL, begin=self._on_robot_wall)
        space.on_collision(ROBOT, ROBOT, begin=self._on_robot_robot)

    # -- bodies ---------------------------------------------------------------------------
    def add_robot(self, rid: int, body: pymunk.Body, shape: pymunk.Shape, base: bool = False) -> None:
        """Add a robot body (built by a body kind in swarmphys.bodies) under id rid (>= 1);
        `base` marks a base-station robot, which robots emerging from it pass through."""
        if rid in self._bodies:
            raise KeyError(f"robot {rid} already exists")
        shape.collision_type = ROBOT
        # group = rid: a robot's own queries never see its own shape
        shape.filter = self._filters[rid] = pymunk.ShapeFilter(
            group=rid, categories=BASE if base else ROBOT, mask=_ALL
        )
        shape.robot_id = rid
        self.space.add(body, shape)
        self._bodies[rid] = body
        self._near.clear()

    def set_passes_bases(self, rid: int, passes: bool) -> None:
        """While True the robot does not collide with base-station robots (it is leaving one)."""
        for shape in self._bodies[rid].shapes:
            f = shape.filter
            shape.filter = self._filters[rid] = pymunk.ShapeFilter(
                group=f.group, categories=f.categories, mask=(WALL | ROBOT) if passes else _ALL
            )
        self._near.clear()  # what the base robots' queries see of it has changed

    def remove_robot(self, rid: int) -> None:
        body = self._bodies.pop(rid)
        self.space.remove(body, *body.shapes)
        del self._filters[rid]
        self._near.clear()

    def set_driven(self, rid: int, driven: bool) -> None:
        """Make a robot DYNAMIC (it can be driven and is stopped by walls) or park it STATIC."""
        body = self._bodies[rid]
        self._near.clear()
        if driven and body.body_type != pymunk.Body.DYNAMIC:
            body.body_type = pymunk.Body.DYNAMIC
        elif not driven and body.body_type != pymunk.Body.STATIC:
            body.velocity = (0.0, 0.0)
            body.angular_velocity = 0.0
            body.body_type = pymunk.Body.STATIC
            self.space.reindex_shapes_for_body(body)

    def is_driven(self, rid: int) -> bool:
        return self._bodies[rid].body_type == pymunk.Body.DYNAMIC

    def set_velocity(self, rid: int, vx: float, vy: float) -> None:
        """Command a driven robot's velocity, cut so that this step cannot carry it into a wall
        or another body (a swept query: pymunk has no continuous collision detection, and a
        velocity re-commanded every step would undo the solver's push-out)."""
        body = self._bodies[rid]
        self._pressed.pop(rid, None)
        body.velocity = self._swept(rid, body, vx, vy)
        body.angular_velocity = 0.0  # wheeled robots do not spin from a bump

    def coast(self, rid: int, vx: float, vy: float) -> None:
        """Command a driven robot's velocity with no swept query, for a caller that made sure
        nothing lies within reach of the steps it will hold (its gap): free flight."""
        body = self._bodies[rid]
        self._pressed.pop(rid, None)
        body.velocity = (vx, vy)
        body.angular_velocity = 0.0

    def pressed(self, rid: int) -> TouchEvent | None:
        """The sensor pressed against a body that cut the last velocity command, if any: a robot
        that already touches a wall and pushes on feels it without a new contact beginning."""
        return self._pressed.get(rid)

    def _press(self, rid: int, body: pymunk.Body, other: pymunk.Shape, n: tuple[float, float]) -> None:
        self._pressed[rid] = self._event(rid, body, -n[0], -n[1], other)  # n points away from it

    def _away(self, other: pymunk.Shape, p: pymunk.Vec2d) -> tuple[float, float]:
        """Unit vector from the nearest point of `other` (a wall segment or a robot) toward p.

        Computed from the geometry rather than taken from the query, whose normal is not the
        surface normal when the swept circle starts in contact: sliding along a wall must keep
        the distance to it exactly. (Segment ends are cached as floats: pymunk's accessors are
        slow; the arithmetic is Vec2d's, term for term.)
        """
        if isinstance(other, pymunk.Segment):
            ax, ay, bx, by = self._ends[other.wall_index]
            abx, aby = bx - ax, by - ay
            l2 = abx**2 + aby**2
            t = max(0.0, min(1.0, float((p.x - ax) * abx + (p.y - ay) * aby) / l2)) if l2 else 0.0
            qx, qy = ax + abx * t, ay + aby * t
        else:
            q = _body(other).position
            qx, qy = q.x, q.y
        dx, dy = p.x - qx, p.y - qy
        length = math.sqrt(dx**2 + dy**2)
        return (dx / length, dy / length) if length > 0 else (0.0, 0.0)

    def _slide(
        self,
        rid: int,
        body: pymunk.Body,
        normals: list[tuple[pymunk.Shape, tuple[float, float]]],
        vx: float,
        vy: float,
    ) -> tuple[float, float]:
        """Remove the velocity components pushing into the shapes the body touches (each with
        its normal; a corner of two walls can take a few passes; wedged, it stops)."""
        for _ in range(3):
            pushing = [(sh, n) for sh, n in normals if n[0] * vx + n[1] * vy < -1e-12]
            if not pushing:
                return (vx, vy)
            for sh, n in pushing:
                self._press(rid, body, sh, n)
                dot = n[0] * vx + n[1] * vy
                vx, vy = vx - dot * n[0], vy - dot * n[1]
        return (0.0, 0.0)

    def _around(self, rid: int, reach: float = 0.0) -> Near:
        """The walls and bodies round rid where it stands (_NEAR R, or `reach` if farther):
        the one proximity query of a step, kept until anything moves."""
        body = self._bodies[rid]
        p = body.position
        flt = self._filters[rid]
        if reach > self._near_reach:  # wider than any step's tests: a query of its own
            return Near((p.x, p.y, flt), p, reach, self.space.point_query(p, reach, flt), self._away)
        key = (p.x, p.y, flt)
        near = self._near.get(rid)
        if near is None or near.key != key:
            hits = self.space.point_query(p, self._near_reach, flt)
            near = self._near[rid] = Near(key, p, self._near_reach, hits, self._away)
        return near

    def _walls_near(self, rid: int, margin: float) -> tuple[Near, list[int]]:
        """The walls within margin * R of contact with rid, in query order."""
        reach = self.radius * (1.0 + margin)
        near = self._around(rid, reach)
        return near, near.within(reach, WALL)

    def _swept(self, rid: int, body: pymunk.Body, vx: float, vy: float) -> tuple[float, float]:
        """Cut (vx, vy) so that this step ends outside every wall and body: first drop the part
        pushing into what it already touches (it slides), then stop at the first new contact.
        The swept query runs only when something it does not already touch lies within the
        step's reach (a shape the sweep meets is closer to its start than radius + length)."""
        flt = self._filters[rid]
        near = self._around(rid)
        p = near.p
        contact = self._contact_distance
        touching = near.within(contact)
        if touching:
            normals = [(near.hits[k].shape, near.normal(k)) for k in touching]
            vx, vy = self._slide(rid, body, normals, vx, vy)
        end = (p.x + vx * self.dt, p.y + vy * self.dt)
        if end == (p.x, p.y):
            return (0.0, 0.0)
        reach = self._sweep_radius + math.hypot(vx, vy) * self.dt + 1e-6 * self.radius
        if reach <= near.reach and all(h.distance < contact or h.distance >= reach for h in near.hits):
            return (vx, vy)  # nothing new within reach, and what it touches it slides along
        if touching:  # the first hit may be what it slides along: look past it
            hits = self.space.segment_query(p, end, self._sweep_radius, flt)
        else:
            first = self.space.segment_query_first(p, end, self._sweep_radius, flt)
            hits = [first] if first is not None else []
        best, best_n = None, (0.0, 0.0)
        for hit in hits:
            n = self._away(hit.shape, p)
            if n[0] * vx + n[1] * vy < -1e-12 and (best is None or hit.alpha < best.alpha):
                best, best_n = hit, n
        if best is None:
            return (vx, vy)
        self._press(rid, body, best.shape, best_n)
        return (vx * best.alpha, vy * best.alpha)  # stop at the contact: a touch begins there

    def set_angle(self, rid: int, angle: float) -> None:
        body = self._bodies[rid]
        body.angle = angle
        self.space.reindex_shapes_for_body(body)
        self._near.clear()

    # -- state ----------------------------------------------------------------------------
    def position(self, rid: int) -> Point:
        p = self._bodies[rid].position
        return (p.x, p.y)

    def velocity(self, rid: int) -> Point:
        v = self._bodies[rid].velocity
        return (v.x, v.y)

    def angle(self, rid: int) -> float:
        return self._bodies[rid].angle

    def body(self, rid: int) -> pymunk.Body:
        """The pymunk body of robot rid, to read (its type says whether it is driven or parked);
        move a robot with `place`, which keeps the queries' index and cache up to date."""
        return self._bodies[rid]

    def has_robot(self, rid: int) -> bool:
        return rid in self._bodies

    def robot_ids(self) -> list[int]:
        return list(self._bodies)

    # -- stepping and touch ---------------------------------------------------------------
    def step(self) -> None:
        self._near.clear()
        self.space.step(self.dt)
        self.time += self.dt
        self.steps += 1

    def wait(self, seconds: float) -> None:
        """Let time pass with nothing moving (no physics step is needed for that)."""
        self.time += max(0.0, seconds)

    def drain_touches(self) -> list[TouchEvent]:
        """Touch events since the last call, in the order they fired."""
        out, self._touches = self._touches, []
        return out

    def _event(self, rid: int, body: pymunk.Body, dx: float, dy: float, other: pymunk.Shape) -> TouchEvent:
        """The touch event of rid's sensor that faces direction (dx, dy), touching `other`."""
        sensor = sensor_index(math.atan2(dy, dx), body.angle, self.touch_sensors)
        if other.collision_type == WALL:
            return TouchEvent(self.time, rid, sensor, "wall", other.wall_index)
        return TouchEvent(self.time, rid, sensor, "robot", other.robot_id)

    def _touch(self, shape: pymunk.Shape, normal: pymunk.Vec2d, other: pymunk.Shape) -> None:
        ev = self._event(shape.robot_id, _body(shape), normal.x, normal.y, other)
        self._touches.append(ev)
        if self.touch_log is not None:
            self.touch_log.append(ev)

    def _on_robot_wall(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        robot, wall = arbiter.shapes
        self._touch(robot, arbiter.normal, wall)

    def _on_robot_robot(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        a, b = arbiter.shapes
        n = arbiter.normal  # points from a to b
        self._touch(a, n, b)
        self._touch(b, -n, a)

    # -- queries --------------------------------------------------------------------------
    def line_of_sight(self, a: Point, b: Point) -> bool:
        """True when the segment a-b crosses no wall (robots never occlude)."""
        return self.space.segment_query_first(a, b, 0.0, _WALLS_ONLY) is None

    def path_clear(
        self, a: Point, b: Point, radius: float, ignore: frozenset[int] = frozenset(), robots: bool = True
    ) -> bool:
        """True when a disc of `radius` can slide from a to b (a == b: stand at a) without meeting
        a wall or, when `robots`, a robot that is not in `ignore`."""
        flt = _ANYTHING if robots else _WALLS_ONLY
        if a == b:
            hits = [h.shape for h in self.space.point_query(a, radius, flt)]
        else:
            hits = [h.shape for h in self.space.segment_query(a, b, radius, flt)]
        return all(sh.collision_type == ROBOT and sh.robot_id in ignore for sh in hits)

    def gap(self, rid: int, p: Point, reach: float, ignore: frozenset[int] = frozenset()) -> float:
        """The free distance robot rid's body would have at p to the nearest wall or other robot
        not in `ignore` (`reach` when nothing is that near; negative when it would overlap)."""
        flt = self._filters[rid]
        if not ignore:
            info = self.space.point_query_nearest(p, reach + self.radius, flt)
            return reach if info is None else min(reach, info.distance - self.radius)
        near = [
            h.distance
            for h in self.space.point_query(p, reach + self.radius, flt)
            if not (h.shape.collision_type == ROBOT and h.shape.robot_id in ignore)
        ]
        return min([reach, *(d - self.radius for d in near)])

    def robots_within(self, point: Point, distance: float) -> list[int]:
        """Ids of robots whose centre lies closer than `distance` to point (pymunk's index)."""
        hits = self.space.point_query(point, max(distance - self.radius, 0.0), _ROBOTS_ONLY)
        px, py = point
        d2 = distance * distance
        out = []
        for h in hits:
            c = _body(h.shape).position
            if (c.x - px) ** 2 + (c.y - py) ** 2 < d2:
                out.append(h.shape.robot_id)
        return out

    def clear_path(self, rid: int, a: Point, b: Point, graze: float = 0.0) -> bool:
        """Could robot rid's disc sweep straight from a to b without touching a wall or a body?
        With `graze` (times R) it may come that much closer: a robot that slid along a wall stands
        at the sweep's distance from it, and a sweep from there meets it at once, even away."""
        flt = self._filters[rid]
        radius = self._sweep_radius - graze * self.radius
        return self.space.segment_query_first(a, b, radius, flt) is None

    def squeezed(self, rid: int, margin: float = 0.05) -> bool:
        """Does rid touch walls on opposite sides (normals more than 120 deg apart)? Then it is in
        a neck about a diameter wide, which the slop lets a body enter but not leave."""
        near, walls = self._walls_near(rid, margin)
        if len(walls) < 2:
            return False
        ns = [near.normal(k) for k in walls]
        return any(a[0] * b[0] + a[1] * b[1] < -0.5 for k, a in enumerate(ns) for b in ns[k + 1 :])

    def move_back(self, rid: int, p: Point) -> None:
        """Put driven robot rid back where it stood a step ago (it backs off what it ran into)."""
        self._bodies[rid].velocity = (0.0, 0.0)
        self.place(rid, p)

    def place(self, rid: int, p: Point) -> None:
        """Put robot rid, parked or driven, at p by hand (not a drive: no touch events)."""
        body = self._bodies[rid]
        body.position = p
        self.space.reindex_shapes_for_body(body)
        self._near.clear()

    def wall_normal(self, rid: int, margin: float = 0.05) -> tuple[float, float] | None:
        """Unit vector away from the walls rid touches (within margin * R of contact), the sum of
        the normals at each touched segment's nearest point; None when it touches none (what a
        ring of touch sensors tells a robot following a wall, 7.2.3)."""
        near, walls = self._walls_near(rid, margin)
        nx = ny = 0.0
        for k in walls:
            n = near.normal(k)
            nx, ny = nx + n[0], ny + n[1]
        length = math.hypot(nx, ny)
        return (nx / length, ny / length) if length > 1e-12 else None

    def touching_walls(self, rid: int, margin: float = 0.05) -> list[TouchEvent]:
        """Touch sensors of rid resting on a wall (within margin * R of contact)."""
        body = self._bodies[rid]
        near, walls = self._walls_near(rid, margin)
        p = near.p
        return [
            self._event(rid, body, h.point.x - p.x, h.point.y - p.y, h.shape)
            for h in (near.hits[k] for k in walls)
        ]
