"""Synthetic floors of the kind real buildings are made of: corridors, T-junctions,
rooms behind doors, furnished rooms with pillars near walls and corners, rooms with acute
spikes, and a small office. Each builder returns a validated `Scenario`; the random ones draw
everything from `np.random.default_rng([seed, stream])`, so a seed names a floor.

They are the floors where "a probe that hits a wall ends the floor" fails: tests and
`benchmarks/hard_floors.py` run them.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import replace
from typing import Any

import numpy as np
from shapely.geometry import Polygon, box
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient
from shapely.ops import unary_union

from swarmphys.scenario.spec import CoverageParams, EventSpec, Point, RobotSpec, Scenario, validate

# A 10 x 8 room with one base station, as a scenario file: the sweeps' tests run it many times.
TINY_TOML = """name = "tiny"
boundary = [[0, 0], [10, 0], [10, 8], [0, 8]]
base_stations = [[5.0, 4.0]]
[robot]
radius = 0.1
visibility = 3.0
"""

__all__ = [
    "corridor",
    "furnished",
    "furnished_room",
    "office",
    "pillars_fit",
    "single_file_robots",
    "spike_room",
    "t_junction",
]

_FURNISHED = 801  # RNG stream ids of the random floors
_SPIKES = 802


def room(
    width: float = 10.0,
    height: float = 8.0,
    bases: Sequence[Point] = ((5.0, 4.0),),
    radius: float = 0.1,
    visibility: float = 3.0,
    events: Sequence[EventSpec] = (),
    name: str = "room",
    **coverage: Any,
) -> Scenario:
    """A validated empty room `width` x `height` with its base stations (by default 10 x 8,
    R = 0.1, r_v = 3, one base at the centre: a run of some tenths of a second)."""
    return validate(
        Scenario(
            name=name,
            description="",
            boundary=((0.0, 0.0), (width, 0.0), (width, height), (0.0, height)),
            base_stations=tuple(bases),
            robot=RobotSpec(radius, visibility),
            events=tuple(events),
            coverage=CoverageParams(**coverage),
        )
    )


def _scenario(
    name: str,
    region: BaseGeometry,
    base: Point,
    radius: float,
    visibility: float,
    *,
    obstacles: Iterable[BaseGeometry] = (),
    description: str = "",
    **coverage: Any,
) -> Scenario:
    """A validated scenario whose boundary is the exterior of `region` (counter-clockwise)."""
    floor = region.buffer(0)
    if not isinstance(floor, Polygon) or len(floor.interiors):
        raise ValueError(f"{name}: the floor must be one polygon without holes")
    ring = tuple((float(x), float(y)) for x, y in orient(floor, 1.0).exterior.coords[:-1])
    obs = tuple(
        tuple((float(x), float(y)) for x, y in p.exterior.coords[:-1])
        for p in obstacles
        if isinstance(p, Polygon)
    )
    return validate(
        Scenario(
            name=name,
            description=description,
            boundary=ring,
            base_stations=(base,),
            robot=RobotSpec(radius, visibility),
            obstacles=obs,
            coverage=CoverageParams(**coverage),
        )
    )


def single_file_robots(length: float, visibility: float, margin: float = 0.97) -> int:
    """Robots a single file needs along a corridor of `length`: one every
    margin * r_v, plus the base station robot."""
    return math.ceil(length / (margin * visibility)) + 1


def corridor(
    width: float, length: float = 40.0, radius: float = 0.1, visibility: float = 2.5, **coverage: Any
) -> Scenario:
    """A straight corridor `length` x `width` with the base station at its west end."""
    return _scenario(
        f"corridor-{width:g}x{length:g}",
        box(0.0, 0.0, length, width),
        (max(radius * 1.5, min(width / 2, 0.5)), width / 2),
        radius,
        visibility,
        description=f"a straight corridor {length:g} long and {width:g} wide, base at one end",
        **coverage,
    )


def t_junction(
    width: float = 1.0,
    door: float = 0.6,
    radius: float = 0.1,
    visibility: float = 2.5,
    wall: float = 0.2,
    **coverage: Any,
) -> Scenario:
    """A corridor 24 long, a side corridor (the T) 10 long off its middle, and an 8 x 6 room at
    the end of the side corridor behind a door `door` wide in a wall `wall` thick."""
    main = box(0.0, 0.0, 24.0, width)
    x0 = 12.0 - width / 2
    side = box(x0, 0.0, x0 + width, width + 10.0)
    y_wall = width + 10.0
    gap = box(12.0 - door / 2, y_wall - 1e-9, 12.0 + door / 2, y_wall + wall)
    room = box(8.0, y_wall + wall, 16.0, y_wall + wall + 6.0)
    return _scenario(
        f"t-junction-{width:g}",
        unary_union([main, side, gap, room]),
        (0.5, width / 2),
        radius,
        visibility,
        description=f"corridors {width:g} wide with a T-junction, a room behind a {door:g} door",
        **coverage,
    )


def office(
    width: float = 1.5,
    door: float = 0.9,
    radius: float = 0.1,
    visibility: float = 2.5,
    wall: float = 0.2,
    **coverage: Any,
) -> Scenario:
    """A small office floor: a corridor 30 long with four 5 x 4 rooms on each side behind doors
    `door` wide, a side corridor off its middle leading to a 10 x 8 hall through a wide opening,
    and one furnished room (two desks, one against a wall)."""
    parts = [box(0.0, 0.0, 30.0, width)]
    for k in range(4):
        x = 1.0 + 7.0 * k
        for below in (True, False):
            y0, y1 = (-wall - 4.0, -wall) if below else (width + wall, width + wall + 4.0)
            gy0, gy1 = (-wall - 1e-9, 1e-9) if below else (width - 1e-9, width + wall + 1e-9)
            parts.append(box(x, y0, x + 5.0, y1))
            parts.append(box(x + 2.5 - door / 2, gy0, x + 2.5 + door / 2, gy1))
    parts.append(box(30.0 - 1e-9, -5.0, 30.0 + width, width + 5.0))  # the side corridor at the east end
    parts.append(box(30.0 + width - 1e-9, width + 1.0, 40.0 + width, width + 9.0))  # hall off it
    desks = [box(1.5, -wall - 4.0, 3.0, -wall - 3.2), box(3.6, -wall - 2.0, 4.4, -wall - 1.2)]
    return _scenario(
        f"office-{width:g}",
        unary_union(parts),
        (0.5, width / 2),
        radius,
        visibility,
        obstacles=desks,
        description=f"an office floor: a corridor {width:g} wide, eight rooms behind {door:g} doors, a hall",
        **coverage,
    )


def _square(cx: float, cy: float, size: float) -> Polygon:
    return box(cx - size / 2, cy - size / 2, cx + size / 2, cy + size / 2)


Pillar = tuple[float, float, float]  # centre x, centre y, side


def pillars_fit(w: float, h: float, pillars: Sequence[Pillar], fit: float, keep_clear: Point) -> bool:
    """Every gap a pillar leaves to a wall or to another pillar is closed or at least `fit`, the
    pillars lie in the w x h room, and none comes within `fit` of a 1 x 1 square at keep_clear
    (the base station)."""
    squares = [_square(*p) for p in pillars]
    base = box(keep_clear[0] - 0.5, keep_clear[1] - 0.5, keep_clear[0] + 0.5, keep_clear[1] + 0.5)
    for k, ((cx, cy, s), q) in enumerate(zip(pillars, squares, strict=True)):
        edges = (cx - s / 2, cy - s / 2, w - cx - s / 2, h - cy - s / 2)
        if any(e < -1e-9 for e in edges) or any(1e-9 < e < fit for e in edges):
            return False
        if q.distance(base) < fit or any(q.distance(o) < fit for o in squares[:k]):
            return False
    return True


def furnished(
    w: float,
    h: float,
    pillars: Sequence[Pillar],
    radius: float = 0.2,
    visibility: float = 4.0,
    **coverage: Any,
) -> Scenario:
    """A w x h room with square pillars (centre, side) and the base station in its middle."""
    return _scenario(
        f"furnished-{w:.1f}x{h:.1f}",
        box(0.0, 0.0, w, h),
        (w / 2, h / 2),
        radius,
        visibility,
        obstacles=[_square(*p) for p in pillars],
        description=f"a {w:.1f} x {h:.1f} room with {len(pillars)} pillars near walls and corners",
        **coverage,
    )


def furnished_room(seed: int, radius: float = 0.2, visibility: float = 4.0, **coverage: Any) -> Scenario:
    """A room 10-20 x 8-16 with 1-3 square pillars 0.5-2 wide, each against a wall, near a wall or
    in a corner; every gap between a pillar and a wall or another pillar is either closed or
    at least 1.1 robot diameters (a robot fits through)."""
    rng = np.random.default_rng([seed, _FURNISHED])
    w, h = float(rng.uniform(10, 20)), float(rng.uniform(8, 16))
    fit = 2.2 * radius  # narrowest gap a robot passes with a little room
    pillars: list[Pillar] = []
    for _ in range(int(rng.integers(1, 4))):
        for _attempt in range(20):
            s = float(rng.uniform(0.5, 2.0))

            def gap() -> float:
                return 0.0 if rng.random() < 0.3 else float(rng.uniform(fit, 4.0 * fit))

            if rng.integers(3) == 0:  # a corner
                gx, gy = gap(), gap()
                cx = gx + s / 2 if rng.random() < 0.5 else w - gx - s / 2
                cy = gy + s / 2 if rng.random() < 0.5 else h - gy - s / 2
            else:  # along a wall
                g = gap()
                if rng.random() < 0.5:
                    cx = float(rng.uniform(s / 2, w - s / 2))
                    cy = g + s / 2 if rng.random() < 0.5 else h - g - s / 2
                else:
                    cy = float(rng.uniform(s / 2, h - s / 2))
                    cx = g + s / 2 if rng.random() < 0.5 else w - g - s / 2
            if pillars_fit(w, h, [*pillars, (cx, cy, s)], fit, (w / 2, h / 2)):
                pillars.append((cx, cy, s))
                break
    scn = furnished(w, h, pillars, radius, visibility, **coverage)
    return replace(scn, name=f"furnished-{seed}")


def spike_room(seed: int, radius: float = 0.1, visibility: float = 2.5, **coverage: Any) -> Scenario:
    """A room 10-16 x 8-12 with 1-3 triangular spikes out of its walls, each with an apex angle of
    10-30 degrees and 1-2 r_v deep: pockets that lie beyond a wall a probe would hit."""
    rng = np.random.default_rng([seed, _SPIKES])
    w, h = float(rng.uniform(10, 16)), float(rng.uniform(8, 12))
    parts: list[Polygon] = [box(0.0, 0.0, w, h)]
    spikes: list[Polygon] = []
    for _ in range(int(rng.integers(1, 4))):
        for _attempt in range(20):
            apex = math.radians(float(rng.uniform(10, 30)))
            depth = float(rng.uniform(1.0, 2.0)) * visibility
            half = depth * math.tan(apex / 2)
            side = int(rng.integers(4))
            along = w if side in (0, 2) else h
            if along < 2 * half + 2.0:
                continue
            t = float(rng.uniform(half + 1.0, along - half - 1.0))
            tilt = float(rng.uniform(-0.5, 0.5)) * depth  # the tip need not face straight out
            pts = _spike(side, t, half, depth, tilt, w, h)
            spike = Polygon(pts)
            if not spike.is_valid or _apex_angle(pts) > math.radians(30.0):
                continue
            if any(spike.distance(q) < 1.0 for q in spikes):
                continue
            spikes.append(spike)
            break
    parts += spikes
    return _scenario(
        f"spikes-{seed}",
        unary_union(parts),
        (w / 2, h / 2),
        radius,
        visibility,
        description=f"a {w:.1f} x {h:.1f} room with {len(spikes)} acute spikes",
        **coverage,
    )


def _apex_angle(pts: Sequence[Point]) -> float:
    """The angle at the tip pts[2] of a spike triangle from `_spike`."""
    (ax, ay), (bx, by), (tx, ty) = pts
    a1, a2 = math.atan2(ay - ty, ax - tx), math.atan2(by - ty, bx - tx)
    d = abs(a1 - a2) % (2 * math.pi)
    return min(d, 2 * math.pi - d)


def _spike(
    side: int, t: float, half: float, depth: float, tilt: float, w: float, h: float
) -> Sequence[Point]:
    """A triangle (two base points on the wall, then the tip) on wall `side` (0 south, 1 east,
    2 north, 3 west), centred at `t` along it."""
    eps = 1e-6  # overlap the room a little so the union is one polygon
    if side == 0:
        return [(t - half, eps), (t + half, eps), (t + tilt, -depth)]
    if side == 2:
        return [(t - half, h - eps), (t + half, h - eps), (t + tilt, h + depth)]
    if side == 1:
        return [(w - eps, t - half), (w - eps, t + half), (w + depth, t + tilt)]
    return [(eps, t - half), (eps, t + half), (-depth, t + tilt)]
