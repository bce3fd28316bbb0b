"""What both phases share: the world and its camera, the slot <-> robot map, the dead bodies,
and the frames (snapshots) a run hands to its sink every few physics steps.

The coverage phase builds the network on an episode; the dispatch phase then drives cars of
that same episode. Neither phase reaches into the other: each takes the episode.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from enum import IntEnum
from typing import Protocol

import numpy as np

from swarmphys.bodies.disc import DiscRobot
from swarmphys.scenario.spec import Scenario
from swarmphys.snapshot import Snapshot, StopRequested
from swarmphys.world.physics import TouchEvent, World
from swarmphys.world.sensing import Camera

__all__ = ["Episode", "Network", "Stream", "stream"]

Point = tuple[float, float]


class Stream(IntEnum):
    """The random streams of a run, each `default_rng([seed, stream, ...])`: one per random
    choice, so that switching one on or off leaves the draws of the others as they were."""

    REMOVAL = 1  # which useless robot leaves, and whether one does (8.1.3)
    FAILURE = 2  # whether and which robot fails (8.1.4)
    PLACEMENT = 3  # the controller's miss of a new place (footnote 6)
    BEARING = 4  # the camera's bearing noise
    DISPATCH = 6  # the event sensors of the dispatch phase (one per event)
    ODOMETRY = 7  # the odometry's drift (the homing motion)


def stream(seed: int, which: Stream, *more: int) -> np.random.Generator:
    """The generator of one random stream of the run with this seed."""
    return np.random.default_rng([seed, int(which), *more])


class Network(Protocol):
    """What a frame shows of the robots' own network (the coverage planner's view)."""

    @property
    def cycle(self) -> int: ...

    @property
    def computing(self) -> set[int]: ...

    def edge_kinds(self) -> dict[tuple[int, int], int]: ...


@dataclass(frozen=True)
class Hooks:
    """What a caller may attach to a run beside its snapshot sink: `stop`, asked every physics
    step for a reason to end the run now (Ctrl-C); `touch_log`, which receives every touch event;
    `keep_frame`, asked before a coverage frame is built whether the sink wants that step's frame
    (a video that hurries through idle cycles need not build the frames it drops)."""

    stop: Callable[[], str | None] | None = None
    touch_log: list[TouchEvent] | None = None
    keep_frame: Callable[[int], bool] | None = None


class Episode:
    """The world of one run, its robots and the slots they hold, and the frames it emits."""

    def __init__(
        self,
        scn: Scenario,
        disc: DiscRobot,
        network: Network,
        *,
        on_snapshot: Callable[[Snapshot], None] | None = None,
        every: int = 4,
        hooks: Hooks | None = None,
    ) -> None:
        cov = scn.coverage
        self.scn = scn
        self.disc = disc
        self.network = network
        self.rng = np.random.default_rng(cov.seed)  # the headings new robots start with
        self.world = World(scn.walls(), scn.robot.radius, touch_sensors=cov.touch_sensors)
        self.hooks = hooks = hooks or Hooks()
        self.world.touch_log = hooks.touch_log  # every touch event of the run goes here too, when given
        self.camera = Camera(
            self.world, scn.robot.visibility, cov.bearing_noise, stream(cov.seed, Stream.BEARING)
        )
        self.on_snapshot = on_snapshot
        self.every = max(1, int(every))
        self.robot_at: dict[int, int] = {}  # slot -> robot id
        self.slot_of: dict[int, int] = {}  # robot id -> slot
        self.slot_pos: dict[int, Point] = {}  # slot -> where its robot ended
        self.bases: dict[int, Point] = {}  # base slot -> base point
        self.base_robots: set[int] = set()
        self.dead: dict[int, Point] = {}  # failed robot -> where its body stays
        self.moving: set[int] = set()
        self.just_placed = -1
        self.next_id = 1
        self.deployed = 0
        self.note = ""  # what the video caption says is going on (a robot driving home, ...)
        self._note_cycle = 0
        self._coverage_now = math.nan

    # -- robots and slots ---------------------------------------------------------------------
    def spawn(self, p: Point, base: bool = False) -> int:
        """A new robot at a base station; it passes through the base robot until clear of it."""
        rid = self.next_id
        self.next_id += 1
        self.world.add_robot(rid, *self.disc.build(p, float(self.rng.uniform(-math.pi, math.pi))), base=base)
        if not base:
            self.world.set_passes_bases(rid, True)
        self.deployed += 1
        return rid

    def add_base(self, slot: int, p: Point) -> int:
        """The base robot of a base station at `p`, holding `slot`; returns its id."""
        rid = self.spawn(p, base=True)
        self.base_robots.add(rid)
        self.assign(slot, rid)
        self.bases[slot] = p
        return rid

    def unspawn(self, rid: int) -> None:
        """A robot that holds no slot goes back into its base station (it counts as not deployed)."""
        self.world.remove_robot(rid)
        self.deployed -= 1

    def assign(self, slot: int, rid: int) -> None:
        """Robot `rid` holds `slot`, at the place where it stands now."""
        self.robot_at[slot] = rid
        self.slot_of[rid] = slot
        self.slot_pos[slot] = self.world.position(rid)

    def view(self, slot: int) -> dict[int, float]:
        """What the robot of `slot` perceives: the bearing of each robot holding a slot, by slot."""
        per = self.camera.perceive(self.robot_at[slot])
        return {self.slot_of[o]: b for o, b in per.bearings.items() if o in self.slot_of}

    def placed_robots(self) -> list[int]:
        """The robots that hold a slot, by id."""
        return sorted(self.robot_at.values())

    def alive_positions(self) -> np.ndarray:
        """Where the robots that hold a slot stand (ground truth), in slot order."""
        return np.array([self.world.position(r) for r in self.robot_at.values()]).reshape(-1, 2)

    def recall_in_flight(self) -> None:
        """Take robots that hold no slot yet (a test drive or a newcomer cut short) out of the
        world, so a run stopped mid-cycle ends with the network as it stands."""
        for rid in sorted(set(self.world.robot_ids()) - self.slot_of.keys()):
            self.unspawn(rid)
        self.moving = set()

    # -- frames -------------------------------------------------------------------------------
    def say(self, text: str) -> None:
        """Caption text for the video frames of this cycle and the next."""
        self.note, self._note_cycle = text, self.network.cycle

    def show_coverage(self, fraction: float) -> None:
        """The coverage fraction the frames show from now on."""
        self._coverage_now = fraction

    def check_stop(self) -> None:
        """Raise StopRequested(reason) when the run was asked to end (Ctrl-C between two steps)."""
        why = self.hooks.stop() if self.hooks.stop is not None else None
        if why:
            raise StopRequested(why)

    def after_step(self) -> None:
        """The hook of every physics step: a frame to the sink every `every` steps, and the
        check whether the run was asked to end."""
        self.check_stop()
        steps = self.world.steps
        if self.on_snapshot is not None and steps % self.every == 0:
            keep = self.hooks.keep_frame
            if keep is None or keep(steps):
                self.on_snapshot(self.snapshot())

    def snapshot(self, caption: str = "") -> Snapshot:
        """A frozen frame of the world now, with the network's links by kind."""
        ids = np.array(sorted(self.world.robot_ids()), dtype=int)
        index = {int(r): k for k, r in enumerate(ids)}
        pos = np.array([self.world.position(int(r)) for r in ids], dtype=float).reshape(-1, 2)
        ang = np.array([self.world.angle(int(r)) for r in ids], dtype=float)
        kinds = self.network.edge_kinds()
        edges, ek = [], []
        for (a, c), kind in kinds.items():
            ra, rc = self.robot_at.get(a), self.robot_at.get(c)
            if ra in index and rc in index:
                edges.append((index[ra], index[rc]))
                ek.append(kind)
        cycle = self.network.cycle
        return Snapshot(
            time=self.world.time,
            step=self.world.steps,
            cycle=cycle,
            ids=ids,
            positions=pos,
            angles=ang,
            alive=np.array([int(r) not in self.dead for r in ids], bool),
            base=np.array([int(r) in self.base_robots for r in ids], bool),
            moving=np.array([int(r) in self.moving for r in ids], bool),
            edges=np.array(edges, dtype=int).reshape(-1, 2),
            edge_kinds=np.array(ek, dtype=int),
            just_placed=self.just_placed,
            radius=self.scn.robot.radius,
            visibility=self.scn.robot.visibility,
            coverage=self._coverage_now,
            caption=caption or (self.note if cycle - self._note_cycle <= 1 else ""),
            computing=len(self.network.computing),
        )
