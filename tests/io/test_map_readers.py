"""The map readers: ROS map_server YAML with PGM (P5, P2) and PNG images, MovingAI .map and .scen files."""

from pathlib import Path

import numpy as np
import pytest

from robpath.errors import ScenarioError
from robpath.io.occupancy import (
    load_map,
    read_movingai_map,
    read_movingai_scen,
    read_pgm,
    read_ros_map,
    write_movingai_map,
    write_pgm,
)

DATA = Path(__file__).resolve().parent.parent / "data" / "movingai"

# a 3 × 4 image, top row first: black (occupied), white (free), mid grey 205 (unknown in map_saver's maps)
PIXELS = np.array([[0, 254, 254, 205],
                   [254, 0, 254, 254],
                   [205, 254, 254, 0]], np.uint8)


def ros_map(tmp_path, image="m.pgm", **meta):
    lines = {"image": image, "resolution": 0.05, "origin": "[-1.0, -2.0, 0.0]", "negate": 0,
             "occupied_thresh": 0.65, "free_thresh": 0.196, **meta}
    path = tmp_path / "m.yaml"
    path.write_text("".join(f"{k}: {v}\n" for k, v in lines.items() if v is not None))
    return path


def test_pgm_binary_and_plain_read_the_same_pixels(tmp_path):
    write_pgm(tmp_path / "b.pgm", PIXELS)
    plain = "P2\n# a comment\n4 3\n255\n" + "\n".join(" ".join(map(str, row)) for row in PIXELS) + "\n"
    (tmp_path / "p.pgm").write_text(plain)
    assert np.array_equal(read_pgm(tmp_path / "b.pgm"), PIXELS)
    assert np.array_equal(read_pgm(tmp_path / "p.pgm"), PIXELS)


def test_pgm_with_comment_in_the_header_and_16_bits(tmp_path):
    body = (PIXELS.astype(">u2") * 257).tobytes()
    (tmp_path / "w.pgm").write_bytes(b"P5\n# made by hand\n4 3\n# max\n65535\n" + body)
    assert np.array_equal(read_pgm(tmp_path / "w.pgm"), PIXELS)


def test_ros_trinary_unknown_counts_as_occupied_unless_asked(tmp_path):
    write_pgm(tmp_path / "m.pgm", PIXELS)
    grid = read_ros_map(ros_map(tmp_path))
    assert grid.cell_size == 0.05 and grid.occupied.shape == (3, 4)
    # row 0 of the grid is the bottom row of the image
    assert grid.occupied.tolist() == [[True, False, False, True], [False, True, False, False],
                                      [True, False, False, True]]
    free = read_ros_map(ros_map(tmp_path), unknown="free")
    assert free.occupied.tolist() == [[False, False, False, True], [False, True, False, False],
                                      [True, False, False, False]]


def test_ros_negate_swaps_black_and_white(tmp_path):
    write_pgm(tmp_path / "m.pgm", PIXELS)
    grid = read_ros_map(ros_map(tmp_path, negate=1), unknown="free")
    # negated: p = x / 255, so white (254) is occupied and black free; 205 gives p = 0.80 > 0.65: occupied
    assert np.array_equal(grid.occupied, np.flipud(PIXELS > 100))


def test_ros_scale_mode_treats_transparent_pixels_as_unknown(tmp_path):
    from PIL import Image

    rgba = np.zeros((3, 4, 4), np.uint8)
    rgba[..., :3] = PIXELS[..., None]
    rgba[..., 3] = 255
    rgba[1, 2, 3] = 0                    # a free pixel made transparent
    Image.fromarray(rgba, "RGBA").save(tmp_path / "m.png")
    grid = read_ros_map(ros_map(tmp_path, image="m.png", mode="scale"), unknown="free")
    assert not grid.occupied[1, 2]      # unknown, and unknown counts as free here
    grid = read_ros_map(ros_map(tmp_path, image="m.png", mode="scale"))
    assert grid.occupied[1, 2]          # ... and as occupied by default
    trinary = read_ros_map(ros_map(tmp_path, image="m.png"), unknown="free")
    assert not trinary.occupied[1, 2]   # trinary ignores transparency: the pixel is white


def test_ros_raw_mode_reads_percentages(tmp_path):
    raw = np.array([[0, 100, 255, 50]], np.uint8)
    write_pgm(tmp_path / "m.pgm", raw)
    grid = read_ros_map(ros_map(tmp_path, mode="raw"), unknown="free")
    assert grid.occupied[0].tolist() == [False, True, False, False]     # 255 unknown, 50 between thresholds
    grid = read_ros_map(ros_map(tmp_path, mode="raw"))
    assert grid.occupied[0].tolist() == [False, True, True, True]


def test_png_gray_map_reads_like_the_pgm(tmp_path):
    from PIL import Image

    Image.fromarray(PIXELS, "L").save(tmp_path / "m.png")
    write_pgm(tmp_path / "m.pgm", PIXELS)
    assert np.array_equal(read_ros_map(ros_map(tmp_path, image="m.png")).occupied,
                          read_ros_map(ros_map(tmp_path)).occupied)


@pytest.mark.parametrize("meta, message", [
    ({"image": "nothere.pgm"}, "m.yaml:1: image: the map's image 'nothere.pgm' does not exist"),
    ({"mode": "ternary"}, "m.yaml:7: mode: expected one of trinary | scale | raw, got 'ternary'"),
    ({"origin": "[0, 0, 1.57]"}, "m.yaml:3: origin: expected yaw 0 (a rotated map is not supported)"),
    ({"resolution": -1}, "m.yaml:2: resolution: expected a cell size > 0"),
    ({"free_thresh": 0.9}, "m.yaml:6: free_thresh: expected free_thresh <= occupied_thresh"),
    ({"colour": 1}, "m.yaml:7: colour: unknown key"),
])
def test_ros_meta_errors_name_file_line_and_key(tmp_path, meta, message):
    write_pgm(tmp_path / "m.pgm", PIXELS)
    with pytest.raises(ScenarioError) as err:
        read_ros_map(ros_map(tmp_path, **meta))
    assert str(err.value).startswith(str(tmp_path / "m.yaml") + message[len("m.yaml"):])
    assert "\n" not in str(err.value)


def test_pgm_size_disagreeing_with_the_header(tmp_path):
    (tmp_path / "m.pgm").write_bytes(b"P5\n4 3\n255\n" + bytes(11))
    with pytest.raises(ScenarioError, match=r"m\.pgm: expected 4 × 3 = 12 pixels as the header says, got 11"):
        read_ros_map(ros_map(tmp_path))


def test_not_a_pgm(tmp_path):
    (tmp_path / "m.pgm").write_bytes(b"GIF89a....")
    with pytest.raises(ScenarioError, match=r"m\.pgm:1: expected a PGM image \(P5 or P2\)"):
        read_pgm(tmp_path / "m.pgm")


# ------------------------------------------------------------------------------------------------ MovingAI
def test_shared_random_map_reads_with_its_blocked_share():
    grid = read_movingai_map(DATA / "random-32-32-20.map", 1.0)
    assert grid.occupied.shape == (32, 32)
    assert 0.15 < grid.occupied.mean() < 0.25
    rows = (DATA / "random-32-32-20.map").read_text().splitlines()[4:]
    # the file's first row is the grid's top row
    assert grid.occupied[-1].tolist() == [ch == "@" for ch in rows[0]]


def test_loop_map_and_its_scen():
    grid = read_movingai_map(DATA / "loop.map", 0.5)
    assert grid.size == (2.0, 2.0)
    assert grid.occupied.tolist() == [[False] * 4, [False, True, True, False], [False, True, True, False],
                                      [False] * 4]
    agents = read_movingai_scen(DATA / "loop.scen", grid)
    assert [(a.start, a.goal) for a in agents] == [((0, 0), (0, 2)), ((0, 2), (0, 1)), ((0, 1), (0, 3))]
    assert [a.line for a in agents] == [2, 3, 4]
    assert len(read_movingai_scen(DATA / "loop.scen", grid, agents=2)) == 2


def test_empty_map_is_all_free():
    assert not read_movingai_map(DATA / "empty-8-8.map", 1.0).occupied.any()


def test_every_blocked_symbol_and_G(tmp_path):
    (tmp_path / "s.map").write_text("type octile\nheight 1\nwidth 7\nmap\n.G@OTSW\n")
    assert read_movingai_map(tmp_path / "s.map", 1).occupied[0].tolist() == [False, False] + [True] * 5


@pytest.mark.parametrize("text, message", [
    ("type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n", "s.map:6: expected a cell symbol (free: . G; blocked: "
                                                         "@ O T S W), got 'x' in column 1"),
    ("type octile\nheight 2\nwidth 3\nmap\n...\n....\n", "s.map:6: expected 3 cells in the row as the header says, "
                                                          "got 4"),
    ("type octile\nheight 3\nwidth 3\nmap\n...\n...\n", "s.map:6: expected 3 rows as the header says, got 2"),
    ("type octile\nheight two\nwidth 3\nmap\n...\n", "s.map:2: expected the header lines"),
    ("type octile\nwidth 3\nmap\n...\n", "s.map:3: expected a line 'height N' in the header"),
])
def test_movingai_map_errors_name_file_and_line(tmp_path, text, message):
    (tmp_path / "s.map").write_text(text)
    with pytest.raises(ScenarioError) as err:
        read_movingai_map(tmp_path / "s.map", 1.0)
    assert str(err.value).startswith(str(tmp_path / "s.map") + message[len("s.map"):])


def test_scen_start_or_goal_on_a_blocked_cell(tmp_path):
    grid = read_movingai_map(DATA / "loop.map", 1.0)
    (tmp_path / "b.scen").write_text("version 1\n0\tloop.map\t4\t4\t0\t0\t1\t1\t2\n")
    with pytest.raises(ScenarioError, match=r"b\.scen:2: goal \(1, 1\) lies on a blocked cell"):
        read_movingai_scen(tmp_path / "b.scen", grid)
    (tmp_path / "s.scen").write_text("version 1\n0\tloop.map\t4\t4\t0\t0\t0\t1\t1\n0\tloop.map\t4\t4\t2\t2\t0\t1\t1\n")
    with pytest.raises(ScenarioError, match=r"s\.scen:3: start \(2, 2\) lies on a blocked cell"):
        read_movingai_scen(tmp_path / "s.scen", grid)


def test_scen_size_and_field_errors(tmp_path):
    grid = read_movingai_map(DATA / "loop.map", 1.0)
    (tmp_path / "w.scen").write_text("version 1\n0\tloop.map\t5\t4\t0\t0\t0\t1\t1\n")
    with pytest.raises(ScenarioError, match=r"w\.scen:2: expected the map's size 4 × 4, got 5 × 4"):
        read_movingai_scen(tmp_path / "w.scen", grid)
    (tmp_path / "f.scen").write_text("version 1\n0\tloop.map\t4\t4\t0\t0\n")
    with pytest.raises(ScenarioError, match=r"f\.scen:2: expected 9 fields"):
        read_movingai_scen(tmp_path / "f.scen", grid)
    with pytest.raises(ScenarioError, match=r"loop\.scen: expected at least 5 agents, the file has 3"):
        read_movingai_scen(DATA / "loop.scen", grid, agents=5)


def test_written_map_reads_back(tmp_path):
    blocked = np.random.default_rng(3).random((5, 7)) < 0.3
    write_movingai_map(tmp_path / "w.map", blocked)
    assert np.array_equal(read_movingai_map(tmp_path / "w.map", 1).occupied, np.flipud(blocked))


def test_load_map_dispatches_and_needs_a_cell_size_for_movingai(tmp_path):
    with pytest.raises(ScenarioError, match="a MovingAI map needs a cell size"):
        load_map(DATA / "loop.map")
    assert load_map(DATA / "loop.map", 2.0).size == (8.0, 8.0)
    with pytest.raises(ScenarioError, match=r"expected a map file ending in \.yaml"):
        load_map(tmp_path / "x.txt")
    with pytest.raises(ScenarioError, match="cannot read the map"):
        load_map(tmp_path / "absent.map", 1.0)
