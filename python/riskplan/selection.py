"""Choosing one plan from its simulated runs: lexicographic, mean-variance and constrained
strategies, the Pareto front, statistical separation from the runner-up, and the adaptive
allocation of further runs to the two contenders (docs/selection.md).

>>> import numpy as np
>>> from riskplan import selection
>>> a = selection.PlanSample(exec_time_s=np.array([10.0, 11.0, 12.0]), collided=np.zeros(3, bool),
...                          failed=np.zeros(3, bool))
>>> sel = selection.select({"P1": a, "P2": a})
>>> sel.chosen, sel.separated
('P1', False)
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from riskplan import _frames
from riskplan import _io
from riskplan import metrics as _metrics
from riskplan.scenario.assessment import QUANTITIES, AssessmentConfig

__all__ = ["PlanSample", "PlanKeys", "Comparison", "Selection", "Allocation", "STRATEGIES", "select", "allocate",
           "pareto_front", "plan_keys"]

#: The strategies of :func:`select` (``assessment.strategy``).
STRATEGIES = ("lexicographic", "mean_variance", "constrained")

#: Bootstrap resamples of every interval and test.
N_RESAMPLES = 2000


# --- the runs of a plan ----------------------------------------------------------------------------


def _array(name: str, values: Any, n: Optional[int], kind: str) -> np.ndarray:
    x = np.asarray(values)
    if x.ndim != 1:
        raise ValueError(f"PlanSample: {name} must be a 1-D array (one value per run), got shape {x.shape}")
    if n is not None and x.size != n:
        raise ValueError(f"PlanSample: {name} has {x.size} values, expected one per run ({n})")
    if kind == "bool":
        if x.dtype != bool:
            if x.size and not (np.issubdtype(x.dtype, np.integer) and np.isin(x, (0, 1)).all()):
                raise ValueError(f"PlanSample: {name} must be booleans (or 0/1), got dtype {x.dtype}")
            x = x.astype(bool)
    elif kind == "index":
        if x.size and not np.issubdtype(x.dtype, np.integer):
            raise ValueError(f"PlanSample: {name} must be integers, got dtype {x.dtype}")
        x = x.astype(np.int64)
        if x.size and (x.min() < 0 or np.unique(x).size != x.size):
            raise ValueError(f"PlanSample: {name} must be distinct integers >= 0")
    else:
        try:
            x = x.astype(float)
        except (TypeError, ValueError):
            raise ValueError(f"PlanSample: {name} must be numbers, got dtype {x.dtype}") from None
        bad = np.flatnonzero(~np.isfinite(x))
        if bad.size:
            raise ValueError(f"PlanSample: {name} must be finite; run {bad[0]} has {x[bad[0]]}")
    x.setflags(write=False)
    return x


@dataclass(frozen=True)
class PlanSample:
    """The simulated runs of one plan: per run its execution time (s), whether it collided (at
    least one contact), whether it failed (outcome not ``"completed"``), its ``run_index`` (run i
    of every plan shares its seed and current, so runs with the same index are paired; default
    0..n-1) and any other per-run ``quantities`` by name (``energy_j``, ``distance_m``, ...)."""

    exec_time_s: np.ndarray
    collided: np.ndarray
    failed: np.ndarray
    run_index: Optional[np.ndarray] = None
    quantities: Mapping[str, np.ndarray] = field(default_factory=dict)

    def __post_init__(self) -> None:
        t = _array("exec_time_s", self.exec_time_s, None, "float")
        n = t.size
        set_ = object.__setattr__
        set_(self, "exec_time_s", t)
        set_(self, "collided", _array("collided", self.collided, n, "bool"))
        set_(self, "failed", _array("failed", self.failed, n, "bool"))
        idx = np.arange(n) if self.run_index is None else self.run_index
        set_(self, "run_index", _array("run_index", idx, n, "index"))
        set_(self, "quantities", {str(k): _array(f"quantities[{k!r}]", v, n, "float")
                                  for k, v in dict(self.quantities).items()})

    @property
    def n(self) -> int:
        return int(self.exec_time_s.size)

    def values(self, quantity: str) -> np.ndarray:
        """The per-run values of ``quantity`` (``exec_time_s`` or a key of ``quantities``)."""
        if quantity == "exec_time_s":
            return self.exec_time_s
        if quantity not in self.quantities:
            raise ValueError(f"PlanSample: no quantity {quantity!r}; it has exec_time_s"
                             + "".join(f", {k}" for k in self.quantities))
        return self.quantities[quantity]

    def extend(self, more: "PlanSample") -> "PlanSample":
        """These runs and ``more`` (which must carry new run indices and the same quantities)."""
        if set(more.quantities) != set(self.quantities):
            raise ValueError(f"PlanSample.extend: the new runs have quantities {sorted(more.quantities)}, "
                             f"expected {sorted(self.quantities)}")
        repeated = np.intersect1d(self.run_index, more.run_index)
        if repeated.size:
            raise ValueError(f"PlanSample.extend: run index {int(repeated[0])} is already in the sample "
                             f"(the new runs must continue the run indices)")
        return PlanSample(exec_time_s=np.concatenate([self.exec_time_s, more.exec_time_s]),
                          collided=np.concatenate([self.collided, more.collided]),
                          failed=np.concatenate([self.failed, more.failed]),
                          run_index=np.concatenate([self.run_index, more.run_index]),
                          quantities={k: np.concatenate([v, more.quantities[k]]) for k, v in self.quantities.items()})

    @classmethod
    def from_simulation(cls, sim: Any) -> "PlanSample":
        """The runs of a ``riskplan.simulate.Simulation`` (run indices 0..runs-1)."""
        return cls(exec_time_s=sim.exec_time_s, collided=sim.collided, failed=np.asarray(sim.outcome) != "completed",
                   quantities={k: v for k, v in sim.arrays.items() if k != "exec_time_s"})


# --- the keys of one plan --------------------------------------------------------------------------


@dataclass(frozen=True)
class PlanKeys:
    """The figures a selection compares, of one plan: failure and collision probabilities (Wilson
    intervals), and of ``quantity`` over the completed runs the CVaR at ``alpha``, mean and std
    (ddof=1) with bootstrap intervals, and the mean-variance ``score`` mean + k std. None where the
    plan has too few completed runs (CVaR and mean need 1, intervals and std 2)."""

    plan_id: str
    n: int
    completed: int
    failure: _metrics.Proportion
    collision: _metrics.Proportion
    cvar: Optional[float]
    cvar_ci: Optional[_metrics.Interval]
    mean: Optional[float]
    mean_ci: Optional[_metrics.Interval]
    std: Optional[float]
    score: Optional[float]

    def sort_value(self, key: str) -> float:
        """The point estimate of ``key`` for ordering (+inf where it is None)."""
        v = {"failure_probability": self.failure.p, "cvar": self.cvar, "mean": self.mean, "score": self.score}[key]
        return math.inf if v is None else float(v)


def plan_keys(plan_id: str, s: PlanSample, settings: AssessmentConfig, n_resamples: int = N_RESAMPLES) -> PlanKeys:
    """The :class:`PlanKeys` of one plan's runs under ``settings``."""
    if s.n == 0:
        raise ValueError(f"select: plan {plan_id!r} has no runs")
    c = settings.confidence
    x = s.values(settings.quantity)[~s.failed]
    m = int(x.size)
    cvar = mean = std = None
    cvar_ci = mean_ci = None
    if m >= 1:
        cvar = _metrics.var_cvar(x, settings.alpha)[1]
        mean = float(np.mean(x))
    if m >= 2:
        std = float(np.std(x, ddof=1))
        cstat = _cvar_stat(settings.alpha)
        cvar_ci = _metrics.bootstrap_ci(x, cstat, seed=settings.seed, confidence=c, n_resamples=n_resamples)
        mean_ci = _metrics.bootstrap_ci(x, np.mean, seed=settings.seed, confidence=c, n_resamples=n_resamples)
    return PlanKeys(plan_id=plan_id, n=s.n, completed=m, failure=_metrics.proportion(s.failed, c),
                    collision=_metrics.proportion(s.collided, c), cvar=cvar, cvar_ci=cvar_ci, mean=mean,
                    mean_ci=mean_ci, std=std, score=None if std is None else mean + settings.k * std)


def _cvar_stat(alpha: float) -> Callable[..., np.ndarray]:
    def stat(x: np.ndarray, axis: int = -1) -> np.ndarray:
        return _metrics._var_cvar_sorted(np.sort(np.moveaxis(x, axis, -1), axis=-1), alpha)[1]
    return stat


# --- tests between two plans -----------------------------------------------------------------------


@dataclass(frozen=True)
class Comparison:
    """Plan ``a`` against plan ``b`` on one ``key``: ``better`` is the plan the ``test`` shows
    better at the confidence level (None: not separated), with its ``p_value`` (proportion tests)
    or the ``interval`` of the difference a - b (bootstrap tests); ``paired_runs`` is the number of
    runs paired by run index that the test used (0: an unpaired test)."""

    a: str
    b: str
    key: str
    test: str
    better: Optional[str]
    p_value: Optional[float]
    interval: Optional[_metrics.Interval]
    paired_runs: int

    @property
    def separated(self) -> bool:
        return self.better is not None

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


def _paired(sa: PlanSample, sb: PlanSample, mask_a: np.ndarray, mask_b: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Positions in a and in b of the runs both have (same run index) where both masks hold."""
    common, ia, ib = np.intersect1d(sa.run_index, sb.run_index, assume_unique=True, return_indices=True)
    keep = mask_a[ia] & mask_b[ib]
    return ia[keep], ib[keep]


def _compare_failure(ida: str, idb: str, sa: PlanSample, sb: PlanSample, confidence: float) -> Comparison:
    """McNemar's exact test (a binomial test on the discordant pairs) on the runs paired by run
    index; Fisher's exact test on all runs where no run pairs."""
    from scipy import stats

    ia, ib = _paired(sa, sb, np.ones(sa.n, bool), np.ones(sb.n, bool))
    if ia.size:
        fa, fb = sa.failed[ia], sb.failed[ib]
        only_a, only_b = int(np.sum(fa & ~fb)), int(np.sum(~fa & fb))
        p = 1.0 if only_a + only_b == 0 else float(stats.binomtest(only_a, only_a + only_b, 0.5).pvalue)
        test, paired, lower = "mcnemar-exact", int(ia.size), (ida if only_a < only_b else idb)
    else:
        ka, kb = int(sa.failed.sum()), int(sb.failed.sum())
        p = float(stats.fisher_exact([[ka, sa.n - ka], [kb, sb.n - kb]]).pvalue)
        test, paired, lower = "fisher-exact", 0, (ida if ka / sa.n < kb / sb.n else idb)
    better = lower if p < 1.0 - confidence else None
    return Comparison(ida, idb, "failure_probability", test, better, p, None, paired)


def _diff_interval(xa: np.ndarray, xb: np.ndarray, stat: Callable[..., np.ndarray], paired: bool,
                   settings: AssessmentConfig, n_resamples: int) -> _metrics.Interval:
    """The percentile bootstrap interval of stat(a) - stat(b) (``scipy.stats.bootstrap``; paired
    resamples run indices, unpaired resamples each plan's runs on its own)."""
    from scipy import stats

    c = settings.confidence
    if paired and np.array_equal(xa, xb):
        return _metrics.Interval(0.0, 0.0, c, "paired-bootstrap")  # every resample's difference is 0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", category=getattr(stats, "DegenerateDataWarning", RuntimeWarning))
        res = stats.bootstrap((xa, xb), lambda a, b, axis=-1: stat(a, axis=axis) - stat(b, axis=axis),
                              paired=paired, vectorized=True, n_resamples=int(n_resamples), confidence_level=c,
                              method="percentile", rng=np.random.default_rng(settings.seed))
    ci = res.confidence_interval
    return _metrics.Interval(float(ci.low), float(ci.high), c, "paired-bootstrap" if paired else "bootstrap")


def _compare_values(ida: str, idb: str, sa: PlanSample, sb: PlanSample, key: str, settings: AssessmentConfig,
                    n_resamples: int) -> Comparison:
    """CVaR, mean or score of the completed runs: the bootstrap interval of the difference,
    paired on the runs both completed (at least 2 of them), else unpaired."""
    q = settings.quantity
    stat: Callable[..., np.ndarray]
    if key == "cvar":
        stat = _cvar_stat(settings.alpha)
    elif key == "mean":
        stat = np.mean
    else:
        k = settings.k
        stat = lambda x, axis=-1: np.mean(x, axis=axis) + k * np.std(x, axis=axis, ddof=1)  # noqa: E731
    ia, ib = _paired(sa, sb, ~sa.failed, ~sb.failed)
    if ia.size >= 2:
        iv = _diff_interval(sa.values(q)[ia], sb.values(q)[ib], stat, True, settings, n_resamples)
        paired = int(ia.size)
    else:
        xa, xb = sa.values(q)[~sa.failed], sb.values(q)[~sb.failed]
        if xa.size < 2 or xb.size < 2:
            return Comparison(ida, idb, key, "none (fewer than 2 completed runs)", None, None, None, 0)
        iv = _diff_interval(xa, xb, stat, False, settings, n_resamples)
        paired = 0
    better = ida if iv.high < 0.0 else idb if iv.low > 0.0 else None
    return Comparison(ida, idb, key, iv.method, better, None, iv, paired)


class _Tests:
    """The comparisons of a selection, each computed once."""

    def __init__(self, samples: Mapping[str, PlanSample], settings: AssessmentConfig, n_resamples: int):
        self.samples, self.settings, self.n_resamples = samples, settings, n_resamples
        self._done: Dict[Tuple[str, str, str], Comparison] = {}

    def __call__(self, key: str, a: str, b: str) -> Comparison:
        k = (key, a, b)
        if k not in self._done:
            sa, sb = self.samples[a], self.samples[b]
            if key == "failure_probability":
                self._done[k] = _compare_failure(a, b, sa, sb, self.settings.confidence)
            else:
                self._done[k] = _compare_values(a, b, sa, sb, key, self.settings, self.n_resamples)
        return self._done[k]


# --- the selection ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Selection:
    """What :func:`select` chose and why.

    ``chosen`` and ``runner_up`` are plan ids (None when no plan can be chosen: none completed a
    run, or under ``constrained`` none meets the bounds; ``reason`` says which). ``separated`` says
    whether the chosen plan is statistically better than the runner-up at ``settings.confidence``:
    ``key`` is the key that separates them (or the last one tried), ``test`` its test,
    ``p_value`` or ``interval`` (of chosen - runner-up) its result, ``comparisons`` every
    comparison of the two. ``ranking`` orders every plan, ``pareto_front`` lists the plans no other
    plan beats on all of (failure probability, CVaR, mean), ``feasible`` the plans within the
    bounds (``constrained`` only, else None), ``plans`` the keys of each plan."""

    strategy: str
    settings: dict
    chosen: Optional[str]
    runner_up: Optional[str]
    separated: bool
    key: Optional[str]
    test: Optional[str]
    p_value: Optional[float]
    interval: Optional[_metrics.Interval]
    reason: str
    ranking: List[str]
    pareto_front: List[str]
    feasible: Optional[List[str]]
    plans: Dict[str, PlanKeys]
    comparisons: List[Comparison]

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    def to_json(self, *, indent: Optional[int] = 2) -> str:
        """Strict JSON (RFC 8259: no NaN or Infinity, they become null)."""
        return _io.json_dumps(self.to_dict(), indent=indent)

    def __repr__(self) -> str:
        if self.chosen is None:
            head = f"Selection ({self.strategy}): no plan chosen"
        else:
            versus = f" over {self.runner_up}" if self.runner_up else ""
            how = (f"separated on {self.key} ({self.test}" + (f", p = {self.p_value:.3g}" if self.p_value is not None else "")
                   + ")") if self.separated else "not statistically separated"
            head = f"Selection ({self.strategy}): {self.chosen}{versus}, {how}"
        body = [f"ranking {', '.join(self.ranking) or '-'}; Pareto front {', '.join(self.pareto_front) or '-'}",
                _frames.clip(f"why: {self.reason}", 100)]
        return _frames.lines(head, body)

    def to_dataframe(self):
        """One row per plan in ranking order, indexed by ``plan_id``: ``rank`` (1 first),
        ``chosen``, ``pareto`` (on the front), ``feasible`` (``constrained`` only, else None), the
        runs and completed runs, the failure and collision proportions with their Wilson intervals,
        and the CVaR, mean and std of the settings' quantity over the completed runs, its unit in the
        column names (``cvar_exec_time_s``, ``cvar_exec_time_s_low``, ...). Needs pandas
        (``pip install riskplan[pandas]``)."""
        q = self.settings.get("quantity", "exec_time_s")
        cols = ["plan_id", "rank", "chosen", "pareto", "feasible", "runs", "completed", "failure_p", "failure_low",
                "failure_high", "collision_p", "collision_low", "collision_high", f"cvar_{q}", f"cvar_{q}_low",
                f"cvar_{q}_high", f"mean_{q}", f"mean_{q}_low", f"mean_{q}_high", f"std_{q}", "score"]
        order = list(self.ranking) + [p for p in self.plans if p not in self.ranking]
        rows = []
        for i, pid in enumerate(order):
            k = self.plans[pid]
            rows.append(dict(zip(cols, [
                pid, i + 1 if pid in self.ranking else None, pid == self.chosen, pid in self.pareto_front,
                None if self.feasible is None else pid in self.feasible, k.n, k.completed, k.failure.p,
                k.failure.ci.low, k.failure.ci.high, k.collision.p, k.collision.ci.low, k.collision.ci.high, k.cvar,
                None if k.cvar_ci is None else k.cvar_ci.low, None if k.cvar_ci is None else k.cvar_ci.high, k.mean,
                None if k.mean_ci is None else k.mean_ci.low, None if k.mean_ci is None else k.mean_ci.high, k.std,
                k.score])))
        return _frames.frame(rows, cols, index="plan_id")


def pareto_front(keys: Mapping[str, PlanKeys]) -> List[str]:
    """The plans (with a completed run) that no other plan dominates on the point estimates of
    (failure probability, CVaR, mean): none is at most as large on all three and smaller on one."""
    pts = {i: (k.failure.p, k.cvar, k.mean) for i, k in keys.items() if k.completed > 0}

    def dominates(u, v) -> bool:
        return all(x <= y for x, y in zip(u, v)) and any(x < y for x, y in zip(u, v))

    return [i for i, p in pts.items() if not any(dominates(q, p) for j, q in pts.items() if j != i)]


_LEX = ("failure_probability", "cvar", "mean")


def _order(keys: Mapping[str, PlanKeys], ids: Sequence[str], first: Sequence[str], pos: Mapping[str, int]) -> List[str]:
    return sorted(ids, key=lambda i: tuple(keys[i].sort_value(k) for k in first) + (pos[i],))


def _lex_pick(ids: List[str], keys: Mapping[str, PlanKeys], tests: _Tests, pos: Mapping[str, int]) -> str:
    """The lexicographic pick among ``ids``: keep the plans not separated from the best on the
    failure probability, of them those not separated from the best on CVaR, then the least mean."""
    pool = ids
    for i, key in enumerate(_LEX[:2]):
        best = _order(keys, pool, _LEX[i:] + _LEX[:i], pos)[0]
        pool = [p for p in pool if p == best or not tests(key, best, p).separated]
    return _order(keys, pool, ("mean", "cvar", "failure_probability"), pos)[0]


def _lex_rank(keys: Mapping[str, PlanKeys], tests: _Tests, pos: Mapping[str, int]) -> List[str]:
    """Every plan, by repeated :func:`_lex_pick`: a plan with no completed run takes part (its
    failure probability is known) but ranks after those with one that its failure test keeps."""
    left = list(keys)
    ranking: List[str] = []
    while left:
        pick = _lex_pick(left, keys, tests, pos)
        ranking.append(pick)
        left.remove(pick)
    return ranking


def _separation(chosen: str, runner: str, key_seq: Sequence[str], tests: _Tests) -> Tuple[bool, List[Comparison], Comparison]:
    """Whether ``chosen`` is separated from ``runner``: the first key of ``key_seq`` whose test
    separates them decides (separated when it favours the chosen plan)."""
    done = []
    for key in key_seq:
        c = tests(key, chosen, runner)
        done.append(c)
        if c.separated:
            return c.better == chosen, done, c
    return False, done, done[-1]


def _fmt(v: Optional[float]) -> str:
    return "n/a" if v is None else f"{v:.4g}"


def _describe(c: Comparison) -> str:
    if c.p_value is not None:
        return f"{c.test}, p = {c.p_value:.3g}" + (f", {c.paired_runs} paired runs" if c.paired_runs else "")
    if c.interval is not None:
        return (f"{c.test} interval of {c.a} - {c.b} [{c.interval.low:.4g}, {c.interval.high:.4g}]"
                + (f" on {c.paired_runs} runs both completed" if c.paired_runs else ""))
    return c.test


def _no_choice(strategy: str, settings: AssessmentConfig, keys: Dict[str, PlanKeys], reason: str,
               ranking: List[str], feasible: Optional[List[str]]) -> Selection:
    return Selection(strategy=strategy, settings=settings.model_dump(mode="json"), chosen=None, runner_up=None,
                     separated=False, key=None, test=None, p_value=None, interval=None, reason=reason,
                     ranking=ranking, pareto_front=pareto_front(keys), feasible=feasible, plans=keys, comparisons=[])


def _feasibility(k: PlanKeys, settings: AssessmentConfig) -> Optional[str]:
    """Why plan keys ``k`` miss the constrained strategy's bounds (None: they meet them)."""
    why = []
    if k.completed == 0:
        return "no completed run"
    p_max, c_max = settings.max_failure_probability, settings.max_cvar_s
    if p_max is not None and k.failure.ci.high > p_max:
        why.append(f"failure probability upper bound {k.failure.ci.high:.3g} > {p_max:g}")
    if c_max is not None:
        if k.cvar_ci is None:
            why.append("no CVaR interval (fewer than 2 completed runs)")
        elif k.cvar_ci.high > c_max:
            why.append(f"CVaR upper bound {k.cvar_ci.high:.4g} > {c_max:g}")
    return "; ".join(why) or None


def select(samples: Mapping[str, PlanSample], settings: Optional[AssessmentConfig] = None, *,
           strategy: Optional[str] = None, n_resamples: int = N_RESAMPLES) -> Selection:
    """Choose a plan from the runs of each (``samples``: plan id -> :class:`PlanSample`, in the
    order ties are broken) under ``settings`` (the scenario's ``assessment``; default: its
    defaults), ``strategy`` overriding ``settings.strategy``. Every bootstrap draws from
    ``settings.seed``: the same runs give the same selection."""
    settings = AssessmentConfig() if settings is None else settings
    strategy = settings.strategy if strategy is None else strategy
    if strategy not in STRATEGIES:
        raise ValueError(f"select: strategy must be one of {', '.join(STRATEGIES)}, got {strategy!r}")
    if settings.quantity not in QUANTITIES:
        raise ValueError(f"select: quantity must be one of {', '.join(QUANTITIES)}, got {settings.quantity!r}")
    if not samples:
        raise ValueError("select: no plans to choose from")
    settings = settings.model_copy(update={"strategy": strategy})
    keys = {str(i): plan_keys(str(i), s, settings, n_resamples) for i, s in samples.items()}
    samples = {str(i): s for i, s in samples.items()}
    pos = {i: n for n, i in enumerate(keys)}
    tests = _Tests(samples, settings, n_resamples)
    unrankable = _order(keys, [i for i in keys if keys[i].completed == 0], ("failure_probability",), pos)
    feasible: Optional[List[str]] = None
    if strategy == "lexicographic":  # the failure test needs no completed run: every plan is ranked
        ranking, key_seq, unrankable = _lex_rank(keys, tests, pos), _LEX, []
    elif strategy == "mean_variance":
        ranking, key_seq = _order(keys, [i for i in keys if keys[i].completed > 0], ("score", "mean"), pos), ("score",)
    else:
        misses = {i: _feasibility(k, settings) for i, k in keys.items()}
        feasible = _order(keys, [i for i in keys if misses[i] is None], ("mean",), pos)
        rest = _order(keys, [i for i in keys if misses[i] is not None and keys[i].completed > 0], ("mean",), pos)
        if not feasible:
            reason = ("no plan meets the bounds, none chosen: "
                      + "; ".join(f"{i}: {misses[i]}" for i in keys))
            return _no_choice(strategy, settings, keys, reason, rest + unrankable, feasible)
        ranking, key_seq = feasible + rest, ("mean",)
    if not ranking or keys[ranking[0]].completed == 0:
        return _no_choice(strategy, settings, keys, "no plan completed a run, none chosen", ranking + unrankable,
                          feasible)
    chosen = ranking[0]
    contenders = feasible if feasible is not None else ranking
    runner = contenders[1] if len(contenders) > 1 else None
    ranking = ranking + unrankable
    if runner is None:
        why = "the only plan within the bounds" if feasible is not None else "the only plan with a completed run"
        return Selection(strategy=strategy, settings=settings.model_dump(mode="json"), chosen=chosen, runner_up=None,
                         separated=False, key=None, test=None, p_value=None, interval=None,
                         reason=f"{chosen}: {why}; no runner-up to separate it from", ranking=ranking,
                         pareto_front=pareto_front(keys), feasible=feasible, plans=keys, comparisons=[])
    separated, comparisons, decisive = _separation(chosen, runner, key_seq, tests)
    reason = _reason(strategy, chosen, runner, keys, separated, decisive, settings)
    return Selection(strategy=strategy, settings=settings.model_dump(mode="json"), chosen=chosen, runner_up=runner,
                     separated=separated, key=decisive.key, test=decisive.test, p_value=decisive.p_value,
                     interval=decisive.interval, reason=reason, ranking=ranking, pareto_front=pareto_front(keys),
                     feasible=feasible, plans=keys, comparisons=comparisons)


def _reason(strategy: str, chosen: str, runner: str, keys: Mapping[str, PlanKeys], separated: bool, c: Comparison,
            settings: AssessmentConfig) -> str:
    kc, kr = keys[chosen], keys[runner]
    conf = f"{settings.confidence:g}"
    q = settings.quantity
    head = {
        "lexicographic": f"{chosen} by failure probability, then CVaR_{settings.alpha:g} of {q}, then mean",
        "mean_variance": f"{chosen} has the least mean + {settings.k:g} std of {q} ({_fmt(kc.score)}; {runner}: "
                         f"{_fmt(kr.score)})",
        "constrained": f"{chosen} has the least mean {q} ({_fmt(kc.mean)}; {runner}: {_fmt(kr.mean)}) of the plans "
                       f"within the bounds",
    }[strategy]
    figures = (f" (failure {kc.failure.p:.3g} vs {kr.failure.p:.3g}, CVaR {_fmt(kc.cvar)} vs {_fmt(kr.cvar)}, "
               f"mean {_fmt(kc.mean)} vs {_fmt(kr.mean)})") if strategy == "lexicographic" else ""
    if separated:
        tail = f"; separated from the runner-up {runner} on {c.key} at confidence {conf} ({_describe(c)})"
    elif c.separated:
        tail = (f"; not separated from the runner-up {runner}: on {c.key} the test favours {runner} "
                f"({_describe(c)}), the ranking's tests are not transitive")
    else:
        tail = (f"; not separated from the runner-up {runner} at confidence {conf} (on {c.key}: {_describe(c)}); "
                f"the choice rests on point estimates")
    return head + figures + tail


# --- adaptive allocation ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Allocation:
    """The result of :func:`allocate`: the final ``selection``, the runs ``added`` per plan, the
    ``rounds`` run and why it stopped (``stopped``: ``"separated"``, ``"budget"`` or
    ``"no_contenders"``), and the ``samples`` with the added runs."""

    selection: Selection
    added: Dict[str, int]
    rounds: int
    stopped: str
    samples: Dict[str, PlanSample]

    def to_dict(self) -> dict:
        return {"selection": self.selection.to_dict(), "added": dict(self.added), "rounds": self.rounds,
                "stopped": self.stopped}

    def to_json(self, *, indent: Optional[int] = 2) -> str:
        return _io.json_dumps(self.to_dict(), indent=indent)


def allocate(samples: Mapping[str, PlanSample], sample_more: Callable[[str, int], PlanSample], *,
             settings: Optional[AssessmentConfig] = None, select_fn: Optional[Callable[..., Selection]] = None,
             budget_runs: Optional[int] = None, batch_runs: Optional[int] = None) -> Allocation:
    """Give further runs to the two contenders (the chosen plan and the runner-up) until the
    selection separates them or ``budget_runs`` runs (default ``settings.budget_runs``) are spent.

    Each round tops both contenders up to ``batch_runs`` (default ``settings.batch_runs``) more runs
    than the larger of their counts, so that their new runs pair by run index; the last round gets
    what is left of the budget. ``sample_more(plan_id, n)`` must return that plan's next ``n`` runs
    as a :class:`PlanSample` whose run indices continue the plan's (run i of every plan with the
    same seed and run index). ``select_fn(samples)`` chooses (default: :func:`select` with
    ``settings``). Deterministic given the callback."""
    settings = AssessmentConfig() if settings is None else settings
    budget = settings.budget_runs if budget_runs is None else budget_runs
    batch = settings.batch_runs if batch_runs is None else batch_runs
    for name, v in (("budget_runs", budget), ("batch_runs", batch)):
        if not isinstance(v, (int, np.integer)) or isinstance(v, bool) or v < 1:
            raise ValueError(f"allocate: {name} must be an integer >= 1, got {v!r}")
    choose = select_fn if select_fn is not None else (lambda s: select(s, settings))
    cur = {str(i): s for i, s in samples.items()}
    added = {i: 0 for i in cur}
    spent = rounds = 0
    sel = choose(cur)
    while True:
        if sel.separated:
            stopped = "separated"
            break
        if sel.chosen is None or sel.runner_up is None:
            stopped = "no_contenders"
            break
        need = _round_sizes(cur[sel.chosen].n, cur[sel.runner_up].n, int(batch), int(budget) - spent)
        if not any(need):
            stopped = "budget"
            break
        for pid, n in zip((sel.chosen, sel.runner_up), need):
            if n == 0:
                continue
            more = sample_more(pid, n)
            if not isinstance(more, PlanSample) or more.n != n:
                got = f"{more.n} runs" if isinstance(more, PlanSample) else type(more).__name__
                raise ValueError(f"allocate: sample_more({pid!r}, {n}) must return a PlanSample of {n} runs, got {got}")
            cur[pid] = cur[pid].extend(more)
            added[pid] += n
            spent += n
        rounds += 1
        sel = choose(cur)
    return Allocation(selection=sel, added=added, rounds=rounds, stopped=stopped, samples=cur)


def _round_sizes(na: int, nb: int, batch: int, room: int) -> Tuple[int, int]:
    """Runs for the two contenders this round: both up to max(na, nb) + batch, within ``room`` runs;
    when the room is short, the contender with fewer runs gets them first (the chosen one on a tie)."""
    target = max(na, nb) + batch
    a = b = 0
    for _ in range(max(0, min(room, 2 * target - na - nb))):
        if na + a <= nb + b:
            a += 1
        else:
            b += 1
    return a, b
