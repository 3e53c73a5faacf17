"""Executors of the Monte Carlo stage: batches of simulated runs of one plan each, run in local
processes (:class:`LocalExecutor`) or on a Dask cluster (:class:`DaskExecutor`), and stored by
:func:`run_campaign` as they finish.

>>> from riskplan.pipeline import executors
>>> with Store("out/tank_field/riskplan.db") as db:                              # doctest: +SKIP
...     report = executors.run_campaign(db, eid, [("P1", "out/tank_field/refine/trajectories/P1.json", [3])],
...                                     runs=100, seed=1, executor=executors.LocalExecutor(2))

What travels to a worker (a :class:`Batch`): the scenario's YAML text and the trajectory's JSON
text, each with its SHA-256, never paths, so a worker needs no shared file system; only meshes the
scene names by path must be reachable at the same absolute path (docs/pipeline.md). A worker
process builds the ``Simulator`` once per scenario digest and parses a trajectory once per digest
(:func:`run_batch` keeps them in a small cache), then flies ``Simulator.run(trajectory, seed,
run_index, fix_actions)`` per run: run i draws its random streams from (seed, i) alone, so the
rows do not depend on the executor, the worker count or the batching.

Only the main process writes to the store, one transaction per finished batch (its runs and
histories together), so a process killed at any moment loses at most the batches in flight.
"""

from __future__ import annotations

import abc
import collections
import concurrent.futures as _cf
import contextlib
import hashlib
import multiprocessing
import os
import signal
import threading
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, Iterator, List, Optional, Sequence, Set, Tuple, Union

from riskplan.pipeline.store import RUN_COLUMNS, RUN_REAL, Store, StoreError

__all__ = ["Batch", "ScenarioText", "TrajectoryText", "RunError", "ExecutorError", "Executor", "LocalExecutor",
           "DaskExecutor", "CampaignReport", "run_batch", "run_campaign", "extend", "make_executor",
           "DEFAULT_BATCH_RUNS", "THREAD_ENV"]

PathLike = Union[str, os.PathLike]
Progress = Optional[Callable[[int, int], None]]

#: Runs per batch unless asked otherwise (docs/pipeline.md: long enough that the per-batch cost
#: is small against the runs, short enough that a kill loses little and two workers stay busy).
DEFAULT_BATCH_RUNS = 10

#: The environment of every worker process: one thread each (the parallelism is the processes).
THREAD_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
              "NUMEXPR_NUM_THREADS": "1", "VECLIB_MAXIMUM_THREADS": "1"}


class RunError(RuntimeError):
    """A run (or a batch) that failed in a worker: names the plan and the run index."""

    def __init__(self, plan_id: str, run_index: int, message: str):
        super().__init__(plan_id, run_index, message)
        self.plan_id, self.run_index, self.message = plan_id, run_index, message

    def __str__(self) -> str:
        return f"plan {self.plan_id} run {self.run_index}: {self.message}"


class ExecutorError(RuntimeError):
    """An executor that cannot start (a missing optional dependency, an unreachable scheduler) or
    a worker that does not match this process (another riskplan version)."""


# --- what travels to a worker ---------------------------------------------------------------------


def _sha256_text(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


@dataclass(frozen=True)
class ScenarioText:
    """A scenario as text: ``source`` (its path, for messages), the YAML ``text``, ``base_dir``
    (the folder relative mesh paths resolve against) and ``sha256`` (of text and base_dir)."""

    source: str
    text: str
    base_dir: str
    sha256: str

    @classmethod
    def from_path(cls, path: PathLike) -> "ScenarioText":
        p = os.path.abspath(os.fspath(path))
        with open(p, encoding="utf-8") as f:
            text = f.read()
        base = os.path.dirname(p)
        return cls(p, text, base, _sha256_text(base + "\0" + text))


@dataclass(frozen=True)
class TrajectoryText:
    """A trajectory JSON as text, with ``sha256`` of its bytes (``artifacts.sha256`` of the file)."""

    source: str
    text: str
    sha256: str

    @classmethod
    def from_path(cls, path: PathLike) -> "TrajectoryText":
        p = os.path.abspath(os.fspath(path))
        with open(p, "rb") as f:
            data = f.read()
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as e:
            raise ValueError(f"{p}: not a trajectory JSON (not UTF-8 text: {e})") from None
        return cls(p, text, hashlib.sha256(data).hexdigest())


@dataclass(frozen=True)
class Batch:
    """One task: runs ``run_indices`` of plan ``plan_id`` (the trajectory) in the scenario with the
    experiment ``seed`` and the position fixes after ``fix_actions``; ``history_runs`` (a subset of
    ``run_indices``) also return their flown state history. ``history_only``: the runs are stored
    already, only their histories are wanted."""

    scenario: ScenarioText
    trajectory: TrajectoryText
    plan_id: str
    run_indices: Tuple[int, ...]
    seed: int
    fix_actions: Tuple[int, ...] = ()
    history_runs: Tuple[int, ...] = ()
    history_only: bool = False

    def describe(self) -> str:
        r = self.run_indices
        span = f"run {r[0]}" if len(r) == 1 else f"runs {r[0]}..{r[-1]}"
        return f"plan {self.plan_id} {span}"


# --- the worker function --------------------------------------------------------------------------

_CACHE_LOCK = threading.Lock()
_SIMULATORS: "collections.OrderedDict[str, Any]" = collections.OrderedDict()
_TRAJECTORIES: "collections.OrderedDict[str, Any]" = collections.OrderedDict()
_MAX_SIMULATORS, _MAX_TRAJECTORIES = 2, 16


def _cached(cache: "collections.OrderedDict[str, Any]", key: str, limit: int, make: Callable[[], Any]) -> Any:
    with _CACHE_LOCK:
        if key in cache:
            cache.move_to_end(key)
            return cache[key]
    value = make()
    with _CACHE_LOCK:
        cache[key] = value
        while len(cache) > limit:
            cache.popitem(last=False)
    return value


def _build_simulator(sc: ScenarioText):
    from riskplan import scenario as _scenario
    from riskplan import simulate as _simulate

    s = _scenario.loads(sc.text, source=sc.source, base_dir=sc.base_dir)
    return _simulate.simulator(s)


def _parse_trajectory(t: TrajectoryText):
    from riskplan import _core

    return _core.motion.Trajectory.from_json(t.text, t.source)


def _history(h) -> Dict[str, Any]:
    """A ``History`` (rows at the scenario's ``simulation.history_rate_hz``) as the store keeps it."""
    return {"t_s": h.t_s.tolist(), "position_m": h.position_m.tolist(), "reference_m": h.reference_position_m.tolist()}


def _code_version() -> str:
    from riskplan import __version__

    return __version__


def run_batch(batch: Batch) -> Dict[str, Any]:
    """Fly the batch's runs (in a worker process, or in this one): returns ``rows`` (each name of
    ``RUN_COLUMNS`` to one value per run, in ``run_indices`` order; empty when ``history_only``),
    ``histories`` (run index -> {"t_s", "position_m", "reference_m"} lists), ``wall_s``, ``worker``
    (host:pid) and ``code_version``.

    Raises :class:`RunError` naming the plan and the run that failed (for a scenario or
    trajectory that cannot be read: the batch's first run)."""
    t0 = time.perf_counter()
    first = batch.run_indices[0] if batch.run_indices else -1
    try:
        sim = _cached(_SIMULATORS, batch.scenario.sha256, _MAX_SIMULATORS, lambda: _build_simulator(batch.scenario))
        traj = _cached(_TRAJECTORIES, batch.trajectory.sha256, _MAX_TRAJECTORIES,
                       lambda: _parse_trajectory(batch.trajectory))
    except Exception as e:  # a scenario or trajectory the worker cannot read: name the batch
        raise RunError(batch.plan_id, first, f"{type(e).__name__}: {e}") from None
    rows: Dict[str, List[Any]] = {c: [] for c in RUN_COLUMNS}
    histories: Dict[int, Dict[str, Any]] = {}
    keep = set(batch.history_runs)
    fixes = list(batch.fix_actions)
    for i in batch.run_indices:
        try:
            if i in keep:
                r, h = sim.run_with_history(traj, batch.seed, i, fixes)
                histories[i] = _history(h)
            else:
                r = sim.run(traj, batch.seed, i, fixes)
        except Exception as e:
            raise RunError(batch.plan_id, i, f"{type(e).__name__}: {e}") from None
        if batch.history_only:
            continue
        rows["run_index"].append(int(i))
        rows["seed"].append(int(batch.seed))
        rows["outcome"].append(r.outcome)
        rows["collided"].append(r.contacts > 0)
        for c in RUN_REAL:
            rows[c].append(float(getattr(r, c)))
        rows["min_clearance_object"].append(r.min_clearance_object)
    import socket

    return {"plan_id": batch.plan_id, "rows": rows, "histories": histories, "wall_s": time.perf_counter() - t0,
            "worker": f"{socket.gethostname()}:{os.getpid()}", "code_version": _code_version()}


def _worker_init() -> None:
    """A local worker ignores SIGINT, which a terminal sends to the whole process group: Ctrl-C is
    the main process's to handle (it cancels what is pending, stores what finished and stops the
    workers)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _noop() -> None:
    """A task that only makes the pool start a worker."""


@contextlib.contextmanager
def _sigint_ignored() -> Iterator[None]:
    """SIGINT ignored for the moment the pool starts its worker processes: an ignored signal stays
    ignored across exec, so a worker that is still importing (before :func:`_worker_init`) is not
    killed by a Ctrl-C sent to the process group. The main thread only; elsewhere a no-op."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)


# --- executors ------------------------------------------------------------------------------------


@contextlib.contextmanager
def _environment(values: Dict[str, str]) -> Iterator[None]:
    old = {k: os.environ.get(k) for k in values}
    os.environ.update(values)
    try:
        yield
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


class Executor(abc.ABC):
    """Where batches run. Use as a context manager (or :meth:`start` / :meth:`close`);
    :func:`run_campaign` starts and closes one that is not started yet, so a started executor can
    serve several campaigns (the selector's :func:`extend` calls)."""

    name = "executor"
    workers = 1

    def __init__(self) -> None:
        self.started = False

    def __enter__(self) -> "Executor":
        self.start()
        return self

    def __exit__(self, kind, value, tb) -> None:
        self.close(abort=kind is not None)

    def start(self) -> None:
        self.started = True

    def close(self, abort: bool = False) -> None:
        """Stop the workers (``abort``: without waiting for the batches they run)."""
        self.started = False

    @abc.abstractmethod
    def submit(self, batch: Batch) -> Any:
        """A future of :func:`run_batch` (``batch``): ``done()``, ``result()``, ``cancel()``."""

    @abc.abstractmethod
    def wait_first(self, futures: Sequence[Any]) -> Set[Any]:
        """Block until at least one of ``futures`` is done; the done ones."""

    def cancel(self, futures: Sequence[Any]) -> None:
        for f in futures:
            f.cancel()

    def describe(self) -> str:
        return f"{self.name}({self.workers})"


class _Deferred(_cf.Future):
    """The in-process executor's future: the batch runs when it is waited for."""

    def __init__(self, batch: Batch):
        super().__init__()
        self.batch = batch

    def run(self) -> None:
        if not self.set_running_or_notify_cancel():
            return
        try:
            self.set_result(run_batch(self.batch))
        except BaseException as e:  # KeyboardInterrupt included: the campaign sees it from wait_first
            self.set_exception(e)
            if not isinstance(e, Exception):
                raise


class LocalExecutor(Executor):
    """``workers`` local processes (``concurrent.futures.ProcessPoolExecutor``, 'spawn' context:
    no fork of a threaded parent), each single-threaded (:data:`THREAD_ENV`). ``workers=1`` runs the
    batches in this process unless ``in_process=False``."""

    name = "local"

    def __init__(self, workers: int = 1, *, in_process: Optional[bool] = None):
        super().__init__()
        if int(workers) < 1:
            raise ValueError(f"LocalExecutor: workers must be >= 1, got {workers}")
        self.workers = int(workers)
        self.in_process = self.workers == 1 if in_process is None else bool(in_process)
        if self.in_process and self.workers != 1:
            raise ValueError("LocalExecutor: in_process needs workers=1")
        self._pool: Optional[_cf.ProcessPoolExecutor] = None
        self._env: Optional[contextlib.ExitStack] = None

    def start(self) -> None:
        if self.started:
            return
        if not self.in_process:
            # Worker processes are spawned as batches are submitted and inherit os.environ then:
            # the single-thread settings hold for the executor's life (the parent's libraries are
            # loaded already, so they do not change it).
            self._env = contextlib.ExitStack()
            self._env.enter_context(_environment(THREAD_ENV))
            self._pool = _cf.ProcessPoolExecutor(self.workers, mp_context=multiprocessing.get_context("spawn"),
                                                 initializer=_worker_init)
            # Every worker is started now (one submit starts one while none is idle), with SIGINT
            # ignored from its first instruction; the no-op tasks finish once the workers are up.
            with _sigint_ignored():
                for _ in range(self.workers):
                    self._pool.submit(_noop)
        super().start()

    def close(self, abort: bool = False) -> None:
        pool, self._pool = self._pool, None
        if pool is not None:
            if abort:
                processes = list(getattr(pool, "_processes", {}).values())
                pool.shutdown(wait=False, cancel_futures=True)
                for p in processes:  # do not wait for the batches they fly
                    p.terminate()
                for p in processes:
                    p.join(10)
            else:
                pool.shutdown(wait=True, cancel_futures=True)
        if self._env is not None:
            self._env.close()
            self._env = None
        super().close(abort)

    def submit(self, batch: Batch) -> Any:
        if self._pool is None:
            if not self.in_process:
                raise ExecutorError("LocalExecutor: submit before start()")
            return _Deferred(batch)
        return self._pool.submit(run_batch, batch)

    def wait_first(self, futures: Sequence[Any]) -> Set[Any]:
        if self.in_process:
            done = {f for f in futures if f.done()}
            if done:
                return done
            futures[0].run()
            return {futures[0]}
        return _cf.wait(futures, return_when=_cf.FIRST_COMPLETED).done


def _import_distributed():
    try:
        import distributed
    except ImportError as e:
        raise ExecutorError(f"the Dask executor needs dask.distributed, which is not installed ({e}): "
                            "pip install riskplan[dask]") from None
    return distributed


class DaskExecutor(Executor):
    """Batches on a Dask cluster: ``scheduler`` "tcp://host:port" (a running scheduler, whose
    workers have this riskplan installed), or None for a ``distributed.LocalCluster`` of
    ``workers`` single-threaded processes started and closed by the executor. Needs the ``dask``
    extra (``pip install riskplan[dask]``)."""

    name = "dask"

    def __init__(self, scheduler: Optional[str] = None, workers: int = 2, *, timeout_s: float = 30.0):
        super().__init__()
        if scheduler is None and int(workers) < 1:
            raise ValueError(f"DaskExecutor: workers must be >= 1, got {workers}")
        self.scheduler = scheduler
        self.workers = int(workers)
        self.timeout_s = float(timeout_s)
        self.client = None
        self._cluster = None

    def start(self) -> None:
        if self.started:
            return
        distributed = _import_distributed()
        if self.scheduler is None:
            self._cluster = distributed.LocalCluster(n_workers=self.workers, threads_per_worker=1, processes=True,
                                                     dashboard_address=None, env=dict(THREAD_ENV))
            self.client = distributed.Client(self._cluster)
        else:
            try:
                self.client = distributed.Client(self.scheduler, timeout=self.timeout_s)
            except (OSError, TimeoutError) as e:
                raise ExecutorError(f"cannot reach the Dask scheduler {self.scheduler}: {e}") from None
            self.workers = max(1, sum(int(w.get("nthreads", 1)) for w in
                                      self.client.scheduler_info().get("workers", {}).values()))
        super().start()

    def close(self, abort: bool = False) -> None:
        client, cluster = self.client, self._cluster
        self.client = self._cluster = None
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
        super().close(abort)

    def submit(self, batch: Batch) -> Any:
        if self.client is None:
            raise ExecutorError("DaskExecutor: submit before start()")
        return self.client.submit(run_batch, batch, pure=False)

    def wait_first(self, futures: Sequence[Any]) -> Set[Any]:
        distributed = _import_distributed()
        return set(distributed.wait(list(futures), return_when="FIRST_COMPLETED").done)

    def cancel(self, futures: Sequence[Any]) -> None:
        if self.client is not None and futures:
            self.client.cancel(list(futures))

    def describe(self) -> str:
        return f"dask({self.scheduler or 'LocalCluster'}, {self.workers})"


def make_executor(kind: str = "local", workers: int = 1, scheduler: Optional[str] = None) -> Executor:
    """The executor the command line names: ``kind`` "local" or "dask" (``scheduler`` only for dask)."""
    if kind == "local":
        if scheduler is not None:
            raise ValueError("--scheduler needs --executor dask")
        return LocalExecutor(workers)
    if kind == "dask":
        _import_distributed()
        return DaskExecutor(scheduler, workers)
    raise ValueError(f"unknown executor {kind!r}: expected 'local' or 'dask'")


# --- campaigns -------------------------------------------------------------------------------------


@dataclass
class CampaignReport:
    """What a campaign did: runs asked per plan, runs stored now and in all (index < runs),
    batches submitted, wall time and the throughput of the runs it stored."""

    experiment_id: int
    executor: str
    workers: int
    runs: int
    plans: List[str]
    stored_runs: int = 0
    total_runs: int = 0
    skipped_runs: int = 0
    submitted_batches: int = 0
    stored_batches: int = 0
    histories: int = 0
    wall_s: float = 0.0
    per_plan: Dict[str, int] = field(default_factory=dict)

    @property
    def runs_per_s(self) -> float:
        return self.stored_runs / self.wall_s if self.wall_s > 0 else 0.0

    def to_json(self) -> Dict[str, Any]:
        return {"experiment_id": self.experiment_id, "executor": self.executor, "workers": self.workers,
                "runs": self.runs, "plans": list(self.plans), "stored_runs": self.stored_runs,
                "total_runs": self.total_runs, "skipped_runs": self.skipped_runs,
                "submitted_batches": self.submitted_batches, "stored_batches": self.stored_batches,
                "histories": self.histories, "wall_s": self.wall_s, "runs_per_s": self.runs_per_s,
                "per_plan": dict(self.per_plan)}


PlanSpec = Tuple[str, PathLike, Sequence[int]]


def _batches(store: Store, experiment_id: int, scenario: ScenarioText, plans: Sequence[PlanSpec], runs: int,
             seed: int, batch_runs: int, history_runs: Sequence[int], report: CampaignReport) -> List[Batch]:
    """The batches of the runs [0, runs) not stored yet, round-robin over the plans (so every plan
    advances alike), plus the histories asked for whose runs are stored without one."""
    per_plan: List[List[Batch]] = []
    wanted_histories = sorted({int(h) for h in history_runs if 0 <= int(h) < runs})
    for plan_id, path, fixes in plans:
        record = store.plan(experiment_id, plan_id)
        traj = TrajectoryText.from_path(path)
        if traj.sha256 != record.trajectory_sha256:
            raise StoreError(f"{store.path}: plan {plan_id!r} was stored with trajectory sha256 "
                             f"{record.trajectory_sha256[:16]}..., but {traj.source} has {traj.sha256[:16]}... "
                             "(store the plan again: its runs belong to the old trajectory)")
        done = store.done_runs(experiment_id, plan_id)
        report.skipped_runs += len([i for i in done if i < runs])
        todo = [i for i in range(runs) if i not in done]
        keep = set(wanted_histories)
        common = dict(scenario=scenario, trajectory=traj, plan_id=plan_id, seed=seed,
                      fix_actions=tuple(int(a) for a in fixes))
        mine = [Batch(run_indices=tuple(todo[k:k + batch_runs]),
                      history_runs=tuple(i for i in todo[k:k + batch_runs] if i in keep), **common)
                for k in range(0, len(todo), batch_runs)]
        have = set(store.histories(experiment_id, plan_id)) if wanted_histories else set()
        late = tuple(i for i in wanted_histories if i in done and i not in have)
        if late:
            mine.append(Batch(run_indices=late, history_runs=late, history_only=True, **common))
        per_plan.append(mine)
    out: List[Batch] = []
    for k in range(max((len(b) for b in per_plan), default=0)):
        out.extend(b[k] for b in per_plan if k < len(b))
    return out


def run_campaign(store: Store, experiment_id: int, plans: Sequence[PlanSpec], runs: int, seed: int,
                 executor: Executor, *, batch_runs: int = DEFAULT_BATCH_RUNS, history_runs: Sequence[int] = (),
                 progress: Progress = None, scenario: Optional[PathLike] = None) -> CampaignReport:
    """Simulate the runs [0, ``runs``) of every plan that the store does not hold yet, and store
    them as their batches finish (one transaction per batch, only in this process).

    Parameters
    ----------
    store, experiment_id
        The open store and the experiment (its ``seed`` must be ``seed``).
    plans : list of (plan_id, trajectory path, fix_actions)
        Plans stored already (:meth:`Store.put_plan`) with the SHA-256 of that trajectory file.
    runs, seed : int
        Runs per plan; the experiment seed (run i of every plan uses (seed, i)).
    executor : Executor
        Started and closed here unless it is started already.
    batch_runs : int
        Runs per task.
    history_runs : run indices
        Runs whose flown state history is stored too.
    progress : callable(done, total), optional
        Stored runs (index < runs) of these plans against ``len(plans) * runs``, at the start and
        after every stored batch.
    scenario : path, optional
        The scenario file (default: the experiment's ``scenario_path``).

    Raises
    ------
    KeyboardInterrupt
        After cancelling what is pending and storing the batches that had finished.
    RunError
        A run that failed in a worker (naming the plan and run); the finished batches are stored.
    StoreError
        An unknown experiment or plan, another seed, or a trajectory file that is not the plan's.
    """
    runs, seed, batch_runs = int(runs), int(seed), int(batch_runs)
    if runs < 0:
        raise ValueError(f"runs must be >= 0, got {runs}")
    if batch_runs < 1:
        raise ValueError(f"batch_runs must be >= 1, got {batch_runs}")
    t0 = time.perf_counter()
    exp = store.experiment_record(experiment_id)
    if exp.seed != seed:
        raise StoreError(f"{store.path}: experiment {experiment_id} has seed {exp.seed}, the campaign asked for {seed}")
    ids = [str(p[0]) for p in plans]
    if len(set(ids)) != len(ids):
        raise ValueError(f"a plan listed twice in the campaign: {ids}")
    sc = ScenarioText.from_path(scenario if scenario is not None else exp.scenario_path)
    report = CampaignReport(experiment_id, executor.describe(), executor.workers, runs, ids)
    todo = _batches(store, experiment_id, sc, plans, runs, seed, batch_runs, history_runs, report)
    total = runs * len(ids)
    done_runs = report.skipped_runs
    if progress is not None:
        progress(done_runs, total)

    def stored(n: int) -> None:
        nonlocal done_runs
        done_runs += n
        if progress is not None:
            progress(done_runs, total)

    if todo:
        owned = not executor.started
        if owned:
            executor.start()
        try:
            _drive(store, experiment_id, executor, todo, report, stored)
        except BaseException:
            if owned:
                executor.close(abort=True)
            raise
        if owned:
            executor.close()
    for pid in ids:
        report.per_plan[pid] = len([i for i in store.done_runs(experiment_id, pid) if i < runs])
    report.total_runs = sum(report.per_plan.values())
    report.wall_s = time.perf_counter() - t0
    return report


def _drive(store: Store, experiment_id: int, executor: Executor, todo: List[Batch], report: CampaignReport,
           stored: Callable[[int], None]) -> None:
    """Submit the batches (a window of a few per worker in flight), store each as it finishes."""
    window = max(4, 3 * executor.workers)
    queue = collections.deque(todo)
    pending: Dict[Any, Batch] = {}
    version = _code_version()

    def fill() -> None:
        while queue and len(pending) < window:
            b = queue.popleft()
            pending[executor.submit(b)] = b
            report.submitted_batches += 1

    def keep(f: Any) -> None:
        batch = pending.pop(f)
        try:
            result = f.result()
        except RunError:
            raise
        except Exception as e:  # the worker died, or the cluster lost it: name the batch
            raise RunError(batch.plan_id, batch.run_indices[0],
                           f"{batch.describe()} failed on the executor ({type(e).__name__}: {e})") from None
        if result.get("code_version") != version:
            raise ExecutorError(f"worker {result.get('worker')} runs riskplan {result.get('code_version')}, this "
                                f"process {version}: install the same version on every worker")
        n = 0 if batch.history_only else len(result["rows"]["run_index"])
        store.add_runs(experiment_id, batch.plan_id, result["rows"], histories=result["histories"])
        report.stored_runs += n
        report.stored_batches += 1
        report.histories += len(result["histories"])
        stored(n)

    try:
        fill()
        while pending:
            for f in executor.wait_first(list(pending)):
                keep(f)
            fill()
    except BaseException:
        # Ctrl-C or a failed batch: cancel what has not finished, keep what has, then re-raise.
        left = list(pending)
        executor.cancel([f for f in left if not f.done()])
        for f in left:
            if f.done() and not f.cancelled() and f in pending:
                try:
                    keep(f)
                except BaseException:  # its own failure (or the interrupt itself): the first one is raised
                    pending.pop(f, None)
        raise


def extend(store: Store, experiment_id: int, plan_ids: Sequence[str], runs: int, executor: Executor, *,
           batch_runs: int = DEFAULT_BATCH_RUNS, history_runs: Sequence[int] = (), progress: Progress = None,
           scenario: Optional[PathLike] = None) -> CampaignReport:
    """More runs of some stored plans: their runs [0, ``runs``) that are not stored yet, with the
    trajectory path and ``info["fix_actions"]`` of their PlanRecords and the experiment's seed (the
    selector's adaptive allocation calls this with a larger ``runs`` for the contenders)."""
    exp = store.experiment_record(experiment_id)
    specs: List[PlanSpec] = []
    for pid in plan_ids:
        rec = store.plan(experiment_id, pid)
        fixes = rec.info.get("fix_actions")
        if fixes is None:
            raise StoreError(f"{store.path}: plan {pid!r}: info has no 'fix_actions' (the contract's PlanRecord.info)")
        specs.append((pid, rec.trajectory_path, [int(a) for a in fixes]))
    return run_campaign(store, experiment_id, specs, runs, exp.seed, executor, batch_runs=batch_runs,
                        history_runs=history_runs, progress=progress, scenario=scenario)
