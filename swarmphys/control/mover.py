"""What every drive of a disc robot shares: the world, the robot model, r_v, the arrival
tolerance, the step budget and the hook that runs after each physics step."""

from __future__ import annotations

import math
from collections.abc import Callable

from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.rules import ARRIVAL_TOLERANCE, BUDGET_EXTRA_STEPS, BUDGET_FACTOR, released
from swarmphys.world.physics import World

__all__ = ["Mover", "StepHook"]

Point = tuple[float, float]
StepHook = Callable[[], None]


class Mover:
    """Drives disc robots of one model in a World; `hook` runs after every physics step (the
    simulation's clock, its video and tracing) and may be replaced at any time."""

    def __init__(
        self, world: World, robot: DiscRobot, visibility: float, hook: StepHook | None = None
    ) -> None:
        self.world = world
        self.robot = robot
        self.visibility = visibility
        self.hook = hook or (lambda: None)
        self.tolerance = ARRIVAL_TOLERANCE * robot.radius

    def step(self) -> None:
        """One physics step, then the hook."""
        self.world.step()
        self.hook()

    def step_budget(self, a: Point, b: Point) -> int:
        """The physics steps a drive from a to b may take."""
        per_step = self.robot.max_speed(self.world.dt) * self.world.dt
        return int(BUDGET_FACTOR * math.dist(a, b) / per_step) + BUDGET_EXTRA_STEPS

    def release(self, rid: int, p: Point, base: Point) -> bool:
        """Let rid (at p) leave its base station's collision group once it is clear of the
        station at `base`; True when it did."""
        if not released(p, base, self.robot.radius):
            return False
        self.world.set_passes_bases(rid, False)
        return True
