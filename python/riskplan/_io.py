"""Files riskplan writes and reads: atomic writes and strict JSON (RFC 8259).

Every file the Python layer writes goes through :func:`atomic_write_bytes` (a temporary file in
the same folder, flushed and fsynced, then renamed over the target), so that an error or an
interrupt never leaves a half-written file where a user's file was. JSON is written strictly: a
non-finite number (NaN, an infinity) becomes ``null`` (RFC 8259 has no such numbers), NumPy scalars
and arrays become numbers and lists.
"""

from __future__ import annotations

import errno
import json
import math
import os
import shutil
import tempfile
from typing import Any, List, Optional, Union

PathLike = Union[str, os.PathLike]

__all__ = ["atomic_write_bytes", "atomic_write_text", "json_dumps", "write_json", "read_json", "JsonFileError",
           "StagedOutputs"]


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


class StagedOutputs:
    """The files of one stage, written into a hidden folder inside ``folder`` and moved into place
    together by :meth:`commit`: a later stage sees the old set or the new one, never a mix.

    ``marker`` (a name in ``folder``) is the file that names the others (model.json, refine.json,
    map.json): :meth:`commit` removes the old one first, moves every other staged file or folder
    into place (data before the JSON files that describe it; a staged folder replaces the old folder
    whole, so no stale file of an earlier run stays in it) and moves the marker last, so a process killed during the commit leaves no marker,
    which the next stage refuses. Used as a context manager: leaving it by an exception (a full or
    read-only disk, Ctrl-C) removes the staged files and keeps the old set as it was. ``create``:
    make ``folder`` when it is missing (else that is an error naming it).
    """

    def __init__(self, folder: PathLike, marker: str, *, create: bool = True):
        self.folder = os.path.abspath(os.fspath(folder))
        self.marker = marker
        if not create and not os.path.isdir(self.folder):
            raise FileNotFoundError(errno.ENOENT, "cannot write: the folder does not exist", os.fspath(folder))
        try:
            os.makedirs(self.folder, exist_ok=True)
            self.tmp: Optional[str] = tempfile.mkdtemp(prefix=".staging-", dir=self.folder)
        except OSError as e:
            raise OSError(e.errno, f"cannot write in the folder: {e.strerror}", self.folder) from None

    def path(self, name: str) -> str:
        """Where to write ``name`` (a path relative to ``folder``) now; its folders are made."""
        assert self.tmp is not None, "StagedOutputs: used after commit or discard"
        p = os.path.join(self.tmp, name)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        return p

    def final(self, name: str) -> str:
        """Where ``name`` will be after :meth:`commit` (what the files name each other by)."""
        return os.path.join(self.folder, name)

    def commit(self) -> None:
        assert self.tmp is not None, "StagedOutputs: committed twice"
        names: List[str] = sorted(os.listdir(self.tmp))
        if self.marker not in names:
            raise FileNotFoundError(f"StagedOutputs: the marker {self.marker} was not written in {self.tmp}")
        marker = self.final(self.marker)
        if os.path.lexists(marker):
            os.unlink(marker)
        # Data before the JSON files that describe it (map.ot before map.json), the marker last.
        order = sorted((n for n in names if n != self.marker), key=lambda n: (n.endswith(".json"), n))
        for name in order + [self.marker]:
            src, dst = os.path.join(self.tmp, name), self.final(name)
            if os.path.isdir(src) and os.path.lexists(dst):
                aside = os.path.join(self.tmp, f".old-{name}")
                os.replace(dst, aside)  # the old folder goes whole (with the staging folder), the new one takes its place
            os.replace(src, dst)
        self.discard()

    def discard(self) -> None:
        tmp, self.tmp = self.tmp, None
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)

    def __enter__(self) -> "StagedOutputs":
        return self

    def __exit__(self, kind, value, tb) -> None:
        self.discard()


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
