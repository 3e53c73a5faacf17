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
from riskplan._io import write_json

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
                with open(self.path, encoding="utf-8") as f:
                    doc = json.load(f)
                if doc.get("format") != FORMAT or doc.get("version") != VERSION:
                    raise ValueError(f"format {doc.get('format')!r} version {doc.get('version')!r}, expected "
                                     f"{FORMAT!r} version {VERSION}")
                stages = doc.get("stages")
                if not isinstance(stages, dict):
                    raise ValueError("no 'stages' object")
                self.stages = stages
            except (OSError, ValueError) as e:
                self.notes.append(f"{self.path}: not used ({e}); every stage runs")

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


def files_sha(paths: Iterable[str]) -> Dict[str, str]:
    """SHA-256 of each file by its path as given."""
    return {os.fspath(p): _artifacts.sha256(p) for p in paths}
