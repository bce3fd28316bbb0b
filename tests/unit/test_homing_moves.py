"""The coverage phase's moves under the homing motion (phases/homing_moves.py): the push's
reconnect and the placement-error figures."""

from __future__ import annotations

import math

from swarmphys import load_scenario, run_coverage
from swarmphys.control.homing import HomingEnd, HomingGoal
from swarmphys.phases.coverage import CoveragePhase
from swarmphys.phases.homing_moves import RECONNECT_MARGIN
from tests.floors.builders import room

Point = tuple[float, float]
R_V = 2.5
R = 0.05
# A mover that drives back to find the robot behind it seeks at a tenth of R a step and goes on
# RECONNECT_MARGIN R past the point where it first sees it: the gap between them ends within
# that margin and at most one slow step (0.2 R leaves room for it) inside r_v.
NEAREST_GAP = R_V - (RECONNECT_MARGIN + 0.2) * R
FARTHEST_GAP = R_V - RECONNECT_MARGIN * R


def _reconnected(gap: float) -> bool:
    return NEAREST_GAP < gap <= FARTHEST_GAP + 1e-9


def _hall() -> CoveragePhase:
    """A 20 x 6 hall under the homing motion, its base robot at (1, 3), nothing deployed yet."""
    return CoveragePhase(room(20.0, 6.0, ((1.0, 3.0),), R, R_V, name="hall", motion="homing"))


def _place(sim: CoveragePhase, p: Point) -> tuple[int, int]:
    """A new slot and a robot standing in it at p: (slot, robot)."""
    slot, rid = sim.planner.new_slot(), sim.episode.spawn(p)
    sim.episode.assign(slot, rid)
    return slot, rid


def test_a_mover_that_overshot_out_of_sight_drives_back_to_the_robot_behind() -> None:
    """Catches a push that leaves a mover out of sight of the robot that took the slot behind
    it (no reconnect for a living robot behind), that stops it on the edge of sight (no margin),
    or that drives back a whole step at top speed past it (0.8 R: in a file of links near r_v it
    cost the next link)."""
    sim = _hall()
    ep, moves = sim.episode, sim.deployment.homing
    assert moves is not None
    (base,) = ep.bases
    s1, mover = _place(sim, (3.0, 3.0))
    s2, driver = _place(sim, (5.0, 3.0))
    moves.note_start(driver)  # the driver sets off from slot s2 ...
    ep.world.remove_robot(driver)  # ... and is gone on to its new place
    newcomer = ep.spawn(ep.bases[base])
    moves.launch(newcomer, ep.robot_at[base])
    # odometry remembers the link s1-s2 as 3.5 long (it is 2): no landmark corrects it, the mover
    # dead-reckons to x = 6.5, 3.5 from the newcomer that took s1, out of its sight (r_v = 2.5)
    moves.lengths[frozenset((base, s1))] = 2.0
    moves.lengths[frozenset((s1, s2))] = 3.5
    arrived = moves.push([newcomer, mover], [s1, s2], [base, s1], [driver], [newcomer])
    assert arrived == {newcomer: True, mover: True}
    assert ep.camera.look(mover, {newcomer}).bearings  # the chain to the base station holds
    gap = math.dist(ep.world.position(mover), ep.world.position(newcomer))
    assert _reconnected(gap), gap
    assert moves.figures()["reconnected"] == 1


def test_a_homing_run_that_places_no_robot_reports_no_placement_error() -> None:
    """Catches a placement error made up when nothing was measured: a run in which no robot
    finds room beside the base station reports mean and max error 0 over 0 placements."""
    m = run_coverage(load_scenario("rect-25x20", radius=2.4, motion="homing")).metrics
    assert not m["complete"] and m["robots"] == 1
    assert m["placements_measured"] == 0
    assert m["placement_error_mean"] == 0.0 and m["placement_error_max"] == 0.0


def test_a_second_chance_driver_sent_back_returns_to_its_slot() -> None:
    """Catches a rejected wall-following drive (a second chance, driven by the controller even
    under homing) sent home by homing: with no guided way to undo it starts from no
    displacement and "arrives" where it stands, a slot's robot left metres from its slot (one
    on ipa-apartment stood 1.25 m off and broke the next push along it)."""
    sim = _hall()
    ep, dep, moves = sim.episode, sim.deployment, sim.deployment.homing
    assert moves is not None
    slot, rid = _place(sim, (3.0, 3.0))
    moves.homing.last_displacement[rid] = (1.0, 0.0)  # an earlier guided drive's way
    dep.note_follow(rid)  # its second chance begins ...
    assert not dep.homes(rid)
    assert sim.controller.move_all({rid: (4.5, 3.0)})[rid]  # ... drives 1.5 m, and is rejected
    assert dep.go_back(rid, slot, False, ((3.0, 3.0), (4.5, 3.0)), stay=True)
    assert math.dist(ep.world.position(rid), (3.0, 3.0)) < 0.05
    assert ep.slot_pos[slot] == (3.0, 3.0)


def test_a_driver_placed_out_of_sight_of_everyone_drives_back_into_sight() -> None:
    """Catches a guided driver left where it sees no robot of the network (odometry judged its
    link to the slot it left by distance, and a wall stood between): cut off with open sides all
    round, it split gdc-3ne's network under homing. It drives back along its drive's way until it
    sees a robot, a margin further, and stops there."""
    sim = _hall()
    ep, moves = sim.episode, sim.deployment.homing
    assert moves is not None
    _, keeper = _place(sim, (3.0, 3.0))
    _, driver = _place(sim, (8.0, 3.0))  # 5 from the keeper: out of its sight (r_v = 2.5)
    ep.world.set_angle(driver, 0.0)
    moves.homing.last_displacement[driver] = (4.0, 0.0)  # it drove 4 m along +x to get here
    assert not ep.camera.look(driver, {keeper}).bearings
    moves.back_into_sight(driver)
    assert ep.camera.look(driver, {keeper}).bearings
    gap = math.dist(ep.world.position(driver), (3.0, 3.0))
    assert _reconnected(gap), gap
    assert moves.figures()["returns_reconnected"] == 1


def test_a_robot_cut_off_rejoins_by_the_bearing_it_remembers_then_by_its_last_way() -> None:
    """The rejoin under homing, on sensing alone (catches a rejoin that needs the simulator's
    positions): a robot 0.3 m beyond sight of the network first drives along the bearing at
    which it last saw it and finds it within a margin; one whose remembered bearing leads
    nowhere drives back to where it began, and at its second try goes back along the way of
    its last move, into sight (on gdc-3ne one stood 1.15 m from the network behind a wall's end)."""
    sim = _hall()
    ep, moves = sim.episode, sim.deployment.homing
    assert moves is not None
    _, keeper = _place(sim, (3.0, 3.0))
    _, lost = _place(sim, (3.0 + R_V + 0.3, 3.0))
    ep.world.set_angle(lost, 0.0)
    assert moves.seek_network(lost, math.pi, {keeper}, 1)  # it saw the keeper at bearing pi
    assert _reconnected(math.dist(ep.world.position(lost), (3.0, 3.0)))
    ep.world.set_angle(lost, 0.0)
    _, far = _place(sim, (3.0 + R_V + 0.3, 5.0))
    ep.world.set_angle(far, 0.0)
    start = ep.world.position(far)
    assert not moves.seek_network(far, math.pi / 2, {keeper}, 1)  # up the hall: nobody there
    assert math.dist(ep.world.position(far), start) < 0.01 * R
    moves.ways[far] = (R_V, 1.5)  # its last move: R_V along +x and 1.5 up, from near the keeper
    assert moves.seek_network(far, math.pi / 2, {keeper}, 2)
    assert ep.camera.look(far, {keeper}).bearings
    assert moves.figures()["rejoined"] == 3


def test_perception_remembers_the_bearing_of_a_robot_a_base_station_reaches() -> None:
    """`Perception.last_link`: a robot that sees a robot in the base stations' reach remembers
    the bearing it saw it at, in its own frame (catches a rejoin with nothing to go on)."""
    sim = _hall()
    ep = sim.episode
    (base,) = ep.bases
    s1, near = _place(sim, (3.0, 3.0))
    sim.perception.observe([base, s1])
    sim.planner.full_check()
    sim.perception.observe([base, s1])
    assert s1 in sim.planner.hop
    ep.world.set_angle(near, 0.0)
    sim.perception.observe([s1])
    assert abs(math.remainder(sim.perception.last_link[near] - math.pi, math.tau)) < 1e-6  # base at (1, 3)


def test_a_mover_seeks_a_lost_link_of_its_slot_but_not_at_the_cost_of_the_robot_behind() -> None:
    """`_keep_links`: a mover 1 cm out of sight of a landmark its predecessor saw from the slot
    finds it again (catches a link lost to millimetres of homing error and left lost: on gdc-3ne
    such links were a room's only way into the network); but not when the seek would lose the
    robot behind it on its path, which the reconnect had just found (catches a seek that
    trades the base-side link for a side link)."""
    sim = _hall()
    ep, moves = sim.episode, sim.deployment.homing
    assert moves is not None
    _, mover = _place(sim, (8.0, 3.0))
    _, side = _place(sim, (8.0 + R_V + 0.01, 3.0))
    _, behind = _place(sim, (8.0 - R_V + 0.012, 3.0))
    ep.world.set_angle(mover, 0.0)
    goal = {mover: HomingGoal({side: 0.0}, 0.0)}
    arrived = {mover: HomingEnd(True, True, 2.4)}
    moves._keep_links(goal, arrived, {mover: behind})
    assert math.dist(ep.world.position(mover), (8.0, 3.0)) < 0.01 * R  # undone: it kept `behind`
    assert moves.figures()["links_kept"] == 0
    moves._keep_links(goal, arrived, {})
    assert ep.camera.look(mover, {side}).bearings
    assert moves.figures()["links_kept"] == 1


def test_a_mover_that_sees_nobody_where_the_push_put_it_backs_off_to_any_robot() -> None:
    """The reconnect's last resort: a mover that never finds the robot behind it (itself off its
    place) goes forward again to where the push put it, unless it sees nobody there at all (a
    dead-reckoned move past a wall's corner): then it backs off along its way until it sees any
    robot of the network (catches a mover left alone there: it split gdc-3ne)."""
    sim = _hall()
    ep, moves = sim.episode, sim.deployment.homing
    assert moves is not None
    f, behind = _place(sim, (1.5, 3.0))  # never in sight of the mover's way
    _, keeper = _place(sim, (6.0, 3.0))
    d, mover = _place(sim, (12.0, 3.0))  # it came 4 m along +x, from (8, 3)
    ep.world.set_angle(mover, 0.0)
    ends = {mover: HomingEnd(True, False, 4.0, (4.0, 0.0))}
    moves._reconnect([mover], [d], [f], {}, ends)
    assert ep.camera.look(mover, {keeper}).bearings and not ep.camera.look(mover, {behind}).bearings
    assert 8.0 <= ep.world.position(mover)[0] < 6.0 + R_V
