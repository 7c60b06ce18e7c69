"""The end of a run says so: the run pauses, the status bar says why, the summary panel equals ``robpath run``."""

import json
import re
from pathlib import Path

from PySide6.QtWidgets import QApplication, QDockWidget, QLabel

from robpath.cli import main as cli_main
from robpath.gui import dialogs

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
RUN_MS = 120_000
NOT_COMPARED = ("wall_time", "steps_per_second")     # how fast, not what happened


def cli_report(path, capsys) -> dict:
    capsys.readouterr()
    assert cli_main(["run", str(path), "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def without_timing(report: dict) -> dict:
    return {k: v for k, v in report.items() if k not in NOT_COMPARED}


def open_through_the_menu(window, ui, monkeypatch, path):
    monkeypatch.setattr(dialogs.FileDialogs, "open_path", classmethod(lambda cls, parent, start="": str(path)))
    ui.trigger("openAction")
    assert window.document.path == Path(path)


def run_to_the_end(window, ui, qtbot, faster: int):
    ctl = window.simulation
    for _ in range(faster):              # many steps per frame: the run must still stop at the same step
        ui.trigger("fasterAction")
    with qtbot.waitSignal(ctl.finished, timeout=RUN_MS):
        ui.trigger("startAction")
    assert not ctl.running
    return ctl


def test_every_robot_arrived_pauses_says_so_and_the_summary_equals_robpath_run(window, ui, qtbot, monkeypatch,
                                                                                capsys):
    path = SCENARIOS / "conflict_head_on.yaml"
    expected = cli_report(path, capsys)
    assert expected["all_arrived"] and expected["conflicts"]["negotiated"] >= 1
    open_through_the_menu(window, ui, monkeypatch, path)
    dock = window.findChild(QDockWidget, "runSummaryDock")
    assert dock is not None and not dock.isVisible()
    ctl = run_to_the_end(window, ui, qtbot, faster=5)          # 32 steps a frame: the run ends mid-frame
    assert expected["steps"] % 32
    assert ctl.sim.step_count == expected["steps"]
    assert window.statusBar().currentMessage() == f"Every robot arrived after {expected['steps']} steps " \
                                                   f"({ctl.sim.time:.1f} s)"
    assert dock.isVisible()
    assert without_timing(dock.report) == without_timing(expected)
    assert window.findChild(QLabel, "summary_arrivedLabel").text() == "2 of 2"
    # the last frame shows both parked (Task 1), the robot that arrived in the last step too
    assert window.scene.robots_item.colour_index.tolist() == [0, 0]
    k = expected["conflicts"]
    assert window.findChild(QLabel, "summary_conflictsLabel").text() == \
        f"{k['detected']} detected · {k['negotiated']} negotiated · {k['waits']} waits"
    assert window.findChild(QLabel, "summary_timeLabel").text() == \
        f"{expected['sim_time']:.2f} s ({expected['steps']} steps)"
    ui.trigger("startAgainAction")                   # a fresh run has no summary yet
    assert dock.report is None and window.findChild(QLabel, "summary_arrivedLabel").text() == "—"


def test_the_step_budget_ends_a_run_where_robpath_run_stops(window, ui, qtbot, monkeypatch, capsys, tmp_path):
    text = (SCENARIOS / "dead_ends.yaml").read_text()
    text, count = re.subn(r"max_steps: *\d+", "max_steps: 150", text)
    assert count == 1
    path = tmp_path / "dead_ends_short.yaml"
    path.write_text(text)
    expected = cli_report(path, capsys)
    assert expected["steps"] == 150 and not expected["all_arrived"]
    open_through_the_menu(window, ui, monkeypatch, path)
    ctl = run_to_the_end(window, ui, qtbot, faster=3)           # 8 steps a frame; 150 is no multiple of 8
    assert ctl.sim.step_count == 150
    assert window.statusBar().currentMessage().startswith("Step budget of 150 steps spent (7.5 s): ")
    dock = window.findChild(QDockWidget, "runSummaryDock")
    assert without_timing(dock.report) == without_timing(expected)
    assert window.findChild(QLabel, "summary_outcomeLabel").text() == "Step budget spent before every robot arrived"
    with qtbot.waitSignal(ctl.stepped, timeout=RUN_MS):        # Start goes on past the budget
        ui.trigger("startAction")
    qtbot.waitUntil(lambda: ctl.sim.step_count > 160, timeout=RUN_MS)
    assert ctl.running
    ui.trigger("pauseAction")


def test_the_summary_can_be_shown_and_hidden_from_the_view_menu(window, ui):
    dock = window.findChild(QDockWidget, "runSummaryDock")
    ui.trigger("showRunSummaryAction")
    assert dock.isVisible()
    ui.trigger("showRunSummaryAction")
    assert not dock.isVisible()


def test_the_canvas_keeps_its_width_when_the_summary_fills_in(window, ui, qtbot, monkeypatch):
    """The summary's long rows ("857 detected · 325 negotiated · 82 waits") widened the right dock area when a run
    ended, and the canvas shrank under the user's eyes: the panel now has room for them from the start."""
    window.resize(1280, 800)
    open_through_the_menu(window, ui, monkeypatch, SCENARIOS / "dead_ends.yaml")      # long rows: 857 detected · ...
    ui.trigger("showRunSummaryAction")
    qtbot.waitUntil(lambda: window.findChild(QDockWidget, "runSummaryDock").isVisible())
    QApplication.processEvents()
    canvas_width = window.view.width()
    dock = window.findChild(QDockWidget, "runSummaryDock")
    room = dock.minimumSizeHint().width()
    run_to_the_end(window, ui, qtbot, faster=7)
    qtbot.waitUntil(lambda: window.findChild(QLabel, "summary_arrivedLabel").text() == "15 of 15")
    QApplication.processEvents()
    assert window.view.width() == canvas_width
    assert dock.minimumSizeHint().width() <= room          # the filled rows ask for no more room than the dashes


def test_the_canvas_keeps_its_width_when_the_summary_shows_itself_at_the_end(window, ui, qtbot, monkeypatch):
    """The summary shows itself when a run ends. It was wider than the property panel, so the right dock area grew
    by about 90 px at that moment, and the canvas shrank and cut the world's left edge off (found in a real window
    at the end of the moving-obstacles hall). The area is as wide as the summary needs from the start."""
    window.resize(1280, 800)
    open_through_the_menu(window, ui, monkeypatch, SCENARIOS / "conflict_head_on.yaml")
    dock = window.findChild(QDockWidget, "runSummaryDock")
    assert not dock.isVisible()
    QApplication.processEvents()
    canvas_width = window.view.width()
    run_to_the_end(window, ui, qtbot, faster=4)
    qtbot.waitUntil(dock.isVisible)
    QApplication.processEvents()
    assert window.view.width() == canvas_width


def test_opening_another_scenario_or_a_new_one_forgets_the_last_run_s_numbers(window, ui, qtbot, monkeypatch):
    """The summary kept the circle's "Every robot arrived, 50 of 50" beside a freshly opened six-robot scenario
    that had not started: it forgot its numbers only when a simulation was built, not when one was dropped."""
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest

    open_through_the_menu(window, ui, monkeypatch, SCENARIOS / "conflict_head_on.yaml")
    run_to_the_end(window, ui, qtbot, faster=5)
    dock = window.findChild(QDockWidget, "runSummaryDock")
    arrived = window.findChild(QLabel, "summary_arrivedLabel")
    assert dock.report is not None and arrived.text() == "2 of 2"
    open_through_the_menu(window, ui, monkeypatch, SCENARIOS / "rooms.yaml")
    assert window.simulation.sim is None
    assert dock.report is None and arrived.text() == "—"
    assert not window.findChild(QDockWidget, "runSummaryDock").copy_button.isEnabled()
    run_to_the_end(window, ui, qtbot, faster=6)
    assert dock.report is not None
    window.activateWindow()
    QTest.keyClick(window.view, Qt.Key.Key_N, Qt.KeyboardModifier.ControlModifier)         # File ▸ New
    assert window.document.path is None and window.simulation.sim is None
    assert dock.report is None and arrived.text() == "—"


def test_the_summary_shows_a_micrometre_gap_and_a_small_overlap_as_they_are():
    """Seen in the window: robots settled at the contact floor (1 µm) read "robot 0.000 m", which looks like a
    contact, and an overlap of 0.4 mm would have read "-0.000 m"."""
    from robpath.gui.live.run_summary import _WIDEST, summary_rows

    report = dict(_WIDEST, min_clearance={"obstacle": -4e-4, "robot": 1e-6})
    assert summary_rows(report)["clearance"] == "obstacle -4.0e-04 m · robot 1.0e-06 m"
