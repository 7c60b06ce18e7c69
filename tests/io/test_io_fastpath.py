"""The fast reading (no line marks) gives exactly what the line-keeping reading gives, and leaves every refusal to it.

``parse_scenario`` first reads a file without lines (``compose_fast``, the ``quick`` value readers); on any problem it
reads the file again the line-keeping way, which raises the message. These tests compare the two readings directly.
"""

from __future__ import annotations

import gc
import math
import re
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robpath.engine.benchworld import bench_scenario
from robpath.errors import ScenarioError
from robpath.io import _parse, dump_scenario, parse_scenario
from robpath.io.schema import (
    BOOLEAN,
    ID,
    NON_NEGATIVE,
    NON_NEGATIVE_INT,
    NOT_QUICK,
    NUMBER,
    PAIR,
    POSITIVE,
    POSITIVE_INT,
    SIZE,
    TEXT,
    Choice,
    Nullable,
)
from robpath.io.yamlnodes import MAX_FAST_DEPTH, LineMap, NeedsFullRead, Source, compose, compose_fast

REPO = Path(__file__).resolve().parents[2]

from test_io_fuzz import REPLACEMENTS, TOKENS, VALID  # noqa: E402  (pytest puts tests/io on the path)

BUNDLED = sorted((REPO / "scenarios").glob("*.yaml"))
INVALID = sorted((REPO / "tests" / "io" / "invalid").glob("*.yaml")) + \
    sorted((REPO / "tests" / "io" / "invalid_extra").glob("*.yaml"))


def _same(a, b) -> bool:
    """Equal, and of the same types all the way down (1 and 1.0 and True are told apart; NaN equals NaN)."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return list(a) == list(b) and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, float):
        return (math.isnan(a) and math.isnan(b)) or (a == b and math.copysign(1, a) == math.copysign(1, b))
    return a == b


def _fast_or_none(text: str):
    """The fast reading's scenario, or None when it hands the file over to the line-keeping reading."""
    try:
        return _parse(text, "f.yaml", None, fast=True)
    except (NeedsFullRead, ScenarioError):
        return None


def _slow(text: str):
    try:
        return _parse(text, "f.yaml", None, fast=False)
    except ScenarioError as err:
        return str(err)


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.stem)
def test_bundled_scenarios_read_the_same_both_ways(path):
    text = path.read_text(encoding="utf-8")
    assert _same(compose_fast(text), compose(text, path.name)[0])
    fast = _parse(text, path.name, None, fast=True)
    assert fast == _parse(text, path.name, None, fast=False)
    assert parse_scenario(text, path.name) == fast


def test_a_big_generated_file_reads_the_same_both_ways():
    scenario = bench_scenario(3000)        # above LARGE_SCENARIO: written by libyaml's emitter
    text = dump_scenario(scenario)
    assert _same(compose_fast(text), compose(text, "big.yaml")[0])
    fast = _parse(text, "big.yaml", None, fast=True)
    assert fast == scenario
    assert _parse(text, "big.yaml", None, fast=False) == scenario


def _text(path: Path) -> str | None:
    try:
        return path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError:
        return None      # refused before any YAML reading, so neither reading is asked


@pytest.mark.parametrize("path", [p for p in INVALID if _text(p) is not None], ids=lambda p: p.stem)
def test_refused_files_get_the_line_keeping_message(path):
    text = _text(path)
    # the fast reading never accepts a file that the line-keeping one refuses ...
    assert _fast_or_none(text) is None
    slow = _slow(text)
    assert isinstance(slow, str), "the corpus file should be refused"
    # ... and the message is the line-keeping one, with its line
    with pytest.raises(ScenarioError) as caught:
        parse_scenario(text, "f.yaml")
    assert str(caught.value) == slow


SCALARS = """\
a: [0, -0, +5, 012, 0o12, 0x1f, 0b101, 1_000, '1_000', 1:30, 190:20:30, 07, 08]
b: [1.5, -0.0, +.5, 1., 1.5e3, 1.0e+3, 1e3, 1_0.5, 1:30.5, .inf, -.Inf, .nan, 6.8523015e+5]
c: [~, null, Null, '', yes, No, on, OFF, true, False, y, n]
d: [2024-01-01, 2001-12-14t21:59:43.10-05:00, =, !!str 5, !!float 1, !!int "7", !!bool yes, !!null '', "x"]
e: {2024-01-01: date key, =: value key, 'k': !!str , plain: text with spaces}
f: |
  literal
  block
g: >
  folded
  block
"""


def test_scalar_spellings_read_the_same_both_ways():
    assert _same(compose_fast(SCALARS), compose(SCALARS, "s.yaml")[0])


@pytest.mark.parametrize("text", [
    "a: ! 5\nb: ! [1, x]\nc: ! {d: '1'}\n",                   # '!' resolves like no tag
    "a: !!seq [1]\nb: !!map {c: 2}\nc: !!str\n",
    "a:\nb: ''\nc: []\nd: {}\ne: [~, null, '']\n",
    "? complex\n: value\n'quoted key': 1\n\"double\": \"x\"\n",
    "--- \na: 1\n...\n", "---\n", "~\n", "- 1\n- [2, {b: 3}]\n", "plain text\n",
    "a: " + "[" * (MAX_FAST_DEPTH - 1) + "]" * (MAX_FAST_DEPTH - 1) + "\n",
    VALID,
])
def test_documents_read_the_same_both_ways(text):
    assert _same(compose_fast(text), compose(text, "d.yaml")[0])


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet="0123456789.+-_:eExXoObB~nNuUlLtTrRfFaAsSyY<=' ", min_size=0, max_size=8))
def test_plain_texts_resolve_as_the_composer_resolves_them(word):
    """The fast reading resolves plain scalars without the resolver's call; the values are the composer's."""
    text = f"a: [{word}]\n{word}: 1\n"
    try:
        fast = compose_fast(text)
    except NeedsFullRead:
        return                                 # the line-keeping reading decides
    assert _same(fast, compose(text, "w.yaml")[0])


def test_the_fast_resolution_holds_for_the_loader():
    """What the fast reading's resolution of plain scalars leaves out of ``Resolver.resolve``."""
    from robpath.io.yamlnodes import _LOADER
    assert None not in _LOADER.yaml_implicit_resolvers         # no pattern for "any first character"
    assert not _LOADER.yaml_path_resolvers


@pytest.mark.parametrize("text", [
    "a: !!map [1]\n", "a: !!seq {b: 1}\n", "a: !!omap [{b: 1}]\n", "a: !!int " + "9" * 5000 + "\n",
    "a: " + "9" * 5000 + "\n", "a: " + "[" * (MAX_FAST_DEPTH + 1) + "]" * (MAX_FAST_DEPTH + 1) + "\n",
    "a: *x\n", "a: &x 1\nb: *x\n", "{1: a}\n", "a: 1\na: 2\n", "<<: {a: 1}\n", "a: !!set {b}\n", "a: !custom 1\n",
    "a: !!int abc\n", "a: !!float x\n", "a: !!bool maybe\n", "", "# only a comment\n", "a: [1\n", "a: 1\n---\nb: 2\n",
    "[[1]]: x\n", "a: !!binary aGk=\n",
])
def test_unusual_documents_go_to_the_line_keeping_reading(text):
    with pytest.raises(NeedsFullRead):
        compose_fast(text)


QUICK_VALUES = [0, 1, -1, 2, 0.0, -0.0, 0.5, -2.5, 1e9, -1e9, 10 ** 9, 10 ** 9 + 1, 1e9 + 1e-6, 1e300, 10 ** 400,
                math.inf, -math.inf, math.nan, True, False, None, "", " ", "x", "5", "lower-id", [], [1], [1, 2],
                [1.5, -2], [0, 1], [1, 0], [True, 1], [1, "2"], [1, 2, 3], [math.nan, 1], (1, 2), {"a": 1}]
QUICK_KINDS = [NUMBER, POSITIVE, NON_NEGATIVE, POSITIVE_INT, NON_NEGATIVE_INT, BOOLEAN, TEXT, ID, PAIR, SIZE,
               Choice(("closer-to-target", "lower-id")), Nullable(NON_NEGATIVE), Nullable(ID)]


@pytest.mark.parametrize("kind", QUICK_KINDS, ids=repr)
def test_quick_values_are_what_read_gives(kind):
    src = Source("q.yaml", LineMap())
    accepted = 0
    for value in QUICK_VALUES:
        quick = kind.quick(value)
        if quick is NOT_QUICK:
            continue
        accepted += 1
        read = kind.read(value, "x", src)        # never refused: quick accepts only what read accepts
        assert type(quick) is type(read) and quick == read, (kind, value)
    assert accepted, f"{kind!r} has no quick form for any common value: the fast reading would gain nothing"


def test_an_integer_of_too_many_digits_is_refused_with_a_message():
    text = VALID.replace("seed: 3", "seed: " + "9" * 5000)   # more digits than Python's int() converts
    with pytest.raises(ScenarioError, match=r"^f\.yaml:4: sim\.seed: "):
        parse_scenario(text, "f.yaml")


def test_collector_is_restored_after_loading():
    assert gc.isenabled()
    parse_scenario(VALID, "v.yaml")
    assert gc.isenabled()
    with pytest.raises(ScenarioError):
        parse_scenario("version: 2\n", "v.yaml")
    assert gc.isenabled()
    gc.disable()
    try:
        parse_scenario(VALID, "v.yaml")
        assert not gc.isenabled()
    finally:
        gc.enable()


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(st.integers(0, len(TOKENS) - 1), st.sampled_from(REPLACEMENTS + ["a b", "1:2", "0x10",
                                                                                          "1_0", "+1", "yes"])),
                min_size=1, max_size=3))
def test_edited_files_read_the_same_both_ways(edits):
    text = VALID
    for index, replacement in sorted(dict(edits).items(), reverse=True):
        start, end = TOKENS[index]
        text = text[:start] + replacement + text[end:]
    fast, slow = _fast_or_none(text), _slow(text)
    if fast is not None:
        assert fast == slow
    elif not isinstance(slow, str):
        # handed over although valid (an alias, say): parse_scenario still gives the line-keeping result
        assert parse_scenario(text, "f.yaml") == slow


def test_known_techniques_are_checked_on_both_readings():
    text = VALID + "technique: modifed\n"
    with pytest.raises(ScenarioError, match=re.escape("f.yaml:")) as caught:
        parse_scenario(text, "f.yaml", known_techniques=iter(["classic", "modified"]))   # an iterator, read twice
    assert "did you mean 'modified'" in str(caught.value)
    assert parse_scenario(VALID, "f.yaml", known_techniques=iter(["classic"])).technique == "modified-escape"


@pytest.mark.parametrize("positions, ids, path, words", [
    ([(1, 1), (5, 5), (-1, 2), (3, 3)], ["a", "b", "c", "a"], "targets[1].position", "outside every obstacle"),
    ([(1, 1), (3, 3), (-1, 2), (5, 5)], ["a", "a", "c", "d"], "targets[1]", "unique target id"),
    ([(1, 1), (3, 3), (-1, 2), (5, 5)], ["a", "b", "c", "c"], "targets[2].position", "inside the world"),
    ([(1, 1), (3, 3), (2, 2), (5, 5)], ["a", "b", "c", "d"], "targets[3].position", "obstacle 'o1'"),
])
def test_the_first_target_with_a_problem_is_reported(positions, ids, path, words):
    """The target checks run over all targets at once; the message is still the first target's first problem."""
    from robpath.io.checks import check_scenario
    from robpath.model import CircleObstacle, Scenario, Target, World
    scenario = Scenario(world=World(10.0, 10.0), obstacles=(CircleObstacle(id="o1", center=(5.0, 5.0), radius=1.0),
                                                            CircleObstacle(id="o2", center=(5.0, 5.5), radius=1.0)),
                        targets=tuple(Target(i, p) for i, p in zip(ids, positions)))
    with pytest.raises(ScenarioError) as caught:
        check_scenario(scenario)
    assert caught.value.path.startswith(path) and words in str(caught.value)


@pytest.mark.parametrize("text", ["a: &x 1\nb: &x 2\n", "a: &x 1\nb: {c: &x 2}\n", "a: &x [1, 2]\nb: &y {c: 3}\n"])
def test_anchors_go_to_the_line_keeping_reading(text):
    """A defect the fuzz test above found: the fast reading took an anchor given twice, which the composer
    refuses ("found duplicate anchor"), so the same file loaded one way and was refused the other."""
    with pytest.raises(NeedsFullRead):
        compose_fast(text)
