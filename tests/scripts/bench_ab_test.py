#!/usr/bin/python3
"""The A/B gate (scripts/bench_ab.py analyse on synthetic rounds): a gated benchmark that is
slower fails, an ungated one does not, a changed deterministic counter fails, speed-ups pair
the 1- and N-thread runs of one round; and the filters that run one group of benchmarks."""
import json
import subprocess
import sys
import tempfile
from pathlib import Path

from gbench_fixtures import SCRIPTS, entry, noisy, write

sys.path.insert(0, str(SCRIPTS))
import bench_ab  # noqa: E402

ROUNDS = 6
GATED, FREE = "BM_Gated/threads:1", "BM_Free/n:10"


def make_work(d, slow_gated=1.0, slow_free=1.0, slow_two_threads=1.0, rays_b=1000):
    """Rounds of A and B: a common drift per round, 2 % noise; B's times scaled by the factors."""
    d = Path(d)
    plan = {"sides": {s: {"rev": s.upper(), "commit": s * 40, "dirty": False, "benchmarks": {}} for s in "ab"},
            "units": [], "filter": ".", "rounds": ROUNDS, "min_time": None, "machine": {"key": "test-machine"},
            "date": "2026-01-01T00:00:00Z"}
    (d / "plan.json").write_text(json.dumps(plan))
    drift = noisy(1.0, ROUNDS, 0.3, seed=7)
    for r in range(1, ROUNDS + 1):
        for side, seed in (("a", 100 + r), ("b", 200 + r)):
            f = 1.0 if side == "a" else None
            e = noisy(1.0, 4, 0.02, seed)
            k = drift[r - 1]
            write(d / f"round-{r}" / f"{side}-core-0.json", [
                entry(GATED, 10 * k * e[0] * (f or slow_gated), rays=1000 if side == "a" else rays_b),
                entry("BM_Gated/threads:2", 6 * k * e[1] * (f or slow_gated * slow_two_threads), rays=1000),
            ])
            write(d / f"round-{r}" / f"{side}-core-1.json", [
                entry(FREE, 5 * k * e[2] * (f or slow_free), **{"rays/s": 1e6 * e[3]})])
    return d


def analyse(work, gates):
    g = Path(work) / "gates.json"
    g.write_text(json.dumps({"threshold": 0.05, "gates": gates}))
    save = Path(work) / "ab.json"
    r = subprocess.run([sys.executable, str(SCRIPTS / "bench_ab.py"), "analyse", str(work), "--gates", str(g),
                        "--save", str(save)], capture_output=True, text=True)
    return r, json.loads(save.read_text()) if save.exists() else None


def row(result, name, metric="time"):
    return next(x for x in result["rows"] if x["benchmark"] == name and x["metric"] == metric)


passed = 0
gates = {r"^core:BM_Gated/threads:1$": 0.05, r"^core:BM_Gated/threads:2#speedup$": 0.10}
with tempfile.TemporaryDirectory() as d:
    r, res = analyse(make_work(d), gates)  # A/A: nothing changed
    assert r.returncode == 0 and res["status"] == "pass", r.stdout + r.stderr
    assert all(x["verdict"] == "no change" for x in res["rows"]), r.stdout
    passed += 1
with tempfile.TemporaryDirectory() as d:
    r, res = analyse(make_work(d, slow_free=1.3), gates)  # an ungated benchmark slower: reported, not failed
    assert r.returncode == 0, r.stdout + r.stderr
    assert row(res, FREE)["verdict"] == "slower" and not row(res, FREE)["gated"], r.stdout
    assert "slower" in r.stdout
    passed += 1
with tempfile.TemporaryDirectory() as d:
    r, res = analyse(make_work(d, slow_gated=1.2), gates)  # a gated benchmark slower: fails
    assert r.returncode == 1 and res["status"] == "fail", r.stdout + r.stderr
    x = row(res, GATED)
    assert x["gated"] and x["verdict"] == "slower" and x["lo"] > 1.0 and "FAIL" in r.stdout, r.stdout
    assert row(res, "BM_Gated/threads:2", "speedup")["verdict"] == "no change"  # both thread counts slower alike
    passed += 1
with tempfile.TemporaryDirectory() as d:
    r, res = analyse(make_work(d, slow_gated=0.8), gates)  # gated but faster: passes
    assert r.returncode == 0 and row(res, GATED)["verdict"] == "faster", r.stdout
    passed += 1
with tempfile.TemporaryDirectory() as d:
    r, res = analyse(make_work(d, slow_two_threads=1.25), gates)  # 2 threads slower: the speed-up drops
    assert r.returncode == 1, r.stdout + r.stderr
    s = row(res, "BM_Gated/threads:2", "speedup")
    assert s["verdict"] == "slower" and s["gated"] and s["ratio"] < 0.85, r.stdout
    assert row(res, GATED)["verdict"] == "no change"
    passed += 1
with tempfile.TemporaryDirectory() as d:
    r, res = analyse(make_work(d, rays_b=1001), gates)  # the work done changed
    assert r.returncode == 1 and "COUNTER CHANGED" in r.stdout, r.stdout
    assert res["counters_changed"] == [{"program": "core", "benchmark": GATED, "counter": "rays", "a": 1000, "b": 1001}]
    passed += 1
# One process runs one group: the variants that differ only in threads:N, matched exactly.
units = bench_ab.units_of(["BM_F/kind:0/threads:1/real_time", "BM_F/kind:0/threads:2/real_time",
                           "BM_F/kind:1/threads:1/real_time", "BM_G/n:1.5"])
assert sorted(map(len, units)) == [1, 1, 2], units
assert bench_ab.exact_filter(["BM_G/n:1.5", "BM_H"]) == r"^(BM_G/n:1\.5|BM_H)$"
passed += 1
print(f"bench_ab: {passed} passed, 0 failed")
