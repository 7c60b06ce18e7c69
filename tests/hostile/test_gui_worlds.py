"""Start in the window on a world a thousand kilometres wide, under a memory ceiling: the first steps come as
quickly as on a small world and the event loop never freezes (before: a 14.6 TiB trail image)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from cases import world
from ceiling import run_limited

HERE = Path(__file__).resolve().parent
FAR = ("obstacles:\n  - {id: far, type: circle, center: [999990, 999990], radius: 1.0}\n"
       "  - {id: mover, type: circle, center: [20.0, 20.0], radius: 1.0, motion: {velocity: [0.5, 0.0]}}\n")


@pytest.mark.parametrize("width", [40, 1_000_000])
def test_start_on_a_huge_world_does_not_freeze(tmp_path, width):
    path = tmp_path / "s.yaml"
    path.write_text(world(width, extra=FAR if width > 1000 else ""))
    outcome = run_limited([sys.executable, str(HERE / "gui_start.py"), str(path)], ceiling_mb=2500, timeout=120)
    assert outcome.returncode == 0, outcome.stderr[-3000:]
    report = json.loads(outcome.stdout.strip().splitlines()[-1])
    assert report["steps"] >= 10 and report["longest_turn"] < 2.0 and report["peak_mb"] < 600, report
