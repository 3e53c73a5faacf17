"""Risk metrics of a plan from its per-run values (execution time, energy, clearance, ...).

Pure, vectorised functions on 1-D arrays of per-run values; definitions in docs/metrics.md:

- :func:`mean`, :func:`variance` and :func:`std` (sample variance, ``ddof=1``);
- :func:`entropy_bits`: Shannon entropy, in bits, of the binned distribution (Freedman-Diaconis bin
  width unless the caller gives one; a constant sample has entropy 0);
- :func:`var_cvar`: value at risk and conditional value at risk of the upper tail (costs, times),
  the discrete-sample definition of Rockafellar and Uryasev;
- :func:`exceedance` and :func:`proportion`: a probability of exceeding a bound, or of a per-run
  event (collision, failure), with its Wilson score interval (:func:`wilson_interval`);
- :func:`bootstrap_ci`: a seeded bootstrap confidence interval (``scipy.stats.bootstrap``);
- :func:`summarize`: all of them as one typed :class:`Summary` with strict-JSON output.

>>> from riskplan import metrics
>>> s = metrics.summarize([1.0, 2.0, 3.0, 4.0], quantity="execution_time", unit="s", seed=1)
>>> s.mean.value, s.var_alpha.value, s.cvar.value
(2.5, 4.0, 4.0)
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from statistics import NormalDist
from typing import Any, Callable, Dict, Mapping, Optional, Tuple

import numpy as np

from riskplan import _io

__all__ = ["wilson_interval", "mean", "variance", "std", "entropy_bits", "fd_bin_width", "var_cvar", "exceedance",
           "proportion", "bootstrap_ci", "summarize", "Interval", "Estimate", "Entropy", "Proportion", "Summary"]


def wilson_interval(k: int, n: int, confidence: float = 0.95) -> Tuple[float, float]:
    """The Wilson score interval of a binomial proportion: k successes in n trials, at
    ``confidence`` (two-sided; z the standard normal quantile of (1 + confidence) / 2)."""
    if n <= 0:
        raise ValueError(f"wilson_interval: n must be >= 1, got {n}")
    if not 0 <= k <= n:
        raise ValueError(f"wilson_interval: k must be in [0, n = {n}], got {k}")
    _check_level("wilson_interval", "confidence", confidence)
    z = NormalDist().inv_cdf(0.5 + confidence / 2.0)
    p = k / n
    z2n = z * z / n
    centre = (p + z2n / 2.0) / (1.0 + z2n)
    half = z * math.sqrt(p * (1.0 - p) / n + z2n / (4.0 * n)) / (1.0 + z2n)
    # The bounds are exactly 0 and 1 at k = 0 and k = n (the formula leaves rounding there).
    return 0.0 if k == 0 else max(0.0, centre - half), 1.0 if k == n else min(1.0, centre + half)


# --- input checks ----------------------------------------------------------------------------------


def _check_level(where: str, name: str, level: float) -> float:
    """``level`` as a float strictly between 0 and 1, or a ValueError naming it."""
    try:
        x = float(level)
    except (TypeError, ValueError):
        raise ValueError(f"{where}: {name} must be a number in (0, 1), got {level!r}") from None
    if not 0.0 < x < 1.0:
        raise ValueError(f"{where}: {name} must be in (0, 1), got {level!r}")
    return x


def _values(where: str, values: Any, *, min_n: int = 1) -> np.ndarray:
    """``values`` as a 1-D float array of at least ``min_n`` finite numbers, or a ValueError."""
    try:
        x = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{where}: values must be a 1-D array of numbers, got {type(values).__name__}") from None
    if x.ndim != 1:
        raise ValueError(f"{where}: values must be 1-D (one value per run), got shape {x.shape}")
    if x.size < min_n:
        raise ValueError(f"{where}: needs at least {min_n} value(s), got {x.size}")
    bad = np.flatnonzero(~np.isfinite(x))
    if bad.size:
        raise ValueError(f"{where}: values must be finite; value {bad[0]} is {x[bad[0]]}")
    return x


def _check_seed(where: str, seed: Any) -> int:
    """``seed`` as a non-negative int, or a ValueError naming it."""
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0:
        raise ValueError(f"{where}: seed must be a non-negative integer, got {seed!r}")
    return int(seed)


def _flags(where: str, flags: Any) -> np.ndarray:
    """``flags`` as a non-empty 1-D bool array (one per run), or a ValueError."""
    x = np.asarray(flags)
    if x.ndim != 1 or x.size == 0:
        raise ValueError(f"{where}: flags must be a non-empty 1-D array (one per run), got shape {x.shape}")
    if x.dtype != bool:
        if not np.issubdtype(x.dtype, np.integer) or not np.isin(x, (0, 1)).all():
            raise ValueError(f"{where}: flags must be booleans (or 0/1), got dtype {x.dtype}")
        x = x.astype(bool)
    return x


# --- moments ---------------------------------------------------------------------------------------


def mean(values: Any) -> float:
    """The sample mean."""
    return float(np.mean(_values("mean", values)))


def variance(values: Any) -> float:
    """The sample variance with ``ddof=1`` (the unbiased estimator, divisor n - 1); needs n >= 2."""
    return float(np.var(_values("variance", values, min_n=2), ddof=1))


def std(values: Any) -> float:
    """The sample standard deviation with ``ddof=1`` (square root of :func:`variance`); needs n >= 2."""
    return float(np.std(_values("std", values, min_n=2), ddof=1))


# --- entropy ---------------------------------------------------------------------------------------


def fd_bin_width(values: Any) -> Tuple[float, str]:
    """The bin width of the Freedman-Diaconis rule, 2 IQR n^(-1/3), and the rule's name. When the
    interquartile range is 0 but the values are not all equal, Scott's rule 3.49 s n^(-1/3) (s the
    ``ddof=1`` standard deviation); for a constant sample the width is 0 (one bin)."""
    x = _values("fd_bin_width", values)
    n = x.size
    q75, q25 = np.percentile(x, [75.0, 25.0])
    if q75 > q25:
        return float(2.0 * (q75 - q25) * n ** (-1.0 / 3.0)), "freedman-diaconis"
    if x.max() > x.min():
        return float(3.49 * np.std(x, ddof=1) * n ** (-1.0 / 3.0)), "scott"
    return 0.0, "constant"


@dataclass(frozen=True)
class Entropy:
    """The entropy of the binned distribution: ``bits`` with ``bins`` bins of ``bin_width`` (in the
    values' unit) from ``origin`` (the sample minimum); ``rule`` says how the width was chosen."""
    bits: float
    bin_width: float
    bins: int
    origin: float
    rule: str


def _bin_index(x: np.ndarray, origin: float, width: float, bins: int) -> np.ndarray:
    """The bin of each value: bins [origin + i w, origin + (i + 1) w), the last one closed."""
    if width == 0.0:
        return np.zeros(x.shape, dtype=np.intp)
    return np.clip(np.floor((x - origin) / width).astype(np.intp), 0, bins - 1)


def _entropy_rows(counts: np.ndarray) -> np.ndarray:
    """-sum p log2 p along the last axis of bin counts (0 log 0 = 0)."""
    p = counts / counts.sum(axis=-1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        terms = np.where(p > 0.0, -p * np.log2(np.where(p > 0.0, p, 1.0)), 0.0)
    return terms.sum(axis=-1) + 0.0  # + 0.0 turns -0.0 into 0.0


_MAX_BINS = 1_000_000


def _binning(x: np.ndarray, bin_width: Optional[float]) -> Tuple[float, float, int, str]:
    """(origin, width, bins, rule) of the binning of ``x``."""
    origin, span = float(x.min()), float(x.max() - x.min())
    if bin_width is None:
        width, rule = fd_bin_width(x)
    else:
        try:
            width, rule = float(bin_width), "fixed"
        except (TypeError, ValueError):
            raise ValueError(f"entropy_bits: bin_width must be a positive number, got {bin_width!r}") from None
        if not (math.isfinite(width) and width > 0.0):
            raise ValueError(f"entropy_bits: bin_width must be a positive number, got {bin_width!r}")
    if span == 0.0:
        return origin, width, 1, rule
    bins = int(math.floor(span / width)) + 1  # the maximum's bin is the last
    if bins > _MAX_BINS:
        raise ValueError(f"entropy_bits: bin width {width} gives {bins} bins over the range {span}; "
                         f"expected at most {_MAX_BINS} (a larger bin_width)")
    return origin, width, bins, rule


def entropy_bits(values: Any, bin_width: Optional[float] = None) -> Entropy:
    """Shannon entropy in bits, H = -sum_i p_i log2 p_i, of the fractions p_i of the values in bins of
    equal width starting at the sample minimum. ``bin_width`` (in the values' unit) fixes the width;
    without it the Freedman-Diaconis rule chooses it (:func:`fd_bin_width`). A constant sample falls
    in one bin and has entropy 0; k equally filled bins have log2 k. This is the entropy of a
    discrete distribution, not a differential entropy, so it depends on the bin width (reported)."""
    x = _values("entropy_bits", values)
    origin, width, bins, rule = _binning(x, bin_width)
    counts = np.bincount(_bin_index(x, origin, width, bins), minlength=bins)
    return Entropy(bits=float(_entropy_rows(counts.astype(float))), bin_width=width, bins=bins, origin=origin,
                   rule=rule)


# --- tail risk -------------------------------------------------------------------------------------


def _var_cvar_sorted(s: np.ndarray, alpha: float) -> Tuple[np.ndarray, np.ndarray]:
    """VaR and CVaR along the last axis of sorted samples ``s`` (see :func:`var_cvar`)."""
    n = s.shape[-1]
    # The smallest k with k / n >= alpha; the tolerance keeps e.g. 0.7 * 10 = 7.000000000000001 at 7.
    k = max(1, int(math.ceil(alpha * n - 1e-9 * max(1.0, alpha * n))))
    var = s[..., k - 1]
    cvar = var + np.maximum(s - var[..., None], 0.0).sum(axis=-1) / (n * (1.0 - alpha))
    return var, cvar


def var_cvar(values: Any, alpha: float) -> Tuple[float, float]:
    """Value at risk and conditional value at risk of the upper tail (large values are bad) at level
    ``alpha`` in (0, 1), for the empirical distribution of the sample (each value mass 1/n):

    - VaR_alpha = min{x : F(x) >= alpha}, the lower alpha-quantile (the ceil(alpha n)-th smallest value);
    - CVaR_alpha = VaR_alpha + E[(X - VaR_alpha)+] / (1 - alpha) (Rockafellar and Uryasev), the mean of
      the worst (1 - alpha) probability mass, splitting the atom at VaR where needed.

    So CVaR >= VaR, and both equal the constant for a constant sample."""
    a = _check_level("var_cvar", "alpha", alpha)
    x = _values("var_cvar", values)
    var, cvar = _var_cvar_sorted(np.sort(x), a)
    return float(var), float(cvar)


@dataclass(frozen=True)
class Interval:
    """A two-sided confidence interval at ``confidence``, computed by ``method``."""
    low: float
    high: float
    confidence: float
    method: str


@dataclass(frozen=True)
class Proportion:
    """``k`` of ``n`` runs had the event; ``p = k / n`` with its Wilson score interval."""
    k: int
    n: int
    p: float
    ci: Interval


def proportion(flags: Any, confidence: float = 0.95) -> Proportion:
    """The frequency of a per-run event (``flags``: one bool per run, e.g. collided or failed) with its
    Wilson score interval at ``confidence``."""
    f = _flags("proportion", flags)
    k, n = int(f.sum()), int(f.size)
    lo, hi = wilson_interval(k, n, confidence)
    return Proportion(k=k, n=n, p=k / n, ci=Interval(lo, hi, float(confidence), "wilson"))


def exceedance(values: Any, bound: float, confidence: float = 0.95) -> Proportion:
    """The probability that a run's value exceeds ``bound`` (strictly: X > bound), with its Wilson
    score interval at ``confidence``."""
    x = _values("exceedance", values)
    b = float(bound)
    if not math.isfinite(b):
        raise ValueError(f"exceedance: bound must be a finite number, got {bound!r}")
    return proportion(x > b, confidence)


# --- bootstrap -------------------------------------------------------------------------------------


def bootstrap_ci(values: Any, statistic: Callable[[np.ndarray], Any], *, seed: int, confidence: float = 0.95,
                 n_resamples: int = 2000) -> Interval:
    """The percentile bootstrap interval of ``statistic`` at ``confidence`` by
    ``scipy.stats.bootstrap`` with ``n_resamples`` resamples drawn from ``numpy.random.default_rng(seed)``.
    ``statistic(x, axis=-1)`` must reduce the last axis (vectorised). The same seed gives the same
    interval. A constant sample gives the degenerate interval [s, s]."""
    from scipy import stats  # imported here: SciPy is only needed for bootstrap intervals

    x = _values("bootstrap_ci", values, min_n=2)
    c = _check_level("bootstrap_ci", "confidence", confidence)
    _check_seed("bootstrap_ci", seed)
    if not isinstance(n_resamples, (int, np.integer)) or n_resamples < 1:
        raise ValueError(f"bootstrap_ci: n_resamples must be a positive integer, got {n_resamples!r}")
    if x.max() == x.min():
        s = float(np.asarray(statistic(x[None, :], axis=-1)).reshape(-1)[0])
        return Interval(s, s, c, "bootstrap-percentile")
    # Resamples in batches of about 2e6 values, so that memory stays bounded for long samples.
    res = stats.bootstrap((x,), statistic, n_resamples=int(n_resamples), vectorized=True, axis=-1,
                          batch=max(1, 2_000_000 // x.size),
                          confidence_level=c, method="percentile", rng=np.random.default_rng(int(seed)))
    ci = res.confidence_interval
    return Interval(float(ci.low), float(ci.high), c, "bootstrap-percentile")


# --- the summary -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Estimate:
    """A point estimate with its confidence interval (None where one cannot be computed, n < 2)."""
    value: Optional[float]
    ci: Optional[Interval]


@dataclass(frozen=True)
class Summary:
    """The metrics of one quantity over a plan's runs. ``unit`` is the values' unit (variance is in
    ``unit``^2, entropy in bits); ``variance`` and ``std`` use ``ddof`` (1). ``var_alpha`` and ``cvar``
    are of the upper tail at ``alpha``; ``exceedance`` is P(X > ``bound``) (None without a bound);
    ``events`` maps a per-run event's name (e.g. "collision") to its frequency. Intervals are at
    ``confidence``: Wilson for probabilities, the seeded bootstrap (``seed``, ``n_resamples``) else."""
    quantity: str
    unit: str
    n: int
    ddof: int
    alpha: float
    confidence: float
    seed: int
    n_resamples: int
    mean: Estimate
    variance: Estimate
    std: Estimate
    entropy: Estimate
    entropy_binning: Entropy
    var_alpha: Estimate
    cvar: Estimate
    bound: Optional[float]
    exceedance: Optional[Proportion]
    events: Dict[str, Proportion]

    def to_dict(self) -> Dict[str, Any]:
        """Plain dict (nested dataclasses as dicts)."""
        return dataclasses.asdict(self)

    def to_json(self, *, indent: Optional[int] = 2) -> str:
        """Strict JSON (RFC 8259): no NaN or Infinity, they become null."""
        return _io.json_dumps(self.to_dict(), indent=indent)


def _entropy_stat(origin: float, width: float, bins: int) -> Callable[..., np.ndarray]:
    """A vectorised entropy with the binning fixed (that of the whole sample), for the bootstrap."""
    def stat(x: np.ndarray, axis: int = -1) -> np.ndarray:
        x = np.moveaxis(np.asarray(x, dtype=float), axis, -1)
        idx = _bin_index(x, origin, width, bins)
        flat = np.zeros((int(np.prod(x.shape[:-1], dtype=np.intp)), bins))
        np.add.at(flat, (np.repeat(np.arange(flat.shape[0]), x.shape[-1]), idx.reshape(-1)), 1.0)
        return _entropy_rows(flat.reshape(x.shape[:-1] + (bins,)))
    return stat


def summarize(values: Any, *, quantity: str, unit: str, alpha: float = 0.95, bound: Optional[float] = None,
              seed: int, confidence: float = 0.95, n_resamples: int = 2000, bin_width: Optional[float] = None,
              events: Optional[Mapping[str, Any]] = None) -> Summary:
    """Every metric of ``values`` (one per run; e.g. execution times in ``unit`` "s") as a :class:`Summary`.
    ``events`` maps names to per-run bool flags of the same length (collision, failure, ...). With one
    run, the variance, std and every bootstrap interval are None (null in JSON)."""
    if not isinstance(quantity, str) or not quantity:
        raise ValueError(f"summarize: quantity must be a non-empty string, got {quantity!r}")
    if not isinstance(unit, str) or not unit:
        raise ValueError(f"summarize: unit must be a non-empty string, got {unit!r}")
    x = _values(f"summarize({quantity})", values)
    a = _check_level("summarize", "alpha", alpha)
    c = _check_level("summarize", "confidence", confidence)
    seed = _check_seed("summarize", seed)
    n = int(x.size)
    ent = entropy_bits(x, bin_width)

    def est(value: Optional[float], stat: Callable[..., Any]) -> Estimate:
        if n < 2:
            return Estimate(value, None)
        return Estimate(value, bootstrap_ci(x, stat, seed=seed, confidence=c, n_resamples=n_resamples))

    var, cvar = var_cvar(x, a)
    var_stat = lambda s, axis=-1: _var_cvar_sorted(np.sort(s, axis=axis), a)[0]  # noqa: E731
    cvar_stat = lambda s, axis=-1: _var_cvar_sorted(np.sort(s, axis=axis), a)[1]  # noqa: E731
    ev: Dict[str, Proportion] = {}
    for name, flags in (events or {}).items():
        p = proportion(flags, c)
        if p.n != n:
            raise ValueError(f"summarize: events[{name!r}] has {p.n} flags, expected one per run ({n})")
        ev[str(name)] = p
    return Summary(
        quantity=quantity, unit=unit, n=n, ddof=1, alpha=a, confidence=c, seed=int(seed), n_resamples=int(n_resamples),
        mean=est(float(np.mean(x)), np.mean),
        variance=est(float(np.var(x, ddof=1)) if n >= 2 else None, lambda s, axis=-1: np.var(s, axis=axis, ddof=1)),
        std=est(float(np.std(x, ddof=1)) if n >= 2 else None, lambda s, axis=-1: np.std(s, axis=axis, ddof=1)),
        entropy=est(ent.bits, _entropy_stat(ent.origin, ent.bin_width, ent.bins)), entropy_binning=ent,
        var_alpha=est(var, var_stat), cvar=est(cvar, cvar_stat),
        bound=None if bound is None else float(bound),
        exceedance=None if bound is None else exceedance(x, bound, c), events=ev)
