"""Sweep files: which scenarios, techniques, seeds and parameter values to run, read like scenario files.

A sweep file is YAML with strict keys and ``file:line: path:`` errors (the scenario loader's tables and
messages)::

    sweep: 1
    scenarios: [scenarios/fig6_u_enclosure.yaml, scenarios/dead_ends.yaml]   # relative to the sweep file
    techniques: [modified, modified-escape]     # default: each scenario's own technique
    seeds: {first: 0, count: 50}                # each run's sim.seed; default {first: 0, count: 1}
    vary:                                       # scenario keys by dotted path; the product of all lists
      field.n: [0.5, 1, 2, 3]
      robot_defaults.max_speed: [0.5, 1.0]
    max_steps: 5000                             # default: each scenario's sim.max_steps

Every run is one scenario with the overrides written into its data, read and checked as a scenario file is, so a
value the format refuses is an error naming the sweep file's line.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from robpath.errors import ScenarioError
from robpath.io.checks import check_scenario
from robpath.io.reading import read_text
from robpath.io.scenario_file import TOP_LEVEL_KEYS, Section, scenario_from_data
from robpath.io.schema import NON_NEGATIVE_INT, POSITIVE_INT, Integer, Key, Kind, did_you_mean, read_keys
from robpath.io.yamlnodes import Source, child_path, compose, describe, item_path
from robpath.model import Scenario

SWEEP_VERSION = 1
# keys a sweep sets its own way: the run's seed and step budget, and the technique
OWN_KEYS = {"sim.seed": "use 'seeds: {first: ..., count: ...}'", "sim.max_steps": "use the sweep's 'max_steps'",
            "technique": "use the sweep's 'techniques'"}


@dataclass(frozen=True)
class Run:
    """One run of a sweep: a scenario file's text with overrides, a technique, a seed and a step budget.

    ``scenario`` is the path as the sweep file writes it (the table's name for it); ``overrides`` are
    (dotted path, value) in the sweep file's order; ``key`` names the run's result (a hash of the rest).
    """

    scenario: str
    text: str
    filename: str
    technique: str
    seed: int
    overrides: tuple[tuple[str, Any], ...]
    max_steps: int | None

    @property
    def key(self) -> str:
        data = json.dumps([self.text, [list(o) for o in self.overrides], self.technique, self.seed,
                           self.max_steps], sort_keys=True)
        return hashlib.sha256(data.encode()).hexdigest()[:20]

    @property
    def config(self) -> tuple:
        """What runs that differ only by seed share: they may be stepped together."""
        return (self.filename, self.text, self.overrides, self.technique, self.max_steps)

    def load(self) -> Scenario:
        """The run's scenario: the overrides applied, checked, and ``sim.seed`` set to the seed."""
        return scenario_with(self.text, self.filename, self.overrides + (("sim.seed", self.seed),))


@dataclass(frozen=True)
class Sweep:
    """A read sweep file. ``vary`` is ((dotted path, (values, ...)), ...) in file order."""

    path: str
    scenarios: tuple[str, ...]
    techniques: tuple[str, ...] | None
    first_seed: int
    seed_count: int
    vary: tuple[tuple[str, tuple[Any, ...]], ...]
    max_steps: int | None
    folder: str = "."

    @property
    def seeds(self) -> range:
        return range(self.first_seed, self.first_seed + self.seed_count)

    @property
    def varied(self) -> tuple[str, ...]:
        return tuple(name for name, _ in self.vary)

    def runs(self) -> list[Run]:
        """Every run, in the table's order: scenario, technique, varied values (file order), seed."""
        out = []
        for name in self.scenarios:
            filename = os.path.join(self.folder, name)
            text = read_text(filename)
            techniques = self.techniques or (scenario_with(text, filename, ()).technique,)
            for technique in techniques:
                for values in itertools.product(*(v for _, v in self.vary)):
                    overrides = tuple(zip(self.varied, values))
                    out += [Run(name, text, filename, technique, seed, overrides, self.max_steps)
                            for seed in self.seeds]
        return out


@dataclass(frozen=True)
class _SeedRange:
    first: int = 0
    count: int = 1


SEED_KEYS = (Key("first", NON_NEGATIVE_INT), Key("count", POSITIVE_INT, required=True))


class _Version(Kind):
    what = f"the sweep format version {SWEEP_VERSION}"

    def read(self, value, path, src):
        if not (isinstance(value, int) and not isinstance(value, bool) and value == SWEEP_VERSION):
            raise src.error(path, f"unsupported sweep version {describe(value)}; supported: {SWEEP_VERSION}")
        return value


class _NameList(Kind):
    """A non-empty list of distinct non-empty texts (scenario paths, technique names)."""

    def __init__(self, noun: str):
        self.noun = noun
        self.what = f"a non-empty list of {noun}"

    def read(self, value, path, src) -> tuple[str, ...]:
        if not isinstance(value, list) or not value:
            raise self.refuse(value, path, src)
        seen: dict[str, int] = {}
        for i, item in enumerate(value):
            if not isinstance(item, str) or not item.strip():
                raise src.error(item_path(path, i), f"expected one of the {self.noun} as text, got {describe(item)}")
            if item in seen:
                raise src.error(item_path(path, i), f"{item!r} is listed twice (first at [{seen[item]}])")
            seen[item] = i
        return tuple(value)


class _Vary(Kind):
    """``{dotted.path: [value, ...], ...}``: each path a key of a scenario section, each list non-empty."""

    what = "a mapping of scenario keys by dotted path (field.n, robot_defaults.max_speed, ...) to lists of values"

    def read(self, value, path, src) -> tuple[tuple[str, tuple[Any, ...]], ...]:
        if value is None:
            return ()
        if not isinstance(value, dict):
            raise self.refuse(value, path, src)
        out = []
        for name, values in value.items():
            key_line = src.lines.keys.get(child_path(path, name))
            problem = scenario_key_problem(name)
            if problem:
                raise src.error(child_path(path, name), problem, line=key_line)
            if not isinstance(values, list) or not values:
                raise src.error(child_path(path, name), f"expected a non-empty list of values, got "
                                                        f"{describe(values)}")
            out.append((name, tuple(values)))
        return tuple(out)


SWEEP_KEYS = (
    Key("sweep", _Version(), required=True),
    Key("scenarios", _NameList("scenario files"), required=True),
    Key("techniques", _NameList("technique names")),
    Key("seeds", Section(_SeedRange, SEED_KEYS, "the seeds")),
    Key("vary", _Vary()),
    Key("max_steps", Integer(1)),
)


def scenario_key_problem(name: str) -> str | None:
    """Why ``name`` is not a dotted path to one key of a scenario section (``field.n``), or None when it is."""
    if name in OWN_KEYS:
        return f"a sweep does not vary {name!r}; {OWN_KEYS[name]}"
    sections = {key.name: key.kind for key in TOP_LEVEL_KEYS if isinstance(key.kind, Section)}
    head, dot, tail = name.partition(".")
    if head not in sections or not dot:
        hint = did_you_mean(head, list(sections)) if head not in sections else ""
        return (f"unknown scenario key {name!r}{hint}; write a section and one of its keys, such as field.n or "
                f"robot_defaults.max_speed (sections: {', '.join(sections)})")
    names = [key.name for key in sections[head].keys]
    if tail not in names:
        return f"unknown key {tail!r} of {head}{did_you_mean(tail, names)}; {head} takes: {', '.join(names)}"
    return None


def load_sweep(path: str | os.PathLike, known_techniques=None) -> tuple[Sweep, list[Run]]:
    """The sweep file at ``path`` and its runs, every run's scenario read and checked.

    Raises ScenarioError naming the sweep file's line for a bad key or value, a scenario file that cannot be read,
    an unknown technique, or an override that the scenario format refuses.
    """
    filename = os.fspath(path)
    text = read_text(filename)
    data, lines = compose(text, filename)
    src = Source(filename, lines)
    if not isinstance(data, dict):
        raise src.error("", f"expected a sweep as a mapping (sweep: 1, scenarios, ...), got {describe(data)}")
    values = read_keys(data, "", src, SWEEP_KEYS, "a sweep")
    seeds = values.get("seeds", _SeedRange())
    folder = str(Path(filename).parent)
    sweep = Sweep(filename, values["scenarios"], values.get("techniques"), seeds.first, seeds.count,
                  values.get("vary", ()), values.get("max_steps"), folder)
    for i, name in enumerate(sweep.scenarios):
        scenario_file = os.path.join(folder, name)
        try:
            read_text(scenario_file)
        except ScenarioError as err:
            raise src.error(item_path("scenarios", i), err.message) from None
    if known_techniques is not None and sweep.techniques:
        known = tuple(known_techniques)
        for i, name in enumerate(sweep.techniques):
            if name not in known:
                raise src.error(item_path("techniques", i), f"expected a known technique ({' | '.join(known)}), "
                                                            f"got {name!r}{did_you_mean(name, known)}")
    return sweep, _checked_runs(sweep, src, known_techniques)


def _checked_runs(sweep: Sweep, src: Source, known_techniques) -> list[Run]:
    """The sweep's runs, once every scenario with every combination of overrides has been read and checked."""
    checked: set[tuple] = set()
    for i, name in enumerate(sweep.scenarios):
        filename = os.path.join(sweep.folder, name)
        text = read_text(filename)
        try:
            scenario_with(text, filename, (), known_techniques)
        except ScenarioError as err:
            raise src.error(item_path("scenarios", i), f"{err}") from None
    runs = sweep.runs()
    for run in runs:
        if (run.filename, run.overrides) in checked:
            continue
        try:
            scenario_with(run.text, run.filename, run.overrides)
        except ScenarioError as err:
            raise _override_error(err, run, sweep, src) from None
        checked.add((run.filename, run.overrides))
    return runs


def _override_error(err: ScenarioError, run: Run, sweep: Sweep, src: Source) -> ScenarioError:
    """The error of a scenario with overrides, at the sweep file's line of the value that caused it."""
    for name, value in run.overrides:
        if err.path == name:
            index = dict(sweep.vary)[name].index(value)
            return src.error(item_path(child_path("vary", name), index), f"{err.message} (in {run.scenario})")
    where = ", ".join(f"{name} = {describe(value)}" for name, value in run.overrides)
    return src.error("vary", f"{run.scenario} with {where}: {err}")


def scenario_with(text: str, filename: str, overrides, known_techniques=None) -> Scenario:
    """The scenario file's ``text`` with each (dotted path, value) written into its data, read and checked."""
    data, lines = compose(text, filename)
    if overrides:
        data = copy.deepcopy(data) if isinstance(data, dict) else data
        for name, value in overrides:
            section, _, key = name.partition(".")
            if isinstance(data, dict):
                if not isinstance(data.get(section), dict):
                    data[section] = {}
                data[section][key] = value
    src = Source(filename, lines)
    scenario = scenario_from_data(data, src)
    check_scenario(scenario, src, known_techniques)
    return scenario
