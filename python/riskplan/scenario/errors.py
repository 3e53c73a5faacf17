"""The one error of the scenario layer, and the key paths and values its messages show."""

from __future__ import annotations

import re
from typing import Any, Optional, Sequence, Union

import yaml

KeyPath = Sequence[Union[str, int]]


class ScenarioError(ValueError):
    """A scenario file (or dictionary) that does not follow the schema.

    The message reads ``FILE:LINE:COLUMN: KEY: PROBLEM``, e.g.
    ``tank_field.yaml:42:83: scene.objects[1].parts[0].dimensions.radius: expected a number > 0, got -1``.

    Attributes
    ----------
    path : str or None
        The scenario file (``"<string>"`` or ``"<dict>"`` when not read from a file).
    key : str
        The key path of the offending value, e.g. ``scene.objects[3].dimensions.radius``
        (empty for the document itself).
    line, column : int or None
        1-based position in the file where the YAML parser knows it.
    value : object
        The offending value (the key itself for unknown keys, None for missing keys).
    expected : str
        What the schema expected there.
    """

    def __init__(self, message: str, *, path: Optional[str] = None, key: str = "",
                 line: Optional[int] = None, column: Optional[int] = None,
                 value: Any = None, expected: str = ""):
        super().__init__(message)
        self.path = path
        self.key = key
        self.line = line
        self.column = column
        self.value = value
        self.expected = expected


class FieldProblem(ValueError):
    """Raised by a section's own checks (pydantic validators): the offending value's key path
    relative to the section, the value and what was expected. The reader turns it into a
    :class:`ScenarioError` with the section's place in the file."""

    def __init__(self, key: KeyPath, value: Any, expected: str, *, problem: Optional[str] = None):
        super().__init__(problem or f"expected {expected}, got {show(value)}")
        self.key = tuple(key)
        self.value = value
        self.expected = expected
        self.problem = problem


def value_at(data: Any, path: KeyPath) -> Any:
    """The value at ``path`` in nested dicts and lists, or None where the path does not lead."""
    for k in path:
        if isinstance(data, dict) and k in data:
            data = data[k]
        elif isinstance(data, list) and isinstance(k, int) and 0 <= k < len(data):
            data = data[k]
        else:
            return None
    return data


def key_str(path: KeyPath) -> str:
    """``("scene", "objects", 3, "name")`` -> ``scene.objects[3].name``."""
    out = ""
    for p in path:
        if isinstance(p, int):
            out += f"[{p}]"
        else:
            out += ("." if out else "") + str(p)
    return out


#: Longest piece of user input (a name, a path, a value) a message echoes.
MAX_ECHO = 200
_SURROGATE = re.compile("[\ud800-\udfff]")


def shorten(text: str, limit: int = MAX_ECHO) -> str:
    """``text`` as a message shows it: at most ``limit`` characters (its start and end, with the
    number left out), and undecodable bytes of a file name (surrogate escapes) as U+FFFD."""
    if len(text) > limit:
        head, tail = limit - limit // 4 - 20, limit // 4
        text = f"{text[:head]}...[{len(text) - head - tail} more characters]...{text[-tail:]}"
    if _SURROGATE.search(text):
        try:
            raw = text.encode("utf-8", "surrogateescape")
        except UnicodeEncodeError:  # a lone surrogate that is no escaped byte
            raw = text.encode("utf-8", "replace")
        text = raw.decode("utf-8", "replace")
    return text


def show(v: Any) -> str:
    """A value as the messages show it: YAML-like, at most 80 characters."""
    if isinstance(v, str):
        s = repr(v)
    elif isinstance(v, bool):
        s = "true" if v else "false"
    elif v is None:
        s = "null"
    elif isinstance(v, (dict, list, tuple)):
        s = yaml.safe_dump(_plain_value(v), default_flow_style=True, width=10_000).strip()
    else:
        s = repr(v)
    return s if len(s) <= 80 else s[:77] + "..."


def _plain_value(v: Any) -> Any:
    if isinstance(v, (list, tuple)):
        return [_plain_value(x) for x in v]
    if isinstance(v, dict):
        return {str(k): _plain_value(x) for k, x in v.items()}
    if isinstance(v, (str, int, float, bool)) or v is None:
        return v
    return str(v)
