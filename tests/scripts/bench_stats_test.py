#!/usr/bin/python3
"""The A/B statistics: a slower series is flagged slower, an equal noisy one is not, a faster one
is faster, paired by round through the machine's drift; speed-ups count higher as better; gates."""
import random
import sys

from gbench_fixtures import ROOT, SCRIPTS

sys.path.insert(0, str(SCRIPTS))
import bench_stats as bs  # noqa: E402

ROUNDS = 7


def series(factor, seed, noise=0.03, drift=0.3):
    """Per-round times of A and B: a common drift per round (the machine's speed), its own noise each."""
    rng = random.Random(seed)
    a, b = [], []
    for _ in range(ROUNDS):
        d = 1 + rng.uniform(-drift, drift)
        a.append(100 * d * (1 + rng.uniform(-noise, noise)))
        b.append(100 * factor * d * (1 + rng.uniform(-noise, noise)))
    return a, b


def judge(a, b, threshold=0.05, higher=False):
    return bs.verdict(*bs.paired_ratio(a, b), threshold, higher)


passed = 0
for seed in range(20):
    assert judge(*series(1.15, seed)) == "slower", seed
    assert judge(*series(0.85, seed)) == "faster", seed
    ratio, lo, hi = bs.paired_ratio(*series(1.15, seed))
    assert lo <= ratio <= hi and 1.05 < ratio < 1.25, (seed, ratio, lo, hi)
passed += 3
# Equal series: no verdict at a noise of ±3 %; at ±15 % the interval does the work, and about
# 7 % of such series fall outside it at 7 rounds (the expanded bootstrap interval's coverage).
assert sum(judge(*series(1.0, seed, 0.03)) != "no change" for seed in range(100)) == 0
flagged = sum(judge(*series(1.0, seed, 0.15)) != "no change" for seed in range(100))
assert flagged <= 12, flagged
passed += 1
# A change below the threshold is no change, even where it is significant.
assert judge(*series(1.03, 1, noise=0.005)) == "no change"
passed += 1
# Speed-ups: higher is better, so a lower one of B is "slower".
a, b = series(0.8, 3)
assert judge(a, b, higher=True) == "slower" and judge(b, a, higher=True) == "faster"
passed += 1
# Unpaired drift is what the pairing removes: the same data shuffled between rounds is no longer significant.
a, b = series(1.10, 5, noise=0.01, drift=0.3)
assert judge(a, b) == "slower"
assert judge(a, b[::-1]) == "no change"
passed += 1
# Gates: the first matching regex gives the threshold; the others are ungated with the default.
g = bs.Gates(0.05, {r"^render:BM_PrimaryRays/scene:3/accel:1$": 0.02, r"#speedup$": 0.1})
assert g.lookup("render:BM_PrimaryRays/scene:3/accel:1") == (True, 0.02)
assert g.lookup(bs.metric_id("euler", "BM_Step3D/threads:2/n:64", "speedup")) == (True, 0.1)
assert g.lookup("euler:BM_Step3D/threads:2/n:64") == (False, 0.05)
passed += 1
# The shipped gates file reads (its regexes compile) and gates the primary rays.
shipped = bs.Gates.load(ROOT / "bench" / "gates.json")
assert shipped.lookup("render:BM_PrimaryRays/scene:3/accel:1")[0] and not shipped.lookup("core:BM_Sha256/4096")[0]
passed += 1
try:
    bs.paired_ratio([1, 2], [1])
    raise AssertionError("series of unequal length accepted")
except ValueError:
    passed += 1
print(f"bench_stats: {passed} passed, 0 failed")
