"""Helpers the benchmarks share: run scenarios in a small process pool (niced, for
2 shared cores) and print Markdown tables."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from typing import Any

from swarmphys import run_coverage
from swarmphys.scenario import Scenario, load_scenario, validate


def _nice() -> None:
    os.nice(10)


def pool_map(fn: Callable[[Any], Any], jobs: Sequence[Any], workers: int = 2) -> list[Any]:
    """fn over jobs in `workers` niced processes, results in job order."""
    with ProcessPoolExecutor(workers, initializer=_nice) as ex:
        return list(ex.map(fn, jobs))


def scenario(name: str, bases: Iterable[tuple[float, float]] | None = None, **overrides: Any) -> Scenario:
    """A bundled scenario with overrides and, optionally, other base stations."""
    scn = load_scenario(name, **overrides)
    return scn if bases is None else validate(replace(scn, base_stations=tuple(bases)))


def metrics(
    scn: Scenario, hexagonal: bool = False, max_cycles: int | None = None, footprints: bool = False
) -> dict[str, Any]:
    """The run's metrics; with `hexagonal`, also the hexagonality of its final alive robots'
    Voronoi cells (share of interior cells with six sides, swarmphys.analysis.voronoi) as "hexagonality";
    with `footprints`, how close the expansions of shared steps came (run_coverage)."""
    result = run_coverage(scn, max_cycles=max_cycles, footprints=footprints)
    m = dict(result.metrics)
    if hexagonal:
        from swarmphys.analysis.voronoi import hexagonality, voronoi_cells

        m["hexagonality"] = hexagonality(voronoi_cells(scn, result.positions()))
    return m


def table(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)
