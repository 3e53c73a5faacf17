"""The record of which pipeline stages have run on which inputs: ``pipeline.json`` in the output
folder (format ``riskplan.pipeline``, version 1; docs/pipeline.md).

A stage's *inputs digest* is the SHA-256 of what it reads: the scenario sections it uses (as
validated data, so a comment or a key's order does not count), the options given on the command
line that it uses, and the SHA-256 of every artifact of an earlier stage it reads. A stage is
skipped when its record has the same inputs digest and every output it recorded is still there with
the same SHA-256; otherwise it runs and its record is replaced. The record is written atomically
after each stage, so an interrupted run keeps the records of the stages that finished.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
from typing import Any, Dict, Iterable, List, Mapping, Optional

from riskplan import artifacts as _artifacts
from riskplan._io import read_json, write_json
from riskplan.scenario.errors import shorten

__all__ = ["StageRecords", "digest", "FORMAT", "VERSION"]

FORMAT = "riskplan.pipeline"
VERSION = 1


def digest(*parts: Any) -> str:
    """SHA-256 of the parts as canonical JSON (sorted keys, no spaces)."""
    text = json.dumps(parts, sort_keys=True, separators=(",", ":"), allow_nan=True, default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


class StageRecords:
    """``pipeline.json`` of an output folder: read when it exists (an unreadable or foreign file is
    ignored with a note: every stage then runs), written after each stage."""

    def __init__(self, out_dir: str, *, force: bool = False):
        self.out_dir = out_dir
        self.path = os.path.join(out_dir, "pipeline.json")
        self.force = force
        self.notes: List[str] = []
        self.stages: Dict[str, Dict[str, Any]] = {}
        if os.path.exists(self.path):
            try:
                self.stages = _read_stages(self.path)
            except (OSError, ValueError) as e:
                self.notes.append(f"{shorten(self.path)}: not used ({shorten(str(e), 400)}); every stage runs")

    def up_to_date(self, name: str, inputs: str) -> bool:
        """Whether stage ``name`` ran on these inputs and its outputs are unchanged."""
        if self.force:
            return False
        r = self.stages.get(name)
        if not isinstance(r, dict) or r.get("inputs_sha256") != inputs:
            return False
        outputs = r.get("outputs")
        if not isinstance(outputs, dict):
            return False
        for rel, sha in outputs.items():
            p = os.path.join(self.out_dir, rel)
            if not os.path.isfile(p) or _artifacts.sha256(p) != sha:
                return False
        return True

    def outputs_sha(self, name: str) -> Dict[str, str]:
        r = self.stages.get(name) or {}
        return dict(r.get("outputs") or {})

    def record(self, name: str, inputs: str, outputs: Iterable[str], seconds: float,
               extra: Optional[Mapping[str, Any]] = None) -> None:
        """Replace stage ``name``'s record (``outputs``: paths of the files it wrote) and write the file."""
        outs = {}
        for p in outputs:
            rel = os.path.relpath(os.path.abspath(p), os.path.abspath(self.out_dir))
            outs[rel] = _artifacts.sha256(p)
        self.stages[name] = {"inputs_sha256": inputs, "outputs": outs, "seconds": float(seconds),
                             "finished_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
                             **dict(extra or {})}
        write_json(self.path, {"format": FORMAT, "version": VERSION, "stages": self.stages})


def _read_stages(path: str) -> Dict[str, Dict[str, Any]]:
    """The ``stages`` of a pipeline.json, or a ValueError saying why it cannot be used (strict JSON,
    nested at most a few levels; each record an object whose ``outputs`` map paths to digests)."""
    doc = read_json(path)
    if not isinstance(doc, dict) or doc.get("format") != FORMAT or doc.get("version") != VERSION:
        got = (f"format {shorten(repr(doc.get('format')), 60)} version {shorten(repr(doc.get('version')), 20)}"
               if isinstance(doc, dict) else f"a JSON {type(doc).__name__}")
        raise ValueError(f"{got}, expected {FORMAT!r} version {VERSION}")
    stages = doc.get("stages")
    if not isinstance(stages, dict):
        raise ValueError("no 'stages' object")
    for name, r in stages.items():
        outputs = r.get("outputs") if isinstance(r, dict) else None
        if not isinstance(outputs, dict) or not all(isinstance(v, str) for v in outputs.values()):
            raise ValueError(f"stages.{shorten(name, 60)}: expected an object with 'outputs' (paths to SHA-256 digests)")
    return stages


def files_sha(paths: Iterable[str]) -> Dict[str, str]:
    """SHA-256 of each file by its path as given."""
    return {os.fspath(p): _artifacts.sha256(p) for p in paths}
