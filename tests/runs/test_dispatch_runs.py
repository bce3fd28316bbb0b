"""The dispatch phase end to end (Algorithm 5): the state file's `dispatch` part checked against
geometry recomputed here from the scenario and the poses, the pillar of Fig. 10.5, several
events, noise, and the command line."""

from __future__ import annotations

import json
import math
import os
from dataclasses import replace
from pathlib import Path

import networkx as nx
import pytest
from shapely.geometry import LineString, Point

from swarmphys import load_scenario, run_coverage
from swarmphys.analysis.metrics import free_space
from swarmphys.cli.app import main
from swarmphys.scenario.spec import EventSpec
from swarmphys.state import state_dict

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

KEYS = ("at", "leader", "robots", "localised", "true", "targets", "final", "reached", "time_s", "links_left")


@pytest.fixture(scope="module")
def room():
    result = run_coverage(load_scenario("event-25x20"))
    return result, state_dict(result)


def _to_leader(leader: list[float], p: list[float]) -> tuple[float, float, float]:
    c, s = math.cos(leader[2]), math.sin(leader[2])
    dx, dy = p[0] - leader[0], p[1] - leader[1]
    return (c * dx + s * dy, -s * dx + c * dy, math.remainder(p[2] - leader[2], 2 * math.pi))


def _links(scn, positions: dict[int, tuple[float, float]]) -> nx.Graph:
    """Who sees whom: closer than r_v with no wall between (the camera's rule, recomputed with shapely)."""
    walls = [LineString(w) for w in scn.walls()]
    g = nx.Graph()
    g.add_nodes_from(positions)
    ids = sorted(positions)
    for i, a in enumerate(ids):
        for b in ids[i + 1 :]:
            pa, pb = positions[a], positions[b]
            if math.dist(pa, pb) < scn.robot.visibility:
                sight = LineString([pa, pb])
                if not any(sight.crosses(w) or sight.touches(w) for w in walls):
                    g.add_edge(a, b)
    return g


def test_state_has_the_dispatch_keys_of_formats_md(room) -> None:
    _, state = room
    (e,) = state["dispatch"]["events"]
    assert all(k in e for k in KEYS)
    assert e["status"] == "dispatched" and e["robots"][0] == e["leader"]
    assert len(e["robots"]) == 6  # M = 6
    assert set(e["true"]) == set(e["final"]) == set(e["localised"]) == {str(r) for r in e["robots"]}
    assert e["localised"][str(e["leader"])] == [0.0, 0.0, 0.0]
    cars = {str(r) for r in e["robots"][1:]}
    assert set(e["targets"]) == set(e["reached"]) == cars


def test_localised_poses_are_the_true_ones_in_the_leader_frame(room) -> None:
    _, state = room
    (e,) = state["dispatch"]["events"]
    leader = e["true"][str(e["leader"])]
    for rid, pose in e["localised"].items():
        truth = _to_leader(leader, e["true"][rid])
        assert math.hypot(pose[0] - truth[0], pose[1] - truth[1]) < 1e-5
        assert abs(math.remainder(pose[2] - truth[2], 2 * math.pi)) < 1e-5


def test_targets_are_a_regular_hexagon_round_the_event_and_every_car_reached(room) -> None:
    result, state = room
    (e,) = state["dispatch"]["events"]
    assert e["targets_moved"] == {} and not e["leader_moves"]
    leader = e["true"][str(e["leader"])]
    corners = [tuple(leader[:2])] + [tuple(t) for t in e["targets"].values()]
    d0 = math.dist(corners[0], e["at"])
    angles = sorted(math.atan2(c[1] - e["at"][1], c[0] - e["at"][0]) for c in corners)
    for k, c in enumerate(corners):
        assert math.dist(c, e["at"]) == pytest.approx(d0, abs=1e-5)
        gap = (angles[(k + 1) % 6] - angles[k]) % (2 * math.pi)
        assert gap == pytest.approx(math.pi / 3, abs=1e-5)
    L = 1.5 * result.scenario.robot.radius
    for rid, target in e["targets"].items():
        assert math.dist(e["final"][rid][:2], target) <= L + 1e-6
        assert e["reached"][rid] is True
    assert sum(e["wall_touches"].values()) == 0


def test_links_left_and_connectivity_recounted_from_the_final_poses(room) -> None:
    result, state = room
    (e,) = state["dispatch"]["events"]
    pos = {r["id"]: (r["x"], r["y"]) for r in state["robots"]}
    for rid, p in e["final"].items():
        pos[int(rid)] = (p[0], p[1])
    g = _links(result.scenario, pos)
    group = set(e["robots"])
    assert e["links_left"] == sum(1 for a, b in g.edges() if (a in group) != (b in group))
    assert e["connected"] == nx.is_connected(g)


def test_a_car_that_ends_out_of_the_leader_s_sight_lost_its_link(room) -> None:
    """Catches a link_lost that is never set: the hexagon's far corner is 2 d_0 = 5.3 from the
    leader, beyond r_v = 5, so the car there ends out of sight of the leader and must say it
    lost its link; a car that never left sight (within r_v at both ends) may not."""
    result, _ = room
    (e,) = result.dispatch["events"]
    rv = result.scenario.robot.visibility
    leader = e["final"][str(e["leader"])][:2]
    far = [c for c in e["link_lost"] if math.dist(e["final"][c][:2], leader) >= rv]
    assert far, "the hexagon's far corner lies beyond r_v"
    assert all(e["link_lost"][c] for c in far)


def test_state_robots_stay_the_network_at_the_end_of_coverage(room) -> None:
    result, state = room
    (e,) = state["dispatch"]["events"]
    moved = [r for r in state["robots"] if str(r["id"]) in e["targets"]]
    for r in moved:
        assert [round(r["x"], 5), round(r["y"], 5)] == [round(v, 5) for v in e["true"][str(r["id"])][:2]]
    assert result.robots[0].x == state["robots"][0]["x"]


def test_pillar_cars_reach_their_targets_without_touching_and_the_thesis_law_does_not() -> None:
    scn = load_scenario("event-pillar")
    (e,) = run_coverage(scn).dispatch["events"]
    assert e["status"] == "dispatched" and all(e["reached"].values())
    assert sum(e["wall_touches"].values()) == 0
    assert e["targets_moved"] or any(e["routes"].values())  # something had to go round the pillar
    free = free_space(scn)
    for rid, p in e["final"].items():
        assert free.exterior.distance(Point(p[:2])) >= scn.robot.radius - 1e-6
        assert all(Point(p[:2]).distance(h) >= scn.robot.radius - 1e-6 for h in free.interiors), rid
    for rid, info in e["targets_moved"].items():
        assert "obstacle" in info["reason"] or "wall" in info["reason"] or "robot" in info["reason"], rid
    thesis = replace(scn, dispatch=replace(scn.dispatch, route=False))
    (t,) = run_coverage(thesis).dispatch["events"]
    assert sum(t["wall_touches"].values()) >= 1  # 10.2: straight at the targets, into the pillar


def test_events_one_after_another_with_after() -> None:
    scn = load_scenario(
        "rect-25x20",
        events=[EventSpec((20.0, 10.0), 0.1, 0.0005), EventSpec((5.0, 5.0), 0.1, 0.0005, after=30.0)],
        dispatch={"max_robots": 3, "k": 0.3},
    )
    first, second = run_coverage(scn).dispatch["events"]
    assert first["status"] == second["status"] == "dispatched"
    assert second["appeared_s"] - first["appeared_s"] == pytest.approx(30.0, abs=1e-5)
    assert second["started_s"] >= first["started_s"] + first["time_s"] - 1e-6


def test_noise_is_seeded_and_moves_the_localisation() -> None:
    noisy = {"bearing_noise": math.radians(3.0), "intensity_noise": 0.05, "max_robots": 4, "k": 0.3}
    scn = load_scenario("rect-25x20", events=[EventSpec((20.0, 10.0), 0.1, 0.0005)], dispatch=noisy)
    a, b = run_coverage(scn).dispatch, run_coverage(scn).dispatch
    for e in (a, b):
        for ev in e["events"]:
            ev.pop("wall_time_s")
    assert a == b
    (e,) = a["events"]
    assert 1e-4 < e["localisation_error"] < 2.0


def test_an_event_no_robot_senses_ends_with_a_clear_summary(tmp_path: Path, capsys) -> None:
    state = tmp_path / "s.json"
    # lambda = 50 with the default threshold: R_E = 0.6, and no robot stands within 0.6 of a corner
    code = main(["run", "--no-video", "--event", "0.4,0.4,50", "--state", str(state)])
    out, err = capsys.readouterr()
    assert code == 1 and "Traceback" not in err
    assert "event (0.4, 0.4): no robot senses it" in out  # the summary line is on stdout
    data = json.loads(state.read_text())
    (e,) = data["dispatch"]["events"]
    assert e["status"] == "not sensed" and e["robots"] == [] and e["leader"] is None
    assert all(math.dist((r["x"], r["y"]), (0.4, 0.4)) > e["support_radius"] for r in data["robots"])


@pytest.mark.parametrize(
    "table, key, problem",
    [
        ("[[events]]\nat = [2.5, 2.5]\n", "events[0].at", "not in free space"),
        ("[[events]]\nat = [1, 1]\nlambda = 1\nthreshold = 0.2\n", "events[0].threshold", "undetectable"),
        ("[[events]]\nat = [1, 1]\nafter = -1\n", "events[0].after", "at least 0"),
        ("[dispatch]\nmax_robots = 1\n", "dispatch.max_robots", "at least 2"),
        ('[dispatch]\nlaw = "fast"\n', "dispatch.law", "'heuristic' or 'rough'"),
        ("[dispatch]\nwheelbase = 1.0\n", "dispatch.wheelbase", "between 0 and 0.5"),
        ("[dispatch]\nmax_reverse = 5\n", "dispatch.max_reverse", "between 0 and 1"),
    ],
)
def test_bad_dispatch_tables_exit_2(tmp_path: Path, capsys, table: str, key: str, problem: str) -> None:
    f = tmp_path / "bad.toml"
    f.write_text(
        'name = "x"\nboundary = [[0,0],[6,0],[6,6],[0,6]]\nobstacles = [[[2,2],[3,2],[3,3],[2,3]]]\n'
        "base_stations = [[1,1]]\n[robot]\nradius = 0.25\nvisibility = 2.0\n" + table
    )
    assert main(["run", str(f), "--quiet", "--no-video"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"swarmphys: error: {f}: {key}: {err.split(f'{key}: ', 1)[1]}" and problem in err
