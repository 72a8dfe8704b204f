"""Safe, bounded YAML loading that remembers the line of every key, for error messages.

Only PyYAML's SafeLoader node composer is used (no Python tags, no eval): the node tree
is walked into plain dicts and lists while recording the line of each path. A study file
is a few kilobytes written by a person, so everything past generous limits is refused with
the file and line before it can cost time or memory: the file size, the length of one
value, the nesting depth, the number of values after YAML aliases are expanded (the
"billion laughs" file), tags other than YAML's plain types, bytes that are not UTF-8 and
control characters. Numbers must be finite.
"""

from __future__ import annotations

import math
import re
import stat
from pathlib import Path
from typing import Any

import yaml

from .problems import Problem, StudyError

PathKey = tuple[Any, ...]

MAX_FILE_BYTES = 1 << 20  # 1 MiB: the shipped studies are under 4 kB
MAX_SCALAR_CHARS = 10_000  # one value (a name, a note, a unit string)
MAX_DEPTH = 64  # nested mappings / lists
MAX_NODES = 50_000  # values, in the text and after aliases are expanded
MAX_INT = 2**63  # integers beyond this are refused (they overflow floats and C integers)

_CORE = "tag:yaml.org,2002:"
ALLOWED_TAGS = {_CORE + t for t in ("str", "int", "float", "bool", "null", "map", "seq", "timestamp")}
_MERGE = _CORE + "merge"

# Characters YAML forbids (C0/C1 controls other than tab/newline/CR, DEL, NUL) plus the bidirectional
# overrides that make text read differently from what it is ("Trojan source").
_BAD_CHARS = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x84\x86-\x9f\u202a-\u202e\u2066-\u2069\ufffe\uffff]")


def _fail(file, line: int | None, field: str, message: str) -> StudyError:
    return StudyError([Problem(file, line, field, message)])


try:  # libyaml's event parser, when PyYAML was built with it: many times faster than the pure-Python one
    from yaml.cyaml import CParser as _CParser
except ImportError:  # pragma: no cover
    _CParser = None


class _BoundedComposer(yaml.composer.Composer, yaml.resolver.Resolver):
    """PyYAML's (recursive, pure-Python) composer on top of an event parser, refusing nesting deeper
    than MAX_DEPTH and more than MAX_NODES nodes while the events arrive (before the text is all read)."""

    def __init__(self):
        yaml.composer.Composer.__init__(self)
        yaml.resolver.Resolver.__init__(self)
        self._depth = 0
        self._nodes = 0

    def compose_node(self, parent, index):
        self._depth += 1
        self._nodes += 1
        try:
            if self._depth > MAX_DEPTH:
                raise _Refused(self.peek_event().start_mark.line + 1, f"nested deeper than {MAX_DEPTH} levels")
            if self._nodes > MAX_NODES:
                raise _Refused(self.peek_event().start_mark.line + 1, f"more than {MAX_NODES:,} values")
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


if _CParser is not None:
    class _Loader(_BoundedComposer, _CParser):
        def __init__(self, stream):
            _CParser.__init__(self, stream)
            _BoundedComposer.__init__(self)

        def dispose(self):
            pass
else:  # pragma: no cover - PyYAML without libyaml
    class _Loader(_BoundedComposer, yaml.reader.Reader, yaml.scanner.Scanner, yaml.parser.Parser):
        def __init__(self, stream):
            yaml.reader.Reader.__init__(self, stream)
            yaml.scanner.Scanner.__init__(self)
            yaml.parser.Parser.__init__(self)
            _BoundedComposer.__init__(self)

        def dispose(self):
            yaml.parser.Parser.dispose(self)


class _Refused(Exception):
    def __init__(self, line: int, message: str):
        self.line = line
        self.message = message


class _Builder:
    """Walk a composed node tree into plain Python values, counting every value built."""

    def __init__(self, file):
        self.file = file
        self.nodes = 0
        self._constructor = yaml.constructor.SafeConstructor()

    def build(self, node: yaml.Node, path: PathKey, lines: dict[PathKey, int] | None, depth: int = 0) -> Any:
        line = node.start_mark.line + 1
        self.nodes += 1
        if self.nodes > MAX_NODES:
            raise _fail(self.file, line, _dotted(path), f"more than {MAX_NODES:,} values (YAML aliases expanding "
                                                        "into a huge document?)")
        if depth > MAX_DEPTH:  # aliases can nest deeper than the text (an alias to its own ancestor)
            raise _fail(self.file, line, _dotted(path), f"nested deeper than {MAX_DEPTH} levels")
        if node.tag not in ALLOWED_TAGS:
            raise _fail(self.file, line, _dotted(path), f"unsupported YAML tag {_short(node.tag)!r} "
                                                        "(study files are plain YAML: no tags)")
        if lines is not None:
            lines.setdefault(path, line)
        if isinstance(node, yaml.MappingNode):
            return self._mapping(node, path, lines, depth)
        if isinstance(node, yaml.SequenceNode):
            return [self.build(item, path + (i,), lines, depth + 1) for i, item in enumerate(node.value)]
        return self._scalar(node, path)

    def _mapping(self, node: yaml.MappingNode, path: PathKey, lines, depth: int) -> dict[str, Any]:
        out: dict[str, Any] = {}
        merged: list[tuple[dict[str, Any], int]] = []
        for key_node, value_node in node.value:
            key_line = key_node.start_mark.line + 1
            if key_node.tag == _MERGE:  # `<<: *defaults`: keys of the named mapping(s) not given here
                sources = value_node.value if isinstance(value_node, yaml.SequenceNode) else [value_node]
                for source in sources:
                    value = self.build(source, path, None, depth + 1)
                    if not isinstance(value, dict):
                        raise _fail(self.file, key_line, _dotted(path), "'<<' must name a mapping (<<: *anchor)")
                    merged.append((value, key_line))
                continue
            key = self.build(key_node, path + ("<key>",), None, depth + 1)
            if not isinstance(key, (str, int, float)) or isinstance(key, bool):
                raise _fail(self.file, key_line, _dotted(path), "mapping keys must be plain scalars")
            if key in out:
                raise _fail(self.file, key_line, _dotted(path + (key,)), "duplicate key")
            if lines is not None:
                lines[path + (key,)] = key_line
            out[key] = self.build(value_node, path + (key,), lines, depth + 1)
        for source, key_line in merged:
            for key, value in source.items():
                if key not in out:
                    out[key] = value
                    if lines is not None:
                        lines.setdefault(path + (key,), key_line)
        return out

    def _scalar(self, node: yaml.ScalarNode, path: PathKey) -> Any:
        line = node.start_mark.line + 1
        if len(node.value) > MAX_SCALAR_CHARS:
            raise _fail(self.file, line, _dotted(path), f"a value of {len(node.value):,} characters "
                                                        f"(at most {MAX_SCALAR_CHARS:,})")
        try:  # the safe constructor resolves int/float/bool/null/str/timestamp exactly as safe_load would
            value = self._constructor.construct_object(node, deep=True)
        except Exception as exc:  # ValueError, KeyError (!!bool maybe), OverflowError, ConstructorError
            problem = getattr(exc, "problem", None) or f"{type(exc).__name__}: {exc}"
            raise _fail(self.file, line, _dotted(path), f"cannot read the value: {_clip(problem)}") from None
        if isinstance(value, float) and not math.isfinite(value):
            raise _fail(self.file, line, _dotted(path), f"{_clip(node.value)!r} is not a finite number "
                                                        "(inf and nan are not allowed)")
        if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= MAX_INT:
            raise _fail(self.file, line, _dotted(path), "integer out of range (at most 2**63)")
        return value


def _dotted(path: PathKey) -> str:
    return ".".join(str(p) for p in path if p != "<key>")


def _short(tag: str) -> str:
    return "!!" + tag[len(_CORE):] if tag.startswith(_CORE) else tag


def _clip(text: Any, limit: int = 80) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _line_of_offset(data: bytes | str, offset: int) -> int:
    return data.count(b"\n" if isinstance(data, bytes) else "\n", 0, offset) + 1


def read_study_bytes(path: Path) -> bytes:
    """The bytes of a regular file of at most MAX_FILE_BYTES (a FIFO or /dev/zero would never end)."""
    try:
        info = path.stat()
        if not stat.S_ISREG(info.st_mode):
            raise _fail(path, None, "", "not a regular file")
        with open(path, "rb") as handle:
            data = handle.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise _fail(path, None, "", f"cannot read file: {exc.strerror or exc}") from None
    if len(data) > MAX_FILE_BYTES:
        raise _fail(path, None, "", f"file larger than {MAX_FILE_BYTES // 1024} KiB; a study file is a short "
                                    "text file")
    return data


def decode_study(data: bytes, path: Path | str) -> str:
    """UTF-8 text (a UTF-8 byte-order mark is allowed); anything else names the line of the first bad byte."""
    head = data[:400]
    if data.startswith((b"\xff\xfe", b"\xfe\xff")) or (len(head) >= 4 and head.count(0) * 3 >= len(head)):
        raise _fail(path, 1, "", "the file looks UTF-16 (or UTF-32) encoded; save it as UTF-8")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = _line_of_offset(data, exc.start)
        raise _fail(path, line, "", f"byte 0x{data[exc.start]:02x} is not UTF-8; save the file as UTF-8") from None


def check_characters(text: str, path: Path | str) -> None:
    match = _BAD_CHARS.search(text)
    if match:
        line = _line_of_offset(text, match.start())
        column = match.start() - (text.rfind("\n", 0, match.start()) + 1) + 1
        raise _fail(path, line, "", f"control character U+{ord(match.group()):04X} at column {column} "
                                    "(not allowed in a study file)")


def load_yaml(path: Path) -> tuple[dict[str, Any], dict[PathKey, int]]:
    """Read a study file into a dict plus a map from key paths to line numbers."""
    path = Path(path)
    return load_yaml_text(decode_study(read_study_bytes(path), path), path)


def _compose(text: str, path: Path | str) -> yaml.Node | None:
    if len(text) > MAX_FILE_BYTES:
        raise _fail(path, None, "", f"text longer than {MAX_FILE_BYTES // 1024} KiB")
    check_characters(text, path)
    loader = _Loader(text)
    try:
        return loader.get_single_node()
    except _Refused as exc:
        raise _fail(path, exc.line, "", exc.message) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        line = mark.line + 1 if mark is not None else None
        if isinstance(exc, yaml.reader.ReaderError):
            line = _line_of_offset(text, exc.position)
        raise _fail(path, line, "", f"not valid YAML: {_clip(getattr(exc, 'problem', None) or exc, 120)}") from None
    finally:
        loader.dispose()


def load_yaml_text(text: str, path: Path | str = "<string>") -> tuple[dict[str, Any], dict[PathKey, int]]:
    node = _compose(text, path)
    if node is None:
        raise _fail(path, None, "", "the file is empty (no YAML document)")
    lines: dict[PathKey, int] = {}
    data = _Builder(path).build(node, (), lines)
    if not isinstance(data, dict):
        raise _fail(path, 1, "", "a study file must be a mapping (key: value) at the top level")
    return data, lines


def load_value_text(text: str, where: str) -> Any:
    """One value (a ``--set`` right-hand side) under the same limits; errors name ``where``."""
    try:
        node = _compose(text, where)
    except StudyError as exc:
        raise StudyError([Problem(where, None, "", p.message) for p in exc.problems]) from None
    if node is None:
        return None
    try:
        return _Builder(where).build(node, (), None)
    except StudyError as exc:
        raise StudyError([Problem(where, None, "", p.message) for p in exc.problems]) from None


def line_of(lines: dict[PathKey, int], loc: tuple[Any, ...]) -> int | None:
    """The line of the longest prefix of ``loc`` that the file has (missing keys: their parent)."""
    loc = tuple(loc)
    while loc:
        if loc in lines:
            return lines[loc]
        loc = loc[:-1]
    return lines.get((), None)
