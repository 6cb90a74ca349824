#!/usr/bin/python3
"""Statistics of benchmark comparisons: paired ratios with bootstrap intervals, verdicts, gates.

A comparison of revisions A and B has, per benchmark metric, one value per round for each
(times: seconds, lower is better; speed-ups: t1/tN, higher is better; ratio counters such as
lumiflow_over_embree: lower is better). The ratio B/A is the geometric mean of the per-round
ratios b_r / a_r (paired by round, so that the machine's drift from round to round cancels),
and its 95 % interval is a bootstrap over the rounds (pairs resampled together): the expanded
percentile interval (Hesterberg 2015), whose percentiles are widened by sqrt(n/(n-1)) t(n-1)/z
because the plain percentile interval is too narrow for a handful of rounds (about 85 % rather
than 95 % coverage at 5 rounds).

Verdict against a threshold th (the smallest change that counts, e.g. 0.05):
  slower     the interval lies above 1 and the ratio exceeds 1 + th (for a higher-is-better
             metric: below 1 and under 1 - th, i.e. B scales worse)
  faster     the mirror image
  no change  otherwise: within the noise, or smaller than the threshold
The gates (bench/gates.json) name the metrics whose "slower" fails a comparison:
  {"threshold": 0.05,                       verdict threshold of every other metric
   "gates": {"regex": threshold, ...}}      re.search on the metric id
where a metric id is the benchmark name for its time, "<name>#speedup" for its speed-up and
"<name>#<counter>" for a ratio counter, each prefixed with "<program>:" (e.g.
"render:BM_PrimaryRays/scene:3/accel:1", "euler:BM_Step3D/threads:2/n:64/iterations:20#speedup").
"""
from __future__ import annotations

import json
import math
import re
from pathlib import Path
from statistics import NormalDist

import numpy as np

BOOTSTRAP_SAMPLES = 20000
CONFIDENCE = 0.95


def paired_ratio(a, b, samples: int = BOOTSTRAP_SAMPLES, seed: int = 1) -> tuple[float, float, float]:
    """(ratio, low, high): the geometric mean of b_r / a_r and its bootstrap interval."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.shape != b.shape or a.size == 0:
        raise ValueError(f"paired_ratio needs two series of one length, not {a.size} and {b.size}")
    if np.any(a <= 0) or np.any(b <= 0):
        raise ValueError("paired_ratio needs positive values")
    logs = np.log(b / a)
    ratio = math.exp(logs.mean())
    if logs.size == 1:
        return ratio, ratio, ratio
    rng = np.random.default_rng(seed)
    means = logs[rng.integers(0, logs.size, size=(samples, logs.size))].mean(axis=1)
    n = logs.size
    z = math.sqrt(n / (n - 1)) * t_quantile(1 - (1 - CONFIDENCE) / 2, n - 1)
    tail = NormalDist().cdf(-z) * 100
    lo, hi = np.percentile(means, [tail, 100 - tail])
    return ratio, math.exp(lo), math.exp(hi)


def t_quantile(p: float, df: int) -> float:
    """The p quantile of Student's t distribution with df degrees of freedom."""
    from scipy.stats import t  # Debian's python3-scipy (scripts/install-deps.sh)
    return float(t.ppf(p, df))


def verdict(ratio: float, lo: float, hi: float, threshold: float, higher_is_better: bool = False) -> str:
    """"slower", "faster" or "no change" (see the module doc)."""
    worse_up = not higher_is_better  # for times, a ratio above 1 is worse
    if lo > 1 and ratio > 1 + threshold:
        return "slower" if worse_up else "faster"
    if hi < 1 and ratio < 1 - threshold:
        return "faster" if worse_up else "slower"
    return "no change"


class Gates:
    """bench/gates.json: the default verdict threshold and the gated metrics' thresholds."""

    def __init__(self, threshold: float = 0.05, gates: dict[str, float] | None = None):
        self.threshold = float(threshold)
        self.gates = [(re.compile(k), float(v)) for k, v in (gates or {}).items()]

    @classmethod
    def load(cls, path: Path | None) -> "Gates":
        if path is None or not Path(path).exists():
            return cls()
        data = json.loads(Path(path).read_text())
        unknown = set(data) - {"threshold", "gates", "comment"}
        if unknown:
            raise ValueError(f"{path}: unknown keys {sorted(unknown)} (threshold, gates, comment)")
        return cls(data.get("threshold", 0.05), data.get("gates", {}))

    def lookup(self, metric_id: str) -> tuple[bool, float]:
        """(gated, threshold) of a metric: the first gate whose regex matches it."""
        for pattern, threshold in self.gates:
            if pattern.search(metric_id):
                return True, threshold
        return False, self.threshold


def metric_id(program: str, name: str, metric: str) -> str:
    return f"{program}:{name}" + ("" if metric == "time" else f"#{metric}")


def higher_is_better(metric: str) -> bool:
    """Speed-ups (and counters named so); times and "a_over_b" ratios are better lower."""
    return "speedup" in metric.lower()


def fmt_value(metric: str, v: float) -> str:
    """A time with its unit (s, ms, us, ns), other metrics with 4 significant digits."""
    if metric != "time":
        return f"{v:.4g}"
    unit, scale = next(((u, k) for u, k in (("s", 1), ("ms", 1e-3), ("us", 1e-6)) if v >= k), ("ns", 1e-9))
    return f"{v / scale:.3g} {unit}" if v / scale < 1000 else f"{v / scale:.0f} {unit}"


def fmt_span(metric: str, v: list[float]) -> str:
    """[median, min, max] as "median [min-max] unit"."""
    if metric != "time":
        return f"{v[0]:.4g} [{v[1]:.4g}-{v[2]:.4g}]"
    unit, scale = next(((u, k) for u, k in (("s", 1), ("ms", 1e-3), ("us", 1e-6)) if v[0] >= k), ("ns", 1e-9))
    num = lambda x: f"{x:.3g}" if x < 1000 else f"{x:.0f}"
    return f"{num(v[0] / scale)} [{num(v[1] / scale)}-{num(v[2] / scale)}] {unit}"
