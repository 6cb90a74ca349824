#!/usr/bin/python3
"""The benchmark comparison fails on a changed deterministic counter and ignores rates."""
import json
import subprocess
import sys
import tempfile
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "bench_counters.py"


def bench(rays, rate):
    return {"benchmarks": [{"name": "BM_Trace_mean", "run_name": "BM_Trace", "run_type": "aggregate",
                            "aggregate_name": "mean", "iterations": 3, "real_time": 1.0, "cpu_time": 1.0,
                            "time_unit": "ms", "rays": rays, "rays_per_second": rate}]}


def run(old, new):
    with tempfile.TemporaryDirectory() as d:
        a, b = Path(d) / "a.json", Path(d) / "b.json"
        a.write_text(json.dumps(old))
        b.write_text(json.dumps(new))
        return subprocess.run([sys.executable, str(SCRIPT), str(a), str(b)], capture_output=True, text=True)


same = run(bench(1000, 5e6), bench(1000, 4e6))  # only the rate changed: noise, not a regression
assert same.returncode == 0, same.stdout
changed = run(bench(1000, 5e6), bench(1001, 5e6))  # the work done changed
assert changed.returncode == 1 and "REGRESSION" in changed.stdout, changed.stdout
print("bench_counters: 2 passed, 0 failed")
