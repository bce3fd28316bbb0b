"""(swarmphys) The screen of second chances: a first drive a wall stopped, along a wall the
network already watches both ways, closes its item instead of waiting for a wall-following
second chance (beyond the thesis: its 9.3 narrow passages, left as future work in 11.2)."""

from __future__ import annotations

import math

from swarmphys.algorithms.angles import wrap_angle
from swarmphys.algorithms.items import Outcome

__all__ = ["SCREEN_ANGLE", "SCREEN_HEAD_ON", "watched"]

# A first drive a wall stopped head on (the touch ring's normal within SCREEN_HEAD_ON of the
# goal's bearing; 8 sensors resolve it to 22.5 degrees) with a robot of the network, or the place
# it started from, seen within SCREEN_ANGLE of each of the wall's two directions gets no second
# chance.
SCREEN_HEAD_ON = math.radians(25.0)
SCREEN_ANGLE = math.radians(75.0)


def watched(outcome: Outcome) -> bool:
    """Is the wall that stopped a first drive one that the network watches both ways?

    The touch ring gives the wall's normal (the circular mean of the sensors that hit it) and
    with it the wall's two directions, 90 degrees either side. The wall is watched both ways
    when the drive met it head on (the normal within `SCREEN_HEAD_ON` of the goal's bearing:
    the wall runs across the drive, as a room's wall runs along the fence side facing it) and
    in each of its two directions, within `SCREEN_ANGLE`, the robot sees a robot of the network
    or the place it started from (which its robot returns to). Along that wall, then, robots
    stand either way, their own items reach beyond them, and a wall-following drive from here
    would pass through space they see, place nothing and drive back: the item closes, as every
    wall-stopped item did before second chances. At a file's end in a corridor the robots are
    only behind it, at a wall met obliquely (a spike's side, the face of a pillar met at a slant)
    the wall leads somewhere the drive was not aimed at: those keep their second chance.
    Bearings, the touch ring and odometry only, in the driver's own frame."""
    if not outcome.wall_touches or outcome.goal is None:
        return False
    touches = outcome.wall_touches
    normal = math.atan2(sum(math.sin(t) for t in touches), sum(math.cos(t) for t in touches))
    if abs(wrap_angle(outcome.goal - normal)) > SCREEN_HEAD_ON:
        return False
    seen = [b for _, b in outcome.view] + ([] if outcome.home is None else [outcome.home])
    return all(
        any(abs(wrap_angle(b - normal - side * math.pi / 2.0)) <= SCREEN_ANGLE for b in seen)
        for side in (1, -1)
    )
