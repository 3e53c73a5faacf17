"""The fuzz targets of riskplan's Python readers (issue 18): each reads one file the way riskplan
does, and may fail only with the errors its reader documents. Anything else that escapes
(KeyError, TypeError, RecursionError, MemoryError, AttributeError, ...) is a finding.

A target is a name, the file name the input is written as, the read, the documented errors, and the
seed files (from ``scenarios/`` and from a corpus folder that ``fuzz_readers.py corpus`` fills by
running the pipeline once on a small scenario). Used by ``fuzz_readers.py`` (atheris) and by
``tests/py/hardening/test_hardening_readers.py`` (seeded mutations and the regression inputs).
"""

from __future__ import annotations

import glob
import os
import pathlib
from typing import Any, Callable, Dict, List, NamedTuple, Optional, Tuple

REPO = pathlib.Path(__file__).resolve().parents[3]


class Target(NamedTuple):
    name: str
    file_name: str  #: the input is written to a file of this name in a fresh folder, then read
    read: Callable[[str], Any]
    allowed: Tuple[type, ...]  #: the documented errors
    seeds: Tuple[str, ...]  #: glob patterns: relative to the repository, or "corpus:" + pattern in the corpus


def _artifact(cls_name: str, module: str = "riskplan.artifacts") -> Callable[[str], Any]:
    def read(path: str):
        import importlib

        from riskplan import artifacts

        cls = getattr(importlib.import_module(module), cls_name)
        return artifacts.read(path, cls)
    return read


def _scenario(path: str):
    from riskplan import scenario

    return scenario.load(path)


def _roadmap(path: str):
    from riskplan import refine

    return refine.load_roadmap(path)


def _trajectory(path: str):
    from riskplan import refine

    return refine.load_trajectory(path)


def _pipeline_records(path: str):
    """pipeline.json as ``riskplan run`` reads it: a foreign or broken file is ignored with a note,
    so nothing may escape; then every stage's record is consulted."""
    from riskplan.pipeline.stages import StageRecords

    r = StageRecords(os.path.dirname(path))
    for name in ("map", "model", "sweep", "refine", "routes"):
        r.up_to_date(name, "0" * 64)
        r.outputs_sha(name)
    return r


def _mesh(path: str):
    from riskplan.scenario import geometry

    geometry._read_mesh_vertices.cache_clear()
    return geometry.mesh_vertices(path)


def _errors() -> Dict[str, Tuple[type, ...]]:
    from riskplan import _core
    from riskplan.scenario import ScenarioError

    artifact = (_core.mapping.ArtifactError,)
    return {"scenario": (ScenarioError,), "artifact": artifact, "none": (), "mesh": (ValueError,)}


def targets() -> Dict[str, Target]:
    """Every target by name."""
    e = _errors()
    out = [
        Target("scenario", "scenario.yaml", _scenario, e["scenario"], ("scenarios/*.yaml", "corpus:*.yaml")),
        Target("map_json", "map.json", _artifact("MapFile"), e["artifact"], ("corpus:out/map.json",)),
        Target("model_json", "model.json", _artifact("ModelFile"), e["artifact"], ("corpus:out/model/model.json",)),
        Target("candidates_json", "candidates.json", _artifact("CandidatesFile"), e["artifact"],
               ("corpus:out/candidates.json",)),
        Target("refine_json", "refine.json", _artifact("RefineFile"), e["artifact"], ("corpus:out/**/refine.json",)),
        Target("routes_json", "routes.json", _artifact("RoutesFile"), e["artifact"], ("corpus:out/**/routes.json",)),
        Target("plan_json", "P1.plan.json", _artifact("PlanFile", "riskplan.export"), e["artifact"],
               ("corpus:out/selected/*.plan.json",)),
        Target("edge_probabilities_json", "edge_probabilities.json", _artifact("CalibrationFile", "riskplan.calibrate"),
               e["artifact"], ("corpus:edge_probabilities.json",)),
        Target("roadmap_json", "roadmap.json", _roadmap, e["artifact"], ("corpus:out/model/roadmap.json",)),
        Target("trajectory_json", "P1.json", _trajectory, e["artifact"], ("corpus:out/**/trajectories/*.json",)),
        Target("pipeline_json", "pipeline.json", _pipeline_records, e["none"], ("corpus:out/pipeline.json",)),
        Target("mesh_stl", "mesh.stl", _mesh, e["mesh"], ("corpus:*.stl",)),
        Target("mesh_obj", "mesh.obj", _mesh, e["mesh"], ("corpus:*.obj",)),
    ]
    return {t.name: t for t in out}


def seed_files(target: Target, corpus: Optional[str]) -> List[str]:
    """The seed files of ``target`` (the corpus folder's only when one is given)."""
    found: List[str] = []
    for pattern in target.seeds:
        if pattern.startswith("corpus:"):
            if corpus is None:
                continue
            found += glob.glob(os.path.join(corpus, pattern[len("corpus:"):]), recursive=True)
        else:
            found += glob.glob(str(REPO / pattern), recursive=True)
    return sorted(set(f for f in found if os.path.isfile(f)))


def run_one(target: Target, data: bytes, folder: str) -> Optional[BaseException]:
    """Write ``data`` as the target's file in ``folder`` (emptied first) and read it. Returns the
    exception that is a finding (not one of ``target.allowed``), else None."""
    for old in os.listdir(folder):
        os.unlink(os.path.join(folder, old))
    path = os.path.join(folder, target.file_name)
    with open(path, "wb") as f:
        f.write(data)
    try:
        target.read(path)
    except target.allowed:
        return None
    except Exception as exc:  # a finding: an error the reader does not document (MemoryError, RecursionError too)
        return exc
    return None
