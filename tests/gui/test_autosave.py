"""Nothing is ever lost: autosave while modified, an offer to restore after a crash or a kill, no file after a
clean close or a save."""

import json
import os
import signal
import subprocess
import sys
import textwrap
from argparse import Namespace
from pathlib import Path

import pytest
from PySide6.QtWidgets import QApplication

from robpath.gui import autosave
from robpath.gui.main_window import MainWindow
from robpath.io import load_scenario, save_scenario
from robpath.model.entities import Target
from robpath.model.scenario import Scenario

WAIT_MS = 30_000


def draw_a_circle(ui):
    ui.trigger("drawCircleAction")
    ui.drag((10.0, 10.0), (12.0, 10.0))
    ui.trigger("selectModeAction")


def test_an_edit_is_autosaved_when_the_timer_fires_and_a_save_removes_it(window, ui, tmp_path):
    saver = window.autosave
    assert saver.timer.interval() == 60_000 and not saver.timer.isActive()
    draw_a_circle(ui)
    assert window.document.dirty and saver.timer.isActive()
    saver.timer.timeout.emit()
    assert saver.path.is_file() and saver.path.parent == autosave.recovery_dir()
    assert str(saver.path).startswith(os.environ["XDG_DATA_HOME"])      # the test's folder, not the user's
    assert load_scenario(saver.path) == window.document.scenario
    assert json.loads(saver.meta.read_text())["document"] is None
    assert window.save_as(tmp_path / "saved.yaml")
    assert not saver.path.exists() and not saver.meta.exists() and not saver.timer.isActive()


def test_a_tiny_interval_autosaves_by_itself(window, ui, qtbot):
    window.autosave.timer.setInterval(5)
    draw_a_circle(ui)
    with qtbot.waitSignal(window.autosave.saved, timeout=WAIT_MS) as blocker:
        pass
    assert Path(blocker.args[0]) == window.autosave.path
    assert load_scenario(window.autosave.path) == window.document.scenario


def test_undo_to_the_saved_state_and_a_clean_close_remove_the_recovery(window, ui, dialog_log):
    saver = window.autosave
    draw_a_circle(ui)
    saver.timer.timeout.emit()
    assert saver.path.is_file()
    ui.trigger("undoAction")
    assert not window.document.dirty and not saver.path.exists()
    ui.trigger("redoAction")
    saver.timer.timeout.emit()
    assert saver.path.is_file()
    dialog_log.unsaved_answer = "discard"
    assert window.close()
    assert not saver.path.exists() and not saver.meta.exists()


def test_a_recovery_of_a_running_window_is_not_offered(window, ui):
    draw_a_circle(ui)
    window.autosave.timer.timeout.emit()
    assert autosave.pending_recoveries() == []          # this process runs: the window is open


CHILD = textwrap.dedent("""
    import sys
    from PySide6.QtWidgets import QApplication
    from robpath.gui import autosave
    from robpath.gui.main_window import MainWindow
    from robpath.io import load_scenario

    app = QApplication([])
    autosave.AUTOSAVE_MS = 20
    window = MainWindow(load_scenario(sys.argv[1]), sys.argv[1])
    window.show()
    window.autosave.saved.connect(lambda path: (print("autosaved", path, flush=True), window.autosave.timer.stop()))
    scenario = window.document.scenario
    window.document.push(scenario.with_(name="work of the killed window"), "Rename")
    app.exec()
""")


def test_after_a_kill_the_next_start_offers_the_autosaved_work(qtbot, tmp_path, dialog_log, monkeypatch):
    original = tmp_path / "yard.yaml"
    save_scenario(Scenario(name="yard", targets=(Target(id="t1", position=(5.0, 5.0)),)), original)
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(original)], stdout=subprocess.PIPE, text=True,
                             env=env)
    try:
        line = child.stdout.readline()           # waits for the child's first autosave
        assert line.startswith("autosaved "), line
    finally:
        child.send_signal(signal.SIGKILL)
        child.wait(timeout=60)
        child.stdout.close()
    assert child.returncode == -signal.SIGKILL
    [pending] = autosave.pending_recoveries()
    assert pending.document == str(original.resolve()) and pending.name.startswith("work of the killed window")

    # the next start: run_gui shows the window and asks; "restore" brings the work back, unsaved
    monkeypatch.setattr(QApplication, "exec", lambda self: 0)
    dialog_log.recovery_answer = "restore"
    from robpath.gui.app import run_gui

    assert run_gui(Namespace(scenario=str(original), run=False, steps=None, screenshot=None, record=None)) == 0
    [window] = [w for w in QApplication.topLevelWidgets() if isinstance(w, MainWindow) and w.isVisible()]
    qtbot.addWidget(window)
    assert dialog_log.recoveries == [pending]
    document = window.document
    assert document.scenario.name == "work of the killed window" and document.dirty
    assert document.path == original.resolve() or document.path.resolve() == original.resolve()
    assert not pending.scenario.exists() and autosave.pending_recoveries() == []
    window.undo_stack.undo()                     # one undo step back to the file as saved
    assert document.scenario == load_scenario(original) and not document.dirty
    window.close()


def left_behind(folder: Path, name: str, document=None, text=None) -> Path:
    """A recovery as a killed process (a pid that no longer runs) leaves it."""
    folder.mkdir(parents=True, exist_ok=True)
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    stem = folder / f"{int(dead.stdout)}-1"
    scenario_path = stem.with_suffix(".yaml")
    if text is None:
        save_scenario(Scenario(name=name), scenario_path)
    else:
        scenario_path.write_text(text)
    stem.with_suffix(".json").write_text(json.dumps({"pid": int(dead.stdout), "document": document, "name": name,
                                                     "saved": 1.0}))
    return scenario_path


@pytest.mark.parametrize("answer", ["discard", "later"])
def test_discard_deletes_the_recovery_and_not_now_keeps_it(window, dialog_log, private_recovery_folder, answer):
    left = left_behind(private_recovery_folder, "lost work")
    dialog_log.recovery_answer = answer
    assert not autosave.offer_recovery(window)
    assert [r.name for r in dialog_log.recoveries] == ["lost work"]
    assert left.exists() == (answer == "later")
    assert window.document.scenario == Scenario() and not window.document.dirty


def test_an_untitled_recovery_comes_back_untitled_and_unsaved(window, dialog_log, private_recovery_folder):
    left_behind(private_recovery_folder, "never saved")
    dialog_log.recovery_answer = "restore"
    assert autosave.offer_recovery(window)
    assert window.document.path is None and window.document.dirty
    assert window.document.scenario.name == "never saved"


def test_an_unreadable_recovery_is_reported_and_kept(window, dialog_log, private_recovery_folder):
    left = left_behind(private_recovery_folder, "broken", text="version: 1\nworld: {width: north, height: 3}\n")
    dialog_log.recovery_answer = "restore"
    assert not autosave.offer_recovery(window)
    assert left.exists() and len(dialog_log.errors) == 1 and "world.width" in dialog_log.errors[0]
    assert window.document.scenario == Scenario()

