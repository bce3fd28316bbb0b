"""A read map turned into a floor (scenario/maps/floorplan.py): what the report says about the
polygon it made, checked against the polygon itself."""

from __future__ import annotations

from pathlib import Path

from swarmphys import import_map
from tests.floors.maps import small_room


def test_the_report_counts_the_vertices_of_the_boundary_and_every_obstacle(tmp_path: Path) -> None:
    """Catches a miscount of an obstacle's vertices (its closing point dropped twice): the report
    must count the points the scenario holds, boundary and obstacles."""
    made = import_map(small_room(tmp_path, pillar=True), radius=0.05, visibility=1.0, tolerance=0.1)
    scn = made.scenario
    assert len(scn.obstacles) == 1 and made.report.obstacles == 1
    assert made.report.vertices == len(scn.boundary) + sum(len(h) for h in scn.obstacles)


def test_a_tolerance_that_passes_is_reported_as_given(tmp_path: Path) -> None:
    """Catches the tolerance halved after a simplification that passed: a plain room passes at
    the tolerance given (0.1 m), and the report must say that tolerance, not 0.05 m."""
    made = import_map(small_room(tmp_path, pillar=True), radius=0.05, visibility=1.0, tolerance=0.1)
    assert made.report.tolerance == 0.1
    assert "simplified to 0.1 m" in "\n".join(made.report.lines())
