"""Random input for the main window, many actions over many seeds; prints what went wrong, grouped.

    QT_QPA_PLATFORM=offscreen python benchmarks/fuzz_gui.py [--seeds 10] [--actions 3000] [--first-seed 0]

Each seed opens a fresh window on the bundled default scenario and does ``--actions`` random actions (see
``robpath.gui.fuzz``), saving the document and loading it back every ``--check-every`` actions. Exit code 1 when
anything was found. The suite's ``tests/gui/test_fuzz.py`` runs the same with a few hundred actions a seed.
"""

from __future__ import annotations

import argparse
import collections
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from PySide6.QtCore import QSettings  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--actions", type=int, default=3000)
    parser.add_argument("--check-every", type=int, default=100)
    parser.add_argument("--verbose", action="store_true", help="print every finding's traceback")
    parser.add_argument("--all", action="store_true",
                        help="also report the findings of defects fixed elsewhere (robpath.gui.fuzz.known_elsewhere)")
    parser.add_argument("--trace", default=None, metavar="FILE", help="write every action to FILE as it is done")
    args = parser.parse_args(argv)
    app = QApplication.instance() or QApplication([])
    from robpath.gui import autosave
    from robpath.gui.app import default_scenario_path
    from robpath.gui.fuzz import Fuzzer, known_elsewhere
    from robpath.gui.main_window import MainWindow
    from robpath.io import load_scenario

    tmp = Path(tempfile.mkdtemp(prefix="robpath-fuzz-"))
    os.environ["XDG_DATA_HOME"] = str(tmp / "xdg")          # autosaves of the fuzzed windows stay here
    autosave.RecoveryDialog.ask = classmethod(lambda cls, parent, recovery: cls.LATER)
    findings, total, began = [], 0, time.perf_counter()
    trace = open(args.trace, "w", encoding="utf-8") if args.trace else None
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        settings = QSettings(str(tmp / f"settings-{seed}.ini"), QSettings.Format.IniFormat)
        window = MainWindow(load_scenario(default_scenario_path()), settings=settings)
        window.resize(1100, 760)
        window.show()
        window.view.fit_world()
        ignore = None if args.all else known_elsewhere(window)
        fuzzer = Fuzzer(window, seed, tmp / f"seed-{seed}", ignore=ignore, trace=trace)
        t0 = time.perf_counter()
        found = fuzzer.run(args.actions, args.check_every)
        total += fuzzer.stats.actions
        print(f"seed {seed}: {fuzzer.stats.actions} actions, {fuzzer.stats.dialogs_answered} dialogs answered, "
              f"{fuzzer.stats.round_trips} save/load checks, {len(found)} findings "
              f"({len(fuzzer.ignored)} of defects fixed elsewhere set aside), "
              f"{time.perf_counter() - t0:.0f} s", flush=True)
        findings += [(seed, f) for f in found]
        window.simulation.pause()
        window.live_actions.stop_recording()
        window.document.undo_stack.setClean()
        window.close()
        window.deleteLater()
        app.processEvents()
    groups = collections.defaultdict(list)
    for seed, f in findings:
        groups[f.key()].append((seed, f))
    print(f"\n{total} actions over {args.seeds} seeds in {time.perf_counter() - began:.0f} s: "
          f"{len(findings)} findings of {len(groups)} kinds")
    for key, items in sorted(groups.items(), key=lambda kv: -len(kv[1])):
        seed, first = items[0]
        print(f"\n{len(items)}× {key}\n   first: seed {seed}, {first.action}")
        if args.verbose or first.detail:
            print("   " + (first.detail if args.verbose else first.detail.strip().splitlines()[-3]).strip())
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
