"""The results table: whole rows only, a partial last line cut, new columns without losing rows."""

from __future__ import annotations

import csv
from pathlib import Path

import pandas as pd
import pytest

from swarmphys.sweeps.table import ResultsTable, read_results


def _row(rid: str, **extra: object) -> dict[str, object]:
    base: dict[str, object] = dict(
        radius=0.25, visibility=5.0, seed=1, complete=True, coverage_fraction=0.998, robots=25,
        deployed=25, removed=0, failed=0, bound=23, bound_n_mc=21, bound_area=23, bound_n_m=None,
        ratio=1.087, steps=67, wall_time_s=0.1, error="", run_id=rid,
    )  # fmt: skip
    base.update(extra)
    return base


def _lines(path: Path) -> list[list[str]]:
    with path.open(newline="") as fh:
        return list(csv.reader(fh))


def test_rows_are_appended_whole_and_read_back_typed(tmp_path: Path) -> None:
    path = tmp_path / "results.csv"
    with ResultsTable(path, ["radius", "visibility", "coverage.rules"]) as t:
        t.append(_row("a", **{"coverage.rules": "thesis"}))
        t.append(_row("b", **{"coverage.rules": "swarmphys"}, error="timeout: x\nsecond line", complete=None))
    rows = _lines(path)
    assert len(rows) == 3 and rows[0][:3] == ["radius", "visibility", "coverage.rules"]
    assert path.read_text().count("\n") == 3  # an error message never breaks a row
    df = read_results(path, ["coverage.rules"])
    assert list(df["run_id"]) == ["a", "b"] and list(df["coverage.rules"]) == ["thesis", "swarmphys"]
    assert df["robots"].dtype == "Int64" and df["complete"].dtype == "boolean"
    assert bool(df["complete"].iloc[0]) is True
    assert pd.isna(df["complete"].iloc[1]) and df["error"].iloc[1] == "timeout: x second line"
    assert df["error"].iloc[0] == "" and df["ratio"].iloc[0] == 1.087  # floats exact (repr)


def test_a_partial_last_row_is_cut_on_opening(tmp_path: Path) -> None:
    path = tmp_path / "results.csv"
    with ResultsTable(path, ["radius", "visibility"]) as t:
        t.append(_row("a"))
        t.append(_row("b"))
    whole = path.read_bytes()
    path.write_bytes(whole + b"0.25,5.0,3,True,0.99")  # a crash in the middle of a write
    t = ResultsTable(path, ["radius", "visibility"]).open()
    assert t.run_ids == ["a", "b"] and t.dropped_tail == len(b"0.25,5.0,3,True,0.99")
    t.append(_row("c"))
    t.close()
    assert path.read_bytes().startswith(whole)
    assert list(read_results(path)["run_id"]) == ["a", "b", "c"]


def test_a_new_metric_becomes_a_column_and_earlier_rows_stay(tmp_path: Path) -> None:
    path = tmp_path / "results.csv"
    with ResultsTable(path, ["radius", "visibility"]) as t:
        t.append(_row("a"))
        t.append(_row("b", hexagonality=0.42, betti=[1, 0], physics_steps=1234))
        t.append(_row("c"))
    df = read_results(path)
    assert list(df["run_id"]) == ["a", "b", "c"]
    assert df["hexagonality"].isna().tolist() == [True, False, True] and df["hexagonality"].iloc[1] == 0.42
    assert df["betti"].tolist() == ["", "[1,0]", ""]
    header = _lines(path)[0]
    # optional metrics sit with the fixed columns, other metrics after them
    assert header.index("hexagonality") < header.index("wall_time_s") < header.index("physics_steps")
    assert not list(tmp_path.glob("*.part"))


def test_a_table_of_another_sweep_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "results.csv"
    with ResultsTable(path, ["radius", "visibility"]) as t:
        t.append(_row("a"))
    with pytest.raises(ValueError, match=r"no column 'coverage\.rules'"):
        ResultsTable(path, ["radius", "visibility", "coverage.rules"]).open()


def test_a_closed_table_takes_no_rows_and_closes_again_quietly(tmp_path: Path) -> None:
    """Catches close() that leaves the file open (rows still appended after it) or fails when
    called twice (the sweep closes the table in a finally, after a with block may have)."""
    path = tmp_path / "results.csv"
    t = ResultsTable(path, ["radius", "visibility"]).open()
    t.append(_row("a"))
    t.close()
    with pytest.raises(ValueError, match="table is not open"):
        t.append(_row("b"))
    t.close()
    assert list(read_results(path)["run_id"]) == ["a"]
