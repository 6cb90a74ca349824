#!/usr/bin/python3
"""The benchmark history: thread variants pair into speed-ups by repetition, deterministic
counters are told from noisy ones, and a record round-trips through its file and stays compact."""
import json
import os
import sys
import tempfile
import zlib
from pathlib import Path

from gbench_fixtures import SCRIPTS, aggregate, entry, write

sys.path.insert(0, str(SCRIPTS))
os.environ["LUMIFLOW_MACHINE_KEY"] = "test-machine"
import bench_history as bh  # noqa: E402

passed = 0
# Pairing: every spelling of the names has threads:N as an argument; only variants that differ in
# nothing else pair, and only with a threads:1 partner.
names = ["BM_Frame/kind:0/threads:1/accel:0/real_time", "BM_Frame/kind:0/threads:2/accel:0/real_time",
         "BM_Frame/kind:0/threads:2/accel:2/real_time", "BM_Step3D/threads:1/n:64/iterations:20",
         "BM_Step3D/threads:2/n:64/iterations:20", "BM_Stencil/n:65536/threads:2/dynamic:1/real_time",
         "BM_Stencil/n:65536/threads:1/dynamic:0/real_time", "BM_Sum/threads:1", "BM_Sum/threads:16",
         "BM_Other/nthreads:2", "BM_Other/nthreads:1"]
assert bh.thread_pairs(names) == {
    "BM_Frame/kind:0/threads:2/accel:0/real_time": "BM_Frame/kind:0/threads:1/accel:0/real_time",
    "BM_Step3D/threads:2/n:64/iterations:20": "BM_Step3D/threads:1/n:64/iterations:20",
    "BM_Sum/threads:16": "BM_Sum/threads:1"}
passed += 1
# Speed-ups pair by repetition (or round) index: t1[i] / tN[i].
ups = bh.speedups({"BM_X/threads:1": {0: 10.0, 1: 20.0, 2: 30.0}, "BM_X/threads:2": {0: 5.0, 1: 10.0}})
assert ups == {"BM_X/threads:2": {0: 2.0, 1: 2.0}}, ups
passed += 1
# Deterministic counters: equal in every repetition and no time/rate/memory name; ratios apart.
counters = {"rays": {0: 5.0, 1: 5.0}, "rays/s": {0: 1.0, 1: 2.0}, "s_forces": {0: 1.0, 1: 1.0},
            "render_ms": {0: 3.0, 1: 3.0}, "peak_rss_bytes_per_particle": {0: 9.0, 1: 9.0},
            "load": {0: 1.0, 1: 1.5}, "nodes_visited": {0: 6.6894512345678, 1: 6.6894512345678},
            "lumiflow_over_embree": {0: 1.2, 1: 1.3}}
assert bh.deterministic_counters(counters) == {"nodes_visited": 6.689451235, "rays": 5}
assert list(bh.ratio_counters(counters)) == ["lumiflow_over_embree"]
passed += 1

with tempfile.TemporaryDirectory() as d:
    d = Path(d)
    results, history = d / "results", d / "history"
    reps = 3
    write(results / "lumiflow-bench-render.json",
          [entry("BM_Frame/kind:0/threads:1/real_time", t, i, reps, rays=495913, **{"rays/s": 1e7 / t})
           for i, t in enumerate([60.0, 58.0, 64.0])] +
          [entry("BM_Frame/kind:0/threads:2/real_time", t, i, reps, rays=495913) for i, t in enumerate([30.0, 31.0, 29.0])] +
          [entry("BM_Anchor", t, i, reps, hits=185213, lumiflow_over_embree=q) for i, (t, q) in
           enumerate([(75.0, 1.2), (76.0, 1.25), (74.0, 1.22)])] +
          [aggregate("BM_Frame/kind:0/threads:1/real_time", "median", 60.0, reps)], commit="ab" * 20, dirty=True)
    bh.begin(results, ["--benchmark_repetitions=3", "--benchmark_filter=Frame"])
    (results / "seconds.txt").write_text("lumiflow-bench-render 12\n")
    path = bh.finish(results, history)
    assert path.parent == history / "test-machine" and path.name.endswith("-abababababab.json"), path
    rec = bh.read_record(path)
    assert rec["commit"] == "ab" * 20 and rec["dirty"] is True and rec["compiler"] == "GNU 12.2.0"
    assert rec["machine"]["key"] == "test-machine" and rec["machine"]["cores"] and rec["machine"]["kernel"]
    assert len(rec["load_before"]) == 3 and len(rec["load_after"]) == 3 and rec["repetitions"] == 3
    assert rec["options"] == ["--benchmark_filter=Frame"] and rec["seconds"] == {"render": 12}
    b = rec["benchmarks"]["render"]
    assert b["BM_Frame/kind:0/threads:1/real_time"] == {"t": [0.06, 0.058, 0.064], "c": {"rays": 495913}}, b
    assert b["BM_Frame/kind:0/threads:2/real_time"]["s"] == [2.0, 1.871, 2.207], b  # 60/30, 58/31, 64/29
    assert b["BM_Anchor"]["r"] == {"lumiflow_over_embree": [1.22, 1.2, 1.25]} and b["BM_Anchor"]["c"] == {"hits": 185213}
    passed += 1
    # Round trip: the file is what dumps() writes of what it reads, and load_run reads a results folder too.
    assert bh.dumps(rec) == path.read_text()
    assert bh.load_run(results)["benchmarks"] == rec["benchmarks"]
    assert bh.records(history / "test-machine") == [path]
    passed += 1
    # Compact: a run of 150 benchmarks with 3 repetitions and counters takes a few KB.
    big = [entry(f"BM_Family{i // 10}/n:{i}/threads:{1 + i % 2}/real_time", 10.0 + i + rep, rep, reps,
                 rays=1000 * i, pairs=77 * i, nodes_visited=6.689451 + i, **{"rays/s": 1.0 + rep})
           for i in range(150) for rep in range(reps)]
    write(results / "lumiflow-bench-render.json", big)
    text = bh.dumps(bh.make_record(results, json.loads((results / "run.json").read_text())))
    assert len(text) < 150 * 170 and len(zlib.compress(text.encode())) < 6000, (len(text), len(zlib.compress(text.encode())))
    assert text.count("\n") < 150 + 30  # one line per benchmark
    print(f"record of 150 benchmarks: {len(text)} bytes, {len(zlib.compress(text.encode()))} compressed")
    passed += 1
    # A file with only aggregates (report_aggregates_only) gives the mean as one value.
    write(results / "lumiflow-bench-core.json", [aggregate("BM_A", "mean", 2.0, 3), aggregate("BM_A", "stddev", 0.1, 3)])
    assert bh.summarize(bh.parse_gbench(results / "lumiflow-bench-core.json")) == {"BM_A": {"t": [0.002, 0.002, 0.002], "n": 1}}
    # An empty file (a filter that matched nothing in a program) has no benchmarks.
    (results / "lumiflow-bench-euler.json").write_text("")
    assert bh.parse_gbench(results / "lumiflow-bench-euler.json")["benchmarks"] == {}
    passed += 1
print(f"bench_history: {passed} passed, 0 failed")
