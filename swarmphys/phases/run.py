"""A whole run: the coverage phase, then, when the scenario has events, the dispatch phase
(Algorithm 5) on the episode coverage left."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from swarmphys.phases.coverage import cover
from swarmphys.phases.dispatch import Dispatcher
from swarmphys.phases.episode import Hooks
from swarmphys.phases.results import STOPPED, CoverageResult
from swarmphys.scenario.spec import Scenario
from swarmphys.snapshot import Snapshot, StopRequested

__all__ = ["run_coverage", "run_scenario"]


def run_scenario(
    scn: Scenario,
    *,
    incremental: bool = True,
    on_snapshot: Callable[[Snapshot], None] | None = None,
    every: int = 4,
    progress: Callable[[int, int], None] | None = None,
    max_cycles: int | None = None,
    footprints: bool = False,
    hooks: Hooks | None = None,
) -> CoverageResult:
    """Both phases on a validated scenario: coverage until the fence is empty or robots/time
    run out, then each event of the scenario (none: coverage alone). `footprints` measures how
    close the expansions of the steps of several base stations came (slower)."""
    result, episode = cover(
        scn,
        incremental=incremental,
        on_snapshot=on_snapshot,
        every=every,
        progress=progress,
        max_cycles=max_cycles,
        footprints=footprints,
        hooks=hooks,
    )
    if not scn.events or result.stopped:
        return result
    phase = Dispatcher(episode, result.edges, on_snapshot=on_snapshot, every=every)
    try:
        part = phase.run(scn.events)
    except StopRequested as why:  # q or Ctrl-C: the events handled so far, and why no more
        part = {"events": phase.entries, "stopped": str(why) or STOPPED}
    return replace(result, dispatch=part, last=phase.final_snapshot())


def run_coverage(
    scn: Scenario,
    *,
    incremental: bool = True,
    on_snapshot: Callable[[Snapshot], None] | None = None,
    every: int = 4,
    progress: Callable[[int, int], None] | None = None,
    max_cycles: int | None = None,
    dispatch: bool = True,
    footprints: bool = False,
    hooks: Hooks | None = None,
) -> CoverageResult:
    """The package's entry point by its long-standing name: :func:`run_scenario` (coverage,
    then the events), or the coverage phase alone when `dispatch` is off."""
    if dispatch:
        return run_scenario(
            scn,
            incremental=incremental,
            on_snapshot=on_snapshot,
            every=every,
            progress=progress,
            max_cycles=max_cycles,
            footprints=footprints,
            hooks=hooks,
        )
    result, _ = cover(
        scn,
        incremental=incremental,
        on_snapshot=on_snapshot,
        every=every,
        progress=progress,
        max_cycles=max_cycles,
        footprints=footprints,
        hooks=hooks,
    )
    return result
