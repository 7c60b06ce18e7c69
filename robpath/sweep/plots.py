"""A sweep's figures: success rate against each varied key per technique, and the distributions of arrival time
and path length per technique. ``matplotlib.figure.Figure`` with the Agg canvas only (no pyplot, no Qt)."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from robpath.io.atomic import atomic_write
from robpath.sweep.summary import aggregate

DPI = 110


def _numeric(values: list) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)


def success_figure(rows: list[dict[str, Any]], key: str) -> Figure:
    """Success rate (with its 95 % interval) against the values of ``key``, one line per technique."""
    fig = Figure(figsize=(6.0, 4.0), dpi=DPI)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    values = list(dict.fromkeys(r[key] for r in rows))
    numeric = _numeric(values)
    for technique in dict.fromkeys(r["technique"] for r in rows):
        groups = aggregate([r for r in rows if r["technique"] == technique], (key,))
        x = [g[key] if numeric else values.index(g[key]) for g in groups]
        rate = np.array([g["success_rate"] for g in groups])
        err = np.array([[g["success_rate"] - g["success_low"] for g in groups],
                        [g["success_high"] - g["success_rate"] for g in groups]])
        ax.errorbar(x, rate, yerr=err, marker="o", capsize=3, label=technique)
    if not numeric:
        ax.set_xticks(range(len(values)), [str(v) for v in values])
    ax.set_xlabel(key)
    ax.set_ylabel("success rate (every robot arrived)")
    ax.set_ylim(-0.05, 1.05)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    return fig


def distributions_figure(rows: list[dict[str, Any]]) -> Figure:
    """Box plots of arrival time (successful runs) and path length (all runs), per technique."""
    fig = Figure(figsize=(9.0, 4.0), dpi=DPI)
    FigureCanvasAgg(fig)
    techniques = list(dict.fromkeys(r["technique"] for r in rows))
    for k, (column, label) in enumerate((("arrival_time", "arrival time [s] (successful runs)"),
                                         ("path_length.mean", "path length per robot [m]"))):
        ax = fig.add_subplot(1, 2, k + 1)
        data = [[r[column] for r in rows if r["technique"] == t and r[column] is not None] for t in techniques]
        shown = [(t, d) for t, d in zip(techniques, data) if d]
        if shown:
            ax.boxplot([d for _, d in shown], tick_labels=[t for t, _ in shown])
        else:
            ax.text(0.5, 0.5, "no run arrived", ha="center", va="center", transform=ax.transAxes)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    return fig


def write_plots(root: str | Path, rows: list[dict[str, Any]], varied: tuple[str, ...]) -> list[Path]:
    """plots/success_<key>.png for every varied key (by scenario when nothing is varied) and
    plots/distributions.png, each written atomically; returns the files."""
    folder = Path(root) / "plots"
    folder.mkdir(parents=True, exist_ok=True)
    figures = [(f"success_{re.sub(r'[^A-Za-z0-9_.-]', '_', key)}.png", success_figure(rows, key))
               for key in varied or ("scenario",)]
    figures.append(("distributions.png", distributions_figure(rows)))
    written = []
    for name, fig in figures:
        atomic_write(folder / name, lambda handle, fig=fig: fig.savefig(handle, format="png"), binary=True)
        written.append(folder / name)
    return written
