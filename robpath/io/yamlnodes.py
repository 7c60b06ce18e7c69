"""Safe YAML composition into plain Python data, remembering the line of every value and every key.

``yaml.compose`` with ``SafeLoader`` gives nodes with marks but builds no objects; this module turns the nodes into
dicts, lists, str, int, float, bool and None itself, refusing what a scenario never needs (tags, merge keys,
duplicate keys, non-text keys, recursive or exploding aliases). Paths are written the way error messages show them:
``obstacles[3].center``; the root is ``""``.

``compose_fast`` gives the same data without the lines, for the files that ``compose`` accepts, straight from the
parser's events; for anything it is not sure of (aliases, tags, odd keys, YAML errors) it raises NeedsFullRead, and
``compose`` reads the file instead.
"""

from __future__ import annotations

import gc
import math
import re
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import yaml
from yaml.constructor import SafeConstructor
from yaml.events import (
    DocumentEndEvent,
    DocumentStartEvent,
    MappingEndEvent,
    MappingStartEvent,
    ScalarEvent,
    SequenceEndEvent,
    SequenceStartEvent,
    StreamEndEvent,
)
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from robpath.errors import ScenarioError

STANDARD_TAG = "tag:yaml.org,2002:"
SCALAR_TAGS = {STANDARD_TAG + name for name in ("str", "int", "float", "bool", "null")}
# Implicit resolutions that a scenario has no use for: keep the text as written, so that the type checks
# report "expected a number, got '2024-01-01'" instead of a date object.
TEXT_TAGS = {STANDARD_TAG + "timestamp", STANDARD_TAG + "value"}
MERGE_TAG = STANDARD_TAG + "merge"
MAX_ALIAS_NODES = 100_000     # nodes visited again through aliases; stops "billion laughs" documents
DESCRIBE_WIDTH = 48           # characters of a found value quoted in a message


def child_path(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def item_path(path: str, index: int) -> str:
    return f"{path}[{index}]"


_LAST_STEP = re.compile(r"(?:\.[^.\[\]]*|\[\d+\])$")


def parent_path(path: str) -> str:
    """``obstacles[3].center`` → ``obstacles[3]`` → ``obstacles`` → ``""``."""
    trimmed = _LAST_STEP.sub("", path)
    return "" if trimmed == path else trimmed


@dataclass
class LineMap:
    """1-based line of the value (``values``) and of the key or list item (``keys``) at every path."""

    values: dict[str, int] = field(default_factory=dict)
    keys: dict[str, int] = field(default_factory=dict)

    def line_of(self, path: str, *, at_key: bool = False) -> int | None:
        """The line of ``path``, or of its nearest ancestor that the document has (a missing key's owner)."""
        first, second = (self.keys, self.values) if at_key else (self.values, self.keys)
        while True:
            for table in (first, second):
                if path in table:
                    return table[path]
            if not path:
                return None
            path = parent_path(path)


@dataclass
class Source:
    """Where the data came from: turns a path into a ``file:line: path: message`` ScenarioError."""

    filename: str
    lines: LineMap
    defaulted_ids: set[str] = field(default_factory=set)    # paths of entries whose id the loader chose
    # (file, cell_size, unknown) -> the grid of a map already loaded: an editor's scenario, read again by
    # as_written, keeps its maps (whose files are relative to a folder it does not know) without reading them again
    loaded_maps: dict = field(default_factory=dict)

    def error(self, path: str, message: str, *, at_key: bool = False, line: int | None = None) -> ScenarioError:
        """The error at ``path``, on its value's line (``at_key``: its key's line; ``line``: that line)."""
        if line is None:
            line = self.lines.line_of(path, at_key=at_key)
        return ScenarioError(message, file=self.filename, line=line, path=path or None)


def describe(value: Any) -> str:
    """A found value as the file spells it, short and on one line: ``'north'``, ``null``, ``.nan``, ``[1, 2]``."""
    if value is None:
        text = "null"
    elif isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, float):
        text = ".nan" if math.isnan(value) else (".inf" if value > 0 else "-.inf") if math.isinf(value) \
            else repr(value)
    elif isinstance(value, int):
        text = str(value) if abs(value) < 10 ** 30 else f"an integer of {len(str(abs(value)))} digits"
    elif isinstance(value, str):
        text = repr(value) if len(value) <= DESCRIBE_WIDTH else repr(value[:DESCRIBE_WIDTH]) + "..."
    elif isinstance(value, list):
        text = "[" + ", ".join(describe(v) for v in value[:8]) + (", ...]" if len(value) > 8 else "]")
        if not value:
            text = "an empty list []"
    elif isinstance(value, dict):
        inner = ", ".join(f"{k}: {describe(v)}" for k, v in list(value.items())[:4])
        text = "a mapping {" + inner + (", ...}" if len(value) > 4 else "}")
        if not value:
            text = "an empty mapping {}"
    else:
        text = repr(value)
    if len(text) > 2 * DESCRIBE_WIDTH:
        text = text[: 2 * DESCRIBE_WIDTH] + "..."
    return text


def short_tag(tag: str) -> str:
    return "!!" + tag[len(STANDARD_TAG):] if tag.startswith(STANDARD_TAG) else tag


class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """libyaml's parser gives the same nodes and marks about ten times faster (a 100,000-robot file in seconds)."""

    def __init__(self, stream):
        super().__init__(stream)
        self._plain_tags: dict[str, str] = {}

    def resolve(self, kind, value, implicit):
        # A plain scalar's tag depends on its text alone, and a big file repeats its numbers and keys: each
        # distinct text goes through the resolver's regexes once.
        if kind is ScalarNode and implicit[0]:
            tag = self._plain_tags.get(value)
            if tag is None:
                tag = self._plain_tags[value] = super().resolve(kind, value, implicit)
            return tag
        return super().resolve(kind, value, implicit)

    # The composer calls these path-resolver hooks for every node; the safe loader has no path resolvers, so
    # they only cost time.
    def descend_resolver(self, current_node, current_index):
        pass

    def ascend_resolver(self):
        pass


_LOADER = _Loader


@contextmanager
def gc_paused():
    """The cyclic collector off while a file is read: parsing allocates millions of small acyclic objects, and
    the collector's passes over them took more than half of loading a 100,000-robot file."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def compose(text: str, filename: str) -> tuple[Any, LineMap]:
    """Plain data of the single YAML document in ``text`` and the line of every path in it.

    Raises ScenarioError for a YAML syntax error, an empty document, or any construct listed in the module doc.
    """
    try:
        root = yaml.compose(text, Loader=_LOADER)
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark or err.context_mark
        problem = err.problem or err.context or "cannot be read"
        if err.context and err.problem:
            problem = f"{err.problem} ({err.context})"
        raise ScenarioError(f"invalid YAML: {problem}", file=filename,
                            line=mark.line + 1 if mark else None) from None
    except yaml.reader.ReaderError as err:
        line = text.count("\n", 0, err.position) + 1
        character = chr(err.character) if isinstance(err.character, int) else err.character
        raise ScenarioError(f"invalid YAML: expected printable text, got the control character {character!r}",
                            file=filename, line=line) from None
    except yaml.YAMLError as err:
        raise ScenarioError(f"invalid YAML: {err}", file=filename) from None
    except RecursionError:
        raise ScenarioError("invalid YAML: lists or mappings nested too deeply", file=filename) from None
    if root is None:
        raise ScenarioError("the file is empty; expected a scenario mapping with at least 'version: 1' and "
                            "'world:'", file=filename, line=1)
    builder = _Builder(filename)
    try:
        data = builder.build(root, "", via_alias=False)
    except RecursionError:
        raise ScenarioError("lists or mappings nested too deeply", file=filename) from None
    return data, builder.lines


class _Builder:
    """One walk over the node tree; aliases are followed (their nodes are shared with the anchor)."""

    def __init__(self, filename: str):
        self.filename = filename
        self.lines = LineMap()
        self.constructor = SafeConstructor()
        self.seen: set[int] = set()
        self.open: set[int] = set()         # nodes being built: meeting one again means a recursive alias
        self.alias_nodes = 0

    def fail(self, node: Node, path: str, message: str, *, where_written: bool = False) -> ScenarioError:
        """The error on ``node``'s line; ``where_written``: on the line of the key or item at ``path`` instead,
        which is where an alias is written (an alias shares the anchor's node, and so its line)."""
        line = node.start_mark.line + 1
        if where_written:
            line = self.lines.keys.get(path, line)
        return ScenarioError(message, file=self.filename, line=line, path=path or None)

    def build(self, node: Node, path: str, *, via_alias: bool) -> Any:
        ident = id(node)
        if ident in self.open:
            raise self.fail(node, path, "expected data without cycles, got an alias that refers to its own "
                                        "anchor", where_written=True)
        if ident in self.seen:
            via_alias = True
        self.seen.add(ident)
        if via_alias:
            self.alias_nodes += 1
            if self.alias_nodes > MAX_ALIAS_NODES:
                raise self.fail(node, path, f"expected a document of reasonable size, got aliases that expand to "
                                            f"more than {MAX_ALIAS_NODES} values", where_written=True)
        self.lines.values[path] = node.start_mark.line + 1
        if isinstance(node, ScalarNode):
            return self.scalar(node, path)
        self.open.add(ident)
        try:
            if isinstance(node, SequenceNode) and node.tag == STANDARD_TAG + "seq":
                return self.sequence(node, path, via_alias)
            if isinstance(node, MappingNode) and node.tag == STANDARD_TAG + "map":
                return self.mapping(node, path, via_alias)
        finally:
            self.open.discard(ident)
        raise self.fail(node, path, f"expected a plain YAML value, got the tag {short_tag(node.tag)!r}; "
                                    f"tags are not allowed")

    def scalar(self, node: ScalarNode, path: str) -> Any:
        if node.tag in TEXT_TAGS or node.tag == STANDARD_TAG + "str":
            return node.value
        if node.tag not in SCALAR_TAGS:
            raise self.fail(node, path, f"expected a plain YAML value, got the tag {short_tag(node.tag)!r}; "
                                        f"tags are not allowed")
        try:
            return self.constructor.construct_object(node)
        except (ValueError, KeyError, OverflowError, yaml.YAMLError):
            # only an explicit tag can force a constructor onto text it cannot read (``!!int abc``)
            raise self.fail(node, path, f"expected a value readable as {short_tag(node.tag)}, got "
                                        f"{node.value!r}") from None

    def sequence(self, node: SequenceNode, path: str, via_alias: bool) -> list:
        items = []
        for index, child in enumerate(node.value):
            child_at = item_path(path, index)
            self.lines.keys[child_at] = child.start_mark.line + 1
            items.append(self.build(child, child_at, via_alias=via_alias))
        return items

    def mapping(self, node: MappingNode, path: str, via_alias: bool) -> dict:
        result: dict[str, Any] = {}
        first_line: dict[str, int] = {}
        for key_node, value_node in node.value:
            line = key_node.start_mark.line + 1
            if key_node.tag == MERGE_TAG:
                raise self.fail(key_node, path, "expected plain keys, got a merge key '<<'; merge keys are not "
                                                "supported, write the keys out")
            key = self.scalar(key_node, path) if isinstance(key_node, ScalarNode) else None
            if not isinstance(key, str):
                found = describe(key) if isinstance(key_node, ScalarNode) else (
                    "a list" if isinstance(key_node, SequenceNode) else "a mapping")
                hint = f"; quote it: '{key_node.value}'" if isinstance(key_node, ScalarNode) else ""
                raise self.fail(key_node, path, f"expected a text key, got {found}{hint}")
            if key in result:
                raise self.fail(key_node, path, f"expected each key once, got a duplicate key {key!r} "
                                                f"(first on line {first_line[key]})")
            first_line[key] = line
            child_at = child_path(path, key)
            self.lines.keys[child_at] = line
            result[key] = self.build(value_node, child_at, via_alias=via_alias)
        return result


# --- the fast reading: plain data without lines ------------------------------------------------------------------

class NeedsFullRead(Exception):
    """The fast reading met something that only ``compose`` reports exactly (or reads at all): read it that way."""


_SIMPLE_INT = re.compile(r"[-+]?(?:0|[1-9][0-9]*)")
_SIMPLE_FLOAT = re.compile(r"[-+]?(?:[0-9]+\.[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?")
_STR, _INT, _FLOAT = STANDARD_TAG + "str", STANDARD_TAG + "int", STANDARD_TAG + "float"
_SEQ, _MAP = STANDARD_TAG + "seq", STANDARD_TAG + "map"
_PLAIN_TEXT_TAGS = TEXT_TAGS | {_STR}
MAX_FAST_DEPTH = 64     # deeper documents (a scenario has 6 levels) go to ``compose``, which refuses the deepest


def compose_fast(text: str) -> Any:
    """The same plain data as ``compose(text, ...)[0]``, without remembering lines, for a file that ``compose``
    accepts; NeedsFullRead for anything else (and for aliases), so that ``compose`` gives the message.

    The data is built straight from the parser's events: no node tree (nodes with marks, then a walk over them),
    which made most of the time of loading a big file.
    """
    if "*" in text:
        raise NeedsFullRead("aliases")     # every alias starts with '*'; without one, no value is shared
    if "&" in text:
        raise NeedsFullRead("anchors")     # an anchor given twice is an error the composer alone reports
    try:
        loader = _LOADER(text)           # the pure-Python reader checks the characters here already
        try:
            return _EventReader(loader).document()
        finally:
            loader.dispose()
    except yaml.YAMLError:
        raise NeedsFullRead("not readable YAML") from None


class _EventReader:
    """The plain data of the one document of a loader's event stream, the way ``compose`` and ``_Builder`` make it
    for the common cases; every other case is left to them."""

    def __init__(self, loader):
        self.loader = loader
        self.patterns = loader.yaml_implicit_resolvers

    def document(self) -> Any:
        get_event = self.loader.get_event
        get_event()                                         # the stream's start
        if type(get_event()) is not DocumentStartEvent:
            raise NeedsFullRead("empty")                    # the stream's end: no document
        root = self.node_events(get_event)
        if type(get_event()) is not StreamEndEvent:
            raise NeedsFullRead("more than one document")
        return root

    def node_events(self, get_event) -> Any:
        """Read the events of the document's root node, up to the document's end, into its value.

        Every open list and mapping is a list of its values so far (a mapping's: key, value, key, value, ...), so
        that a scalar, the most common event by far, is just appended to the innermost one.
        """
        # names bound locally: this loop runs once per event, millions of times for a big file
        plain, other_scalar = _PlainValues(self.plain_value), self.other_scalar
        Scalar, SequenceStart, MappingStart, SequenceEnd, MappingEnd = (
            ScalarEvent, SequenceStartEvent, MappingStartEvent, SequenceEndEvent, MappingEndEvent)
        root: list = []
        stack = [root]
        top = root
        while True:
            event = get_event()
            kind = type(event)
            if kind is Scalar:
                # the parser marks a plain scalar without a tag (or with the tag '!') as "plain implicit": the
                # composer resolves its tag from its text alone
                top.append(plain[event.value] if event.implicit[0] else other_scalar(event))
            elif kind is SequenceStart or kind is MappingStart:
                if event.tag is not None:
                    _check_collection_tag(event)
                if len(stack) > MAX_FAST_DEPTH:
                    raise NeedsFullRead("nested too deeply")
                top = []
                stack.append(top)
            elif kind is SequenceEnd:
                done = stack.pop()
                top = stack[-1]
                top.append(done)
            elif kind is MappingEnd:
                done = stack.pop()
                top = stack[-1]
                top.append(_mapping(done))
            elif kind is DocumentEndEvent:
                return root[0]
            else:
                raise NeedsFullRead("alias")        # the only other event inside a document

    def plain_value(self, text: str) -> Any:
        """A plain untagged scalar's value. Its tag is what ``Resolver.resolve`` gives, without its generality (a
        call and a list per text): the first pattern that matches among those filed under the text's first
        character, else str; the safe loader files no pattern under "any character" and has no path resolvers."""
        for tag, pattern in self.patterns.get(text[:1], ()):
            if pattern.match(text):
                return self.converted(tag, text)
        return text

    def other_scalar(self, event) -> Any:
        """A quoted or tagged scalar's value; the tag resolved the way the composer resolves it."""
        tag = event.tag
        if tag is None:
            tag = self.loader.resolve(ScalarNode, event.value, event.implicit)
        return self.converted(tag, event.value)

    def converted(self, tag: str, text: str) -> Any:
        """``_Builder.scalar``'s value of a scalar with the resolved ``tag``."""
        if tag in _PLAIN_TEXT_TAGS:
            return text
        try:
            # decimal spellings, read by SafeConstructor exactly as int() and float() read them
            if tag == _FLOAT and _SIMPLE_FLOAT.fullmatch(text):
                return float(text)
            if tag == _INT and _SIMPLE_INT.fullmatch(text):
                return int(text)
            if tag not in SCALAR_TAGS:
                raise NeedsFullRead("tag")
            return self.loader.construct_object(ScalarNode(tag, text))
        except (ValueError, KeyError, OverflowError, yaml.YAMLError):
            # int() of more digits than Python converts, or text that an explicit tag cannot read (``!!int abc``)
            raise NeedsFullRead("unreadable scalar") from None


class _PlainValues(dict):
    """Plain scalars' values by their text, each text read once: a big file repeats its numbers and keys."""

    def __init__(self, read):
        super().__init__()
        self.read = read

    def __missing__(self, text: str) -> Any:
        value = self[text] = self.read(text)
        return value


def _check_collection_tag(event) -> None:
    """A list or mapping may carry only its own standard tag (or ``!``, which the composer resolves to it)."""
    own = _SEQ if type(event) is SequenceStartEvent else _MAP
    if event.tag not in (own, "!"):
        raise NeedsFullRead("tag")


def _mapping(items: list) -> dict[str, Any]:
    """The mapping of ``items`` (key, value, key, value, ...): only text keys (not merge keys, numbers, lists),
    each once."""
    pairs = iter(items)
    try:
        result = dict(zip(pairs, pairs))
    except TypeError:
        raise NeedsFullRead("key") from None       # a list or mapping as a key
    if 2 * len(result) != len(items):
        raise NeedsFullRead("key")                 # a key given twice
    for key in result:
        if type(key) is not str:
            raise NeedsFullRead("key")
    return result
