"""Tests of the homing motion: the visual-homing law of 7.2.2 (algorithms.homing), the closed loop
through the physics (control.homing), the guided test drives (control.guided), odometry, and
that the homing path steers by sensing alone."""

from __future__ import annotations

import inspect
import math
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import swarmphys
from swarmphys.algorithms.homing import (
    MIN_SPREAD,
    determined,
    frame_rotation,
    homing_velocity,
    in_frame,
    side_by_sines,
    spread,
)
from swarmphys.bodies.disc import DiscRobot
from swarmphys.control import guided, homing
from swarmphys.control.guided import triangulate
from swarmphys.control.homing import Homing, HomingGoal
from swarmphys.scenario import CoverageParams
from swarmphys.world.physics import World
from swarmphys.world.sensing import Camera, Odometry

R = 0.25
R_V = 5.0
ROOM = [((-10.0, -10.0), (10.0, -10.0)), ((10.0, -10.0), (10.0, 10.0)),
        ((10.0, 10.0), (-10.0, 10.0)), ((-10.0, 10.0), (-10.0, -10.0))]  # fmt: skip
# Homing stops when the mean bearing error is below HOMING_TOLERANCE R / r_v (0.02 R / r_v): a
# landmark at most r_v away is then off by at most 0.02 R in the direction across its sight
# line, and two sight lines that cross at theta turn that into at most 0.02 R / sin(theta / 2)
# along either one. Every layout below has its sight lines crossing at 50 degrees or more at
# the goal: 0.05 R covers it; 0.1 R leaves room for the last step's remainder.
PLACE_TOLERANCE = 0.1 * R


def world_with(landmarks: dict[int, tuple[float, float]], noise: float = 0.0, seed: int = 0):
    w = World(ROOM, R)
    disc = DiscRobot(R)
    for rid, p in landmarks.items():
        w.add_robot(rid, *disc.build(p, 0.3 * rid))
    cam = Camera(w, R_V, noise, np.random.default_rng(seed))
    return w, disc, cam


def desired_at(w: World, disc: DiscRobot, cam: Camera, goal, heading: float) -> dict[int, float]:
    """The bearings a robot with this heading sees at the goal (a probe put there and taken away)."""
    w.add_robot(99, *disc.build(goal, heading))
    view = Camera(w, R_V).perceive(99).bearings
    w.remove_robot(99)
    return view


def home(landmarks, goal, start, heading=0.4, noise=0.0):
    w, disc, cam = world_with(landmarks, noise)
    want = desired_at(w, disc, cam, goal, heading)
    w.add_robot(50, *disc.build(start, heading))
    h = Homing(w, disc, cam, Odometry(w))
    end = h.home_all({50: HomingGoal(want, math.atan2(goal[1] - start[1], goal[0] - start[0]) - heading)})[50]
    return end, math.dist(w.position(50), goal)


TWO = {1: (0.0, 3.0), 2: (3.0, 0.0)}
THREE = {1: (0.0, 3.0), 2: (3.0, 0.0), 3: (-2.5, -2.0)}
STARTS = [(-3.0, 1.0), (2.0, 2.5), (-1.0, -3.0), (3.5, -2.5), (0.5, 0.5)]


@pytest.mark.parametrize("landmarks", [TWO, THREE], ids=["two landmarks", "three landmarks"])
@pytest.mark.parametrize("start", STARTS)
def test_homes_to_the_place_from_several_starts(landmarks, start):
    """A mover homes on the bearings seen at the goal, from starts all round it, and stops
    within PLACE_TOLERANCE (catches a sign error in the law, a wrong frame, a stop too early)."""
    end, miss = home(landmarks, (0.0, 0.0), start)
    assert end.arrived and end.by_landmarks
    assert miss < PLACE_TOLERANCE


def home_by(landmarks, goal, start, length=None, drop_after=None, heading=0.4):
    """`home` with a remembered length, and the landmarks taken away after `drop_after` physics
    steps (they went out of sight)."""
    w, disc, cam = world_with(landmarks)
    want = desired_at(w, disc, cam, goal, heading)
    w.add_robot(50, *disc.build(start, heading))
    h = Homing(w, disc, cam, Odometry(w))
    steps = []

    def hook():
        steps.append(1)
        if len(steps) == drop_after:
            for k in landmarks:
                w.remove_robot(k)

    h.hook = hook
    bearing = math.atan2(goal[1] - start[1], goal[0] - start[0]) - heading
    end = h.home_all({50: HomingGoal(want, bearing, length)})[50]
    return end, math.dist(w.position(50), goal)


WEAK = {1: (0.0, 4.5), 2: (0.0, -4.5), 3: (3.5 * math.sin(0.35), -3.5 * math.cos(0.35))}


@pytest.mark.parametrize("start", [(0.0, 1.5), (0.5, -1.5)])
def test_landmarks_that_fix_the_goal_weakly_still_place_the_mover(start):
    """Two landmarks on one line through the goal and a third 20 degrees off it fix the goal
    along that line 1 / spread = 19 times more weakly than across it: the tolerance narrows
    by the spread (catches a mover that stops 0.3-0.5 R short along the weak direction, with
    its bearings within the plain tolerance: it distorted ipa-apartment's lattice)."""
    assert spread({k: math.atan2(p[1], p[0]) for k, p in WEAK.items()}) < 0.06
    end, miss = home_by(WEAK, (0.0, 0.0), start)
    assert end.arrived and end.by_landmarks
    assert miss < PLACE_TOLERANCE


def test_dead_reckoning_stops_where_a_landmark_crossing_its_way_has_its_bearing():
    """One landmark does not fix the goal, but its sight line crosses the way from the start at
    45 degrees: odometry's line and the camera's meet at the goal, whatever length memory says
    (catches a mover that drives the remembered length, 0.9 m too long here)."""
    end, miss = home_by({1: (3.0, 3.0)}, (0.0, 0.0), (-3.0, 0.0), length=3.9)
    assert end.arrived and not end.by_landmarks
    assert miss < PLACE_TOLERANCE


def test_a_mover_that_loses_its_landmarks_dead_reckons_to_the_goal_not_abreast_of_it():
    """Homing's path bends off the straight way; a mover whose landmarks vanish after 10 steps
    goes on by odometry to the goal's point, not along the way's bearing to its length (catches
    a mover left 0.4 R abreast of its goal, out of sight of landmarks it would see there)."""
    end, miss = home_by(TWO, (0.0, 0.0), (-3.0, 1.0), length=math.hypot(3.0, 1.0), drop_after=10)
    assert end.arrived and end.by_landmarks
    assert miss < PLACE_TOLERANCE


def test_a_mover_seeks_a_link_it_lost_by_millimetres_and_undoes_a_seek_that_finds_nothing():
    """`Homing.seek` (a push mover that lost a link its slot had): a landmark 1 cm beyond r_v
    along the bearing is found within the margin and one slow step (catches a seek at full
    speed, 0.8 R a step, whose overshoot broke the next link of a file); one 2 R beyond the
    reach of the seek is not, and the mover ends where it began; so does one whose seek would
    cost it a robot it sees (catches a seek that trades one link for another)."""
    w, disc, cam = world_with({1: (R_V + 0.01, 0.0), 2: (-R_V + 0.03, 0.0), 3: (R_V + 3 * R, 2.0)})
    w.add_robot(50, *disc.build((0.0, 0.0), 0.0))
    h = Homing(w, disc, cam, Odometry(w))
    assert not cam.look(50, [1]).bearings and cam.look(50, [2]).bearings
    assert not h.seek(50, 0.0, R, [1], [2], 0.1 * R)  # it would lose robot 2: undone
    assert math.dist(w.position(50), (0.0, 0.0)) < 0.01 * R
    assert h.seek(50, 0.0, R, [1], [], 0.1 * R)
    assert 0.01 <= w.position(50)[0] <= 0.01 + 0.1 * R + 0.1 * R + 1e-9
    here = w.position(50)
    bearing_3 = math.atan2(2.0 - here[1], R_V + 3 * R - here[0])
    assert not h.seek(50, bearing_3, R, [3], [], 0.1 * R)  # out of the seek's reach
    assert math.dist(w.position(50), here) < 0.01 * R


def test_a_small_robot_that_loses_its_landmarks_early_still_dead_reckons_the_whole_way():
    """A robot of R = 0.05 (0.04 m a step) loses its landmarks after 2 steps, 1.3 m from the
    goal: it dead-reckons there (catches a progress count that compared the log of a bearing
    error with metres, so that dead reckoning never counted as progress and the mover gave up
    after 30 steps, 2 R short)."""
    small = 0.05
    w = World(ROOM, small)
    disc = DiscRobot(small)
    marks = {1: (0.0, 1.0), 2: (1.0, 0.0)}
    for rid, p in marks.items():
        w.add_robot(rid, *disc.build(p, 0.0))
    cam = Camera(w, 2.5, 0.0, np.random.default_rng(0))
    want = desired_at(w, disc, cam, (0.0, 0.0), 0.0)
    start = (-1.2, 0.6)
    w.add_robot(50, *disc.build(start, 0.0))
    h = Homing(w, disc, cam, Odometry(w))
    steps = []

    def hook():
        steps.append(1)
        if len(steps) == 2:
            for k in marks:
                w.remove_robot(k)

    h.hook = hook
    goal = HomingGoal(want, math.atan2(-start[1], -start[0]), math.hypot(*start))
    end = h.home_all({50: goal})[50]
    assert end.arrived
    assert math.dist(w.position(50), (0.0, 0.0)) < 0.2 * small


@given(
    angles=st.lists(st.floats(-math.pi, math.pi), min_size=1, max_size=6),
    turn=st.floats(-math.pi, math.pi),
)
def test_spread_is_a_share_that_turning_every_bearing_keeps(angles, turn):
    """spread is in [0, 1], the same for the bearings all turned by one angle (a frame), 0 for
    landmarks on one line through the goal, 1 for two at right angles."""
    marks = dict(enumerate(angles))
    got = spread(marks)
    assert 0.0 <= got <= 1.0
    assert spread({k: a + turn for k, a in marks.items()}) == pytest.approx(got, abs=1e-9)
    assert spread({0: angles[0], 1: angles[0] + math.pi, 2: angles[0]}) == pytest.approx(0.0, abs=1e-9)
    assert spread({0: angles[0], 1: angles[0] + math.pi / 2}) == pytest.approx(1.0)


def test_collinear_landmarks_cannot_fix_the_goal():
    """Landmarks on one line through the goal fix no place (7.2.2): `determined` says so and the
    mover does not claim to have homed by landmarks (catches homing that 'arrives' anywhere on
    the line)."""
    assert not determined({1: 0.0, 2: math.pi})
    assert not determined({1: 0.5, 2: 0.5 + math.pi, 3: 0.5})
    assert not determined({1: 0.2})
    assert determined({1: 0.0, 2: math.pi / 2})
    end, _ = home({1: (-3.0, 0.0), 2: (4.0, 0.0)}, (0.0, 0.0), (1.0, 0.0))
    assert not end.by_landmarks


def test_a_mover_out_of_sight_drives_back_until_it_sees_the_robot_behind():
    """The reconnect after a push: a mover that went too far along a file (out of its base-side
    robot's sight) drives back along its odometry until it sees that robot, a margin further,
    and no further than where it set off (catches a back-off in the wrong frame or direction,
    one that stops short of sight, or one that overshoots its start); asked to, one that never
    sees it drives forward again to where it began backing off (catches a mover left between
    two places, in sight of neither: it split gdc-3ne's network under homing)."""
    w, disc, cam = world_with({1: (-6.0, 0.0)})
    w.add_robot(50, *disc.build((-6.0 + 0.8 * R_V, 0.0), 1.1))
    h = Homing(w, disc, cam, Odometry(w))
    out = h.home_all({50: HomingGoal({}, -1.1, 0.5 * R_V)})[50]  # dead-reckons out of sight
    assert out.arrived and not out.by_landmarks and not cam.look(50, [1]).bearings
    assert h.back_until(50, out.way, [1], 0.05 * R_V)
    gap = math.dist(w.position(50), (-6.0, 0.0))
    assert 0.9 * R_V < gap < R_V
    far = Homing(w, disc, cam, Odometry(w))
    away = (-0.1 * R_V * math.cos(-1.1), -0.1 * R_V * math.sin(-1.1))  # back along world +x
    assert not far.back_until(50, away, [99], 0.05 * R_V)  # a robot it never sees: the whole way
    assert math.dist(w.position(50), (-6.0, 0.0)) == pytest.approx(gap + 0.1 * R_V, abs=0.02 * R_V)
    here = w.position(50)
    assert not far.back_until(50, away, [99], 0.05 * R_V, undo=True)  # never sees it, undoes it
    assert math.dist(w.position(50), here) < 0.02 * R_V


def test_homing_velocity_points_to_the_goal():
    """sum_j (u_j - u_j*) has a positive component toward the goal (the cost's descent)."""
    goal, here = np.array([0.0, 0.0]), np.array([1.0, -0.7])
    marks = {1: (0.0, 3.0), 2: (3.0, 0.0), 3: (-2.0, -2.0)}

    def bearings(p):
        return {k: math.atan2(q[1] - p[1], q[0] - p[0]) for k, q in marks.items()}

    (vx, vy), n = homing_velocity(bearings(here), bearings(goal))
    assert n == 3
    assert np.dot([vx, vy], goal - here) > 0


@given(
    hi=st.floats(-math.pi, math.pi), hj=st.floats(-math.pi, math.pi),
    x=st.floats(-5, 5), y=st.floats(-5, 5),
)  # fmt: skip
def test_frame_rotation_from_mutual_bearings(hi, hj, x, y):
    """h_j - h_i follows from the mutual bearings alone (catches a sign or a missing pi)."""
    if math.hypot(x, y) < 1e-3:
        return
    a = math.atan2(y, x)
    rot = frame_rotation(a - hi, a + math.pi - hj)
    assert abs(math.remainder(rot - (hj - hi), 2 * math.pi)) < 1e-9
    # a bearing j measures, turned by it, is the bearing i would measure of the same direction
    b = in_frame({1: 0.7 - hj}, rot)[1]
    assert abs(math.remainder(b - (0.7 - hi), 2 * math.pi)) < 1e-9


@settings(max_examples=200)
@given(
    lx=st.floats(-5, 5), ly=st.floats(-5, 5),
    px=st.floats(-3, 3), py=st.floats(-3, 3),
)  # fmt: skip
def test_triangulate_finds_a_landmark_seen_from_two_places(lx, ly, px, py):
    """A landmark seen from the start and from here, odometry between: it is where the two sight
    lines meet, or None when they are too nearly parallel to tell."""
    if math.hypot(lx, ly) < 0.5 or math.hypot(lx - px, ly - py) < 0.5:
        return
    b0, b1 = math.atan2(ly, lx), math.atan2(ly - py, lx - px)
    x = triangulate(b0, b1, (px, py))
    if abs(math.sin(b1 - b0)) > math.sin(math.radians(3.0)):
        assert x is not None and math.dist(x, (lx, ly)) < 1e-6 * (1 + math.hypot(lx, ly))
    elif x is not None:
        assert math.dist(x, (lx, ly)) < 1e-3 * (1 + math.hypot(lx, ly)) / math.sin(math.radians(2.0))


def test_odometry_is_exact_without_drift_and_errs_by_drift_per_metre():
    """Odometry measures a drive's displacement in the robot's own frame; its error is about
    drift x distance (catches a world-frame reading, or drift that does not grow with distance)."""
    errs = []
    for seed in range(200):
        w = World(ROOM, R)
        w.add_robot(1, *DiscRobot(R).build((0.0, 0.0), 1.0))
        odo = Odometry(w, 0.0 if seed == 0 else 0.05, np.random.default_rng(seed))
        odo.start(1)
        w.set_driven(1, True)
        for _ in range(20):
            w.set_velocity(1, 0.5 / w.dt * 0.1, 0.0)
            w.step()
            odo.update(1)
        dx, dy = odo.displacement(1)
        truth = w.position(1)
        own = (
            math.cos(-1.0) * truth[0] - math.sin(-1.0) * truth[1],
            math.sin(-1.0) * truth[0] + math.cos(-1.0) * truth[1],
        )
        e = math.dist((dx, dy), own) / math.hypot(*truth)
        if seed == 0:
            assert e < 1e-12
        else:
            errs.append(e)
    # scale and turn errors each N(0, 0.05^2): |error| / distance has mean 0.05 sqrt(pi / 2)
    assert 0.8 * 0.0627 < float(np.mean(errs)) < 1.2 * 0.0627


HOMING_SOURCES = [Path(inspect.getfile(m)) for m in (homing, guided)]


def test_the_homing_path_reads_no_body_position_in_its_source():
    """Grep-able: the homing controller and the guided drives never ask the world where a body is
    (no .position( / .velocity( / slot_pos / goal_point): the camera, the odometry and the wheels
    are their only way to the world."""
    for path in HOMING_SOURCES:
        code = "\n".join(line for line in path.read_text().splitlines() if not line.lstrip().startswith("#"))
        for banned in (r"\.position\(", r"\.velocity\(", r"slot_pos", r"goal_point", r"_bodies"):
            assert not re.search(banned, code), f"{path.name} uses {banned}"


def test_the_homing_path_reads_no_body_position_when_it_runs(monkeypatch):
    """At run time: during homing, World.position is called only from world/ (the sensors)."""
    callers: set[str] = set()
    real = World.position

    def spy(self, rid):
        callers.add(Path(inspect.stack()[1].filename).parent.name)
        return real(self, rid)

    monkeypatch.setattr(World, "position", spy)
    end, _ = home(THREE, (0.0, 0.0), (-3.0, 1.0))
    assert end.arrived
    callers.discard("unit")  # this test's own set-up and check
    assert callers == {"world"}


def test_ideal_is_the_default_motion():
    """The stand-in stays the default: scenario files without the key run as before."""
    assert CoverageParams().motion == "ideal"
    assert CoverageParams().odometry_drift == 0.0


@pytest.mark.parametrize("rules", ["swarmphys", "thesis"])
def test_a_homing_run_covers_the_default_room(rules):
    """A whole run of the default room in homing mode covers it with the ideal's robots (within
    one under the thesis rules), every placement near the ideal's (catches a homing path that
    completes only by luck, or misplaces robots)."""
    ideal = swarmphys.run_coverage(swarmphys.load_scenario("rect-25x20", rules=rules)).metrics
    m = swarmphys.run_coverage(swarmphys.load_scenario("rect-25x20", rules=rules, motion="homing")).metrics
    assert m["complete"] and m["coverage_fraction"] >= 0.99
    assert abs(m["robots"] - ideal["robots"]) <= (0 if rules == "swarmphys" else 1)
    assert m["placement_error_mean"] < 0.1 * R
    assert "placement_error_mean" not in ideal


def test_a_robot_leaving_its_base_is_let_out_by_odometry_beyond_2_2_radii_and_says_so():
    """Catches a release that does not report itself: a robot that set off from inside its base
    station's body passes through it until odometry puts it more than 2.2 R out; then
    `release_by_odometry` lets it out and answers True (False before), and from then on the base
    stops it like any body: driven back, it halts touching the base (2 R from its centre)."""
    w, disc, cam = world_with({})
    w.add_robot(1, *disc.build((0.0, 0.0), 0.0), base=True)
    w.add_robot(50, *disc.build((0.0, 0.0), 0.0))
    w.set_passes_bases(50, True)
    h = Homing(w, disc, cam, Odometry(w))
    w.set_driven(50, True)
    h.odometry.start(50)

    def out(steps: int) -> None:  # 0.8 R a step along +x, as odometry measures it
        for _ in range(steps):
            h.motors.command(50, 0.8 * R / w.dt, 0.0)
            w.step()
            h.odometry.update(50)

    out(2)  # 1.6 R out: still inside the base's reach
    assert not h.release_by_odometry(50)
    out(1)  # 2.4 R out
    assert h.release_by_odometry(50)
    for _ in range(10):
        h.motors.command(50, -0.8 * R / w.dt, 0.0)
        w.step()
    assert w.position(50)[0] == pytest.approx(2.0 * R, abs=0.05 * R)
    assert h.release_by_odometry(50, force=True)  # forced: let out at once, and says so


def test_a_mover_held_head_on_by_a_resting_robot_steps_round_it_at_full_speed():
    """Catches a side-step scaled wrongly (the slide along the body crawling instead of going at
    the commanded speed): dead-reckoning 2 m along +y at 0.8 R a step (10 steps in free space),
    a mover meets a resting robot exactly head-on at (0, 1), where the world's slide along the
    body leaves none of its command. It slides round the body and gets there within twice the free
    steps; the detour leaves it about one body width (2 R) to the side."""
    w, disc, cam = world_with({1: (0.0, 1.0)})
    w.add_robot(50, *disc.build((0.0, 0.0), 0.0))
    h = Homing(w, disc, cam, Odometry(w))
    steps = []
    h.hook = lambda: steps.append(w.position(50))
    end = h.home_all({50: HomingGoal({}, math.pi / 2, 2.0)})[50]
    assert end.arrived and not end.by_landmarks
    assert w.position(50)[1] == pytest.approx(2.0, abs=0.02 * R)
    assert 1.5 * R < abs(w.position(50)[0]) < 2.5 * R
    assert len(steps) <= 20


def test_the_first_homing_step_is_the_error_times_half_r_v_times_one_and_a_quarter():
    """Catches a homing gain that starts elsewhere than 1: the first step of a mover near its
    goal is gain x err x 0.5 r_v (7.2.2's adaptive gain; a step below the 0.8 R cap), the gain
    having grown from 1 by a quarter as the error first fell. err = |sum_j (u_j - u_j*)| / n is
    worked out here from the geometry: landmarks at (0, 3) and (3, 0), goal at the origin, the
    mover 0.1 m east of it (0.052 m: well below the cap of 0.2 m)."""
    start = (0.1, 0.0)
    marks = np.array(list(TWO.values()))
    u_now = (marks - start) / np.linalg.norm(marks - start, axis=1)[:, None]
    u_goal = marks / np.linalg.norm(marks, axis=1)[:, None]
    err = float(np.linalg.norm((u_now - u_goal).sum(axis=0))) / len(marks)
    first = 1.25 * err * 0.5 * R_V
    assert first == pytest.approx(0.052, abs=1e-3) and first < 0.8 * R
    w, disc, cam = world_with(TWO)
    want = desired_at(w, disc, cam, (0.0, 0.0), 0.4)
    w.add_robot(50, *disc.build(start, 0.4))
    h = Homing(w, disc, cam, Odometry(w))
    steps = []
    h.hook = lambda: steps.append(w.position(50))
    end = h.home_all({50: HomingGoal(want, math.pi - 0.4)})[50]
    assert end.arrived and end.by_landmarks
    assert math.dist(steps[0], start) == pytest.approx(first, rel=1e-6)
    assert math.dist(steps[0], (0.0, 0.0)) < math.dist(start, (0.0, 0.0))  # toward the goal


_coord = st.floats(-5.0, 5.0, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(_coord, _coord, _coord, _coord, _coord, _coord)
def test_a_link_from_a_triangle_with_a_known_side_is_its_true_length(
    ax: float, ay: float, bx: float, by: float, kx: float, ky: float
) -> None:
    """Catches the law of sines applied to the wrong angle (the side a-b is opposite the angle
    at k, the known side a-k opposite the angle at b): from the angles two robots measure
    between each other and a third robot, and one side, the link comes out true; a triangle
    too flat to say (an angle at b or k within MIN_SPREAD of 0 or pi) gives None."""
    a, b, k = (ax, ay), (bx, by), (kx, ky)
    ab, ak, bk = math.dist(a, b), math.dist(a, k), math.dist(b, k)
    if min(ab, ak, bk) < 0.1:
        return

    def angle(p: tuple[float, float], u: tuple[float, float], v: tuple[float, float]) -> float:
        t1 = math.atan2(u[1] - p[1], u[0] - p[0])
        t2 = math.atan2(v[1] - p[1], v[0] - p[0])
        return abs(math.remainder(t1 - t2, 2 * math.pi))

    at_a, at_b, at_k = angle(a, b, k), angle(b, a, k), angle(k, a, b)
    got = side_by_sines(at_a, at_b, ak)
    flat = min(math.sin(at_b), math.sin(at_k)) < math.sin(MIN_SPREAD)
    if flat:
        assert got is None
    else:
        assert got == pytest.approx(ab, rel=1e-6)
