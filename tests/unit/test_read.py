"""Reading a map_server map (scenario/maps/read.py): pixels to map coordinates and back, the
thresholds at their edge, 1-bit and 16-bit images."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from swarmphys.scenario.maps.read import OccupancyMap, read_map

RES = 0.1


def yaml_for(tmp: Path, image: str, **keys: object) -> Path:
    """A map YAML beside `image` (resolution 0.1, origin (0, 0, 0)), with extra keys."""
    fields: dict[str, object] = {"image": image, "resolution": RES, "origin": "[0.0, 0.0, 0.0]"}
    fields.update(keys)
    path = tmp / "map.yaml"
    path.write_text("".join(f"{k}: {v}\n" for k, v in fields.items()))
    return path


def occupancy_map(rows: int, cols: int, origin: tuple[float, float, float]) -> OccupancyMap:
    """An all-free map of rows x cols cells of 0.1 m at `origin`."""
    free = np.ones((rows, cols), dtype=bool)
    return OccupancyMap("m.yaml", Path("m.pgm"), RES, origin, False, 0.65, 0.196, "trinary", free)


def test_a_cell_centre_in_the_map_frame_is_that_cell() -> None:
    """Catches a shifted pixel frame in to_pixel: the centre of a cell must read back as that
    cell's (row, col), or a base station given in map coordinates lands in the next cell."""
    m = occupancy_map(4, 6, (-1.0, 2.0, 0.0))
    # cell (row 1, col 3) of a 4-row image: x = -1 + (3 + 0.5) 0.1 = -0.65,
    # y = 2 + (4 - 1 - 0.5) 0.1 = 2.25 (row 0 is the top)
    assert m.to_pixel((-0.65, 2.25)) == pytest.approx((1.0, 3.0))
    assert m.to_map(np.array([[1, 3]]))[0] == pytest.approx((-0.65, 2.25))
    # the bottom-left corner of the image (the origin) is half a cell outside cell (3, 0)
    assert m.to_pixel((-1.0, 2.0)) == pytest.approx((3.5, -0.5))


def test_a_rotated_map_reads_its_cell_centres_back() -> None:
    """Catches to_pixel and to_map disagreeing in a rotated frame (yaw 30 degrees)."""
    m = occupancy_map(5, 7, (1.5, -0.5, np.pi / 6))
    cells = np.array([[0, 0], [4, 6], [2, 3]])
    back = [m.to_pixel(tuple(p)) for p in m.to_map(cells)]
    assert np.allclose(back, cells)


def test_equal_thresholds_are_accepted(tmp_path: Path) -> None:
    """Catches refusing free_thresh == occupied_thresh: map_server allows it (no unknown band);
    only free_thresh above occupied_thresh is contradictory."""
    img = np.full((3, 4), 254, dtype=np.uint8)
    img[0, :] = 0
    Image.fromarray(img).save(tmp_path / "m.png")
    m = read_map(yaml_for(tmp_path, "m.png", free_thresh=0.5, occupied_thresh=0.5))
    expected = np.ones((3, 4), dtype=bool)
    expected[0, :] = False  # occupancy (255 - 0) / 255 = 1 is not below 0.5; 1/255 is
    assert np.array_equal(m.free, expected)


def test_a_one_bit_image_reads_white_as_free(tmp_path: Path) -> None:
    """Catches 1-bit images (mode "1", e.g. a PNG drawn in black and white) refused or misread:
    white is free, black is a wall."""
    white = np.ones((4, 5), dtype=bool)
    white[1:3, 2] = False
    Image.fromarray(white).save(tmp_path / "bw.png")  # a bool array is a mode "1" image
    assert Image.open(tmp_path / "bw.png").mode == "1"
    m = read_map(yaml_for(tmp_path, "bw.png"))
    assert np.array_equal(m.free, white)


def test_a_sixteen_bit_image_brighter_than_255_is_read_on_the_16_bit_scale(tmp_path: Path) -> None:
    """Catches the edge between 8-bit values stored in a 16-bit image and a true 16-bit image:
    a brightest value of 256 cannot be 8-bit, so it is 256 / 65535 of white (nearly black)."""
    img = np.array([[0, 256], [256, 0]], dtype=np.uint16)
    Image.fromarray(img).save(tmp_path / "deep.png")
    assert Image.open(tmp_path / "deep.png").mode.startswith("I")
    # occupancy 1 - 256 / 65535 = 0.996: every cell is a wall
    assert not read_map(yaml_for(tmp_path, "deep.png")).free.any()
    # a brightest value of 255 is an 8-bit image in 16 bits: 255 is white, free
    Image.fromarray(np.array([[0, 255], [255, 0]], dtype=np.uint16)).save(tmp_path / "deep.png")
    assert np.array_equal(read_map(yaml_for(tmp_path, "deep.png")).free, [[False, True], [True, False]])


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16])
def test_an_image_one_pixel_high_is_refused_in_8_and_16_bits(tmp_path: Path, dtype: type) -> None:
    """Catches the size check skipped for 16-bit images (their branch returned early): a 3 x 1
    image is too small to be a map in either depth, with the one message naming the file."""
    from swarmphys.scenario.values import ScenarioError

    Image.fromarray(np.array([[0, 200, 0]], dtype=dtype)).save(tmp_path / "thin.png")
    with pytest.raises(ScenarioError, match=r"3 x 1 pixels, too small"):
        read_map(yaml_for(tmp_path, "thin.png"))


def test_a_sixteen_bit_grey_is_scaled_to_the_8_bit_range_before_the_thresholds(tmp_path: Path) -> None:
    """Catches a wrong 16-bit scale: 45875 of 65535 is 178.5 of 255, an occupancy of
    1 - 45875 / 65535 = 0.30, between free_thresh 0.196 and occupied_thresh 0.65: unknown, so
    not free; white (65535) is free and black (0) a wall."""
    img = np.array([[45875, 65535], [0, 65535]], dtype=np.uint16)
    Image.fromarray(img).save(tmp_path / "grey.png")
    assert read_map(yaml_for(tmp_path, "grey.png")).free.tolist() == [[False, True], [False, True]]
