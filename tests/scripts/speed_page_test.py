#!/usr/bin/python3
"""report/speed.py writes speed.html with an empty history, with one run and with several runs
and an A/B result, and shows the peer table."""
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from gbench_fixtures import ROOT, SCRIPTS, entry, write

sys.path.insert(0, str(SCRIPTS))
os.environ["LUMIFLOW_MACHINE_KEY"] = "test-machine"
import bench_history as bh  # noqa: E402

SPEED = ROOT / "report" / "speed.py"


def build(history, out):
    r = subprocess.run([sys.executable, str(SPEED), "--history", str(history), "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    return (Path(out) / "speed.html").read_text()


def add_run(d, history, k):
    res = Path(d) / f"results-{k}"
    write(res / "lumiflow-bench-euler.json",
          [entry(f"BM_Step3D/threads:{t}/n:64/iterations:20", (50.0 if t == 1 else 28.0) * (1 + 0.01 * i + 0.02 * k), i, 3,
                 cells=262144) for t in (1, 2) for i in range(3)], commit=f"{k:02d}" * 20)
    bh.begin(res, ["--benchmark_repetitions=3"])
    bh.finish(res, history)


passed = 0
with tempfile.TemporaryDirectory() as d:
    page = build(Path(d) / "no-history", Path(d) / "out0")
    assert "No benchmark history" in page and "Peers" in page and "Embree 3.13.5" in page, page
    passed += 1
    hist = Path(d) / "history"
    add_run(d, hist, 1)
    page = build(hist, Path(d) / "out1")
    assert "test-machine" in page and "1 run(s)" in page and 'src="speed/test-machine/euler-BM_Step3D.png"' in page, page
    assert (Path(d) / "out1" / "speed" / "test-machine" / "euler-BM_Step3D.png").stat().st_size > 1000
    passed += 1
    for k in (2, 3):
        add_run(d, hist, k)
    ab = hist / "test-machine" / "ab" / "a_b.json"
    ab.parent.mkdir()
    ab.write_text(json.dumps({"date": "2026-01-01T00:00:00Z", "a": {"rev": "HEAD~1", "commit": "a" * 40}, "b": {"rev": "HEAD", "commit": "b" * 40},
                              "rounds": 7, "filter": "Step3D", "status": "fail", "counters_changed": [],
                              "rows": [{"program": "euler", "benchmark": "BM_Step3D/threads:1/n:64/iterations:20", "metric": "time",
                                        "ratio": 1.12, "lo": 1.08, "hi": 1.16, "verdict": "slower", "gated": True, "threshold": 0.05}]}))
    page = build(hist, Path(d) / "out3")
    assert "3 run(s)" in page and "Latest A/B run" in page and 'class="slower">slower (gated 5%)' in page, page
    passed += 1
print(f"speed_page: {passed} passed, 0 failed")
