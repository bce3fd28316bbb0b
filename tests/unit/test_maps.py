"""ROS map_server maps in: reading (modes, thresholds, negate, PGM/PNG), the map frame, the
polygon against hand-drawn floors, passages through simplification, refusals of bad maps."""

from __future__ import annotations

import json
import math
import os
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image
from shapely import affinity
from shapely.geometry import Point, Polygon, box

from swarmphys import import_map, load_map, load_scenario, run_coverage
from swarmphys.analysis.metrics import free_space
from swarmphys.cli.app import main
from swarmphys.scenario import ScenarioError, bundled_scenarios
from swarmphys.scenario.maps import read_map
from swarmphys.scenario.write import scenario_toml

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

RES = 0.1
ORIGIN = (-1.0, 2.0)
H, W = 40, 60  # pixels: a 6 x 4 m image


def room_image(
    free: int = 254, wall: int = 0, pillar: int | None = 0, unknown: int | None = None
) -> np.ndarray:
    """A room with a 2-pixel wall (and `unknown` outside it, if given) and a 10 x 10 pixel pillar."""
    img = np.full((H, W), wall, dtype=np.uint8)
    if unknown is not None:
        img[:, :] = unknown
        img[1:39, 1:59] = wall
    img[2:38, 2:58] = free
    if pillar is not None:
        img[10:20, 20:30] = pillar
    return img


# The room in the map frame: pixel columns 2..57 and rows 2..37 (row 0 is the top, the origin is
# the bottom-left corner of the image): x from -1 + 0.2 to -1 + 5.8, y from 2 + (40 - 38) * 0.1 to
# 2 + (40 - 2) * 0.1; the pillar (columns 20..29, rows 10..19) x 1.0..2.0, y 4.0..5.0.
ROOM = box(-0.8, 2.2, 4.8, 5.8)
PILLAR = box(1.0, 4.0, 2.0, 5.0)


def write_pgm(path: Path, img: np.ndarray, plain: bool = False) -> None:
    """P5 (binary) or P2 (plain) PGM with `#` comment lines in the header, written by hand."""
    h, w = img.shape
    if plain:
        body = "\n".join(" ".join(str(v) for v in row) for row in img.tolist())
        path.write_text(f"P2\n# CREATOR: test\n{w} {h}\n# a second comment\n255\n{body}\n")
    else:
        path.write_bytes(
            f"P5\n# CREATOR: map_saver.cpp {RES:.3f} m/pix\n{w} {h}\n255\n".encode() + img.tobytes()
        )


def write_map(tmp: Path, img: np.ndarray, name: str = "room", ext: str = "pgm", **keys: object) -> Path:
    image = tmp / f"{name}.{ext}"
    if ext == "png":
        Image.fromarray(img).save(image)
    else:
        write_pgm(image, img, plain=bool(keys.pop("plain", False)))
    yaw = keys.pop("yaw", 0.0)
    fields = {"image": image.name, "resolution": RES, "origin": f"[{ORIGIN[0]}, {ORIGIN[1]}, {yaw}]"}
    fields.update({"negate": 0, "occupied_thresh": 0.65, "free_thresh": 0.196})
    fields.update(keys)
    y = tmp / f"{name}.yaml"
    y.write_text("".join(f"{k}: {v}\n" for k, v in fields.items()))
    return y


def assert_floor(scn_free: object, expected: Polygon, tol: float = 0.75 * RES) -> None:
    """Same floor: Hausdorff distance within the tolerance and the areas within a pixel strip."""
    assert shapely.hausdorff_distance(scn_free, expected) <= tol
    assert abs(scn_free.area - expected.area) <= 0.5 * RES * expected.length  # type: ignore[attr-defined]


def test_room_and_pillar_in_the_map_frame(tmp_path: Path) -> None:
    y = write_map(tmp_path, room_image())
    made = import_map(y, radius=0.05, visibility=1.0)
    free = free_space(made.scenario)
    assert len(made.scenario.obstacles) == 1
    assert_floor(free, ROOM.difference(PILLAR))
    assert Polygon(made.scenario.obstacles[0]).centroid.distance(PILLAR.centroid) < 0.02
    # the pixel areas: 56 x 36 cells minus 10 x 10
    assert made.report.pixel_area == pytest.approx((56 * 36 - 100) * RES * RES)


@pytest.mark.parametrize(
    "variant",
    ["plain P2", "png", "negate", "scale mode"],
)
def test_formats_negate_and_scale_give_the_same_floor(tmp_path: Path, variant: str) -> None:
    img = room_image()
    if variant == "plain P2":
        y = write_map(tmp_path, img, plain=True)
    elif variant == "png":
        y = write_map(tmp_path, img, ext="png")
    elif variant == "negate":  # dark is free when negate is 1
        y = write_map(tmp_path, 255 - img, negate=1)
    else:  # scale grades what lies between the thresholds; free cells are the same
        y = write_map(tmp_path, room_image(pillar=150), mode="scale")
    assert_floor(free_space(import_map(y, radius=0.05, visibility=1.0).scenario), ROOM.difference(PILLAR))


def test_thresholds_decide_a_grey_pillar(tmp_path: Path) -> None:
    grey = room_image(pillar=150)  # occupancy (255 - 150) / 255 = 0.41
    unknown = write_map(tmp_path, grey, name="a")  # 0.196 < 0.41 < 0.65: unknown, a wall
    assert len(load_map(unknown, radius=0.05).obstacles) == 1
    free = write_map(tmp_path, grey, name="b", free_thresh=0.45)  # below free_thresh: free
    scn = load_map(free, radius=0.05)
    assert scn.obstacles == ()
    assert_floor(free_space(scn), ROOM)
    occupied = write_map(tmp_path, grey, name="c", occupied_thresh=0.4)
    assert len(load_map(occupied, radius=0.05).obstacles) == 1


def test_raw_mode_reads_occupancy_percent(tmp_path: Path) -> None:
    # raw: 0 free, 100 occupied, 255 unknown; read as trinary the same image would be dark (walls)
    img = room_image(free=0, wall=100, pillar=100, unknown=255)
    raw = write_map(tmp_path, img, name="raw", mode="raw")
    assert_floor(free_space(load_map(raw, radius=0.05)), ROOM.difference(PILLAR))
    m = read_map(write_map(tmp_path, img, name="tri", mode="trinary"))
    assert m.free.sum() == 2 * (W + H) - 4  # only the unknown frame (255) is free


def test_yaw_rotates_about_the_origin(tmp_path: Path) -> None:
    y = write_map(tmp_path, room_image(), yaw=math.pi / 2)
    expected = affinity.rotate(ROOM.difference(PILLAR), 90, origin=ORIGIN)
    assert_floor(free_space(load_map(y, radius=0.05)), expected)


def test_base_is_farthest_from_walls_or_where_given(tmp_path: Path) -> None:
    y = write_map(tmp_path, room_image())
    floor = ROOM.difference(PILLAR)
    made = import_map(y, radius=0.05)
    # brute force over a fine grid: the largest distance to the floor's walls
    xs, ys = np.meshgrid(np.arange(-0.8, 4.8, 0.02), np.arange(2.2, 5.8, 0.02))
    pts = shapely.points(xs.ravel(), ys.ravel())
    best = max(shapely.distance(pts[shapely.contains(floor, pts)], floor.boundary))
    got = floor.boundary.distance(Point(made.scenario.base_stations[0]))
    assert made.report.base_chosen and got >= best - 1.5 * RES
    given_at = (3.0, 3.0)  # read off RViz: stays where it is, in the map frame
    assert load_map(y, radius=0.05, base=given_at).base_stations == (given_at,)


def corridor_image(width_px: int, seed: int, bumps: bool = True) -> np.ndarray:
    """Two 2 x 2 m rooms (res 0.05) joined by a 3 m corridor `width_px` wide with jagged walls."""
    rng = np.random.default_rng(seed)
    img = np.zeros((60, 200), dtype=np.uint8)
    img[10:50, 10:50] = 254
    img[10:50, 150:190] = 254
    top = 30 - width_px // 2
    img[top : top + width_px, 50:150] = 254
    if bumps:  # one-pixel bumps into the corridor and dents into its walls, never narrowing it
        for col in range(50, 150):
            if rng.random() < 0.3:
                img[top - 1, col] = 254
            if rng.random() < 0.3:
                img[top + width_px, col] = 254
    return img


def robot_components(scn: object, radius: float) -> int:
    reach = free_space(scn).buffer(-radius)  # type: ignore[arg-type]
    return len(getattr(reach, "geoms", [reach])) if not reach.is_empty else 0


@pytest.mark.slow
@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 10_000), extra=st.integers(0, 2))
def test_a_passage_two_diameters_wide_survives(
    tmp_path_factory: pytest.TempPathFactory, seed: int, extra: int
) -> None:
    radius, res = 0.1, 0.05
    tmp = tmp_path_factory.mktemp("corridor")
    width_px = 8 + extra  # 0.4 m = two diameters (plus up to two pixels)
    y = write_map(tmp, corridor_image(width_px, seed), resolution=res)
    made = import_map(y, radius=radius, visibility=1.0)
    assert robot_components(made.scenario, radius) == 1  # both rooms, one region for robot centres
    assert made.report.narrowest is not None and made.report.narrowest >= 2 * radius
    assert made.report.vertices < made.report.vertices_traced / 3  # it did simplify


@pytest.mark.slow
@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_a_gap_narrower_than_a_robot_stays_closed(
    tmp_path_factory: pytest.TempPathFactory, seed: int
) -> None:
    radius, res = 0.1, 0.05
    y = write_map(tmp_path_factory.mktemp("gap"), corridor_image(3, seed, bumps=False), resolution=res)
    made = import_map(y, radius=radius, visibility=1.0)  # 0.15 m < 2R: robots cannot pass
    assert robot_components(made.scenario, radius) == 2


def test_specks_stay_obstacles_unless_despeckled(tmp_path: Path) -> None:
    """Mistake caught: filling occupied specks smaller than a robot without being asked (a post
    a navigation stack avoids), or despeckling more than the size given."""
    img = room_image(pillar=None)
    img[30, 40] = 0  # a one-cell speck (0.01 m^2 < pi R^2 = 0.0314 at R = 0.1)
    img[5:7, 10:12] = 0  # 0.04 m^2
    y = write_map(tmp_path, img)
    made = import_map(y, radius=0.1, visibility=1.0)
    assert not made.report.despeckled and len(made.scenario.obstacles) == 2
    made = import_map(y, radius=0.1, visibility=1.0, despeckle="0.02 m2")
    assert len(made.report.despeckled) == 1 and len(made.scenario.obstacles) == 1


def test_import_map_writes_a_scenario_that_loads_the_same(tmp_path: Path, capsys) -> None:
    y = write_map(tmp_path, room_image())
    out = tmp_path / "floor.toml"
    args = ["import-map", str(y), "--radius", "0.05", "--visibility", "1.5", "--description", "a room"]
    assert main([*args, "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "free area" in printed and "narrowest passage kept" in printed and "1 obstacles" in printed
    scn = load_scenario(out)
    assert scn.description == "a room"
    direct = load_map(y, radius=0.05, visibility=1.5)
    assert scn.boundary == direct.boundary and scn.obstacles == direct.obstacles
    assert scn.base_stations == direct.base_stations and scn.robot == direct.robot


def test_run_a_map_directly(tmp_path: Path) -> None:
    y = write_map(tmp_path, room_image())
    state = tmp_path / "s.json"
    args = ["run", str(y), "--radius", "0.1", "--visibility", "1.5", "--no-video", "--quiet"]
    assert main([*args, "--base=0,3", "--state", str(state)]) in (0, 1)
    data = json.loads(state.read_text())
    assert data["scenario"] == "room" and data["robots"][0]["x"] == pytest.approx(0.0)
    assert data["metrics"]["coverage_fraction"] > 0.9


@pytest.mark.parametrize("name", sorted(bundled_scenarios()))
def test_scenario_file_round_trip(name: str, tmp_path: Path) -> None:
    scn = load_scenario(name)
    path = tmp_path / "x.toml"
    path.write_text(scenario_toml(scn, "a comment\nover two lines"))
    again = load_scenario(path)
    assert replace(again, source=scn.source) == scn


BAD = [
    ("missing image", {"image": "nothere.pgm"}, "image", "no such file"),
    ("unknown mode", {"mode": "fuzzy"}, "mode", "unknown mode"),
    ("thresholds crossed", {"free_thresh": 0.7}, "free_thresh", "above occupied_thresh"),
    ("threshold out of range", {"occupied_thresh": 1.5}, "occupied_thresh", "between 0 and 1"),
    ("zero resolution", {"resolution": 0}, "resolution", "greater than 0"),
    ("origin of two", {"origin": "[0, 0]"}, "origin", "[x, y, yaw]"),
    ("unknown key", {"colour": "red"}, "colour", "unknown key"),
]


@pytest.mark.parametrize("what, keys, key, needle", BAD, ids=[b[0] for b in BAD])
def test_bad_maps_are_refused(tmp_path: Path, capsys, what: str, keys: dict, key: str, needle: str) -> None:
    y = write_map(tmp_path, room_image(), **keys)
    out = tmp_path / "floor.toml"
    assert main(["import-map", str(y), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"{y}: {key}: " in err and needle in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not out.exists()


def test_no_free_space_and_bases_in_walls_are_refused(tmp_path: Path, capsys) -> None:
    y = write_map(tmp_path, np.zeros((H, W), dtype=np.uint8), name="black")
    with pytest.raises(ScenarioError, match="no free space"):
        load_map(y)
    y = write_map(tmp_path, room_image())
    for base, needle in (
        ("1.5,4.5", "lies in a wall"),
        ("-0.75,3", "closer than the robot radius"),
        ("40,40", "outside the map"),
    ):
        assert main(["import-map", str(y), f"--base={base}", "--out", str(tmp_path / "f.toml")]) == 2
        err = capsys.readouterr().err
        assert f"{y}: --base: " in err and needle in err
    assert main(["run", "rect-25x20", "--base=1,1", "--no-video", "--quiet"]) == 2
    assert "applies only to a map file" in capsys.readouterr().err


def test_the_same_map_gives_the_same_file(tmp_path: Path) -> None:
    y = write_map(tmp_path, corridor_image(8, seed=3), resolution=0.05)
    texts = {scenario_toml(load_map(y, radius=0.1, visibility=1.0)) for _ in range(3)}
    assert len(texts) == 1


def test_view_takes_a_map_yaml_as_run_does(tmp_path: Path) -> None:
    """Mistake caught: `swarmphys view STATE --scenario MAP.yaml` refused as bad TOML while
    `swarmphys run MAP.yaml` works."""
    from swarmphys.scenario.maps.source import load_any
    from swarmphys.state import write_state

    y = write_map(tmp_path, room_image())
    state = tmp_path / "s.json"
    write_state(run_coverage(load_any(y, radius=0.05, visibility=1.0, max_robots=8)), state)
    png = tmp_path / "s.png"
    assert main(["view", str(state), "--scenario", str(y), "--png", str(png)]) == 0
    assert png.stat().st_size > 0
