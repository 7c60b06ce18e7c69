"""``robpath field``: the total potential one robot sees, drawn as the paper draws it (its Figs. 2–4).

Every figure has two panels, the classic repulsion on the left and the modified one on the right, computed by
``robpath.engine.fieldmap`` from the engine's own kernels, so the plots show the field the robots descend:

- ``line``: U along the horizontal line through the target (Fig. 2), with the minima along that line marked and
  labelled by their offset from the target, and whether each is also a minimum in 2-D;
- ``contour``: filled contours with the obstacles, the target, the robot's start and the grid's local minima
  (Fig. 3a);
- ``surface``: a 3-D surface (Figs. 3b and 4).

U is capped (shown in the colour bar and axis labels) so that the obstacles' spikes do not flatten the rest.
Obstacles are drawn where the file puts them (moving obstacles at their start). Drawing uses
``matplotlib.figure.Figure`` with the Agg canvas only; no pyplot, no global backend, no Qt.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle
from matplotlib.patches import Polygon as PolygonPatch

from robpath.engine import fieldmap, fields
from robpath.errors import RobpathError
from robpath.model.scenario import Scenario

PLOT_KINDS = ("contour", "surface", "line")
PLOT_SUFFIXES = (".png", ".svg", ".pdf")
REPULSIONS = ("classic", "modified")

CONTOUR_RESOLUTION = 321     # grid samples per axis for contours: ~1.5 cm in the 5 m views of the paper's scenes
SURFACE_RESOLUTION = 121     # fewer for 3-D: every cell is a polygon that Agg must sort and fill
LINE_SAMPLES = 3001          # samples along the line plot
CAP_PERCENTILE = 90          # U is capped at this percentile of its values in the view (spikes are few cells)
SURFACE_CAP_PERCENTILE = 90
SURFACE_ELEVATION = 45       # [deg] camera height, high enough to see into the basins
SURFACE_AZIMUTH = -70        # [deg]
CONTOUR_LEVELS = 24          # filled levels, spaced quadratically so that the low basins get most of them
VIEW_MARGIN = 1.0            # the default view reaches this many ρ0/2 beyond the farthest thing it must show
DPI = 130
FIGSIZE = {"contour": (12.0, 5.4), "surface": (12.5, 5.6), "line": (12.0, 4.8)}
CMAP = "viridis"
TITLES = {
    "classic": "classic: $U_{rep}=\\frac{1}{2}\\alpha\\,(1/\\rho-1/\\rho_0)^2$",
    "modified": "modified: $U_{rep}=\\frac{1}{2}\\alpha\\,(1/\\rho-1/\\rho_0)^2\\,(\\rho_g/L_g)^{n}$, n = {n:g}",
}


def plot_field(scenario: Scenario, out_path, kind: str = "contour", robot_id: str | None = None, *,
               bounds=None) -> Path:
    """Draw the total potential robot ``robot_id`` sees, classic and modified side by side, into ``out_path``.

    scenario : the scenario; out_path : a file name ending in .png, .svg or .pdf (the format follows the suffix);
    kind : "contour" | "surface" | "line"; robot_id : whose field (its target and radius), default the first
    robot, or the first target with a mass point when there are no robots; bounds : (xmin, ymin, xmax, ymax)
    [m] of the view, default a square around the target that holds the obstacles and the robot's start.
    Returns the path written. Raises RobpathError for an unknown suffix, kind or robot id, a scenario without
    targets, or a file that cannot be written.
    """
    out = Path(out_path)
    suffix = out.suffix.lower()
    if suffix not in PLOT_SUFFIXES:
        raise RobpathError(f"--out: expected a file name ending in {', '.join(PLOT_SUFFIXES)}, got {str(out)!r}")
    if kind not in PLOT_KINDS:
        raise RobpathError(f"--kind: expected one of {', '.join(PLOT_KINDS)}, got {kind!r}")
    view = fieldmap.viewpoint(scenario, robot_id)
    box = default_bounds(scenario, view) if bounds is None else tuple(float(b) for b in bounds)

    fig = Figure(figsize=FIGSIZE[kind], dpi=DPI)      # a fixed layout: constrained layout doubles the drawing time
    FigureCanvasAgg(fig)
    draw = {"contour": _draw_contour, "surface": _draw_surface, "line": _draw_line}[kind]
    draw(fig, scenario, view, box)
    who = f"robot {view.robot_id} (radius {view.radius:g} m)" if view.robot_id else "a mass point"
    name = scenario.name or "scenario"
    fig.suptitle(f"{name}: total potential U seen by {who} heading for target {view.target_id} "
                 f"(δ = {scenario.field.delta:g}, α = {scenario.field.alpha:g}, ρ0 = {scenario.field.rho0:g} m)",
                 fontsize=11)
    try:
        fig.savefig(out, format=suffix[1:], dpi=DPI)
    except OSError as err:
        raise RobpathError(f"--out: cannot write {str(out)!r}: {err.strerror or err}") from None
    return out


def default_bounds(scenario: Scenario, view: fieldmap.Viewpoint) -> tuple[float, float, float, float]:
    """A square view centred on the target [m]: it reaches the robot's start and every obstacle (plus a margin
    of ρ0/2), is at least 2·ρ0 wide, and is clipped to the world."""
    from robpath.model.shapes import bounding_box

    tx, ty = view.target_xy
    corners = [np.asarray(bounding_box(o), float).reshape(2, 2) for o in scenario.obstacles]
    if view.start_xy is not None:
        corners.append(np.asarray([view.start_xy]))
    reach = max((float(np.max(np.abs(c - (tx, ty)))) for c in corners), default=0.0)
    half = max(reach + VIEW_MARGIN * scenario.field.rho0 / 2, scenario.field.rho0)
    w, h = scenario.world.width, scenario.world.height
    x0, x1 = max(0.0, tx - half), min(w, tx + half)
    y0, y1 = max(0.0, ty - half), min(h, ty + half)
    return (x0, y0, x1, y1)


def cmd_field(args) -> int:
    """``robpath field SCENARIO --out FILE [--kind contour|surface|line] [--robot ID]``.

    args : an argparse namespace with ``scenario``, ``out``, ``kind`` (None means contour) and ``robot``.
    Returns 0; bad input raises RobpathError (the CLI turns it into exit code 2).
    """
    from robpath.engine.techniques import technique_names
    from robpath.io import load_scenario

    scenario = load_scenario(args.scenario, known_techniques=technique_names())
    plot_field(scenario, args.out, kind=args.kind or "contour", robot_id=args.robot)
    return 0


# ---------------------------------------------------------------------------------------------- panels
def _panel_title(repulsion: str, scenario: Scenario) -> str:
    return TITLES[repulsion].replace("{n:g}", f"{scenario.field.n:g}")


def _cap(values: np.ndarray, percentile: float = CAP_PERCENTILE) -> float:
    """The display cap: the given percentile of the finite values (at least a tiny positive number)."""
    finite = values[np.isfinite(values)]
    if len(finite) == 0:
        return 1.0
    return max(float(np.percentile(finite, percentile)), 1e-9)


def _draw_contour(fig: Figure, scenario: Scenario, view: fieldmap.Viewpoint, box) -> None:
    grids = {rep: fieldmap.potential_grid(scenario, rep, CONTOUR_RESOLUTION, box, view.radius, view.target_xy)
             for rep in REPULSIONS}
    cap = max(_cap(grids[rep][2]) for rep in REPULSIONS)
    levels = cap * np.linspace(0.0, 1.0, CONTOUR_LEVELS + 1) ** 2
    axes = fig.subplots(1, 2, sharex=True, sharey=True)
    filled = None
    for ax, rep in zip(axes, REPULSIONS):
        X, Y, U = grids[rep]
        shown = np.ma.masked_invalid(np.minimum(U, cap))
        filled = ax.contourf(X, Y, shown, levels=levels, cmap=CMAP, extend="neither")
        ax.contour(X, Y, shown, levels=levels[1::2], colors="k", linewidths=0.35, alpha=0.6)
        _draw_scene(ax, scenario, view, box)
        minima = _minima(scenario, rep, view, X, Y, U)
        if len(minima):
            ax.plot(minima[:, 0], minima[:, 1], "o", ms=7, mfc="red", mec="white", mew=1.2,
                    label=f"local minimum other than the target ({len(minima)})", zorder=6)
            for x, y in minima:
                ax.annotate(f"q − q_g = ({x - view.target_xy[0]:.3f}, {y - view.target_xy[1]:.3f})", (x, y),
                            textcoords="offset points", xytext=(8, -4), fontsize=8, color="white", zorder=7,
                            bbox=dict(boxstyle="round,pad=0.2", fc="darkred", ec="none", alpha=0.85))
        ax.set_title(_panel_title(rep, scenario), fontsize=10)
        ax.set_xlabel("x [m]")
        ax.set_aspect("equal")
        ax.set_xlim(box[0], box[2])
        ax.set_ylim(box[1], box[3])
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8, frameon=False)
    axes[0].set_ylabel("y [m]")
    fig.subplots_adjust(left=0.05, right=0.89, bottom=0.2, top=0.88, wspace=0.12)
    bar = fig.colorbar(filled, cax=fig.add_axes((0.91, 0.2, 0.013, 0.68)))
    bar.set_ticks(levels[::4])
    bar.set_ticklabels([f"{v:.2g}" for v in levels[::4]])
    bar.set_label(f"U (capped at {cap:.3g})")


def _minima(scenario: Scenario, repulsion: str, view: fieldmap.Viewpoint, X, Y, U) -> np.ndarray:
    """The local minima of U in the view other than the target, polished to full precision: (K, 2) [m]."""
    found = fieldmap.grid_local_minima(X, Y, U)
    if len(found) == 0:
        return found
    found = fieldmap.refine_minima(found, scenario, repulsion, view.radius, view.target_xy)
    cell = float(np.max(np.diff(X[0])))
    far = np.hypot(*(found - np.asarray(view.target_xy)).T) > 2.0 * cell
    found = found[far]
    keep = []          # neighbouring grid minima of one basin polish to the same point
    for p in found:
        if all(np.hypot(*(p - q)) > cell for q in keep):
            keep.append(p)
    return np.asarray(keep).reshape(-1, 2)


def _draw_scene(ax, scenario: Scenario, view: fieldmap.Viewpoint, box) -> None:
    """Obstacles (grey, points as black crosses), the world's walls, the target and the robot's start."""
    from robpath.model.shapes import obstacle_region

    points = []
    for obstacle in scenario.obstacles:
        outline = obstacle.outline()
        if outline.shape == "marker":
            points.append(outline.center)
            continue
        if outline.shape == "circle":
            ax.add_patch(Circle(outline.center, outline.radius, fc="0.45", ec="k", lw=0.8, zorder=4))
            continue
        region = obstacle_region(obstacle)
        for poly in getattr(region, "geoms", [region]):
            ax.add_patch(PolygonPatch(np.asarray(poly.exterior.coords), closed=True, fc="0.45", ec="k", lw=0.8,
                                      zorder=4))
    if points:
        p = np.asarray(points, float)
        ax.plot(p[:, 0], p[:, 1], "x", color="k", ms=9, mew=2.2, label="point obstacle", zorder=5)
    if scenario.world.walls:
        ax.add_patch(Rectangle((0, 0), scenario.world.width, scenario.world.height, fill=False, ec="k", lw=2.5,
                               zorder=4))
    tx, ty = view.target_xy
    ax.plot([tx], [ty], "*", ms=15, mfc="gold", mec="k", label=f"target {view.target_id}", zorder=6)
    if view.start_xy is not None:
        ax.plot([view.start_xy[0]], [view.start_xy[1]], "^", ms=8, mfc="white", mec="k",
                label=f"start of {view.robot_id}", zorder=6)


def _draw_surface(fig: Figure, scenario: Scenario, view: fieldmap.Viewpoint, box) -> None:
    grids = {rep: fieldmap.potential_grid(scenario, rep, SURFACE_RESOLUTION, box, view.radius, view.target_xy)
             for rep in REPULSIONS}
    cap = max(_cap(grids[rep][2], SURFACE_CAP_PERCENTILE) for rep in REPULSIONS)
    surf = None
    tx, ty = view.target_xy
    for k, rep in enumerate(REPULSIONS):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d", computed_zorder=False)
        X, Y, U = grids[rep]
        # spikes (and obstacles) become plateaus at the cap; where the attraction alone exceeds the cap, the
        # surface is left out, so the bowl ends in a clean rim instead of a flat square frame
        rho_g = np.hypot(X - tx, Y - ty)
        beyond = fields.attractive_potential(rho_g, scenario.field.delta, scenario.field.m) >= cap
        shown = np.where(np.isnan(U), cap, np.minimum(U, cap))
        shown = np.where(beyond, np.nan, shown)
        surf = ax.plot_surface(X, Y, shown, cmap=CMAP, vmin=0.0, vmax=cap, rstride=1, cstride=1, linewidth=0,
                               antialiased=False, zorder=1)
        u_goal = float(fieldmap.total_potential(np.array([[tx, ty]]), scenario, rep, view.radius,
                                                view.target_xy)[0])
        ax.plot([tx], [ty], [min(u_goal, cap)], "*", ms=14, mfc="gold", mec="k", zorder=10,
                label=f"target {view.target_id}")
        minima = _minima(scenario, rep, view, *fieldmap.potential_grid(
            scenario, rep, CONTOUR_RESOLUTION, box, view.radius, view.target_xy))
        if len(minima):
            u_min = fieldmap.total_potential(minima, scenario, rep, view.radius, view.target_xy)
            ax.plot(minima[:, 0], minima[:, 1], np.minimum(u_min, cap), "o", ms=7, mfc="red", mec="white",
                    zorder=10, label="local minimum other than the target")
        ax.set_zlim(0.0, cap)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("U (capped)")
        ax.set_title(_panel_title(rep, scenario), fontsize=10)
        ax.view_init(elev=SURFACE_ELEVATION, azim=SURFACE_AZIMUTH)
        ax.legend(loc="upper left", fontsize=8)
    fig.subplots_adjust(left=0.02, right=0.9, bottom=0.04, top=0.88, wspace=0.08)
    bar_ax = fig.add_axes((0.92, 0.15, 0.015, 0.65))
    bar = fig.colorbar(surf, cax=bar_ax)
    bar.set_label(f"U (capped at {cap:.3g}: obstacles' spikes are cut flat)")


def _draw_line(fig: Figure, scenario: Scenario, view: fieldmap.Viewpoint, box) -> None:
    tx, ty = view.target_xy
    span = (box[0] - tx, box[2] - tx)
    t = np.linspace(span[0], span[1], LINE_SAMPLES)
    pts = np.column_stack([tx + t, np.full_like(t, ty)])
    axes = fig.subplots(1, 2, sharey=True)
    curves, tops = {}, []
    for rep in REPULSIONS:
        u = fieldmap.total_potential(pts, scenario, rep, view.radius, view.target_xy)
        minima = fieldmap.minima_along_line(scenario, rep, span, direction=(1.0, 0.0), origin=view.target_xy,
                                            robot_radius=view.radius, target_xy=view.target_xy)
        curves[rep] = (u, minima)
        ends = u[np.isfinite(u)][[0, -1]] if np.isfinite(u).any() else np.array([1.0])
        tops.append(max(float(ends.max()), 3.0 * max((m.potential for m in minima), default=0.0)))
    top = 1.15 * max(tops)
    on_line = _obstacles_on_line(scenario, ty, view.radius)
    for ax, rep in zip(axes, REPULSIONS):
        u, minima = curves[rep]
        ax.plot(t, np.where(np.isfinite(u), u, np.nan), color="C0", lw=1.6, label="U along y = target y")
        for k, x in enumerate(on_line):
            ax.axvline(x - tx, color="0.3", ls="--", lw=1.0, label="obstacle on the line" if k == 0 else None)
        ax.plot([0.0], [0.0], "*", ms=14, mfc="gold", mec="k", label=f"target {view.target_id}", zorder=6,
                clip_on=False)
        scale = max(top, 1e-9)
        for k, m in enumerate(minima):
            if abs(m.t) < 1e-6:
                continue
            normal = abs(m.gradient[1])
            flat = normal <= 1e-6 * scale
            style = dict(ms=8, mfc="red" if flat else "white", mec="red", mew=1.5, zorder=7)
            label = ("minimum in 2-D too" if flat else "minimum along the line only (∂U/∂y ≠ 0)")
            ax.plot([m.t], [m.potential], "o", label=label, **style)
            ax.annotate(f"x − x_g = {m.t:.4f}\n∂U/∂y = {m.gradient[1]:.3g}", (m.t, m.potential),
                        textcoords="offset points", xytext=(0, -10), ha="center", va="top", fontsize=8,
                        color="darkred")
        ax.set_ylim(0.0, top)
        ax.set_xlim(span)
        ax.set_xlabel("x − x_target [m]   (along y = y_target)")
        ax.set_title(_panel_title(rep, scenario), fontsize=10)
        ax.grid(True, alpha=0.3)
        handles, labels = ax.get_legend_handles_labels()
        unique = dict(zip(labels, handles))
        ax.legend(unique.values(), unique.keys(), loc="upper center", fontsize=8, framealpha=0.85)
    axes[0].set_ylabel(f"U (spikes cut at {top:.3g})")
    fig.subplots_adjust(left=0.06, right=0.985, bottom=0.12, top=0.86, wspace=0.06)


def _obstacles_on_line(scenario: Scenario, y: float, radius: float) -> list[float]:
    """x of every point obstacle on the line y (within the robot radius), and of the centres of other obstacles
    that the line crosses [m]."""
    from shapely.geometry import LineString

    from robpath.model.shapes import obstacle_region

    xs = []
    w = scenario.world.width
    for obstacle in scenario.obstacles:
        outline = obstacle.outline()
        if outline.shape == "marker":
            if abs(outline.center[1] - y) <= max(radius, 1e-9):
                xs.append(float(outline.center[0]))
            continue
        region = obstacle_region(obstacle)
        hit = region.intersection(LineString([(-10 * w - 1, y), (10 * w + 1, y)]))
        if not hit.is_empty:
            xs.append(float(hit.centroid.x))
    return sorted(xs)
