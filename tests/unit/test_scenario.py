"""Scenario loading and validation (formats.md): every shipped file loads, every bad file is refused."""

from __future__ import annotations

import textwrap
from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmphys.scenario import (
    DEFAULT_SCENARIO,
    RobotSpec,
    Scenario,
    ScenarioError,
    bundled_scenarios,
    load_scenario,
    validate,
)

ROOT = Path(__file__).resolve().parents[2]
FLOORS = sorted((ROOT / "tests" / "floors").glob("*.toml"))

GOOD = """
name = "room"
boundary = [[0, 0], [10, 0], [10, 8], [0, 8]]
base_stations = [[5.0, 4.0]]

[robot]
radius = 0.25
visibility = 2.0
"""


def write(tmp_path: Path, text: str, name: str = "bad.toml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def variant(old: str, new: str, base: str = GOOD) -> str:
    assert old in base
    return base.replace(old, new)


def refused(tmp_path: Path, text: str, key: str, fragment: str) -> ScenarioError:
    path = write(tmp_path, text)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    err = info.value
    assert err.file == str(path)
    assert err.key == key, str(err)
    assert fragment in err.problem, str(err)
    assert str(err) == f"{path}: {key}: {err.problem}"
    return err


# ------------------------------------------------------------------ shipped files

EXPECTED_BUNDLED = {
    "rect-25x20",
    "rect-99x65",
    "hall-100x60",
    "sa1",
    "sa2",
    "sa3",
    "sb",
    "sc",
    "s3",
    "sim_001",
    "sim_002",
    "sim_003",
    "sim_004",
    "sim_005",
    "sim_006",
    "sim_007",
    "sim_008",
    "sim_009",
    "sim_009_reachable",
    "sim_custom",
}


def test_bundled_set() -> None:
    names = bundled_scenarios()
    assert set(names) >= EXPECTED_BUNDLED
    assert DEFAULT_SCENARIO in names
    assert all(p.suffix == ".toml" and p.is_file() for p in names.values())


@pytest.mark.parametrize("name", sorted(bundled_scenarios()))
def test_bundled_loads_by_name(name: str) -> None:
    scn = load_scenario(name)
    assert scn.name == name  # file stem and name agree
    assert scn.description
    assert scn.source == str(bundled_scenarios()[name])
    assert all(isinstance(c, float) for p in scn.boundary for c in p)


@pytest.mark.parametrize("path", FLOORS, ids=lambda p: p.stem)
def test_unseen_floors_load(path: Path) -> None:
    scn = load_scenario(path)
    assert scn.name == path.stem
    assert scn.robot == RobotSpec(radius=0.1, visibility=2.0)


def test_unseen_floor_set_complete() -> None:
    assert {p.stem for p in FLOORS} >= {"l-shape", "pillars", "slanted", "thin-walls", "corridor-rooms"}


def test_default_scenario_values() -> None:
    scn = load_scenario(DEFAULT_SCENARIO)
    assert scn.boundary == ((0.0, 0.0), (25.0, 0.0), (25.0, 20.0), (0.0, 20.0))
    assert scn.base_stations == ((12.5, 10.0),)
    assert scn.robot == RobotSpec(radius=0.25, visibility=5.0)
    assert len(scn.walls()) == 4


def test_thesis_parameters() -> None:
    assert load_scenario("sa1").robot == RobotSpec(0.025, 1.0)
    assert load_scenario("sa2").robot == RobotSpec(5 / 12, 2.5)
    assert load_scenario("sa3").robot == RobotSpec(0.0375, 1.5)
    assert len(load_scenario("sa3").base_stations) == 2
    assert load_scenario("sb").robot == RobotSpec(0.075, 3.0)
    sc = load_scenario("sc")
    assert sc.robot == RobotSpec(0.025, 1.0) and sc.base_stations == ((2.5, 10.0), (15.0, 10.0))
    s3 = load_scenario("s3")
    assert s3.robot == RobotSpec(0.4, 4.0) and s3.coverage.p_rim == 0.9
    assert s3.base_stations == ((1.0, 2.0), (1.0, 10.0))
    assert "narrow passage" in load_scenario("sb").description
    assert "unreachable" in load_scenario("sim_009").description


# ------------------------------------------------------------------ full file


def test_full_file(tmp_path: Path) -> None:
    text = (
        GOOD
        + """
[coverage]
rules = "thesis"
seed = 7
max_robots = 100
p_rim = 1
p_failure = 0.1
placement_noise = 0.05
touch_sensors = 6
directions = 4

[[events]]
at = [8.0, 6.0]
lambda = 2.0
threshold = 0.01

[[events]]
at = [2, 2]

[dispatch]
max_robots = 3
k = 0.25
"""
    )
    scn = load_scenario(write(tmp_path, text, "full.toml"))
    assert scn.coverage.rules == "thesis" and scn.coverage.seed == 7 and scn.coverage.directions == 4
    assert scn.coverage.p_rim == 1.0 and isinstance(scn.coverage.p_rim, float)
    assert scn.events[0].at == (8.0, 6.0) and scn.events[0].lam == 2.0 and scn.events[0].threshold == 0.01
    assert scn.events[1].lam == 1.0
    assert scn.dispatch.max_robots == 3 and scn.dispatch.k == 0.25


def test_repeated_closing_vertex_dropped(tmp_path: Path) -> None:
    text = variant("[0, 8]]", "[0, 8], [0, 0]]")
    scn = load_scenario(write(tmp_path, text))
    assert scn.boundary == ((0.0, 0.0), (10.0, 0.0), (10.0, 8.0), (0.0, 8.0))
    assert len(scn.walls()) == 4


def test_obstacle_touching_boundary_accepted(tmp_path: Path) -> None:
    text = variant("base_stations", "obstacles = [[[0, 0], [2, 0], [2, 2], [0, 2]]]\nbase_stations")
    scn = load_scenario(write(tmp_path, text))
    assert len(scn.obstacles) == 1 and len(scn.walls()) == 8


def test_overlapping_obstacles_accepted(tmp_path: Path) -> None:
    l_shape = "obstacles = [[[6, 1], [9, 1], [9, 2], [6, 2]], [[8, 1], [9, 1], [9, 5], [8, 5]]]\n"
    scn = load_scenario(write(tmp_path, variant("base_stations", l_shape + "base_stations")))
    assert len(scn.obstacles) == 2


def test_obstacle_partly_outside_accepted(tmp_path: Path) -> None:
    text = variant("base_stations", "obstacles = [[[9, 3], [12, 3], [12, 5], [9, 5]]]\nbase_stations")
    assert len(load_scenario(write(tmp_path, text)).obstacles) == 1


def test_barriers(tmp_path: Path) -> None:
    text = variant("base_stations", "barriers = [[[3, 0], [3, 5], [4, 5]]]\nbase_stations")
    scn = load_scenario(write(tmp_path, text))
    assert scn.barriers == (((3.0, 0.0), (3.0, 5.0), (4.0, 5.0)),)
    assert len(scn.walls()) == 6


# ------------------------------------------------------------------ refused files

BAD = [
    # (id, old, new, key, message fragment)
    ("missing-name", 'name = "room"\n', "", "name", "missing required key"),
    (
        "missing-boundary",
        "boundary = [[0, 0], [10, 0], [10, 8], [0, 8]]\n",
        "",
        "boundary",
        "missing required key",
    ),
    ("missing-bases", "base_stations = [[5.0, 4.0]]\n", "", "base_stations", "missing required key"),
    ("missing-robot", "[robot]\nradius = 0.25\nvisibility = 2.0\n", "", "robot", "missing required key"),
    ("missing-radius", "radius = 0.25\n", "", "robot.radius", "missing required key"),
    ("missing-visibility", "visibility = 2.0\n", "", "robot.visibility", "missing required key"),
    ("unknown-top", 'name = "room"\n', 'name = "room"\nbounday = 3\n', "bounday", "unknown key"),
    ("unknown-robot", "radius = 0.25\n", "radius = 0.25\nspeed = 1\n", "robot.speed", "unknown key"),
    (
        "unknown-coverage",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\nsead = 1\n",
        "coverage.sead",
        "unknown key",
    ),
    (
        "unknown-event",
        "visibility = 2.0\n",
        "visibility = 2.0\n[[events]]\nat = [1, 1]\nlamda = 1\n",
        "events[0].lamda",
        "unknown key",
    ),
    (
        "unknown-dispatch",
        "visibility = 2.0\n",
        "visibility = 2.0\n[dispatch]\nK = 1\n",
        "dispatch.K",
        "unknown key",
    ),
    (
        "event-missing-at",
        "visibility = 2.0\n",
        "visibility = 2.0\n[[events]]\nlambda = 1\n",
        "events[0].at",
        "missing required key",
    ),
    (
        "self-intersecting",
        "[[0, 0], [10, 0], [10, 8], [0, 8]]",
        "[[0, 0], [10, 8], [10, 0], [0, 8]]",
        "boundary",
        "self-intersecting",
    ),
    ("collinear", "[[0, 0], [10, 0], [10, 8], [0, 8]]", "[[0, 0], [5, 0], [10, 0]]", "boundary", "zero area"),
    (
        "two-vertices",
        "[[0, 0], [10, 0], [10, 8], [0, 8]]",
        "[[0, 0], [10, 0], [0, 0]]",
        "boundary",
        "at least 3 distinct vertices",
    ),
    (
        "repeated-vertex",
        "[[0, 0], [10, 0], [10, 8], [0, 8]]",
        "[[0, 0], [10, 0], [10, 0], [10, 8], [0, 8]]",
        "boundary[2]",
        "repeats the previous vertex",
    ),
    (
        "string-coordinate",
        "[10, 8], [0, 8]]",
        "['a', 8], [0, 8]]",
        "boundary[2][0]",
        "expected a number, got 'a'",
    ),
    (
        "bool-coordinate",
        "[10, 8], [0, 8]]",
        "[10, true], [0, 8]]",
        "boundary[2][1]",
        "expected a number, got true",
    ),
    ("nan-coordinate", "[10, 8], [0, 8]]", "[10, nan], [0, 8]]", "boundary[2][1]", "finite"),
    (
        "three-coordinates",
        "[10, 8], [0, 8]]",
        "[10, 8, 1], [0, 8]]",
        "boundary[2]",
        "expected a point [x, y]",
    ),
    (
        "boundary-not-list",
        "boundary = [[0, 0], [10, 0], [10, 8], [0, 8]]",
        "boundary = 5",
        "boundary",
        "expected a list of points",
    ),
    ("base-coordinate", "[[5.0, 4.0]]", '[[5.0, "4"]]', "base_stations[0][1]", "expected a number, got '4'"),
    (
        "robot-not-table",
        "[robot]\nradius = 0.25\nvisibility = 2.0\n",
        "robot = 1\n",
        "robot",
        "expected a table",
    ),
    ("base-outside", "[[5.0, 4.0]]", "[[5.0, 4.0], [11.0, 4.0]]", "base_stations[1]", "outside the boundary"),
    (
        "base-in-obstacle",
        "base_stations = [[5.0, 4.0]]",
        "obstacles = [[[4, 3], [6, 3], [6, 5], [4, 5]]]\nbase_stations = [[5.0, 4.0]]",
        "base_stations[0]",
        "inside obstacles[0]",
    ),
    ("base-near-wall", "[[5.0, 4.0]]", "[[0.2, 4.0]]", "base_stations[0]", "closer than the robot radius"),
    ("base-on-wall", "[[5.0, 4.0]]", "[[10.0, 4.0]]", "base_stations[0]", "from a wall (the boundary)"),
    (
        "base-near-obstacle",
        "base_stations = [[5.0, 4.0]]",
        "obstacles = [[[5.1, 3], [6, 3], [6, 5], [5.1, 5]]]\nbase_stations = [[5.0, 4.0]]",
        "base_stations[0]",
        "obstacles[0]",
    ),
    (
        "base-near-barrier",
        "base_stations = [[5.0, 4.0]]",
        "barriers = [[[5.2, 0], [5.2, 5]]]\nbase_stations = [[5.0, 4.0]]",
        "base_stations[0]",
        "barriers[0]",
    ),
    (
        "bases-overlap",
        "[[5.0, 4.0]]",
        "[[5.0, 4.0], [5.3, 4.0]]",
        "base_stations[1]",
        "overlaps base_stations[0]",
    ),
    ("no-bases", "[[5.0, 4.0]]", "[]", "base_stations", "at least one"),
    ("radius-zero", "radius = 0.25", "radius = 0", "robot.radius", "greater than 0"),
    ("radius-negative", "radius = 0.25", "radius = -1", "robot.radius", "greater than 0"),
    ("radius-string", "radius = 0.25", 'radius = "big"', "robot.radius", "expected a number"),
    (
        "visibility-2R",
        "visibility = 2.0",
        "visibility = 0.5",
        "robot.visibility",
        "must be greater than 2*radius",
    ),
    (
        "visibility-small",
        "visibility = 2.0",
        "visibility = 0.1",
        "robot.visibility",
        "must be greater than 2*radius",
    ),
    ("malformed-toml", 'name = "room"', 'name = "room', "toml", "line"),
    ("malformed-toml-2", "[robot]", "[robot", "toml", ""),
    (
        "bad-rules",
        "visibility = 2.0\n",
        'visibility = 2.0\n[coverage]\nrules = "fast"\n',
        "coverage.rules",
        "'swarmphys' or 'thesis'",
    ),
    (
        "bad-seed",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\nseed = 1.5\n",
        "coverage.seed",
        "expected an integer",
    ),
    (
        "bool-seed",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\nseed = true\n",
        "coverage.seed",
        "expected an integer",
    ),
    (
        "bad-max-robots",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\nmax_robots = 0\n",
        "coverage.max_robots",
        "at least 1",
    ),
    (
        "bad-p-rim",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\np_rim = 1.5\n",
        "coverage.p_rim",
        "between 0 and 1",
    ),
    (
        "bad-p-failure",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\np_failure = -0.1\n",
        "coverage.p_failure",
        "between 0 and 1",
    ),
    (
        "bad-noise",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\nplacement_noise = -1\n",
        "coverage.placement_noise",
        "at least 0",
    ),
    (
        "bad-bearing-noise",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\nbearing_noise = -0.1\n",
        "coverage.bearing_noise",
        "at least 0",
    ),
    (
        "bad-full-check",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\nfull_check_every = 0\n",
        "coverage.full_check_every",
        "at least 1",
    ),
    (
        "bad-second-chances-at-once",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\nsecond_chances_at_once = 0\n",
        "coverage.second_chances_at_once",
        "at least 1",
    ),
    (
        "float-full-check",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\nfull_check_every = 2.5\n",
        "coverage.full_check_every",
        "expected an integer",
    ),
    (
        "bad-frontier-only",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\nfrontier_only = 1\n",
        "coverage.frontier_only",
        "expected true or false",
    ),
    (
        "bad-parallel",
        "visibility = 2.0\n",
        'visibility = 2.0\n[coverage]\nparallel_bases = "yes"\n',
        "coverage.parallel_bases",
        "expected true or false",
    ),
    (
        "bad-second-chances",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\nsecond_chances = 0\n",
        "coverage.second_chances",
        "expected true or false",
    ),
    (
        "bad-source-protocol",
        "visibility = 2.0\n",
        'visibility = 2.0\n[coverage]\nsource_protocol = "nearest"\n',
        "coverage.source_protocol",
        "expected 'share' or 'closest', got 'nearest'",
    ),
    (
        "source-protocol-not-a-string",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\nsource_protocol = 1\n",
        "coverage.source_protocol",
        "expected 'share' or 'closest', got 1",
    ),
    (
        "bad-p-failure-high",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\np_failure = 1.5\n",
        "coverage.p_failure",
        "between 0 and 1",
    ),
    (
        "bad-touch",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\ntouch_sensors = 0\n",
        "coverage.touch_sensors",
        "at least 1",
    ),
    (
        "bad-directions",
        "visibility = 2.0\n",
        "visibility = 2.0\n[coverage]\ndirections = 3\n",
        "coverage.directions",
        "at least 4",
    ),
    (
        "bad-lambda",
        "visibility = 2.0\n",
        "visibility = 2.0\n[[events]]\nat = [1, 1]\nlambda = 0\n",
        "events[0].lambda",
        "greater than 0",
    ),
    (
        "bad-threshold",
        "visibility = 2.0\n",
        "visibility = 2.0\n[[events]]\nat = [1, 1]\nthreshold = -1\n",
        "events[0].threshold",
        "greater than 0",
    ),
    (
        "bad-event-at",
        "visibility = 2.0\n",
        "visibility = 2.0\n[[events]]\nat = 3\n",
        "events[0].at",
        "expected a point",
    ),
    (
        "bad-k",
        "visibility = 2.0\n",
        "visibility = 2.0\n[dispatch]\nk = 1\n",
        "dispatch.k",
        "strictly between 0 and 1",
    ),
    (
        "bad-dispatch-max",
        "visibility = 2.0\n",
        "visibility = 2.0\n[dispatch]\nmax_robots = 1\n",
        "dispatch.max_robots",
        "at least 2",
    ),
    ("bad-name", 'name = "room"', 'name = "my room"', "name", "letters, digits"),
    ("empty-name", 'name = "room"', 'name = ""', "name", "must not be empty"),
    ("name-not-string", 'name = "room"', "name = 3", "name", "expected a string"),
    (
        "obstacle-outside",
        "base_stations",
        "obstacles = [[[20, 20], [22, 20], [22, 22]]]\nbase_stations",
        "obstacles[0]",
        "lies outside the boundary",
    ),
    (
        "obstacle-outside-touching",
        "base_stations",
        "obstacles = [[[10, 0], [12, 0], [12, 2]]]\nbase_stations",
        "obstacles[0]",
        "lies outside the boundary",
    ),
    (
        "obstacle-two-points",
        "base_stations",
        "obstacles = [[[1, 1], [2, 2]]]\nbase_stations",
        "obstacles[0]",
        "at least 3 distinct vertices",
    ),
    (
        "obstacle-bowtie",
        "base_stations",
        "obstacles = [[[1, 1], [3, 3], [3, 1], [1, 3]]]\nbase_stations",
        "obstacles[0]",
        "self-intersecting",
    ),
    (
        "obstacle-coordinate",
        "base_stations",
        "obstacles = [[[1, 1], [3, 1], [3, 'x']]]\nbase_stations",
        "obstacles[0][2][1]",
        "expected a number, got 'x'",
    ),
    (
        "no-free-space",
        "base_stations",
        "obstacles = [[[-1, -1], [11, -1], [11, 9], [-1, 9]]]\nbase_stations",
        "obstacles",
        "no free space",
    ),
    (
        "barrier-one-point",
        "base_stations",
        "barriers = [[[1, 1]]]\nbase_stations",
        "barriers[0]",
        "at least 2 points",
    ),
    (
        "barrier-outside",
        "base_stations",
        "barriers = [[[11, 1], [12, 1]]]\nbase_stations",
        "barriers[0]",
        "lies outside the boundary",
    ),
    (
        "barrier-repeat",
        "base_stations",
        "barriers = [[[1, 1], [1, 1], [2, 2]]]\nbase_stations",
        "barriers[0][1]",
        "repeats the previous point",
    ),
]


@pytest.mark.parametrize(("old", "new", "key", "fragment"), [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_refused(tmp_path: Path, old: str, new: str, key: str, fragment: str) -> None:
    refused(tmp_path, variant(old, new), key, fragment)


def test_unknown_key_hint(tmp_path: Path) -> None:
    err = refused(
        tmp_path,
        variant("visibility = 2.0\n", "visibility = 2.0\n[coverage]\nsead = 1\n"),
        "coverage.sead",
        "unknown key",
    )
    assert "seed" in err.problem


def test_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "latin1.toml"
    path.write_bytes(GOOD.replace("room", "r\xe9om").encode("latin-1"))
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert info.value.key == "toml"


def test_unknown_name_refused() -> None:
    with pytest.raises(ScenarioError) as info:
        load_scenario("no-such-scenario")
    assert (info.value.file, info.value.key) == ("no-such-scenario", "file")
    assert "no such file or bundled scenario" in info.value.problem


def test_missing_file_refused(tmp_path: Path) -> None:
    missing = tmp_path / "nope.toml"
    with pytest.raises(ScenarioError) as info:
        load_scenario(missing)
    assert (info.value.file, info.value.key) == (str(missing), "file")
    with pytest.raises(ScenarioError):
        load_scenario(str(missing))
    with pytest.raises(ScenarioError):
        load_scenario(tmp_path)  # a directory


# ------------------------------------------------------------------ overrides


def test_overrides_apply(tmp_path: Path) -> None:
    path = write(tmp_path, GOOD, "good.toml")
    scn = load_scenario(path, radius=0.1, visibility=3.0, seed=42)
    assert scn.robot == RobotSpec(radius=0.1, visibility=3.0)
    assert scn.coverage.seed == 42
    assert load_scenario(path, radius=None, seed=None) == load_scenario(path)
    bundled = load_scenario(DEFAULT_SCENARIO, visibility=4.0, max_robots=10, rules="thesis")
    assert bundled.robot.visibility == 4.0 and bundled.coverage.max_robots == 10
    assert bundled.coverage.rules == "thesis"


def test_overrides_validated(tmp_path: Path) -> None:
    path = write(tmp_path, GOOD, "good.toml")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path, visibility=0.5)  # = 2R
    assert info.value.key == "robot.visibility" and "2*radius" in info.value.problem
    assert "visibility=0.5" in info.value.problem
    with pytest.raises(ScenarioError) as info:
        load_scenario(path, radius=1.5)  # visibility 2.0 <= 3.0
    assert info.value.key == "robot.visibility"
    with pytest.raises(ScenarioError) as info:
        load_scenario(path, radius=-1)
    assert info.value.key == "robot.radius"
    with pytest.raises(ScenarioError) as info:
        load_scenario(path, seed=-3)
    assert info.value.key == "coverage.seed"
    with pytest.raises(TypeError):
        load_scenario(path, colour="red")


def test_with_overrides_on_scenario() -> None:
    scn = load_scenario(DEFAULT_SCENARIO)
    assert scn.with_overrides(radius=0.3).robot.radius == 0.3
    assert scn.with_overrides(seed=5).coverage.seed == 5
    with pytest.raises(ScenarioError) as info:
        scn.with_overrides(radius=3.0)  # base (12.5, 10) is fine, but visibility 5 <= 6
    assert info.value.key == "robot.visibility"
    with pytest.raises(ScenarioError) as info:
        scn.with_overrides(radius=10.5, visibility=30)  # base 10 from the wall
    assert info.value.key == "base_stations[0]"


def test_validate_in_memory() -> None:
    scn = Scenario(
        name="mem",
        boundary=((0, 0), (4, 0), (4, 4), (0, 4)),
        base_stations=((2, 2),),
        robot=RobotSpec(0.1, 1.0),
    )
    assert validate(scn) is scn
    with pytest.raises(ScenarioError) as info:
        validate(replace(scn, base_stations=((0.05, 2),)))
    assert (info.value.file, info.value.key) == ("<memory>", "base_stations[0]")


# ------------------------------------------------------------------ property


@settings(max_examples=60, deadline=None)
@given(
    x0=st.floats(-1000, 1000),
    y0=st.floats(-1000, 1000),
    w=st.floats(0.5, 500),
    h=st.floats(0.5, 500),
    radius_frac=st.floats(0.01, 0.2),
    vis_factor=st.floats(2.1, 50),
    u=st.floats(0.0, 1.0),
    v=st.floats(0.0, 1.0),
)
def test_random_rectangles_validate(
    x0: float, y0: float, w: float, h: float, radius_frac: float, vis_factor: float, u: float, v: float
) -> None:
    radius = radius_frac * min(w, h)  # < w/2, h/2: room for a base
    margin = radius * 1.001 + 1e-9
    bx = x0 + margin + u * (w - 2 * margin)
    by = y0 + margin + v * (h - 2 * margin)
    scn = Scenario(
        name="rect",
        boundary=((x0, y0), (x0 + w, y0), (x0 + w, y0 + h), (x0, y0 + h)),
        base_stations=((bx, by),),
        robot=RobotSpec(radius=radius, visibility=vis_factor * radius),
    )
    assert validate(scn) is scn
    assert len(scn.walls()) == 4
