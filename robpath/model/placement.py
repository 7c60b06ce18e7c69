"""Turn a scenario's robot entries into concrete robots: groups expanded, defaults filled, targets assigned."""

from __future__ import annotations

import math

import numpy as np

from robpath.errors import ScenarioError
from robpath.model.entities import RobotGroup, RobotSpec
from robpath.model.scenario import Scenario
from robpath.model.shapes import clear_discs, obstacle_region

RANDOM_BATCH = 4096          # candidates drawn per round of dart throwing
RANDOM_MAX_ROUNDS = 200      # rounds of dart throwing at most
RANDOM_IDLE_ROUNDS = 3       # rounds in a row that place nothing: the area is full, "cannot fit"
GRID_MAX_CELLS = 64          # cells per robot at most while refining a grid around obstacles
SPACING_SLACK = 1.05         # grid cells are at least this many diameters apart
IDLE_FRACTION = 1e-3         # a round of darts placing fewer than this fraction of the group counts as idle


def expand_robots(scenario: Scenario) -> tuple[RobotSpec, ...]:
    """Every robot of the scenario, in file order, with every parameter set (no ``None``) and a target id.

    Groups become robots named ``prefix + k``. A robot without a target gets the nearest one (straight-line
    distance at start); without any target in the scenario its target stays None (it stands still).

    Parameters
    ----------
    scenario : Scenario

    Returns
    -------
    tuple of RobotSpec

    Raises
    ------
    ScenarioError
        With the path ``robots[i]``, when a group cannot be placed.

    Examples
    --------
    >>> from robpath.model import RobotGroup, RobotSpec, Scenario, Target, World
    >>> group = RobotGroup(count=3, area=(2.0, 2.0, 8.0, 4.0), kind="grid")
    >>> scenario = Scenario(world=World(10.0, 10.0), robots=(RobotSpec("a", (1.0, 1.0)), group),
    ...                     targets=(Target("t", (9.0, 9.0)),))
    >>> [(r.id, r.position, r.target) for r in expand_robots(scenario)]
    [('a', (1.0, 1.0), 't'), ('g1-1', (3.0, 3.0), 't'), ('g1-2', (5.0, 3.0), 't'), ('g1-3', (7.0, 3.0), 't')]
    """
    regions = [obstacle_region(o) for o in scenario.obstacles]
    placed: list[RobotSpec] = []
    # explicit robots are where the file says, so every group keeps clear of all of them, wherever they are listed
    explicit = [_with_defaults(e, scenario) for e in scenario.robots if isinstance(e, RobotSpec)]
    taken = _Taken(sum(e.count for e in scenario.robots if isinstance(e, RobotGroup)) + len(explicit))
    taken.add(np.array([r.position for r in explicit], dtype=float).reshape(-1, 2), [r.radius for r in explicit])
    explicit_iter = iter(explicit)
    group_number = 0
    for index, entry in enumerate(scenario.robots):
        if isinstance(entry, RobotSpec):
            placed.append(next(explicit_iter))
            continue
        group_number += 1
        prefix = entry.id_prefix if entry.id_prefix is not None else f"g{group_number}-"
        placed.extend(_place_group(entry, index, prefix, scenario, regions, taken))
    return tuple(_assign_targets(placed, scenario))


def _place_group(entry: RobotGroup, index: int, prefix: str, scenario: Scenario, regions: list,
                 taken: _Taken) -> list[RobotSpec]:
    """The robots of the group ``robots[index]``, clear of every robot in ``taken`` (which then holds them too)."""
    template = _with_defaults(RobotSpec(id="", position=(0.0, 0.0), heading=entry.heading, target=entry.target,
                                        radius=entry.radius, max_speed=entry.max_speed,
                                        max_turn_rate=entry.max_turn_rate, sensor_range=entry.sensor_range),
                              scenario)
    _check_room(entry, template.radius, scenario, taken, index)
    existing = _Existing(*taken.near(entry.area, template.radius))
    if entry.kind == "grid":
        xy = _grid_positions(entry, template.radius, regions, scenario, existing)
    else:
        rng = np.random.default_rng([scenario.sim.seed, index])
        xy = _random_positions(entry, template.radius, regions, scenario, existing, rng)
    if len(xy) < entry.count:
        raise ScenarioError(room_refusal(entry, template.radius, f"found room for {len(xy)}"),
                            path=f"robots[{index}]")
    xy = xy[: entry.count]
    # the nearest target of each robot without one, found here for the whole group at once
    targets = [template.target] * len(xy) if template.target is not None or not scenario.targets \
        else _nearest_targets(xy, scenario)
    taken.add(xy, template.radius)
    return [RobotSpec(f"{prefix}{k}", (x, y), template.heading, target, template.radius, template.max_speed,
                      template.max_turn_rate, template.sensor_range)
            for k, ((x, y), target) in enumerate(zip(xy.tolist(), targets), start=1)]


class _Taken:
    """The centres and radii of the robots placed so far, in one buffer that grows by doubling (a list of
    rows would cost a hundred bytes per robot and a copy of everything for every group)."""

    def __init__(self, expected: int):
        self.n = 0
        self.xy = np.empty((max(int(min(expected, 1 << 16)), 1), 2))
        self.r = np.empty(len(self.xy))

    def add(self, xy: np.ndarray, radius) -> None:
        k = len(xy)
        if self.n + k > len(self.xy):
            size = max(2 * len(self.xy), self.n + k)
            self.xy = np.concatenate([self.xy[: self.n], np.empty((size - self.n, 2))])
            self.r = np.concatenate([self.r[: self.n], np.empty(size - self.n)])
        self.xy[self.n:self.n + k] = xy
        self.r[self.n:self.n + k] = radius
        self.n += k

    def near(self, area, radius: float) -> tuple[np.ndarray, np.ndarray]:
        """(xy, r) of the robots that may touch a robot of ``radius`` centred in ``area``; the others cannot
        matter to its placement."""
        xy, r = self.xy[: self.n], self.r[: self.n]
        if self.n == 0:
            return xy, r
        grow = radius + float(r.max())
        x0, y0, x1, y1 = area
        keep = ((xy[:, 0] >= x0 - grow) & (xy[:, 0] <= x1 + grow) & (xy[:, 1] >= y0 - grow)
                & (xy[:, 1] <= y1 + grow))
        return xy[keep], r[keep]

    def inside(self, box, radius: float) -> int:
        """How many robots of at least ``radius`` have their centre in box (x0, y0, x1, y1)."""
        xy, r = self.xy[: self.n], self.r[: self.n]
        x0, y0, x1, y1 = box
        return int(np.count_nonzero((r >= radius) & (xy[:, 0] >= x0) & (xy[:, 0] <= x1) & (xy[:, 1] >= y0)
                                    & (xy[:, 1] <= y1)))


def room_bound(box, radius: float) -> float:
    """The most robots of ``radius`` whose centres can lie in box (x0, y0, x1, y1) without overlapping.

    Oler's inequality: points at least d = 2·radius apart in a convex region of area A and perimeter P number at
    most 2A / (√3 d²) + P / (2d) + 1.

    Parameters
    ----------
    box : (x0, y0, x1, y1) float [m]
        Where the centres may lie.
    radius : float [m]
        The robots' radius.

    Returns
    -------
    float
        The bound, a whole number; infinite for mass points (radius 0, or so small that d² underflows), 0 for an
        empty box.

    Examples
    --------
    >>> room_bound((0.0, 0.0, 10.0, 10.0), 0.5)
    136
    >>> room_bound((0.0, 0.0, 1.0, 1.0), 1e-300)
    inf
    """
    x0, y0, x1, y1 = box
    w, h = x1 - x0, y1 - y0
    if w < 0 or h < 0:
        return 0.0
    d = 2.0 * radius
    if d * d <= 0.0:
        return math.inf
    bound = 2.0 * w * h / (math.sqrt(3.0) * d * d) + (w + h) / d + 1.0
    return math.floor(bound) if math.isfinite(bound) else math.inf


def room_refusal(group: RobotGroup, radius: float, found: str) -> str:
    """The message that refuses ``group`` for want of room: what it asks for, how much room there is, and what
    to do. The area to the millimetre: it is often dragged in the window, with sixteen digits.

    Parameters
    ----------
    group : RobotGroup
        The group refused.
    radius : float [m]
        Its robots' radius, the defaults' where the group names none.
    found : str
        How much room there is, in words.

    Returns
    -------
    str
        The message.

    Examples
    --------
    >>> room_refusal(RobotGroup("grid", 9, (0.5082352941, 4.2, 1.5576470588, 5.0)), 0.3, "found room for 4")
    'expected room for 9 robots of radius 0.3 in area [0.508, 4.2, 1.558, 5], found room for 4; enlarge the area or lower the count'
    """
    area = ", ".join(f"{v:.3f}".rstrip("0").rstrip(".") for v in group.area)
    return (f"expected room for {group.count} robots of radius {radius:g} in area [{area}], {found}; "
            f"enlarge the area or lower the count")


def _check_room(group: RobotGroup, radius: float, scenario: Scenario, taken: _Taken, index: int) -> None:
    """Refuse at once a group that cannot fit, whatever the placement: more robots than room_bound allows in
    the part of its area where a centre may lie, counting the robots already there (as large or larger)."""
    x0, y0, x1, y1 = group.area
    w, h = scenario.world.width, scenario.world.height
    box = (max(x0, radius), max(y0, radius), min(x1, w - radius), min(y1, h - radius))
    bound = room_bound(box, radius)
    if group.count + taken.n <= bound:
        return                      # even every robot placed so far inside would leave room
    there = taken.inside(box, radius) if box[0] <= box[2] and box[1] <= box[3] else 0
    if group.count + there > bound:
        already = f" beside the {there} robots already there" if there else ""
        raise ScenarioError(room_refusal(group, radius, f"but at most {max(int(bound) - there, 0)} can fit "
                                                        f"there{already}"), path=f"robots[{index}]")


def _with_defaults(robot: RobotSpec, scenario: Scenario) -> RobotSpec:
    d = scenario.robot_defaults
    return RobotSpec(
        id=robot.id, position=robot.position, heading=robot.heading, target=robot.target,
        radius=d.radius if robot.radius is None else robot.radius,
        max_speed=d.max_speed if robot.max_speed is None else robot.max_speed,
        max_turn_rate=d.max_turn_rate if robot.max_turn_rate is None else robot.max_turn_rate,
        sensor_range=d.sensor_range if robot.sensor_range is None else robot.sensor_range)


def _assign_targets(robots: list[RobotSpec], scenario: Scenario) -> list[RobotSpec]:
    if not scenario.targets:
        return robots
    unassigned = [i for i, r in enumerate(robots) if r.target is None]
    if not unassigned:
        return robots
    robot_xy = np.array([robots[i].position for i in unassigned], dtype=float)
    out = list(robots)
    for i, target in zip(unassigned, _nearest_targets(robot_xy, scenario)):
        r = out[i]
        out[i] = RobotSpec(r.id, r.position, r.heading, target, r.radius, r.max_speed, r.max_turn_rate,
                           r.sensor_range)
    return out


def _nearest_targets(xy: np.ndarray, scenario: Scenario, chunk_cells: int = 1 << 22) -> list[str]:
    """The id of the target nearest to each point (the first of equals), in chunks of points so that the
    (points, targets) distance table stays below ``chunk_cells`` entries."""
    target_xy = np.array([t.position for t in scenario.targets], dtype=float)
    ids = np.array([t.id for t in scenario.targets], dtype=object)
    rows = max(1, chunk_cells // len(target_xy))
    out: list[str] = []
    for start in range(0, len(xy), rows):
        part = xy[start:start + rows]
        out.extend(ids[np.argmin(((part[:, None, :] - target_xy[None, :, :]) ** 2).sum(-1), axis=1)].tolist())
    return out


def _inside_world(xy: np.ndarray, radius: float, scenario: Scenario) -> np.ndarray:
    w, h = scenario.world.width, scenario.world.height
    return ((xy[:, 0] >= radius) & (xy[:, 0] <= w - radius) & (xy[:, 1] >= radius) & (xy[:, 1] <= h - radius))


class _Existing:
    """The robots a group must keep clear of, with their KD-tree built once for all of the group's tries."""

    def __init__(self, xy: np.ndarray, r: np.ndarray):
        self.xy, self.r = xy, r
        self._tree = None

    @property
    def tree(self):
        from scipy.spatial import cKDTree  # only groups need it; plain files validate without SciPy

        if self._tree is None:
            self._tree = cKDTree(self.xy)
        return self._tree


def _clear_of_robots(xy: np.ndarray, radius: float, existing: _Existing) -> np.ndarray:
    from scipy.spatial import cKDTree

    ex_xy, ex_r = existing.xy, existing.r
    if len(ex_xy) == 0 or len(xy) == 0:
        return np.ones(len(xy), dtype=bool)
    tree = existing.tree
    if ex_r.min() == ex_r.max():
        # only "is one within reach" matters: a bound just above the reach prunes the search (a miss is inf)
        reach = radius + ex_r[0]
        return tree.query(xy, k=1, distance_upper_bound=reach * (1 + 1e-9) + 1e-12)[0] > reach
    # mixed radii: every placed robot within reach of the largest must be clear by its own radius
    found = cKDTree(xy).sparse_distance_matrix(tree, radius + ex_r.max(), output_type="ndarray")
    hit = found["v"] <= radius + ex_r[found["j"]]
    ok = np.ones(len(xy), dtype=bool)
    ok[found["i"][hit]] = False
    return ok


def _usable(xy, radius, regions, scenario, existing) -> np.ndarray:
    ok = _inside_world(xy, radius, scenario)
    ok[ok] = clear_discs(regions, xy[ok], radius)
    ok[ok] = _clear_of_robots(xy[ok], radius, existing)
    if any(o.type == "map" for o in scenario.obstacles):
        from robpath.io.maps import clear_of_maps  # maps are rasters, not regions
        ok[ok] = clear_of_maps(scenario, xy[ok], radius)
    return ok


def _grid_positions(group: RobotGroup, radius, regions, scenario, existing) -> np.ndarray:
    """Cell centres filled row by row (bottom row first, left to right), skipping cells that overlap anything.

    Square cells first, as few columns as the count needs, more until enough cells are free; then the densest
    lattice the spacing allows, whose cells may be oblong (four columns 0.76 m apart and five rows 0.66 m apart
    hold 20 robots that no square lattice holds)."""
    x0, y0, x1, y1 = group.area
    w, h = x1 - x0, y1 - y0
    min_spacing = max(2 * radius * SPACING_SLACK, 1e-6)
    best = np.empty((0, 2))
    for cols, rows in _lattices(group.count, w, h, min_spacing):
        # a lattice with fewer cells than robots is still measured: the refusal says how many a grid holds there
        cx = x0 + (np.arange(cols) + 0.5) * (w / cols)
        cy = y0 + (np.arange(rows) + 0.5) * (h / rows)
        xy = np.stack(np.meshgrid(cx, cy, indexing="xy"), axis=-1).reshape(-1, 2)
        xy = xy[_usable(xy, radius, regions, scenario, existing)]
        if len(xy) >= group.count:
            return xy[: group.count]
        best = xy if len(xy) > len(best) else best
    return best


def _lattices(count: int, w: float, h: float, min_spacing: float):
    """(cols, rows) of the lattices ``_grid_positions`` tries, sparsest first: square cells from the near-square
    guess, refined while they stay min_spacing wide and GRID_MAX_CELLS per robot, then the densest lattice,
    min_spacing apart each way."""
    densest = (max(1, math.floor(w / min_spacing + 1e-9)), max(1, math.floor(h / min_spacing + 1e-9)))
    cols = max(1, math.ceil(math.sqrt(count * w / h)))
    while True:
        spacing = w / cols
        if spacing < min_spacing or cols * max(1, math.floor(h / spacing)) > GRID_MAX_CELLS * count:
            break
        rows = max(1, math.floor(h / spacing + 1e-9))
        yield cols, rows
        if (cols, rows) == densest:
            return
        cols += max(1, cols // 8)
    if densest[0] * densest[1] <= GRID_MAX_CELLS * count:
        yield densest


def _random_positions(group: RobotGroup, radius, regions, scenario, existing, rng) -> np.ndarray:
    """Dart throwing in rounds: draw a batch, drop darts that overlap anything placed or an earlier dart."""
    from scipy.spatial import cKDTree

    x0, y0, x1, y1 = group.area
    accepted = np.empty((0, 2))
    # about one dart per disc of radius 2·radius in the area, so the pairs of darts stay about as many as the
    # darts (twice the count of a large group in a small area would give billions of pairs)
    disc = math.pi * 4 * radius * radius            # 0 for mass points, and for radii so small it underflows
    fill = (x1 - x0) * (y1 - y0) / disc if disc > 0 else math.inf
    batch = max(RANDOM_BATCH, int(min(2 * group.count, fill)))
    idle = 0
    for _ in range(RANDOM_MAX_ROUNDS):
        need = group.count - len(accepted)
        if need <= 0 or idle >= RANDOM_IDLE_ROUNDS:
            break
        darts = np.column_stack([rng.uniform(x0, x1, batch), rng.uniform(y0, y1, batch)])
        ok = _usable(darts, radius, regions, scenario, existing)
        if len(accepted):
            ok &= cKDTree(accepted).query(darts, k=1)[0] > 2 * radius
        darts = darts[ok]
        if len(darts) > 1 and radius > 0:
            pairs = cKDTree(darts).query_pairs(2 * radius, output_type="ndarray")
            keep = np.ones(len(darts), dtype=bool)
            keep[pairs.max(axis=1)] = False
            darts = darts[keep]
        idle = idle + 1 if len(darts) < IDLE_FRACTION * group.count or len(darts) == 0 else 0
        accepted = np.vstack([accepted, darts[:need]])
    return accepted
