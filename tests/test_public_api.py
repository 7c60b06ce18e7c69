"""The public API: ``import robpath`` is cheap and Qt-free, its names are the engine's own, and the script of
``docs/api.md`` runs as written."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import robpath

REPO = Path(__file__).resolve().parents[1]


def test_import_robpath_loads_nothing_heavy():
    probe = ("import json, sys, robpath\n"
             "heavy = ('numpy', 'yaml', 'scipy', 'shapely', 'matplotlib', 'PySide6')\n"
             "print(json.dumps(sorted(m for m in sys.modules if m.split('.')[0] in heavy or m.startswith('robpath.'))))")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, cwd=REPO, timeout=120)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout) == []


def test_public_names_are_the_engine_s_own():
    from robpath.engine.report import run_to_end
    from robpath.engine.simulation import Simulation
    from robpath.io import load_scenario, parse_scenario, save_scenario
    from robpath.model import Scenario

    assert robpath.Simulation is Simulation and robpath.load_scenario is load_scenario
    assert robpath.parse_scenario is parse_scenario and robpath.save_scenario is save_scenario
    assert robpath.Scenario is Scenario and robpath.run_to_end is run_to_end
    assert robpath.techniques.Technique.__module__ == "robpath.engine.techniques.base"
    assert {"load_scenario", "Simulation", "techniques"} <= set(dir(robpath))
    try:
        robpath.no_such_name
    except AttributeError as err:
        assert "no attribute 'no_such_name'" in str(err)
    else:
        raise AssertionError("robpath.no_such_name did not raise")


def test_a_scenario_runs_through_the_public_names():
    scenario = robpath.load_scenario(REPO / "scenarios" / "conflict_head_on.yaml")
    sim = robpath.Simulation(scenario)
    robpath.run_to_end(sim, scenario.sim.max_steps)
    assert sim.all_arrived and sim.metrics.robot_robot == 0


def api_script() -> str:
    text = (REPO / "docs" / "api.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    plotting = [b for b in blocks if "savefig" in b]
    assert len(plotting) == 1, "docs/api.md should have one plotting script"
    return plotting[0]


def test_the_api_md_script_runs_and_plots(tmp_path):
    script = tmp_path / "trajectories.py"
    script.write_text(api_script(), encoding="utf-8")
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, cwd=tmp_path, env=env,
                          timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert re.fullmatch(r"10 of 10 robots arrived in \d+ steps \(\d+\.\d s\); contact episodes: 0\n", done.stdout)
    picture = tmp_path / "trajectories.png"
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and picture.stat().st_size > 10_000


def test_all_names_the_lazy_table():
    assert set(robpath.__all__) == set(robpath._LAZY) | {"techniques", "sweep", "__version__"}
