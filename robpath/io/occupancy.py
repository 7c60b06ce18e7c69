"""Occupancy grids from files: ROS map_server maps (a YAML file naming a PGM or PNG image) and MovingAI ``.map``s.

Every reader gives an ``OccupancyGrid``: a boolean raster, True where a cell is blocked, with **row 0 at the
bottom** (world y up, as in the scenario; the files store the top row first) and its cell size in metres.
A cell that the file marks as unknown counts as occupied unless the caller asks for ``unknown="free"``.

Bad input raises ScenarioError naming the file, and the line for text files: a missing image, a size that
disagrees with the header, an unknown cell symbol, a threshold out of range. No Qt; NumPy, PyYAML and (for PNG
images only) Pillow.
"""

from __future__ import annotations

import math
import os
import re
from pathlib import Path

import numpy as np
import yaml

from robpath.errors import ScenarioError
from robpath.io.reading import read_bytes, read_text

UNKNOWN_CHOICES = ("occupied", "free")
ROS_MODES = ("trinary", "scale", "raw")
ROS_KEYS = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode")
MOVINGAI_FREE = ".G"            # passable terrain
MOVINGAI_BLOCKED = "@OTSW"      # out of bounds, trees, swamp and water: blocked for a ground robot
MAP_SUFFIXES = (".yaml", ".yml", ".map")


class OccupancyGrid:
    """A blocked/free raster.

    occupied : (rows, cols) bool, row 0 at the bottom; cell_size : [m] per cell; source : the file it came from
    (an absolute path, so a scenario saved elsewhere can point at it again); ``cache`` holds what the engine
    derives from it (the distance transform), computed once per grid.
    """

    def __init__(self, occupied: np.ndarray, cell_size: float, source: str = ""):
        self.occupied = np.ascontiguousarray(occupied, dtype=bool)
        self.cell_size = float(cell_size)
        self.source = source
        self.cache: dict = {}

    @property
    def rows(self) -> int:
        return self.occupied.shape[0]

    @property
    def cols(self) -> int:
        return self.occupied.shape[1]

    @property
    def size(self) -> tuple[float, float]:
        """(width, height) [m]."""
        return (self.cols * self.cell_size, self.rows * self.cell_size)

    def cell_of(self, xy, origin=(0.0, 0.0)) -> tuple[np.ndarray, np.ndarray]:
        """(row, col) of the cells holding points (P, 2) [m] of a map whose corner lies at ``origin``; −1 outside."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        col = np.floor((xy[:, 0] - origin[0]) / self.cell_size).astype(np.int64)
        row = np.floor((xy[:, 1] - origin[1]) / self.cell_size).astype(np.int64)
        out = (col < 0) | (row < 0) | (col >= self.cols) | (row >= self.rows)
        return np.where(out, -1, row), np.where(out, -1, col)


# ------------------------------------------------------------------------------------------------ any map
_CACHE: dict[tuple, OccupancyGrid] = {}
CACHE_LIMIT = 4                 # grids kept: a few maps open at once, each possibly 4,000 × 4,000 cells


def load_map(path: str | os.PathLike, cell_size: float | None = None, unknown: str = "occupied") -> OccupancyGrid:
    """The grid of a ROS map (``.yaml``) or a MovingAI map (``.map``); the same file read again is not reparsed.

    cell_size : [m] per cell; required for a MovingAI map, optional for a ROS map (default: its ``resolution``)
    unknown : "occupied" or "free", what an unknown cell of a ROS map counts as
    """
    filename = os.path.abspath(os.fspath(path))
    if unknown not in UNKNOWN_CHOICES:
        raise ScenarioError(f"expected unknown cells to count as one of {' | '.join(UNKNOWN_CHOICES)}, "
                            f"got {unknown!r}", file=os.fspath(path))
    suffix = Path(filename).suffix.lower()
    if suffix not in MAP_SUFFIXES:
        raise ScenarioError(f"expected a map file ending in .yaml (ROS map_server) or .map (MovingAI), got "
                            f"{Path(filename).name!r}", file=os.fspath(path))
    try:
        stat = os.stat(filename)
    except OSError as err:
        raise ScenarioError(f"cannot read the map: {err.strerror or err}", file=os.fspath(path)) from None
    key = (filename, stat.st_mtime_ns, stat.st_size, cell_size, unknown)
    grid = _CACHE.get(key)
    if grid is None:
        if suffix == ".map":
            if cell_size is None:
                raise ScenarioError("a MovingAI map needs a cell size in metres (cell_size)", file=os.fspath(path))
            grid = read_movingai_map(filename, cell_size)
        else:
            grid = read_ros_map(filename, unknown=unknown, cell_size=cell_size)
        while len(_CACHE) >= CACHE_LIMIT:
            _CACHE.pop(next(iter(_CACHE)))
        _CACHE[key] = grid
    return grid


# ------------------------------------------------------------------------------------------------ ROS maps
def read_ros_map(yaml_path: str | os.PathLike, unknown: str = "occupied",
                 cell_size: float | None = None) -> OccupancyGrid:
    """A ROS map_server map: the YAML meta-data and its image (PGM read here, PNG through Pillow).

    Each pixel's value x (channels averaged) becomes an occupancy p = (255 − x)/255, or x/255 with ``negate``;
    ``trinary`` (the default) and ``scale``: p > occupied_thresh is occupied, p < free_thresh free, anything
    between unknown (``scale`` also counts a transparent pixel as unknown); ``raw``: x is the occupancy in percent
    (0 free, 100 occupied, above 100 unknown), compared with the thresholds ×100.
    The map's ``origin`` is not used: a scenario places the map's bottom-left corner itself. A rotated map
    (yaw ≠ 0) is refused.
    """
    filename = os.fspath(yaml_path)
    meta = _ros_meta(filename)
    folder = os.path.dirname(os.path.abspath(filename))
    image_path = meta["image"] if os.path.isabs(meta["image"]) else os.path.join(folder, meta["image"])
    if not os.path.exists(image_path):
        raise ScenarioError(f"image: the map's image {meta['image']!r} does not exist (looked for {image_path})",
                            file=filename, line=meta["lines"].get("image"))
    gray, alpha = read_image(image_path)
    # each of the 256 pixel values classified once, then looked up: no float image of a 16-million-cell map
    x = np.arange(256, dtype=float)
    occ_t, free_t = meta["occupied_thresh"], meta["free_thresh"]
    if meta["mode"] == "raw":
        occupied_of, free_of = (x > occ_t * 100) & (x <= 100), x < free_t * 100
    else:
        p = x / 255.0 if meta["negate"] else (255.0 - x) / 255.0
        occupied_of, free_of = p > occ_t, p < free_t
    blocked_of = ~free_of if unknown == "occupied" else occupied_of
    blocked = blocked_of[gray]
    if meta["mode"] == "scale" and alpha is not None:
        blocked[alpha < 255] = unknown == "occupied"
    size = meta["resolution"] if cell_size is None else float(cell_size)
    return OccupancyGrid(np.flipud(blocked), size, os.path.abspath(filename))


def _ros_meta(filename: str) -> dict:
    try:
        text = read_bytes(filename, "the map").decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ScenarioError("expected a ROS map's YAML text, got binary data", file=filename) from None
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        raise ScenarioError(f"expected YAML: {getattr(err, 'problem', None) or err}", file=filename,
                            line=mark.line + 1 if mark else None) from None
    if not isinstance(data, dict):
        raise ScenarioError("expected a mapping with image, resolution, origin, ... (a ROS map_server map)",
                            file=filename)
    lines = {k.value: k.start_mark.line + 1 for k, _ in node.value} if isinstance(node, yaml.MappingNode) else {}
    return _ros_fields(data, filename, lines)


def _ros_fields(data: dict, filename: str, lines: dict[str, int]) -> dict:
    """A ROS map YAML's mapping checked key by key (``lines``: the line of each key), with its defaults."""

    def fail(key, message):
        raise ScenarioError(f"{key}: {message}", file=filename, line=lines.get(key))

    for key in data:
        if key not in ROS_KEYS:
            fail(key, f"unknown key; a ROS map takes: {', '.join(ROS_KEYS)}")
    for key in ("image", "resolution"):
        if key not in data:
            raise ScenarioError(f"missing required key {key!r}", file=filename)
    if not isinstance(data["image"], str) or not data["image"].strip():
        fail("image", f"expected the image file name, got {data['image']!r}")

    def number(key, default, low, high):
        value = data.get(key, default)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                or not low <= value <= high:
            fail(key, f"expected a number in [{low:g}, {high:g}], got {value!r}")
        return float(value)

    resolution = data["resolution"]
    if isinstance(resolution, bool) or not isinstance(resolution, (int, float)) or not math.isfinite(resolution) \
            or resolution <= 0:
        fail("resolution", f"expected a cell size > 0 [m per pixel], got {resolution!r}")
    negate = data.get("negate", 0)
    if negate not in (0, 1, True, False):
        fail("negate", f"expected 0 or 1, got {negate!r}")
    mode = data.get("mode", "trinary")
    if mode not in ROS_MODES:
        fail("mode", f"expected one of {' | '.join(ROS_MODES)}, got {mode!r}")
    origin = data.get("origin", [0.0, 0.0, 0.0])
    if not (isinstance(origin, list) and len(origin) in (2, 3)
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in origin)):
        fail("origin", f"expected [x, y, yaw], got {origin!r}")
    if len(origin) == 3 and origin[2] != 0:
        fail("origin", f"expected yaw 0 (a rotated map is not supported), got {origin[2]!r}")
    occupied_thresh = number("occupied_thresh", 0.65, 0.0, 1.0)
    free_thresh = number("free_thresh", 0.196, 0.0, 1.0)
    if free_thresh > occupied_thresh:
        fail("free_thresh", f"expected free_thresh <= occupied_thresh ({occupied_thresh:g}), got {free_thresh:g}")
    return {"image": data["image"], "resolution": float(resolution), "negate": bool(negate), "mode": mode,
            "occupied_thresh": occupied_thresh, "free_thresh": free_thresh, "lines": lines}


def read_image(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray | None]:
    """(gray (rows, cols) uint8, alpha (rows, cols) uint8 or None) of a PGM or PNG image, top row first; colour
    channels are averaged, as map_server does."""
    filename = os.fspath(path)
    if filename.lower().endswith(".pgm"):
        return read_pgm(filename), None
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(filename) as image:
            image.load()
            mode = image.mode
            if mode == "L":
                return np.asarray(image, dtype=np.uint8), None
            if mode in ("I;16", "I;16B", "I"):
                pixels = np.asarray(image, dtype=float)
                top = 65535.0 if pixels.max(initial=0) > 255 else 255.0
                return np.round(pixels * (255.0 / top)).astype(np.uint8), None
            has_alpha = "A" in mode or "transparency" in image.info
            rgba = np.asarray(image.convert("RGBA"))
    except (OSError, UnidentifiedImageError, ValueError) as err:
        raise ScenarioError(f"expected a PGM or PNG image, could not read it: {err}", file=filename) from None
    gray = np.round(rgba[:, :, :3].mean(axis=2)).astype(np.uint8)
    return gray, (rgba[:, :, 3] if has_alpha else None)


_PGM_TOKEN = re.compile(rb"\s*(?:#[^\n]*\n\s*)*(\S+)")


def read_pgm(path: str | os.PathLike) -> np.ndarray:
    """A binary (P5) or plain (P2) PGM image as (rows, cols) integers, top row first, scaled to 0..255.

    The header is ``P5``/``P2``, width, height, maxval, with ``#`` comments allowed between its fields; a 16-bit
    image (maxval > 255) is big-endian as the format says. The pixel count must match the header.
    """
    filename = os.fspath(path)
    data = read_bytes(filename, "the image")
    if data[:2] not in (b"P5", b"P2"):
        raise ScenarioError(f"expected a PGM image (P5 or P2), got {data[:2].decode('latin-1')!r}", file=filename,
                            line=1)
    fields, at = [], 0
    for _ in range(4):
        match = _PGM_TOKEN.match(data, at)
        if not match:
            raise ScenarioError("expected a PGM header (P5 or P2, width, height, maxval), got the end of the file",
                                file=filename, line=data.count(b"\n", 0, at) + 1)
        fields.append(match.group(1))
        at = match.end()
    magic, *numbers = fields
    try:
        width, height, maxval = (int(v) for v in numbers)
    except ValueError:
        raise ScenarioError(f"expected the PGM header's width, height and maxval as numbers, got "
                            f"{b' '.join(numbers).decode('latin-1')!r}", file=filename, line=1) from None
    if width <= 0 or height <= 0 or not 0 < maxval < 65536:
        raise ScenarioError(f"expected width, height > 0 and 0 < maxval < 65536, got {width} {height} {maxval}",
                            file=filename, line=1)
    if magic == b"P5":
        body = data[at + 1:]               # exactly one whitespace byte ends the header
        dtype = np.dtype(">u2") if maxval > 255 else np.dtype("u1")
        expected = width * height * dtype.itemsize
        if len(body) != expected:
            raise ScenarioError(f"expected {width} × {height} = {width * height} pixels as the header says, got "
                                f"{len(body) // dtype.itemsize}", file=filename)
        pixels = np.frombuffer(body, dtype=dtype).reshape(height, width)
    else:
        text = re.sub(rb"#[^\n]*", b"", data[at:])
        try:
            values = np.array(text.split(), dtype=np.int64)
        except ValueError:
            raise ScenarioError("expected pixel values as numbers in a plain PGM", file=filename) from None
        if len(values) != width * height:
            raise ScenarioError(f"expected {width} × {height} = {width * height} pixels as the header says, got "
                                f"{len(values)}", file=filename)
        if values.min(initial=0) < 0 or values.max(initial=0) > maxval:
            raise ScenarioError(f"expected pixel values in 0..{maxval}, got {int(values.min())}..{int(values.max())}",
                                file=filename)
        pixels = values.reshape(height, width)
    if maxval == 255:
        return pixels.astype(np.uint8)
    return np.round(pixels.astype(float) * (255.0 / maxval)).astype(np.uint8)


def write_pgm(path: str | os.PathLike, pixels: np.ndarray) -> None:
    """Write (rows, cols) uint8 pixels, top row first, as a binary PGM (atomically)."""
    from robpath.io.atomic import atomic_write

    pixels = np.ascontiguousarray(pixels, dtype=np.uint8)
    header = f"P5\n{pixels.shape[1]} {pixels.shape[0]}\n255\n".encode()
    atomic_write(path, lambda handle: handle.write(header + pixels.tobytes()), binary=True)


# ------------------------------------------------------------------------------------------------ MovingAI
def read_movingai_map(path: str | os.PathLike, cell_size: float) -> OccupancyGrid:
    """A MovingAI ``.map``: ``type octile``, ``height H``, ``width W``, ``map``, then H rows of W symbols, top first.

    ``.`` and ``G`` are free; ``@ O T S W`` blocked. cell_size : [m] per cell.
    """
    filename = os.fspath(path)
    if not (isinstance(cell_size, (int, float)) and math.isfinite(cell_size) and cell_size > 0):
        raise ScenarioError(f"expected a cell size > 0 [m], got {cell_size!r}", file=filename)
    lines = _text_lines(filename)
    header: dict[str, int] = {}
    number = 0
    for number, line in enumerate(lines, start=1):
        words = line.split()
        if not words:
            continue
        if words[0] == "map" and len(words) == 1:
            break
        if words[0] == "type":
            continue
        if words[0] in ("height", "width") and len(words) == 2 and words[1].isdigit() and int(words[1]) > 0:
            header[words[0]] = int(words[1])
            continue
        raise ScenarioError(f"expected the header lines 'type octile', 'height H', 'width W' and 'map', got "
                            f"{line.strip()[:40]!r}", file=filename, line=number)
    else:
        raise ScenarioError("expected a line 'map' before the rows, got the end of the file", file=filename,
                            line=max(number, 1))
    for key in ("height", "width"):
        if key not in header:
            raise ScenarioError(f"expected a line '{key} N' in the header", file=filename, line=number)
    height, width = header["height"], header["width"]
    rows = [line.rstrip("\r\n") for line in lines[number:]]
    while rows and not rows[-1].strip():
        rows.pop()                      # blank lines at the end of the file
    if len(rows) != height:
        raise ScenarioError(f"expected {height} rows as the header says, got {len(rows)}", file=filename,
                            line=number + len(rows) if rows else number)
    symbols = set(MOVINGAI_FREE + MOVINGAI_BLOCKED)
    grid = np.zeros((height, width), bool)
    for r, row in enumerate(rows):
        line_no = number + 1 + r
        if len(row) != width:
            raise ScenarioError(f"expected {width} cells in the row as the header says, got {len(row)}",
                                file=filename, line=line_no)
        if not set(row) <= symbols:
            bad = next(ch for ch in row if ch not in symbols)
            raise ScenarioError(f"expected a cell symbol (free: . G; blocked: @ O T S W), got {bad!r} in column "
                                f"{row.index(bad)}", file=filename, line=line_no)
        grid[r] = np.frombuffer(row.encode("ascii"), np.uint8) != ord(".")
        grid[r] &= np.frombuffer(row.encode("ascii"), np.uint8) != ord("G")
    return OccupancyGrid(np.flipud(grid), float(cell_size), os.path.abspath(filename))


class ScenEntry:
    """One agent of a ``.scen`` file: start and goal as (column, row from the top), its optimal length [cells]
    and its line in the file."""

    __slots__ = ("bucket", "map_name", "start", "goal", "optimal", "line")

    def __init__(self, bucket, map_name, start, goal, optimal, line):
        self.bucket, self.map_name, self.start, self.goal, self.optimal, self.line = \
            bucket, map_name, start, goal, optimal, line


def read_movingai_scen(path: str | os.PathLike, grid: OccupancyGrid | None = None,
                       agents: int | None = None) -> list[ScenEntry]:
    """The agents of a MovingAI ``.scen`` file (``version 1``, then tab-separated rows: bucket, map, width,
    height, start x, start y, goal x, goal y, optimal length), the first ``agents`` of them when given.

    grid : the map, to check the size and that no start or goal lies on a blocked cell.
    """
    filename = os.fspath(path)
    lines = _text_lines(filename)
    out: list[ScenEntry] = []
    for number, line in enumerate(lines, start=1):
        if agents is not None and len(out) >= agents:
            break
        text = line.strip()
        if not text or (number == 1 and text.split()[0] == "version"):
            continue
        parts = line.rstrip("\r\n").split("\t")
        if len(parts) != 9:
            parts = text.split()
        if len(parts) != 9:
            raise ScenarioError(f"expected 9 fields (bucket, map, width, height, start x, start y, goal x, goal y, "
                                f"optimal length), got {len(parts)}", file=filename, line=number)
        try:
            bucket, width, height, sx, sy, gx, gy = (int(parts[k]) for k in (0, 2, 3, 4, 5, 6, 7))
            optimal = float(parts[8])
        except ValueError:
            raise ScenarioError(f"expected whole numbers for the bucket, size and cells and a number for the "
                                f"length, got {' '.join(parts)!r}", file=filename, line=number) from None
        if grid is not None:
            if (width, height) != (grid.cols, grid.rows):
                raise ScenarioError(f"expected the map's size {grid.cols} × {grid.rows}, got {width} × {height}",
                                    file=filename, line=number)
            for what, (x, y) in (("start", (sx, sy)), ("goal", (gx, gy))):
                if not (0 <= x < grid.cols and 0 <= y < grid.rows):
                    raise ScenarioError(f"{what} ({x}, {y}) lies outside the {grid.cols} × {grid.rows} map",
                                        file=filename, line=number)
                if grid.occupied[grid.rows - 1 - y, x]:
                    raise ScenarioError(f"{what} ({x}, {y}) lies on a blocked cell", file=filename, line=number)
        out.append(ScenEntry(bucket, parts[1], (sx, sy), (gx, gy), optimal, number))
    if agents is not None and len(out) < agents:
        raise ScenarioError(f"expected at least {agents} agents, the file has {len(out)}", file=filename)
    return out


def write_movingai_map(path: str | os.PathLike, blocked: np.ndarray) -> None:
    """Write (rows, cols) bool, **top row first**, as a MovingAI ``.map`` (``@`` blocked, ``.`` free)."""
    from robpath.io.atomic import atomic_write_text

    rows = ["".join("@" if b else "." for b in row) for row in np.asarray(blocked, bool)]
    atomic_write_text(path, f"type octile\nheight {len(rows)}\nwidth {len(rows[0])}\nmap\n" + "\n".join(rows) + "\n")


def write_movingai_scen(path: str | os.PathLike, map_name: str, size: tuple[int, int],
                        agents: list[tuple[tuple[int, int], tuple[int, int], float]]) -> None:
    """Write agents ((start x, y), (goal x, y), optimal length) as a ``.scen`` file; size : (width, height)."""
    from robpath.io.atomic import atomic_write_text

    rows = [f"{k // 10}\t{map_name}\t{size[0]}\t{size[1]}\t{s[0]}\t{s[1]}\t{g[0]}\t{g[1]}\t{length:.8f}"
            for k, (s, g, length) in enumerate(agents)]
    atomic_write_text(path, "version 1\n" + "\n".join(rows) + "\n")


def _text_lines(filename: str) -> list[str]:
    return read_text(filename).splitlines(keepends=True)
