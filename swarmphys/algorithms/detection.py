"""Detection (8.3.1): which robots take part in the dispatch around an event, and who leads.

Each robot knows only what it senses: the event's intensity at its own place (0 below the
threshold), the event's bearing when it sees it, and the bearings of the robots it sees. The
inverse of eq. 7.6 turns an intensity into the distance from the event.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import dataclass, field

from swarmphys.algorithms.intensity import distance_for

__all__ = ["Detection", "EventReading", "choose_group", "detect"]


@dataclass(frozen=True)
class EventReading:
    """One robot's view of an event and of its neighbours (all in its own frame)."""

    robot: int
    intensity: float  # f_E at its place; 0 when below the threshold F_E
    event_bearing: float | None  # bearing of the event; None out of sight
    bearings: Mapping[int, float] = field(default_factory=dict)  # neighbour id -> bearing


@dataclass(frozen=True)
class Detection:
    """The leader A_0 and its d_0, the robots kept (nearest the event first), why the others went."""

    leader: int | None
    d0: float
    kept: tuple[int, ...]
    distances: Mapping[int, float]
    dropped: Mapping[int, str]


def detect(readings: Mapping[int, EventReading], lam: float, visibility: float, k: float) -> Detection:
    """Steps 1-4 of 8.3.1 on the readings of every robot (step 5's limit M is `choose_group`'s).

    Step 4 prints both "exclude the robots which do not respect d_0 + k d_l > r_v" and then
    "A <- A minus {A_l | d_0 + k d_l > r_v}", which contradict each other. The second keeps the
    robots close to the event (d_l <= (r_v - d_0) / k, so that with k < 1 they stay within
    communication range of the leader's side, footnote 7) and is the one used here; the first
    would keep only the far ones and drop the leader's own neighbourhood.

    The leader is the robot with the highest intensity among those that see the event (3.):
    its bearing to the event anchors the localisation (8.3.2, step 2).
    """
    dropped: dict[int, str] = {}
    sensing = {}
    for rid, r in readings.items():  # step 2: a robot that reads no intensity drops out
        if r.intensity > 0.0:
            sensing[rid] = r
        else:
            dropped[rid] = "no intensity"
    seeing = [rid for rid, r in sensing.items() if r.event_bearing is not None]
    if not seeing:
        for rid in sensing:
            dropped[rid] = "no robot that senses the event sees it"
        return Detection(None, float("nan"), (), {}, dropped)
    dist = {rid: distance_for(lam, r.intensity) for rid, r in sensing.items()}
    leader = max(seeing, key=lambda rid: (sensing[rid].intensity, -rid))  # step 3
    d0 = dist[leader]
    kept = []
    for rid in sorted(sensing, key=lambda r: (dist[r], r)):
        if rid == leader:
            continue
        if d0 + k * dist[rid] <= visibility:  # step 4, the reading that keeps the near robots
            kept.append(rid)
        else:
            dropped[rid] = "d_0 + k d_l > r_v"
    return Detection(leader, d0, tuple(kept), dist, dropped)


def choose_group(det: Detection, localised: Collection[int], max_robots: int) -> tuple[int, ...]:
    """Step 5: the leader and at most M - 1 kept robots, nearest the event first, that could be
    localised (a robot whose pose in the leader's frame is unknown cannot be given a target)."""
    if det.leader is None:
        return ()
    members = [rid for rid in det.kept if rid in localised][: max_robots - 1]
    return (det.leader, *members)
