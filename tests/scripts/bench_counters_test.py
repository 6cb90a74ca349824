#!/usr/bin/python3
"""The benchmark comparison fails on a changed deterministic counter and ignores rates."""
import json
import subprocess
import sys
import tempfile
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "bench_counters.py"


def bench(rays, rate, phase_seconds=1e-3, jitter=0.0):
    common = {"run_name": "BM_Trace", "run_type": "aggregate", "iterations": 3, "real_time": 1.0, "cpu_time": 1.0,
              "time_unit": "ms"}
    return {"benchmarks": [
        dict(common, name="BM_Trace_mean", aggregate_name="mean", rays=rays, rays_per_second=rate,
             s_accelerations=phase_seconds, peak_rss_bytes_per_particle=120.0, load=1.0 + jitter),
        dict(common, name="BM_Trace_stddev", aggregate_name="stddev", rays=0, rays_per_second=1e4,
             s_accelerations=1e-5, peak_rss_bytes_per_particle=0.0, load=0.1)]}


def run(old, new):
    with tempfile.TemporaryDirectory() as d:
        a, b = Path(d) / "a.json", Path(d) / "b.json"
        a.write_text(json.dumps(old))
        b.write_text(json.dumps(new))
        return subprocess.run([sys.executable, str(SCRIPT), str(a), str(b)], capture_output=True, text=True)


same = run(bench(1000, 5e6), bench(1000, 4e6))  # only the rate changed: noise, not a regression
assert same.returncode == 0, same.stdout
# Phase times, memory and a counter that varies between repetitions are noise too.
noise = run(bench(1000, 5e6, 1e-3, 0.0), bench(1000, 5e6, 2e-3, 0.5))
assert noise.returncode == 0, noise.stdout
changed = run(bench(1000, 5e6), bench(1001, 5e6))  # the work done changed
assert changed.returncode == 1 and "REGRESSION" in changed.stdout, changed.stdout
print("bench_counters: 3 passed, 0 failed")
