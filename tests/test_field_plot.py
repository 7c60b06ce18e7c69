"""``robpath field`` plots: every kind writes a real image of the right size; bad input is a RobpathError."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

from robpath.errors import RobpathError
from robpath.io import load_scenario
from robpath.model import (
    CircleObstacle,
    FieldParams,
    PointObstacle,
    RectObstacle,
    RobotSpec,
    Scenario,
    Target,
    UObstacle,
    World,
)
from robpath.plots import field_plot, plot_field

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"


@pytest.fixture(scope="module")
def fig1() -> Scenario:
    return load_scenario(SCENARIOS / "fig1_classic_trap.yaml")


def mixed_scene() -> Scenario:
    return Scenario(
        world=World(12.0, 10.0, walls=True), field=FieldParams(rho0=1.5), name="mixed",
        obstacles=(RectObstacle(id="box", center=(3.0, 5.0), size=(2.0, 1.0), angle=30.0),
                   UObstacle(id="cup", center=(8.0, 3.0), size=(3.0, 2.5), thickness=0.4),
                   CircleObstacle(id="disc", center=(8.5, 7.5), radius=0.8),
                   PointObstacle(id="post", position=(4.5, 5.0))),
        robots=(RobotSpec("a", (1.0, 1.0), radius=0.2), RobotSpec("b", (11.0, 9.0), radius=0.3)),
        targets=(Target("t", (6.0, 5.0), 0.2),))


def assert_real_png(path: Path, kind: str) -> None:
    assert path.stat().st_size > 10_000
    pixels = imread(path)
    w, h = field_plot.FIGSIZE[kind]
    assert pixels.shape[:2] == (round(h * field_plot.DPI), round(w * field_plot.DPI))
    rgb = pixels[..., :3]
    assert rgb.std() > 0.05                                   # not a blank canvas
    assert len(np.unique(rgb.reshape(-1, 3), axis=0)) > 200   # a colour map, not a few flat colours


@pytest.mark.parametrize("kind", field_plot.PLOT_KINDS)
def test_each_kind_writes_a_real_png(fig1, tmp_path, kind):
    out = plot_field(fig1, tmp_path / f"fig1_{kind}.png", kind=kind)
    assert out == tmp_path / f"fig1_{kind}.png"
    assert_real_png(out, kind)


@pytest.mark.parametrize("kind", ["contour", "line"])
def test_svg_with_polygons_walls_and_a_chosen_robot(tmp_path, kind):
    out = plot_field(mixed_scene(), tmp_path / "mixed.svg", kind=kind, robot_id="b")
    text = out.read_text(encoding="utf-8")
    assert text.lstrip().startswith("<?xml") and "<svg" in text
    assert len(text) > 20_000


def test_pdf_by_suffix(fig1, tmp_path):
    out = plot_field(fig1, tmp_path / "fig1.PDF", kind="line")
    assert out.read_bytes()[:5] == b"%PDF-"


@pytest.mark.parametrize("name", ["fig1.jpg", "fig1", "fig1.png.txt"])
def test_unknown_suffix_is_refused(fig1, tmp_path, name):
    with pytest.raises(RobpathError, match=r"\.png, \.svg, \.pdf"):
        plot_field(fig1, tmp_path / name)
    assert not (tmp_path / name).exists()


def test_unknown_robot_and_kind_are_refused(fig1, tmp_path):
    with pytest.raises(RobpathError, match="r1.*'r7'"):
        plot_field(fig1, tmp_path / "x.png", robot_id="r7")
    with pytest.raises(RobpathError, match="contour, surface, line"):
        plot_field(fig1, tmp_path / "x.png", kind="quiver")
    assert not (tmp_path / "x.png").exists()


def test_unwritable_output_is_a_robpath_error(fig1, tmp_path):
    with pytest.raises(RobpathError, match="cannot write"):
        plot_field(fig1, tmp_path / "missing-folder" / "x.png", kind="line")


def test_cmd_field_loads_the_file_and_returns_0(tmp_path):
    out = tmp_path / "cli.png"
    args = argparse.Namespace(scenario=str(SCENARIOS / "fig1_classic_trap.yaml"), out=str(out), kind=None,
                              robot="r1")
    assert field_plot.cmd_field(args) == 0
    assert_real_png(out, "contour")


@pytest.mark.parametrize("name", ["fig3_three_obstacles.yaml", "fig4_four_obstacles.yaml"])
def test_fig3_and_fig4_scenarios_load_and_use_the_modified_technique(name):
    from robpath.engine import fieldmap

    scene = load_scenario(SCENARIOS / name)
    assert scene.technique == "modified"
    assert scene.version == 1
    view = fieldmap.viewpoint(scene)
    box = field_plot.default_bounds(scene, view)
    X, Y, U = fieldmap.potential_grid(scene, "modified", 201, box)
    minima = fieldmap.grid_local_minima(X, Y, U)
    assert np.all(np.hypot(*(minima - view.target_xy).T) < 2 * (X[0, 1] - X[0, 0]))
    X, Y, U = fieldmap.potential_grid(scene, "classic", 201, box)
    assert len(fieldmap.grid_local_minima(X, Y, U)) >= 3
