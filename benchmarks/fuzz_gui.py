"""Random input for the main window, many actions over many seeds; prints what went wrong, grouped.

    QT_QPA_PLATFORM=offscreen python benchmarks/fuzz_gui.py [--seeds 10] [--actions 3000] [--first-seed 0]

Each seed runs in its own process (a crash is reported as a finding, with the last action done), opens a fresh
window on the bundled default scenario and does ``--actions`` random actions (see ``robpath.gui.fuzz``), saving the
document and loading it back every ``--check-every`` actions. Exit code 1 when anything was found. The suite's ``tests/gui/test_fuzz.py`` runs the same with a few hundred actions a seed.
"""

from __future__ import annotations

import argparse
import collections
import dataclasses
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from PySide6.QtCore import QSettings  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402

from robpath.gui.fuzz import Finding  # noqa: E402

MEMORY_LIMIT = 8 << 30        # [bytes] of address space for each seed's process: a runaway allocation fails there


def run_seed(seed: int, args, tmp: Path) -> dict:
    """One seed in this process: a fresh window, ``args.actions`` random actions; the findings and counts."""
    from robpath.gui.app import default_scenario_path
    from robpath.gui.fuzz import Fuzzer
    from robpath.gui.main_window import MainWindow
    from robpath.io import load_scenario

    app = QApplication.instance() or QApplication([])
    settings = QSettings(str(tmp / f"settings-{seed}.ini"), QSettings.Format.IniFormat)
    window = MainWindow(load_scenario(default_scenario_path()), settings=settings)
    window.resize(1100, 760)
    window.show()
    window.view.fit_world()
    trace = open(tmp / f"trace-{seed}.txt", "w", encoding="utf-8")
    fuzzer = Fuzzer(window, seed, tmp / f"seed-{seed}", trace=trace)
    t0 = time.perf_counter()
    found = fuzzer.run(args.actions, args.check_every)
    window.simulation.pause()
    window.live_actions.stop_recording()
    window.document.undo_stack.setClean()
    window.close()
    app.processEvents()
    return {"actions": fuzzer.stats.actions, "dialogs": fuzzer.stats.dialogs_answered,
            "round_trips": fuzzer.stats.round_trips,
            "seconds": time.perf_counter() - t0, "findings": [dataclasses.asdict(f) for f in found]}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--actions", type=int, default=3000)
    parser.add_argument("--check-every", type=int, default=100)
    parser.add_argument("--verbose", action="store_true", help="print every finding's traceback")
    parser.add_argument("--child", type=int, default=None, help=argparse.SUPPRESS)   # one seed, JSON to stdout
    parser.add_argument("--tmp", default=None, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child is not None:
        import resource

        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
        from robpath.gui import autosave

        autosave.RecoveryDialog.ask = classmethod(lambda cls, parent, recovery: cls.LATER)
        print("RESULT " + json.dumps(run_seed(args.child, args, Path(args.tmp))), flush=True)
        return 0

    tmp = Path(tempfile.mkdtemp(prefix="robpath-fuzz-"))
    env = dict(os.environ, XDG_DATA_HOME=str(tmp / "xdg"))     # autosaves of the fuzzed windows stay here
    findings, total, began = [], 0, time.perf_counter()
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        # each seed in its own process: a crash (PySide 6.12 turns an exception in an event handler into a
        # segmentation fault) or a runaway allocation ends that seed only, and is reported as a finding
        command = [sys.executable, "-X", "faulthandler", __file__, "--child", str(seed), "--tmp", str(tmp),
                   "--actions", str(args.actions), "--check-every", str(args.check_every)]
        child = subprocess.run(command, capture_output=True, text=True, env=env)
        lines = [line for line in child.stdout.splitlines() if line.startswith("RESULT ")]
        if lines:
            result = json.loads(lines[-1][len("RESULT "):])
        else:
            trace = (tmp / f"trace-{seed}.txt")
            done = trace.read_text(encoding="utf-8").splitlines() if trace.exists() else []
            last = done[-1] if done else "before the first action"
            python_frames = [line.strip() for line in child.stderr.splitlines() if line.strip().startswith("File ")]
            result = {"actions": len(done) + 1, "dialogs": 0, "round_trips": 0, "seconds": 0.0,
                      "findings": [{"kind": "crash", "action": f"after {last}",
                                    "text": f"the process ended with {child.returncode}",
                                    "detail": "\n".join(python_frames[:6])}]}
        found = [Finding(**f) for f in result["findings"]]
        total += result["actions"]
        print(f"seed {seed}: {result['actions']} actions, {result['dialogs']} dialogs answered, "
              f"{result['round_trips']} save/load checks, {len(found)} findings, {result['seconds']:.0f} s", flush=True)
        findings += [(seed, f) for f in found]
    groups = collections.defaultdict(list)
    for seed, f in findings:
        groups[f.key()].append((seed, f))
    print(f"\n{total} actions over {args.seeds} seeds in {time.perf_counter() - began:.0f} s: "
          f"{len(findings)} findings of {len(groups)} kinds")
    for key, items in sorted(groups.items(), key=lambda kv: -len(kv[1])):
        seed, first = items[0]
        print(f"\n{len(items)}× {key}\n   first: seed {seed}, {first.action}")
        if args.verbose or first.detail:
            lines = first.detail.strip().splitlines()      # a crash: the innermost frame first
            print("   " + (first.detail if args.verbose else lines[0 if first.kind == "crash" else -1]).strip())
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
