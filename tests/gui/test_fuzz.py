"""GUI fuzz test: random actions from fixed seeds on the real window (see ``robpath.gui.fuzz``): no exception, no
Qt warning, no hang, and the document saves and loads back equal after every sequence.

``benchmarks/fuzz_gui.py --seeds 10 --actions 3000`` runs the same with many more actions.
"""

import pytest

from robpath.gui.app import default_scenario_path
from robpath.gui.fuzz import Fuzzer
from robpath.io import load_scenario

SEEDS = (0, 1, 2, 3)
ACTIONS = 300               # a seed; the whole test stays under a minute
CHECK_EVERY = 50


@pytest.mark.parametrize("seed", SEEDS)
def test_random_actions_raise_nothing_and_the_document_round_trips(window, dialog_log, tmp_path, seed):
    window.document.reset(load_scenario(default_scenario_path()), None)
    window.view.fit_world()
    fuzzer = Fuzzer(window, seed, tmp_path / "fuzz")
    findings = fuzzer.run(ACTIONS, CHECK_EVERY)
    report = "\n\n".join(f"{f.kind} at {f.action}: {f.text}\n{f.detail}" for f in findings[:5])
    assert findings == [], f"{len(findings)} findings (seed {seed}); the first:\n{report}"
    assert fuzzer.stats.actions == ACTIONS and fuzzer.stats.round_trips == ACTIONS // CHECK_EVERY
    # the fuzzer reached every part of the window
    assert all(fuzzer.stats.by_kind.get(kind, 0) > 0 for kind in ("trigger_action", "click", "drag", "key"))
    window.live_actions.stop_recording()
