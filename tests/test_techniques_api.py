"""The public techniques API: the classes, the registry's refusals, and a plug-in from another package that joins
through the entry-point group ``robpath.techniques`` (a package and its .dist-info on PYTHONPATH, as pip would
install it), seen by ``robpath techniques`` and used by ``robpath run``."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import robpath.techniques as techniques

REPO = Path(__file__).resolve().parents[1]


def robpath_cli(*args: str, site: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(site))
    return subprocess.run([sys.executable, "-m", "robpath", *args], capture_output=True, text=True, cwd=REPO,
                          env=env, timeout=300)


def test_builtins_are_public_classes():
    assert techniques.technique_names()[:4] == ["classic", "modified", "modified-escape", "wavefront"]
    for cls, name, repulsion in ((techniques.Classic, "classic", "classic"),
                                 (techniques.Modified, "modified", "modified"),
                                 (techniques.ModifiedEscape, "modified-escape", "modified")):
        assert issubclass(cls, techniques.Technique)
        assert cls.name == name and cls.repulsion == repulsion
        assert type(techniques.make_technique(name)) is cls


def test_a_duplicate_name_is_refused(technique_registry):
    class Impostor(techniques.Technique):
        name = "classic"

    with pytest.raises(techniques.TechniqueError, match="the technique name 'classic' is taken by "
                       r"robpath\.engine\.techniques\.potential\.Classic; .*Impostor needs another name"):
        techniques.register(Impostor)
    assert type(techniques.make_technique("classic")) is techniques.Classic


def test_a_class_without_name_or_base_is_refused(technique_registry):
    class Nameless(techniques.Technique):
        pass

    with pytest.raises(techniques.TechniqueError, match="has no name"):
        techniques.register(Nameless)
    with pytest.raises(techniques.TechniqueError, match="expected a subclass"):
        techniques.register(object)


def test_a_registered_subclass_is_usable(technique_registry):
    @techniques.register
    class Gentle(techniques.Modified):
        name = "gentle"
        summary = "modified, registered by a script"

    assert "gentle" in techniques.technique_names()
    assert techniques.technique_summaries()["gentle"] == "modified, registered by a script"
    assert type(techniques.make_technique("gentle")) is Gentle


def test_a_builtin_that_fails_to_import_is_not_hidden(technique_registry, monkeypatch):
    technique_registry._REGISTRY.pop("modified-escape")
    monkeypatch.setitem(sys.modules, "robpath.engine.techniques.escape", None)     # importing it now fails
    with pytest.raises(ImportError):
        techniques.technique_names()


def test_a_plugin_that_fails_to_load_is_named(technique_registry, write_plugin, tmp_path, monkeypatch):
    site = write_plugin(tmp_path / "site", entry="broken = robpath_plugin_demo:NoSuchClass")
    monkeypatch.syspath_prepend(str(site))
    with pytest.raises(techniques.TechniqueError, match=r"the technique plug-in 'broken' "
                       r"\(robpath_plugin_demo:NoSuchClass\) cannot be loaded: AttributeError"):
        techniques.technique_names()
    sys.modules.pop("robpath_plugin_demo", None)


def test_a_plugin_is_listed_and_runs(write_plugin, tmp_path):
    site = write_plugin(tmp_path / "site")
    listed = robpath_cli("techniques", site=site)
    assert listed.returncode == 0, listed.stderr
    names = [line.split()[0] for line in listed.stdout.splitlines()]
    assert names == ["classic", "modified", "modified-escape", "wavefront", "straight-line"]
    assert "steers by the attraction alone (a plug-in)" in listed.stdout

    ran = robpath_cli("run", "scenarios/fig1_classic_trap.yaml", "--technique", "straight-line", "--steps", "40",
                      "--json", "--quiet", site=site)
    assert ran.returncode == 0, ran.stderr
    report = json.loads(ran.stdout)
    assert report["technique"] == "straight-line" and report["steps"] > 0

    # a scenario file may name the plug-in too
    scenario = tmp_path / "straight.yaml"
    text = (REPO / "scenarios" / "fig1_classic_trap.yaml").read_text(encoding="utf-8")
    scenario.write_text(text.replace("technique: classic", "technique: straight-line"), encoding="utf-8")
    assert "technique: straight-line" in scenario.read_text(encoding="utf-8")
    ran = robpath_cli("run", str(scenario), "--steps", "40", "--json", "--quiet", site=site)
    assert ran.returncode == 0, ran.stderr
    assert json.loads(ran.stdout)["technique"] == "straight-line"

    # without the plug-in installed, the name is unknown: a one-line error, exit 2
    missing = robpath_cli("run", str(scenario), "--steps", "40", "--quiet", site=tmp_path)
    assert missing.returncode == 2
    assert missing.stderr == (f"robpath: {scenario}:28: technique: expected a known technique "
                              "(classic | modified | modified-escape | wavefront), got 'straight-line'\n")


def test_a_plugin_taking_a_builtin_name_is_an_error(write_plugin, tmp_path):
    source = ("from robpath.techniques import Technique\n\n\nclass Classic(Technique):\n"
              "    name = 'classic'\n")
    site = write_plugin(tmp_path / "site", source=source, entry="classic = robpath_plugin_demo:Classic")
    listed = robpath_cli("techniques", site=site)
    assert listed.returncode == 2
    assert listed.stderr.strip() == ("robpath: the technique name 'classic' is taken by "
                                     "robpath.engine.techniques.potential.Classic; robpath_plugin_demo.Classic "
                                     "needs another name")
