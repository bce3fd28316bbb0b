"""What `swarmphys import-map` prints about a map import (scenario/maps/report.py), from reports
made by hand."""

from __future__ import annotations

from dataclasses import replace

from swarmphys.scenario.maps.report import MapReport

REPORT = MapReport(
    source="room.yaml",
    area=20.0,
    pixel_area=20.1,
    obstacles=1,
    vertices=12,
    vertices_traced=200,
    speck_cells=0.0,
    despeckled=(),
    tolerance=0.1,
    pinned=8,
    bound_area=5,
    bound_corridor=0,
    narrowest=0.3,
    narrowest_at=(1.0, 2.0),
    narrowest_map=0.35,
    base=(0.5, 0.5),
    base_chosen=True,
)


def line(report: MapReport, start: str) -> str:
    """The one printed line that starts with `start`."""
    (found,) = [ln for ln in report.lines() if ln.startswith(start)]
    return found


def islands(n: int) -> tuple[tuple[float, float, float], ...]:
    """n islands made free at (k, 0), 0.01 m^2 each."""
    return tuple((float(k), 0.0, 0.01) for k in range(n))


def test_the_narrowest_passage_is_printed_with_where_and_its_width_on_the_map() -> None:
    """Catches the narrowest passage printed as "none" when both widths are known."""
    assert (
        line(REPORT, "narrowest")
        == "narrowest passage kept: 0.30 m at (1.00, 2.00) (on the map's cells 0.35 m)"
    )


def test_a_narrowest_passage_known_on_one_side_only_prints_that_side() -> None:
    """Catches the report crashing (formatting None as a width) when only the polygon's or only
    the map's narrowest passage is known, or saying "none" when one of them was found."""
    assert line(replace(REPORT, narrowest_map=None), "narrowest") == (
        "narrowest passage kept: 0.30 m at (1.00, 2.00)"
    )
    assert line(replace(REPORT, narrowest=None, narrowest_at=None), "narrowest") == (
        "narrowest passage kept: on the map's cells 0.35 m"
    )
    assert line(replace(REPORT, narrowest=None, narrowest_at=None, narrowest_map=None), "narrowest") == (
        "narrowest passage kept: none (no passage narrows the floor)"
    )


def test_despeckling_asked_for_is_reported_even_when_it_frees_nothing() -> None:
    """Catches despeckling under 1 cell reported as off: --despeckle 1 was asked for (islands
    under one cell: none can be), and the report must say it ran."""
    report = replace(REPORT, speck_cells=1.0)
    assert line(report, "despeckled") == "despeckled: 0 islands under 1 cells made free (0.000 m^2)"
    assert (
        line(REPORT, "every occupied")
        == "every occupied or unknown island kept as an obstacle (no despeckling)"
    )


def test_five_islands_are_all_listed_and_a_sixth_is_counted() -> None:
    """Catches an off-by-one in the list of islands made free: five are listed in full, more are
    summed up as "and N more"."""
    five = line(replace(REPORT, speck_cells=4.0, despeckled=islands(5)), "despeckled")
    assert five.count("m^2") == 1 + 5 and "more" not in five  # the total, then 5 islands
    assert five.endswith("(4.00, 0.00) 0.0100 m^2")
    six = line(replace(REPORT, speck_cells=4.0, despeckled=islands(6)), "despeckled")
    assert six.count("m^2") == 1 + 5 and six.endswith("(4.00, 0.00) 0.0100 m^2 and 1 more")
    assert "(5.00, 0.00)" not in six
    assert "6 islands" in six and "(0.060 m^2)" in six  # 6 x 0.01
