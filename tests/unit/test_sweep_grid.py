"""The grid of a sweep: ranges, lists, parameters read from the scenario dataclasses, run ids."""

from __future__ import annotations

import re
from dataclasses import dataclass, replace

import pytest
from hypothesis import given
from hypothesis import strategies as st

from swarmphys import ScenarioError, load_scenario
from swarmphys.scenario.spec import CoverageParams
from swarmphys.sweeps.grid import (
    GridError,
    apply_overrides,
    build_grid,
    parse_seeds,
    parse_set,
    parse_values,
    run_id,
    sweepable,
)

SCN = load_scenario("rect-25x20")


def test_range_is_count_values_with_both_ends() -> None:
    # hand-written: 10 values from 0.05 to 0.5 step 0.05; 9 from 1 to 5 step 0.5
    assert parse_values("--radius", "0.05:0.5:10") == (
        0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5,
    )  # fmt: skip
    assert parse_values("--visibility", "1:5:9") == (1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5, 5)
    assert parse_values("--radius", "0.3:0.3:1") == (0.3,)
    assert parse_values("--radius", "0.25, 0.1 ,0.4") == (0.25, 0.1, 0.4)


@pytest.mark.parametrize(
    "spec, needle",
    [
        ("0.1:0.5:0", "count must be at least 1"),
        ("0.1:0.5:-2", "count must be at least 1"),
        ("0.5:0.1:3", "start must be below stop"),
        ("0.5:0.5:2", "start must be below stop"),
        ("0.1:0.5:2.5", "not a whole number"),
        ("a:0.5:3", "'a' is not a number"),
        ("0.1,x", "'x' is not a number"),
        ("0.1:0.5", "expected start:stop:count"),
        ("0.1,nan", "not a finite number"),
        ("0.1,0.1", "appears twice"),
        ("", "no values"),
    ],
)
def test_bad_values_are_one_line(spec: str, needle: str) -> None:
    with pytest.raises(GridError, match=re.escape(needle)) as err:
        parse_values("--radius", spec)
    assert str(err.value).startswith("--radius: ") and "\n" not in str(err.value)


def test_types_follow_the_dataclass_fields() -> None:
    known = sweepable(SCN)
    assert known["coverage.max_robots"].kind is int and known["coverage.rules"].kind is str
    assert known["radius"].kind is float and known["dispatch.k"].kind is float
    assert known["dispatch.wheelbase"].kind is float  # float | None: a default computed from R
    assert known["dispatch.route"].kind is bool and "events" not in " ".join(known)
    assert parse_values("route", "true,False", bool) == (True, False)
    assert parse_values("m", "100:300:3", int) == (100, 200, 300)
    assert all(type(v) is int for v in parse_values("m", "100:300:3", int))
    with pytest.raises(GridError, match="not an integer"):
        parse_values("m", "10.5", int)
    with pytest.raises(GridError, match="numeric parameter"):
        parse_values("rules", "1:2:2", str)
    # the seed is its own axis, and robot.* go by their command-line names
    assert "coverage.seed" not in known and "robot.radius" not in known


def test_a_new_scenario_key_is_sweepable_without_touching_the_sweep() -> None:
    @dataclass(frozen=True)
    class Extended(CoverageParams):
        bearing_noise: float = 0.0

    scn = replace(SCN, coverage=Extended())
    assert sweepable(scn)["coverage.bearing_noise"].kind is float
    grid = build_grid(scn, params={"coverage.bearing_noise": "0,0.1"})
    p, values = grid.params[2]
    assert (p.name, values) == ("coverage.bearing_noise", (0.0, 0.1))
    assert apply_overrides(scn, [(p, 0.1)]).coverage.bearing_noise == 0.1


def test_unknown_parameters_are_refused_with_a_hint() -> None:
    with pytest.raises(
        GridError, match=r"--set coverage.p_failur: unknown .*did you mean 'coverage.p_failure'"
    ):
        build_grid(SCN, params={"coverage.p_failur": "0,0.1"})
    with pytest.raises(GridError, match="sweep it with --radius"):
        build_grid(SCN, params={"robot.radius": "0.1"})
    with pytest.raises(GridError, match="--seeds"):
        build_grid(SCN, params={"coverage.seed": "1,2"})
    with pytest.raises(GridError, match=r"expected section\.key=values"):
        parse_set(["coverage.rules"])
    with pytest.raises(GridError, match="given twice"):
        parse_set(["coverage.rules=thesis", "coverage.rules=swarmphys"])


def test_a_value_that_can_never_run_is_a_scenario_error() -> None:
    with pytest.raises(ScenarioError, match=r"coverage.rules.*swept value coverage.rules=nosuch"):
        build_grid(SCN, params={"coverage.rules": "thesis,nosuch"})
    with pytest.raises(ScenarioError, match=r"coverage.p_failure.*between 0 and 1"):
        build_grid(SCN, params={"coverage.p_failure": "0,2"})
    # a combination that fails only together is left to run (it becomes an error row)
    grid = build_grid(SCN, radius="0.25,2", visibility="3,5")
    assert len(grid.cells()) == 4


def test_cells_enumerate_the_product_in_grid_order() -> None:
    grid = build_grid(
        SCN, radius="0.1,0.2", visibility="3:5:3", params={"coverage.rules": "thesis,swarmphys"}, seeds=2
    )
    cells = grid.cells()
    assert len(cells) == 2 * 3 * 2 * 2
    assert grid.names == ("radius", "visibility", "coverage.rules")
    assert [c.seed for c in cells[:4]] == [1, 2, 1, 2]
    assert cells[0].values == (("radius", 0.1), ("visibility", 3.0), ("coverage.rules", "thesis"))
    assert cells[0].run_id == "r0.1_v3_coverage.rules-thesis_s1"
    assert cells[-1].cell_index == 11 and len({c.run_id for c in cells}) == len(cells)
    # not swept: the scenario's own value, one column all the same
    assert build_grid(SCN).params[0][1] == (0.25,)


def test_seeds() -> None:
    assert parse_seeds(3) == (1, 2, 3) and parse_seeds("3") == (1, 2, 3)
    assert parse_seeds("7,") == (7,) and parse_seeds("4,0,9") == (4, 0, 9)
    for bad, needle in (("0", "at least 1"), ("x", "whole number"), ("1,-1", "at least 0"), ("2,2", "twice")):
        with pytest.raises(GridError, match=needle):
            parse_seeds(bad)


_SAFE = re.compile(r"[A-Za-z0-9.+~_-]+")


@given(st.lists(st.text(min_size=1, max_size=6), min_size=1, max_size=6, unique=True))
def test_run_ids_are_file_safe_and_distinct(texts: list[str]) -> None:
    ids = [run_id((("radius", 0.1), ("coverage.rules", t)), 1) for t in texts]
    assert len(set(ids)) == len(ids)
    assert all(_SAFE.fullmatch(i) for i in ids)


def test_the_sweep_fingerprint_ignores_keys_at_their_defaults() -> None:
    from swarmphys.sweeps.runner import _fingerprint

    @dataclass(frozen=True)
    class Extended(CoverageParams):
        bearing_noise: float = 0.0

    # a key added later (at its default) keeps a sweep resumable; a changed value does not
    assert _fingerprint(replace(SCN, coverage=Extended())) == _fingerprint(SCN)
    assert _fingerprint(replace(SCN, coverage=Extended(bearing_noise=0.1))) != _fingerprint(SCN)
    assert _fingerprint(replace(SCN, source="elsewhere.toml")) == _fingerprint(SCN)
    assert _fingerprint(SCN.with_overrides(visibility=4.0)) != _fingerprint(SCN)
