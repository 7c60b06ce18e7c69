"""Numbers shared across the engine have one home: the progress window W and the zero length TINY."""

from __future__ import annotations

import ast
from pathlib import Path

from robpath.engine import conflicts, fields, geometry
from robpath.engine.conflicts import ConflictSettings
from robpath.engine.constants import PROGRESS_WINDOW

ENGINE = Path(conflicts.__file__).resolve().parent


def assigned_names(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return {target.id for node in tree.body if isinstance(node, ast.Assign)
            for target in node.targets if isinstance(target, ast.Name)}


def test_the_progress_window_is_one_number():
    assert PROGRESS_WINDOW == 60
    assert ConflictSettings().progress_window == PROGRESS_WINDOW
    for module in ("simulation.py", "conflicts.py", "techniques/escape.py"):
        assert "STUCK_WINDOW" not in assigned_names(ENGINE / module)
        assert "PROGRESS_WINDOW" in (ENGINE / module).read_text(encoding="utf-8")


def test_tiny_is_defined_once():
    assert fields.TINY is geometry.TINY
    holders = [p.relative_to(ENGINE) for p in ENGINE.rglob("*.py") if "TINY" in assigned_names(p)]
    assert holders == [Path("geometry.py")]
