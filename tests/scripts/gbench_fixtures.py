"""Synthetic Google Benchmark JSON for the tests of scripts/bench_*.py."""
import json
import random
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCRIPTS = ROOT / "scripts"


def entry(name, ms, rep=0, reps=1, **counters):
    """One repetition of one benchmark, as Google Benchmark writes it (times in ms)."""
    return dict({"name": name, "family_index": 0, "per_family_instance_index": 0, "run_name": name,
                 "run_type": "iteration", "repetitions": reps, "repetition_index": rep, "threads": 1,
                 "iterations": 10, "real_time": ms, "cpu_time": ms, "time_unit": "ms"}, **counters)


def aggregate(name, kind, ms, reps, **counters):
    return dict(entry(name, ms, 0, reps, **counters), name=f"{name}_{kind}", run_type="aggregate",
                aggregate_name=kind, aggregate_unit="time")


def write(path, entries, commit="0123456789abcdef0123456789abcdef01234567", dirty=False):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    context = {"date": "2026-01-01T00:00:00+00:00", "num_cpus": 2, "lumiflow_commit": commit,
               "lumiflow_dirty": "true" if dirty else "false", "lumiflow_compiler": "GNU 12.2.0",
               "lumiflow_flags": " -O3 -DNDEBUG -march=native", "lumiflow_build_type": "Release"}
    path.write_text(json.dumps({"context": context, "benchmarks": entries}))
    return path


def noisy(mean, n, rel, seed):
    """n values around mean with a relative spread `rel` (uniform), reproducible."""
    rng = random.Random(seed)
    return [mean * (1 + rng.uniform(-rel, rel)) for _ in range(n)]
