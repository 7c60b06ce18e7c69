"""ObstacleIndex.pairs against the shapely reference: distances, nearest points, normals, inside flags, reach."""

from __future__ import annotations

import math

import numpy as np
import pytest
import reference as ref
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from shapely import affinity
from shapely.geometry import Point

from robpath.engine.geometry import TINY, ObstacleIndex, build_geometry, scale_rows, unit_rows
from robpath.model import CircleObstacle, PointObstacle, PolygonObstacle, RectObstacle, World

TOL = 1e-9
KINDS = ref.KINDS


def sample_points(rng, obstacles, refs, count, margin=3.0):
    """Points around the obstacles, a third of them drawn inside the solid ones."""
    lo = np.array([math.inf, math.inf])
    hi = -lo
    for r in refs:
        if r.kind in ("point", "circle"):
            b = (r.center[0] - r.radius, r.center[1] - r.radius, r.center[0] + r.radius, r.center[1] + r.radius)
        else:
            b = r.geom.bounds
        lo = np.minimum(lo, b[:2])
        hi = np.maximum(hi, b[2:])
    pts = list(rng.uniform(lo - margin, hi + margin, (count, 2)))
    solids = [r for r in refs if r.kind in ("region", "circle")]
    tries = 0
    while solids and len(pts) < count + count // 2 and tries < 100 * count:
        tries += 1
        p = rng.uniform(lo, hi)
        if any(ref.nearest(p, r).inside for r in solids):
            pts.append(p)
    return np.array(pts)


def check_pairs_against_reference(pos, refs, pairs, reach):
    """Every (point, obstacle) within ``reach`` or containing the point is reported once, and matches."""
    reach = np.broadcast_to(reach, (len(pos),))
    got = {}
    for row in range(len(pairs.robot)):
        key = (int(pairs.robot[row]), int(pairs.obstacle[row]))
        assert key not in got, f"pair {key} reported twice"
        got[key] = row
    checked = 0
    for i, q in enumerate(pos):
        nears = [ref.nearest(q, ob) for ob in refs]
        for k, (ob, near) in enumerate(zip(refs, nears)):
            if abs(near.distance) < 1e-7 or abs(near.distance - reach[i]) < 1e-7:
                continue     # on the boundary or on the reach: either answer is right
            wanted = near.inside or near.distance <= reach[i]
            assert ((i, k) in got) == wanted, (
                f"point {q} obstacle {k} ({ob.kind}): reference distance {near.distance}, reach {reach[i]}, "
                f"reported {(i, k) in got}")
            if not wanted:
                continue
            row = got[(i, k)]
            d = pairs.distance[row]
            assert d == pytest.approx(near.distance, abs=TOL), (q, k, ob.kind)
            p = pairs.nearest[row]
            # the engine's point is at that distance from q and on the boundary (ties on the medial axis allowed)
            assert math.hypot(*(q - p)) == pytest.approx(abs(near.distance), abs=TOL)
            assert on_boundary(p, ob) < TOL
            if unique_nearest(q, ob, near):
                assert p == pytest.approx(near.point, abs=1e-8), (q, k, ob.kind)
                assert pairs.normal[row] == pytest.approx(near.normal, abs=1e-8), (q, k, ob.kind)
            # the normal points from the boundary toward free space: away from p outside, toward p inside
            expected = (q - p) / abs(d) * (1 if d > 0 else -1)
            assert pairs.normal[row] == pytest.approx(expected, abs=1e-8)
            checked += 1
        if not any(abs(near.distance) < 1e-7 for near in nears):
            any_inside = any(near.inside for near in nears)
            assert bool(pairs.inside[i]) == any_inside, (q, any_inside)
    return checked


def on_boundary(p, ob: ref.RefObstacle) -> float:
    if ob.kind == "point":
        return math.hypot(p[0] - ob.center[0], p[1] - ob.center[1])
    if ob.kind == "circle":
        return abs(math.hypot(p[0] - ob.center[0], p[1] - ob.center[1]) - ob.radius)
    boundary = ob.geom.boundary if ob.kind == "region" else ob.geom
    return boundary.distance(Point(p))


def unique_nearest(q, ob, near, h=1e-4) -> bool:
    """True where the nearest point moves continuously around q (q is off the medial axis)."""
    if ob.kind in ("point", "circle"):
        return abs(near.distance) > 1e-6 or ob.kind == "point"
    for ang in np.linspace(0, 2 * np.pi, 4, endpoint=False):
        other = ref.nearest((q[0] + h * math.cos(ang), q[1] + h * math.sin(ang)), ob)
        if math.hypot(other.point[0] - near.point[0], other.point[1] - near.point[1]) > 10 * h:
            return False
    return True


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("seed", range(4))
def test_pairs_match_reference_for_each_kind(kind, seed):
    rng = np.random.default_rng([seed, KINDS.index(kind)])
    obstacles = [ref.random_obstacle(rng, kind, rng.uniform(-5, 5, 2), f"o{j}") for j in range(3)]
    refs = ref.ref_obstacles(obstacles, World(walls=False), 1.0)
    pos = sample_points(rng, obstacles, refs, 120)
    reach = 2.5
    index = ObstacleIndex(build_geometry(obstacles, World(walls=False), 1.0), reach)
    checked = check_pairs_against_reference(pos, refs, index.pairs(pos), reach)
    assert checked > 40


@pytest.mark.parametrize("seed", range(4))
def test_pairs_match_reference_mixed_with_borders_and_per_robot_reach(seed):
    rng = np.random.default_rng([seed, 99])
    world = World(30.0, 20.0, walls=True)
    obstacles = [ref.random_obstacle(rng, KINDS[j % len(KINDS)], rng.uniform((3, 3), (27, 17)), f"o{j}")
                 for j in range(int(rng.integers(4, 9)))]
    refs = ref.ref_obstacles(obstacles, world, 1.0)
    assert len(refs) == len(obstacles) + 4
    pos = np.vstack([sample_points(rng, obstacles, refs, 100, margin=0.0),
                     rng.uniform((0.0, 0.0), (30.0, 20.0), (60, 2))])
    index = ObstacleIndex(build_geometry(obstacles, world, 1.0), 3.0)
    reach = rng.uniform(0.2, 3.0, len(pos))
    checked = check_pairs_against_reference(pos, refs, index.pairs(pos, reach), reach)
    assert checked > 50
    # the scalar reach of the index is the default
    check_pairs_against_reference(pos[::3], refs, index.pairs(pos[::3]), 3.0)


def test_border_walls_are_last_with_their_ids():
    g = build_geometry((PointObstacle(id="p", position=(1.0, 1.0)),), World(10.0, 5.0, walls=True), 0.7)
    assert g.ids == ["p", "border-bottom", "border-right", "border-top", "border-left"]
    assert g.n_user == 1
    pos = np.array([[5.0, 0.5], [9.8, 2.5], [5.0, 4.0], [0.3, 2.5]])
    pairs = ObstacleIndex(g, 1.2).pairs(pos)
    by_robot = {int(r): (int(o), d) for r, o, d in zip(pairs.robot, pairs.obstacle, pairs.distance)}
    assert by_robot == {0: (1, pytest.approx(0.5)), 1: (2, pytest.approx(0.2)), 2: (3, pytest.approx(1.0)),
                        3: (4, pytest.approx(0.3))}
    assert np.all(g.alpha == 0.7)


def test_reach_cut_is_exact_for_a_point_obstacle():
    g = build_geometry((PointObstacle(id="p", position=(0.0, 0.0)),), World(walls=False), 1.0)
    index = ObstacleIndex(g, 2.0)
    pos = np.array([[1.999, 0.0], [2.001, 0.0], [0.0, -1.0], [1.5, 1.5]])
    pairs = index.pairs(pos)
    assert list(pairs.robot) == [0, 2]
    assert pairs.distance == pytest.approx([1.999, 1.0], abs=1e-15)
    pairs = index.pairs(pos, np.array([2.0, 2.0, 0.5, 2.2]))
    assert list(pairs.robot) == [0, 3]
    assert pairs.distance[1] == pytest.approx(math.sqrt(4.5), abs=1e-15)


def test_circle_inside_and_outside_hand_values():
    g = build_geometry((CircleObstacle(id="c", center=(1.0, 2.0), radius=1.5),), World(walls=False), 1.0)
    pos = np.array([[4.0, 6.0], [1.0, 2.5], [1.0, 0.0]])
    pairs = ObstacleIndex(g, 4.0).pairs(pos)
    assert pairs.distance == pytest.approx([3.5, -1.0, 0.5], abs=1e-15)
    assert pairs.nearest == pytest.approx(np.array([[1.9, 3.2], [1.0, 3.5], [1.0, 0.5]]), abs=1e-15)
    assert pairs.normal == pytest.approx(np.array([[0.6, 0.8], [0.0, 1.0], [0.0, -1.0]]), abs=1e-15)
    assert list(pairs.inside) == [False, True, False]


def test_rect_inside_hand_values():
    g = build_geometry((RectObstacle(id="r", center=(0.0, 0.0), size=(4.0, 2.0)),), World(walls=False), 1.0)
    pos = np.array([[1.5, 0.2], [3.0, 2.0]])
    pairs = ObstacleIndex(g, 3.0).pairs(pos)
    # inside: the right edge x = 2 is 0.5 away, the top edge 0.8; outside: the corner (2, 1)
    assert pairs.distance == pytest.approx([-0.5, math.sqrt(2.0)], abs=1e-15)
    assert pairs.nearest == pytest.approx(np.array([[2.0, 0.2], [2.0, 1.0]]), abs=1e-15)
    assert pairs.normal == pytest.approx(np.array([[1.0, 0.0], [math.sqrt(0.5), math.sqrt(0.5)]]), abs=1e-15)
    assert list(pairs.inside) == [True, False]


def test_deep_inside_a_big_axis_aligned_polygon():
    """Depth far beyond the reach: the exit is still the nearest boundary point."""
    g = build_geometry((PolygonObstacle(id="big", points=((0, 0), (100, 0), (100, 60), (0, 60))),),
                       World(walls=False), 1.0)
    pos = np.array([[50.0, 30.0], [10.0, 40.0], [97.0, 5.0]])
    pairs = ObstacleIndex(g, 2.0).pairs(pos)
    assert pairs.distance == pytest.approx([-30.0, -10.0, -3.0], abs=1e-12)
    assert pairs.nearest == pytest.approx(np.array([[50.0, 0.0], [0.0, 40.0], [100.0, 5.0]]), abs=1e-12)
    assert pairs.normal == pytest.approx(np.array([[0.0, -1.0], [-1.0, 0.0], [1.0, 0.0]]), abs=1e-12)
    assert pairs.inside.all()


def test_deep_inside_a_big_triangle():
    """The hypotenuse's box covers the whole triangle, the legs' boxes do not reach (10, 40)."""
    g = build_geometry((PolygonObstacle(id="tri", points=((0, 0), (100, 0), (0, 100))),), World(walls=False), 1.0)
    pos = np.array([[10.0, 40.0]])
    pairs = ObstacleIndex(g, 2.0).pairs(pos)
    # nearest boundary: the leg x = 0 at distance 10 (the hypotenuse is 50/√2 ≈ 35.36 away, the base 40)
    assert pairs.distance == pytest.approx([-10.0], abs=1e-12)
    assert pairs.nearest == pytest.approx(np.array([[0.0, 40.0]]), abs=1e-12)


def deep_inside_mismatches(seeds):
    """(point, reference distance, engine distance) for points deeper than the reach in big random polygons."""
    bad, deep_count = [], 0
    for seed in seeds:
        rng = np.random.default_rng([seed, 7])
        points = ref.star_polygon(rng, 0.0, 0.0, 25.0, 40.0, k=int(rng.integers(4, 12)))
        obstacles = [PolygonObstacle(id="big", points=points)]
        refs = ref.ref_obstacles(obstacles, World(walls=False), 1.0)
        pos = sample_points(rng, obstacles, refs, 40, margin=2.0)
        pairs = ObstacleIndex(build_geometry(obstacles, World(walls=False), 1.0), 1.5).pairs(pos)
        for i, q in enumerate(pos):
            near = ref.nearest(q, refs[0])
            if near.distance >= -1.5:
                continue
            deep_count += 1
            row = np.flatnonzero(pairs.robot == i)
            assert len(row) == 1 and pairs.inside[i]
            if abs(pairs.distance[row[0]] - near.distance) > TOL:
                bad.append((tuple(q), near.distance, float(pairs.distance[row[0]])))
    assert deep_count >= 100
    return bad


def test_deep_inside_big_random_polygons():
    bad = deep_inside_mismatches(range(5))
    assert not bad, f"{len(bad)} deep points wrong, e.g. {bad[:3]}"


@pytest.mark.parametrize("kind", KINDS)
def test_translate_moves_one_obstacle(kind):
    rng = np.random.default_rng(KINDS.index(kind) + 40)
    obstacles = [ref.random_obstacle(rng, kind, (0.0, 0.0), "a"), ref.random_obstacle(rng, "rect", (8.0, 0.0), "b")]
    world = World(walls=False)
    g = build_geometry(obstacles, world, 1.0)
    dx, dy = 2.5, -1.25
    g.translate(0, dx, dy)
    refs = ref.ref_obstacles(obstacles, world, 1.0)
    moved = refs[0]
    if moved.kind in ("point", "circle"):
        moved.center = (moved.center[0] + dx, moved.center[1] + dy)
    else:
        moved.geom = affinity.translate(moved.geom, dx, dy)
    pos = sample_points(rng, obstacles, refs, 150)
    checked = check_pairs_against_reference(pos, refs, ObstacleIndex(g, 2.0).pairs(pos), 2.0)
    assert checked > 30
    box = g.bounds()[0]
    if moved.kind == "circle":
        c, r = moved.center, moved.radius
        assert box == pytest.approx([c[0] - r, c[1] - r, c[0] + r, c[1] + r], abs=1e-12)
    elif moved.kind == "region":
        assert box == pytest.approx(moved.geom.bounds, abs=1e-12)


# --- the column-at-a-time row helpers of the hot paths: bit for bit the broadcast forms they replace ---------
_rows = st.integers(0, 40).flatmap(lambda p: st.tuples(
    arrays(np.float64, (p, 2), elements=st.floats(-1e6, 1e6) | st.sampled_from([0.0, -0.0, 1e-13, np.nan])),
    arrays(np.float64, (p,), elements=st.floats(-1e6, 1e6) | st.sampled_from([0.0, -0.0, 1e-12, 1e-13, np.nan]))))


@settings(max_examples=300, deadline=None, database=None)
@given(_rows)
def test_scale_rows_is_the_broadcast_product(rows):
    v, s = rows
    np.testing.assert_array_equal(scale_rows(s, v), s[:, None] * v)


@settings(max_examples=300, deadline=None, database=None)
@given(_rows)
def test_unit_rows_is_the_guarded_division(rows):
    v, size = rows
    with np.errstate(all="ignore"):
        expected = np.divide(v, size[:, None], out=np.zeros_like(v), where=size[:, None] > TINY)
        np.testing.assert_array_equal(unit_rows(v, size), expected)
