"""The experiment store: one SQLite file holding experiments, their plans (candidates and
hand-written routes, with their trajectories), every simulated run, and the documents of the
later stages (assessment, selection).

>>> from riskplan.pipeline.store import Store
>>> with Store("out/tank_field/riskplan.db") as db:                          # doctest: +SKIP
...     e = db.experiment(key="...", seed=1, name="tank_field", scenario_path="scenarios/tank_field.yaml")
...     db.done_runs(e, "P1")

Why SQLite: one file, no server, transactions. A batch of runs is stored in one transaction, so a
process killed at any moment leaves every batch either whole or absent; the primary key
(experiment, plan, run index) makes a run impossible to store twice. Resuming is asking which run
indices are stored (:meth:`Store.done_runs`) and simulating only the others: the simulator draws
run i's random streams from (seed, i) alone, so a run simulated now equals the one that would have
been simulated before the interruption.

What makes an experiment the same: its ``key``, which the caller derives from everything the runs
depend on (the simulation settings of the scenario and the seed; docs/pipeline.md). A plan's runs
belong to its trajectory: storing a plan again with a different trajectory digest deletes its runs.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import sqlite3
from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Set, Union

import numpy as np

from riskplan._io import json_dumps
from riskplan.simulate import RUN_ARRAYS

__all__ = ["Store", "StoreError", "PlanRecord", "ExperimentRecord", "RUN_TEXT", "RUN_REAL", "RUN_COLUMNS",
           "FORMAT", "VERSION"]

PathLike = Union[str, os.PathLike]

FORMAT = "riskplan.store"
VERSION = 1

#: Per-run columns, in the order of ``riskplan simulate``'s CSV (riskplan.simulate.RUN_COLUMNS);
#: ``run_index`` and ``seed`` are integers, ``collided`` a 0/1 integer.
RUN_TEXT = ("outcome", "min_clearance_object")
RUN_REAL = RUN_ARRAYS
RUN_COLUMNS = ("run_index", "seed", "outcome", "collided") + RUN_REAL + ("min_clearance_object",)

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS experiments (
    id INTEGER PRIMARY KEY,
    key TEXT NOT NULL,
    seed INTEGER NOT NULL,
    name TEXT NOT NULL,
    scenario_path TEXT NOT NULL,
    code_version TEXT NOT NULL,
    created_utc TEXT NOT NULL,
    config_json TEXT NOT NULL,
    UNIQUE (key, seed)
);
CREATE TABLE IF NOT EXISTS plans (
    experiment_id INTEGER NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
    plan_id TEXT NOT NULL,
    source TEXT NOT NULL CHECK (source IN ('planner', 'route')),
    trajectory_path TEXT NOT NULL,
    trajectory_sha256 TEXT NOT NULL,
    info_json TEXT NOT NULL,
    PRIMARY KEY (experiment_id, plan_id)
);
CREATE TABLE IF NOT EXISTS runs (
    experiment_id INTEGER NOT NULL,
    plan_id TEXT NOT NULL,
    run_index INTEGER NOT NULL,
    seed INTEGER NOT NULL,
    outcome TEXT NOT NULL,
    collided INTEGER NOT NULL,
    {real_columns},
    min_clearance_object TEXT NOT NULL,
    PRIMARY KEY (experiment_id, plan_id, run_index),
    FOREIGN KEY (experiment_id, plan_id) REFERENCES plans(experiment_id, plan_id) ON DELETE CASCADE
);
CREATE TABLE IF NOT EXISTS histories (
    experiment_id INTEGER NOT NULL,
    plan_id TEXT NOT NULL,
    run_index INTEGER NOT NULL,
    json TEXT NOT NULL,
    PRIMARY KEY (experiment_id, plan_id, run_index),
    FOREIGN KEY (experiment_id, plan_id) REFERENCES plans(experiment_id, plan_id) ON DELETE CASCADE
);
CREATE TABLE IF NOT EXISTS documents (
    experiment_id INTEGER NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
    kind TEXT NOT NULL,
    json TEXT NOT NULL,
    updated_utc TEXT NOT NULL,
    PRIMARY KEY (experiment_id, kind)
);
""".format(real_columns=", ".join(f"{c} REAL" for c in RUN_REAL))


class StoreError(ValueError):
    """A store file that is not a riskplan store, or of another version, or a request it cannot
    satisfy (an unknown experiment or plan); the message names the file."""


@dataclass(frozen=True)
class ExperimentRecord:
    """One experiment: ``key`` (what the runs depend on) and ``seed`` identify it."""

    id: int
    key: str
    seed: int
    name: str
    scenario_path: str
    code_version: str
    created_utc: str
    config: Dict[str, Any]


@dataclass(frozen=True)
class PlanRecord:
    """A plan of an experiment: a generated candidate (``source`` "planner") or a hand-written route
    ("route"), its trajectory file and that file's SHA-256, and ``info``: what the table and the
    report show (gammas, actions, planning time, lengths, duration, predicted distribution, ...)."""

    plan_id: str
    source: str
    trajectory_path: str
    trajectory_sha256: str
    info: Dict[str, Any] = field(default_factory=dict)


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def _code_version() -> str:
    from riskplan import __version__

    return __version__


class Store:
    """An open store file (created when missing). Use as a context manager, or call :meth:`close`.

    Raises :class:`StoreError` when ``path`` exists but is not a riskplan store of this version,
    and OSError (naming the file) when it cannot be opened or created."""

    def __init__(self, path: PathLike, *, create: bool = True):
        self.path = os.fspath(path)
        if not create and not os.path.exists(self.path):
            raise StoreError(f"{self.path}: no such store file")
        try:
            self._db = sqlite3.connect(self.path, timeout=60.0, isolation_level=None)
        except sqlite3.Error as e:
            raise OSError(f"{self.path}: cannot open the store: {e}") from None
        try:
            self._db.execute("PRAGMA foreign_keys = ON")
            self._db.execute("PRAGMA journal_mode = WAL")
            self._db.execute("PRAGMA synchronous = FULL")
            self._check_or_create()
        except sqlite3.OperationalError as e:  # a read-only folder or file, a full disk: not the file's content
            self._db.close()
            raise OSError(f"{self.path}: cannot open the store for writing: {e}") from None
        except sqlite3.DatabaseError as e:
            self._db.close()
            raise StoreError(f"{self.path}: not a riskplan store ({e})") from None
        except BaseException:
            self._db.close()
            raise

    # --- life cycle -------------------------------------------------------------------------------

    def _check_or_create(self) -> None:
        tables = {r[0] for r in self._db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        if tables and "meta" not in tables:
            raise StoreError(f"{self.path}: an SQLite file, but not a riskplan store (no meta table)")
        if "meta" in tables:
            meta = dict(self._db.execute("SELECT key, value FROM meta"))
            if meta.get("format") != FORMAT:
                raise StoreError(f"{self.path}: format {meta.get('format')!r}, expected {FORMAT!r}")
            if meta.get("version") != str(VERSION):
                raise StoreError(f"{self.path}: {FORMAT} version {meta.get('version')}, this riskplan reads "
                                 f"version {VERSION}")
            return
        with self._transaction():
            for stmt in _SCHEMA.split(";"):
                if stmt.strip():
                    self._db.execute(stmt)
            self._db.executemany("INSERT INTO meta (key, value) VALUES (?, ?)",
                                 [("format", FORMAT), ("version", str(VERSION))])

    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> "Store":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    class _Tx:
        """One write transaction. A write the disk refuses (read-only, full: SQLite's
        OperationalError) is rolled back and raised as an OSError naming the store; what earlier
        transactions stored stays."""

        def __init__(self, db: sqlite3.Connection, path: str):
            self.db, self.path = db, path

        def _failed(self, e: sqlite3.OperationalError) -> OSError:
            return OSError(f"{self.path}: cannot write the store: {e} (what was stored before is kept)")

        def __enter__(self):
            try:
                self.db.execute("BEGIN IMMEDIATE")
            except sqlite3.OperationalError as e:
                raise self._failed(e) from None
            return self.db

        def __exit__(self, kind, value, tb):
            try:
                self.db.execute("COMMIT" if kind is None else "ROLLBACK")
            except sqlite3.OperationalError as e:
                if self.db.in_transaction:
                    try:
                        self.db.execute("ROLLBACK")
                    except sqlite3.Error:
                        pass
                if kind is None or issubclass(kind, sqlite3.OperationalError):
                    raise self._failed(e) from None
                return False
            if kind is not None and issubclass(kind, sqlite3.OperationalError):
                raise self._failed(value) from None
            return False

    def _transaction(self) -> "Store._Tx":
        return Store._Tx(self._db, self.path)

    # --- experiments --------------------------------------------------------------------------------

    def experiment(self, *, key: str, seed: int, name: str, scenario_path: str,
                   config: Optional[Mapping[str, Any]] = None) -> int:
        """The id of the experiment (``key``, ``seed``), created when it is not stored yet."""
        row = self._db.execute("SELECT id FROM experiments WHERE key = ? AND seed = ?", (key, int(seed))).fetchone()
        if row is not None:
            return int(row[0])
        with self._transaction() as db:
            cur = db.execute(
                "INSERT INTO experiments (key, seed, name, scenario_path, code_version, created_utc, config_json) "
                "VALUES (?, ?, ?, ?, ?, ?, ?)",
                (key, int(seed), name, scenario_path, _code_version(), _now(), json_dumps(dict(config or {}), indent=None)))
            return int(cur.lastrowid)

    def experiments(self) -> List[ExperimentRecord]:
        """Every stored experiment, oldest first."""
        rows = self._db.execute("SELECT id, key, seed, name, scenario_path, code_version, created_utc, config_json "
                                "FROM experiments ORDER BY id").fetchall()
        return [ExperimentRecord(int(r[0]), r[1], int(r[2]), r[3], r[4], r[5], r[6], json.loads(r[7])) for r in rows]

    def set_config(self, experiment_id: int, config: Mapping[str, Any]) -> None:
        """Replace the experiment's ``config`` (what the latest pipeline run used: folders, runs
        asked, the artifacts the report reads)."""
        with self._transaction() as db:
            cur = db.execute("UPDATE experiments SET config_json = ? WHERE id = ?",
                             (json_dumps(dict(config), indent=None), experiment_id))
            if cur.rowcount != 1:
                raise StoreError(f"{self.path}: no experiment {experiment_id}")

    def experiment_record(self, experiment_id: int) -> ExperimentRecord:
        for e in self.experiments():
            if e.id == experiment_id:
                return e
        raise StoreError(f"{self.path}: no experiment {experiment_id}")

    # --- plans --------------------------------------------------------------------------------------

    def put_plan(self, experiment_id: int, plan: PlanRecord) -> bool:
        """Store (or update) a plan. Returns True when the plan's stored runs were kept, False when
        it is new or its trajectory changed (its old runs, if any, are deleted)."""
        if plan.source not in ("planner", "route"):
            raise StoreError(f"{self.path}: plan {plan.plan_id!r}: source must be 'planner' or 'route', "
                             f"got {plan.source!r}")
        with self._transaction() as db:
            row = db.execute("SELECT trajectory_sha256 FROM plans WHERE experiment_id = ? AND plan_id = ?",
                             (experiment_id, plan.plan_id)).fetchone()
            kept = row is not None and row[0] == plan.trajectory_sha256
            if row is not None and not kept:
                for table in ("runs", "histories"):
                    db.execute(f"DELETE FROM {table} WHERE experiment_id = ? AND plan_id = ?",
                               (experiment_id, plan.plan_id))
            db.execute(
                "INSERT INTO plans (experiment_id, plan_id, source, trajectory_path, trajectory_sha256, info_json) "
                "VALUES (?, ?, ?, ?, ?, ?) ON CONFLICT (experiment_id, plan_id) DO UPDATE SET "
                "source = excluded.source, trajectory_path = excluded.trajectory_path, "
                "trajectory_sha256 = excluded.trajectory_sha256, info_json = excluded.info_json",
                (experiment_id, plan.plan_id, plan.source, plan.trajectory_path, plan.trajectory_sha256,
                 json_dumps(plan.info, indent=None)))
            return kept

    def remove_plans_except(self, experiment_id: int, plan_ids: Iterable[str]) -> List[str]:
        """Delete the experiment's plans (and their runs) not in ``plan_ids``; returns their ids."""
        keep = set(plan_ids)
        gone = [p.plan_id for p in self.plans(experiment_id) if p.plan_id not in keep]
        with self._transaction() as db:
            for pid in gone:
                db.execute("DELETE FROM runs WHERE experiment_id = ? AND plan_id = ?", (experiment_id, pid))
                db.execute("DELETE FROM histories WHERE experiment_id = ? AND plan_id = ?", (experiment_id, pid))
                db.execute("DELETE FROM plans WHERE experiment_id = ? AND plan_id = ?", (experiment_id, pid))
        return gone

    def plans(self, experiment_id: int) -> List[PlanRecord]:
        """The experiment's plans, in the order they were first stored."""
        rows = self._db.execute("SELECT plan_id, source, trajectory_path, trajectory_sha256, info_json FROM plans "
                                "WHERE experiment_id = ? ORDER BY rowid", (experiment_id,)).fetchall()
        return [PlanRecord(r[0], r[1], r[2], r[3], json.loads(r[4])) for r in rows]

    def plan(self, experiment_id: int, plan_id: str) -> PlanRecord:
        for p in self.plans(experiment_id):
            if p.plan_id == plan_id:
                return p
        raise StoreError(f"{self.path}: experiment {experiment_id} has no plan {plan_id!r}")

    # --- runs ---------------------------------------------------------------------------------------

    def done_runs(self, experiment_id: int, plan_id: str) -> Set[int]:
        """The run indices of the plan that are stored."""
        rows = self._db.execute("SELECT run_index FROM runs WHERE experiment_id = ? AND plan_id = ?",
                                (experiment_id, plan_id))
        return {int(r[0]) for r in rows}

    def add_runs(self, experiment_id: int, plan_id: str, rows: Mapping[str, Sequence[Any]],
                 histories: Optional[Mapping[int, Mapping[str, Any]]] = None) -> int:
        """Store a batch of runs in one transaction: ``rows`` maps every name of :data:`RUN_COLUMNS`
        to one value per run; ``histories`` (run index -> history, see :meth:`put_history`) are
        stored (replaced) in the same transaction. A run index already stored is an error (nothing
        of the batch is stored then). Returns the number of runs stored."""
        missing = [c for c in RUN_COLUMNS if c not in rows]
        if missing:
            raise StoreError(f"{self.path}: a batch of runs without the columns {missing}")
        n = len(rows["run_index"])
        if any(len(rows[c]) != n for c in RUN_COLUMNS):
            raise StoreError(f"{self.path}: a batch of runs whose columns differ in length")
        table = []
        for i in range(n):
            row = [experiment_id, plan_id, int(rows["run_index"][i]), int(rows["seed"][i]), str(rows["outcome"][i]),
                   int(bool(rows["collided"][i]))]
            row += [_real(rows[c][i]) for c in RUN_REAL]
            row.append(str(rows["min_clearance_object"][i]))
            table.append(row)
        sql = (f"INSERT INTO runs (experiment_id, plan_id, {', '.join(RUN_COLUMNS)}) "
               f"VALUES ({', '.join('?' * (len(RUN_COLUMNS) + 2))})")
        hist = [(experiment_id, plan_id, int(i), json_dumps(dict(self._checked_history(plan_id, int(i), h)), indent=None))
                for i, h in sorted((histories or {}).items())]
        try:
            with self._transaction() as db:
                db.executemany(sql, table)
                db.executemany(_PUT_HISTORY, hist)
        except sqlite3.IntegrityError as e:
            raise StoreError(f"{self.path}: plan {plan_id!r}: a run of this batch is stored already, or the plan "
                             f"is not ({e})") from None
        return n

    def runs(self, experiment_id: int, plan_id: str, limit: Optional[int] = None) -> Dict[str, np.ndarray]:
        """The plan's stored runs by run index: each name of :data:`RUN_COLUMNS` to an array (text
        columns as object arrays). ``limit``: only the runs with index < limit."""
        q = f"SELECT {', '.join(RUN_COLUMNS)} FROM runs WHERE experiment_id = ? AND plan_id = ?"
        args: List[Any] = [experiment_id, plan_id]
        if limit is not None:
            q += " AND run_index < ?"
            args.append(int(limit))
        rows = self._db.execute(q + " ORDER BY run_index", args).fetchall()
        out: Dict[str, np.ndarray] = {}
        for j, c in enumerate(RUN_COLUMNS):
            vals = [r[j] for r in rows]
            if c in RUN_TEXT:
                out[c] = np.array(vals, dtype=object)
            elif c == "collided":
                out[c] = np.array(vals, dtype=bool)
            elif c in ("run_index", "seed"):
                out[c] = np.array(vals, dtype=np.int64)
            else:
                out[c] = np.array([np.nan if v is None else v for v in vals], dtype=float)
        return out

    # --- histories -----------------------------------------------------------------------------------

    def put_history(self, experiment_id: int, plan_id: str, run_index: int, history: Mapping[str, Any]) -> None:
        """Store (replace) the flown state history of one run: ``history`` holds at least ``t_s``
        (one time per sample) and ``position_m`` (one [x, y, z] per sample), as lists."""
        self._checked_history(plan_id, run_index, history)
        with self._transaction() as db:
            db.execute(_PUT_HISTORY, (experiment_id, plan_id, int(run_index), json_dumps(dict(history), indent=None)))

    def _checked_history(self, plan_id: str, run_index: int, history: Mapping[str, Any]) -> Mapping[str, Any]:
        for k in ("t_s", "position_m"):
            if k not in history:
                raise StoreError(f"{self.path}: plan {plan_id!r} run {run_index}: a history without {k!r}")
        return history

    def histories(self, experiment_id: int, plan_id: str) -> Dict[int, Dict[str, Any]]:
        """The plan's stored run histories by run index (see :meth:`put_history`)."""
        rows = self._db.execute("SELECT run_index, json FROM histories WHERE experiment_id = ? AND plan_id = ? "
                                "ORDER BY run_index", (experiment_id, plan_id))
        return {int(r[0]): json.loads(r[1]) for r in rows}

    # --- documents ----------------------------------------------------------------------------------

    def put_document(self, experiment_id: int, kind: str, doc: Mapping[str, Any]) -> None:
        """Store (replace) the experiment's document of ``kind`` ("assessment", "selection", ...)."""
        with self._transaction() as db:
            db.execute("INSERT INTO documents (experiment_id, kind, json, updated_utc) VALUES (?, ?, ?, ?) "
                       "ON CONFLICT (experiment_id, kind) DO UPDATE SET json = excluded.json, "
                       "updated_utc = excluded.updated_utc", (experiment_id, kind, json_dumps(dict(doc), indent=None), _now()))

    def document(self, experiment_id: int, kind: str) -> Optional[Dict[str, Any]]:
        row = self._db.execute("SELECT json FROM documents WHERE experiment_id = ? AND kind = ?",
                               (experiment_id, kind)).fetchone()
        return None if row is None else json.loads(row[0])


_PUT_HISTORY = ("INSERT INTO histories (experiment_id, plan_id, run_index, json) VALUES (?, ?, ?, ?) "
                "ON CONFLICT (experiment_id, plan_id, run_index) DO UPDATE SET json = excluded.json")


def _real(v: Any) -> Optional[float]:
    x = float(v)
    return x if np.isfinite(x) else None
