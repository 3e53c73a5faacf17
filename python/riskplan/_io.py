"""Files riskplan writes and reads: atomic writes and strict JSON (RFC 8259).

Every file the Python layer writes goes through :func:`atomic_write_bytes` (a temporary file in
the same folder, flushed and fsynced, then renamed over the target), so that an error or an
interrupt never leaves a half-written file where a user's file was. JSON is written strictly: a
non-finite number (NaN, an infinity) becomes ``null`` (RFC 8259 has no such numbers), NumPy scalars
and arrays become numbers and lists.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from typing import Any, Union

PathLike = Union[str, os.PathLike]

__all__ = ["atomic_write_bytes", "atomic_write_text", "json_dumps", "write_json", "read_json", "JsonFileError"]


def _umask() -> int:
    """The process's umask (read by setting it and setting it back)."""
    m = os.umask(0o022)
    os.umask(m)
    return m


def atomic_write_bytes(path: PathLike, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically: the old file (if any) stays whole until the new
    one is complete on disk. An OSError names ``path`` (its ``filename``), not the temporary file."""
    p = os.path.abspath(os.fspath(path))
    folder = os.path.dirname(p)
    try:
        fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(p) + ".", suffix=".tmp", dir=folder)
    except OSError as e:  # no such folder, no permission: say which file could not be written
        raise OSError(e.errno, e.strerror, os.fspath(path)) from e
    try:
        # mkstemp makes the file 0600; give it the mode the target has, or a new file's (umask).
        try:
            mode = os.stat(p).st_mode & 0o7777
        except FileNotFoundError:
            mode = 0o666 & ~_umask()
        os.chmod(tmp, mode)
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, p)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def atomic_write_text(path: PathLike, text: str) -> None:
    """:func:`atomic_write_bytes` of ``text`` in UTF-8."""
    atomic_write_bytes(path, text.encode("utf-8"))


def _plain(v: Any) -> Any:
    """``v`` with every non-finite float replaced by None and NumPy values made plain."""
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, (str, int, bool)) or v is None:
        return v
    tolist = getattr(v, "tolist", None)  # NumPy scalars and arrays
    if tolist is not None:
        return _plain(tolist())
    return v


def _layout(v: Any, indent: int, level: int) -> str:
    """Objects one key per line; a list of plain values on one line, other lists one entry per line."""
    pad, inner = " " * (indent * level), " " * (indent * (level + 1))
    if isinstance(v, dict):
        if not v:
            return "{}"
        items = [f"{inner}{json.dumps(str(k))}: {_layout(x, indent, level + 1)}" for k, x in v.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(v, list) and any(isinstance(x, (dict, list)) for x in v):
        return "[\n" + ",\n".join(inner + _layout(x, indent, level + 1) for x in v) + "\n" + pad + "]"
    return json.dumps(v, allow_nan=False)


def json_dumps(obj: Any, *, indent: Union[int, None] = 2) -> str:
    """``obj`` as strict JSON text: no NaN or Infinity (they become ``null``). With ``indent``,
    objects have one key per line and lists of numbers or strings stay on one line."""
    plain = _plain(obj)
    if indent is None:
        return json.dumps(plain, allow_nan=False)
    return _layout(plain, indent, 0)


def write_json(path: PathLike, obj: Any) -> None:
    """Write ``obj`` to ``path`` as strict JSON, atomically."""
    atomic_write_text(path, json_dumps(obj) + "\n")


class JsonFileError(ValueError):
    """A JSON file that cannot be read: the message names the file (and line and column).

    Attributes: ``file``, ``line`` and ``column`` (1-based; 0 when the error has no place, such as
    a document nested too deeply) and ``reason``."""

    def __init__(self, file: str, reason: str, line: int = 0, column: int = 0):
        super().__init__(f"{file}:{line}:{column}: invalid JSON: {reason}" if line else f"{file}: invalid JSON: {reason}")
        self.file, self.reason, self.line, self.column = file, f"invalid JSON: {reason}", line, column


class _Duplicate(ValueError):
    pass


def _unique_keys(pairs):
    out = {}
    for k, v in pairs:
        if k in out:
            raise _Duplicate(f"the key {json.dumps(k)} appears twice in one object")
        out[k] = v
    return out


def read_json(path: PathLike) -> Any:
    """The JSON document in ``path``.

    Raises
    ------
    JsonFileError
        (a ValueError) naming the file, line and column of a syntax error, or a document that
        uses NaN or Infinity (not JSON) or repeats a key in an object.
    OSError
        When the file cannot be read.
    """
    p = os.fspath(path)
    with open(p, "rb") as f:
        data = f.read()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise JsonFileError(p, f"not UTF-8 text (byte {e.start})") from None

    def _reject(name: str):
        raise ValueError(f"{name} is not a JSON number (RFC 8259)")

    try:
        return json.loads(text, parse_constant=_reject, object_pairs_hook=_unique_keys)
    except json.JSONDecodeError as e:
        raise JsonFileError(p, e.msg, e.lineno, e.colno) from None
    except ValueError as e:
        raise JsonFileError(p, str(e)) from None
    except RecursionError:
        raise JsonFileError(p, "nested too deeply") from None
