#!/usr/bin/python3
"""The comparison of two runs (scripts/bench_counters.py, behind scripts/bench-compare.sh): a
changed deterministic counter fails it; rates, phase times, memory and varying counters do not;
time and speed-up changes are reported in both directions."""
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from gbench_fixtures import SCRIPTS, entry, write

SCRIPT = SCRIPTS / "bench_counters.py"


def run_file(path, rays=1000, rate=5e6, phase=1e-3, load=(1.0, 1.0, 1.0), t1=(10.0, 10.2, 9.9), t2=(5.0, 5.1, 5.05)):
    reps = len(t1)
    return write(path, [entry("BM_Trace/threads:1", t, i, reps, rays=rays, **{"rays/s": rate, "s_accelerations": phase,
                                                                             "peak_rss_bytes_per_particle": 120.0 + i, "load": load[i]})
                        for i, t in enumerate(t1)] +
                 [entry("BM_Trace/threads:2", t, i, reps, rays=rays) for i, t in enumerate(t2)])


def compare(d, old_kw, new_kw, *extra):
    a, b = run_file(Path(d) / "old" / "lumiflow-bench-render.json", **old_kw), run_file(Path(d) / "new" / "lumiflow-bench-render.json", **new_kw)
    return subprocess.run([sys.executable, str(SCRIPT), str(a), str(b), *extra], capture_output=True, text=True)


passed = 0
with tempfile.TemporaryDirectory() as d:
    r = compare(d, {}, {"rate": 4e6})  # only a rate changed: not a counter change
    assert r.returncode == 0 and "0 changed" in r.stdout, r.stdout
    passed += 1
    r = compare(d, {}, {"phase": 2e-3, "load": (1.0, 1.5, 1.2)})  # phase times, memory, a varying counter: noise
    assert r.returncode == 0, r.stdout
    passed += 1
    r = compare(d, {}, {"rays": 1001})  # the work done changed
    assert r.returncode == 1 and "COUNTER CHANGED render BM_Trace/threads:1 rays: 1000 -> 1001" in r.stdout, r.stdout
    passed += 1
    r = compare(d, {}, {"rays": 999})  # ... in either direction
    assert r.returncode == 1 and "COUNTER CHANGED" in r.stdout, r.stdout
    passed += 1
    # Times and speed-ups are reported, slower and faster alike, with both spreads.
    r = compare(d, {}, {"t1": (13.0, 13.2, 12.9)})
    lines = {tuple(l.split()[:3]): l for l in r.stdout.splitlines() if l.startswith("render ")}
    assert r.returncode == 0, r.stdout
    assert lines[("render", "BM_Trace/threads:1", "time")].rstrip().endswith("slower"), r.stdout
    assert "[9.9-10.2] ms" in lines[("render", "BM_Trace/threads:1", "time")], r.stdout
    assert lines[("render", "BM_Trace/threads:2", "speedup")].rstrip().endswith("more speed-up"), r.stdout
    r = compare(d, {}, {"t1": (7.0, 7.1, 6.9)})
    lines = {tuple(l.split()[:3]): l for l in r.stdout.splitlines() if l.startswith("render ")}
    assert lines[("render", "BM_Trace/threads:1", "time")].rstrip().endswith("faster"), r.stdout
    assert lines[("render", "BM_Trace/threads:2", "speedup")].rstrip().endswith("less speed-up"), r.stdout
    r = compare(d, {}, {"t1": (10.5, 10.6, 10.4)})  # within the flag threshold: printed, not flagged
    assert "0 time/speed-up change(s)" in r.stdout and "BM_Trace/threads:1" in r.stdout, r.stdout
    passed += 3
    # Against the history: the latest record that is not the run itself.
    sys.path.insert(0, str(SCRIPTS))
    os.environ["LUMIFLOW_MACHINE_KEY"] = "test-machine"
    import bench_history as bh
    hist = Path(d) / "history"
    for n, kw in (("first", {"rays": 1}), ("second", {"rays": 1000}), ("third", {"rays": 1000, "t1": (13.0, 13.1, 13.2)})):
        res = Path(d) / n
        run_file(res / "lumiflow-bench-render.json", **kw)
        bh.begin(res, ["--benchmark_repetitions=3"])
        bh.finish(res, hist)
    r = subprocess.run([sys.executable, str(SCRIPT), "--history", str(hist / "test-machine"), str(Path(d) / "third")],
                       capture_output=True, text=True)
    assert r.returncode == 0 and "slower" in r.stdout and "0 changed" in r.stdout, r.stdout + r.stderr
    passed += 1
print(f"bench_counters: {passed} passed, 0 failed")
