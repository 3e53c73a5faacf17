"""The risk metrics (riskplan.metrics) against analytic values and independent computations."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy import stats

from riskplan import calibrate, metrics


def test_wilson_interval_matches_scipy():
    for k, n, c in [(0, 20, 0.95), (3, 20, 0.95), (20, 20, 0.9), (7, 1000, 0.99), (1, 1, 0.5)]:
        ci = stats.binomtest(k, n).proportion_ci(confidence_level=c, method="wilson")
        lo, hi = metrics.wilson_interval(k, n, c)
        assert lo == pytest.approx(ci.low, abs=1e-12) and hi == pytest.approx(ci.high, abs=1e-12), (k, n, c)
    with pytest.raises(ValueError, match="k must be in"):
        metrics.wilson_interval(3, 2)
    assert calibrate.wilson_interval is metrics.wilson_interval  # one definition


def test_moments_use_ddof_1():
    x = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]  # sum of squared deviations from the mean 5 is 32
    assert metrics.mean(x) == 5.0
    assert metrics.variance(x) == pytest.approx(32.0 / 7.0, rel=1e-15)
    assert metrics.std(x) == pytest.approx(math.sqrt(32.0 / 7.0), rel=1e-15)
    with pytest.raises(ValueError, match="at least 2"):
        metrics.variance([1.0])


@pytest.mark.parametrize("k", [1, 2, 5, 8, 13])
def test_entropy_of_k_equally_filled_bins_is_log2_k(k):
    x = np.repeat(np.arange(k, dtype=float), 7)  # seven values at each bin's left edge
    e = metrics.entropy_bits(x, bin_width=1.0)
    assert e.bins == k and e.bin_width == 1.0 and e.rule == "fixed"
    assert e.bits == pytest.approx(math.log2(k), abs=1e-12)
    centres = np.repeat(np.arange(k) + 0.5, 3) * 0.25  # bin centres, width 0.25
    assert metrics.entropy_bits(centres, bin_width=0.25).bits == pytest.approx(math.log2(k), abs=1e-12)


def test_entropy_matches_an_independent_histogram():
    x = np.random.default_rng(3).gamma(2.0, 1.5, size=500)
    e = metrics.entropy_bits(x)
    q75, q25 = np.percentile(x, [75, 25])
    assert e.rule == "freedman-diaconis" and e.bin_width == pytest.approx(2 * (q75 - q25) / 500 ** (1 / 3))
    edges = e.origin + e.bin_width * np.arange(e.bins + 1)
    counts, _ = np.histogram(x, bins=edges)
    assert counts.sum() == 500  # every value binned
    assert e.bits == pytest.approx(stats.entropy(counts, base=2), abs=1e-12)


def test_entropy_of_a_constant_is_zero_and_rules_fall_back():
    e = metrics.entropy_bits(np.full(40, 12.5))
    assert e.bits == 0.0 and e.bins == 1 and e.rule == "constant"
    x = np.r_[np.zeros(30), 1.0, 2.0]  # interquartile range 0, not constant: Scott's rule
    e = metrics.entropy_bits(x)
    assert e.rule == "scott" and e.bin_width == pytest.approx(3.49 * np.std(x, ddof=1) * 32 ** (-1 / 3))
    with pytest.raises(ValueError, match="bin_width must be a positive number"):
        metrics.entropy_bits(x, bin_width=0.0)
    with pytest.raises(ValueError, match="at most"):
        metrics.entropy_bits([0.0, 1e9], bin_width=1.0)


def test_var_cvar_of_known_discrete_samples():
    x = np.arange(1.0, 11.0)  # 1..10, each mass 0.1
    assert metrics.var_cvar(x, 0.9) == (9.0, 10.0)
    var, cvar = metrics.var_cvar(x, 0.85)  # the worst 0.15: 0.1 at 10 and 0.05 of the atom at 9
    assert var == 9.0 and cvar == pytest.approx((0.1 * 10 + 0.05 * 9) / 0.15, rel=1e-14)
    assert metrics.var_cvar(x, 0.7) == (7.0, pytest.approx(9.0))  # 0.7 * 10 rounds above 7 in floating point
    assert metrics.var_cvar(x[::-1], 0.5) == (5.0, pytest.approx(8.0))  # order does not matter
    assert metrics.var_cvar(np.full(9, 3.25), 0.95) == (3.25, 3.25)
    rng = np.random.default_rng(11)
    for _ in range(20):  # CVaR >= VaR, and CVaR is the tail mean when alpha n is whole
        y, a = rng.normal(size=40), rng.uniform(0.01, 0.99)
        v, c = metrics.var_cvar(y, a)
        assert c >= v
        v, c = metrics.var_cvar(y, 0.75)
        assert c == pytest.approx(np.sort(y)[30:].mean(), rel=1e-12)


def test_var_cvar_of_the_exponential():
    for a in (0.5, 0.9, 0.95):
        q = -math.log1p(-a)  # VaR of Exp(1); CVaR = 1 + VaR (memorylessness)
        n = 200_000  # the quantile grid: the empirical tail mean converges as 1/n
        grid = -np.log1p(-(np.arange(n) + 0.5) / n)
        v, c = metrics.var_cvar(grid, a)
        assert v == pytest.approx(q, abs=1e-4) and c == pytest.approx(1 + q, rel=1e-3)
        v, c = metrics.var_cvar(np.random.default_rng(5).exponential(size=n), a)
        assert v == pytest.approx(q, abs=0.03) and c == pytest.approx(1 + q, abs=0.04)


def test_exceedance_and_event_frequencies():
    p = metrics.exceedance([1.0, 2.0, 3.0, 4.0, 5.0], bound=3.0)  # strictly above: 4 and 5
    assert (p.k, p.n, p.p) == (2, 5, 0.4)
    assert (p.ci.low, p.ci.high) == metrics.wilson_interval(2, 5) and p.ci.method == "wilson"
    f = metrics.proportion([True, False, False, True], confidence=0.9)
    ci = stats.binomtest(2, 4).proportion_ci(confidence_level=0.9, method="wilson")
    assert f.p == 0.5 and f.ci.low == pytest.approx(ci.low, abs=1e-12) and f.ci.high == pytest.approx(ci.high, abs=1e-12)
    with pytest.raises(ValueError, match="booleans"):
        metrics.proportion([0.5, 1.0])


def test_bootstrap_is_seeded_and_covers_the_statistic():
    x = np.random.default_rng(2).exponential(2.0, size=200)
    a = metrics.bootstrap_ci(x, np.mean, seed=7, n_resamples=500)
    assert a == metrics.bootstrap_ci(x, np.mean, seed=7, n_resamples=500)
    assert a != metrics.bootstrap_ci(x, np.mean, seed=8, n_resamples=500)
    assert a.low < x.mean() < a.high and a.method == "bootstrap-percentile"
    # Independent computation: the percentile interval of means of resamples from the same generator
    # as SciPy draws them (integers(0, n, (n_resamples, n))).
    idx = np.random.default_rng(7).integers(0, x.size, (500, x.size))
    means = x[idx].mean(axis=-1)
    assert a.low == pytest.approx(np.percentile(means, 2.5), rel=1e-2)
    assert a.high == pytest.approx(np.percentile(means, 97.5), rel=1e-2)
    c = metrics.bootstrap_ci(np.full(10, 4.0), np.mean, seed=1)
    assert (c.low, c.high) == (4.0, 4.0)
    with pytest.raises(ValueError, match="seed must be"):
        metrics.bootstrap_ci(x, np.mean, seed=None)  # type: ignore[arg-type]


def test_summarize_is_consistent_and_strict_json():
    rng = np.random.default_rng(4)
    t = 100.0 + rng.exponential(10.0, size=150)
    collided = rng.uniform(size=150) < 0.1
    s = metrics.summarize(t, quantity="execution_time", unit="s", alpha=0.9, bound=120.0, seed=3,
                          n_resamples=300, events={"collision": collided})
    assert s.n == 150 and s.ddof == 1 and s.unit == "s"
    assert s.mean.value == pytest.approx(t.mean()) and s.std.value == pytest.approx(t.std(ddof=1))
    assert (s.var_alpha.value, s.cvar.value) == metrics.var_cvar(t, 0.9)
    assert s.entropy.value == metrics.entropy_bits(t).bits == s.entropy_binning.bits
    for e in (s.mean, s.variance, s.std, s.entropy, s.var_alpha, s.cvar):
        assert e.ci.low <= e.value <= e.ci.high, e
    assert s.exceedance == metrics.exceedance(t, 120.0)
    assert s.events["collision"].k == int(collided.sum())
    again = metrics.summarize(t, quantity="execution_time", unit="s", alpha=0.9, bound=120.0, seed=3,
                              n_resamples=300, events={"collision": collided})
    assert again == s  # seeded
    doc = json.loads(s.to_json())
    assert doc["cvar"]["value"] == s.cvar.value and doc["events"]["collision"]["ci"]["method"] == "wilson"
    one = metrics.summarize([5.0], quantity="energy", unit="J", seed=0)
    text = one.to_json(indent=None)
    assert "NaN" not in text and json.loads(text)["std"] == {"value": None, "ci": None}
    assert json.loads(text)["entropy"]["value"] == 0.0


def test_bad_input_is_named():
    with pytest.raises(ValueError, match=r"summarize\(execution_time\): values must be finite; value 1 is nan"):
        metrics.summarize([1.0, float("nan")], quantity="execution_time", unit="s", seed=0)
    with pytest.raises(ValueError, match="alpha must be in"):
        metrics.var_cvar([1.0, 2.0], 1.0)
    with pytest.raises(ValueError, match="must be 1-D"):
        metrics.mean([[1.0, 2.0]])
    with pytest.raises(ValueError, match="unit must be"):
        metrics.summarize([1.0], quantity="time", unit="", seed=0)
    with pytest.raises(ValueError, match=r"events\['collision'\] has 1 flags"):
        metrics.summarize([1.0, 2.0], quantity="time", unit="s", seed=0, events={"collision": [True]})
