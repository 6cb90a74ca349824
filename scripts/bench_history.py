#!/usr/bin/python3
"""Benchmark history: one compact record per scripts/bench.sh run, per machine.

  bench_history.py begin RESULTS [-- OPTIONS...]   machine, load average and options before a run
  bench_history.py finish RESULTS [--history DIR]  load after it; RESULTS/record.json, and a copy
                                                   in DIR/<machine>/ (the history, kept in git)
  bench_history.py show [RECORD|RESULTS]           print a record (default: this machine's latest)

A record (bench/history/<machine>/<UTC time>-<commit>.json, one line and 100 to 150 bytes per
benchmark, a fifth of that compressed as git stores it) holds the run's commit,
dirty flag, compiler and flags, CPU model, core count, memory, kernel, load averages before and
after, and per benchmark program and benchmark (times in seconds, 4 significant digits):
  "t": [median, min, max] of the repetitions' wall-clock times
  "n": repetitions (left out when it is the run's)
  "s": [median, min, max] speed-up t(threads:1) / t(threads:N), paired by repetition (the
       variants of one benchmark that differ only in "threads:N")
  "r": {counter: [median, min, max]} ratio counters ("a_over_b", e.g. lumiflow_over_embree, and
       any counter named "speedup")
  "c": {counter: value} deterministic counters (work done: rays, pairs, iterations ...)
  "e": error message, for a benchmark that failed
The machine key (scripts/machine-id.sh) is the CPU model, core count, memory and a hash of the
CPU flags, so that two machines with the same CPU name keep apart histories.
"""
from __future__ import annotations

import json
import math
import os
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HISTORY = ROOT / "bench" / "history"
FORMAT = 1
PROGRAM_PREFIX = "lumiflow-bench-"

# Counters that measure time, rates or memory: not deterministic (the work done is).
NOISY_NAME = re.compile(r"(^|_)(s|ms|us|ns)(_|$)|/s$|per_|rate|time|seconds|rss|bytes|speedup|_over_", re.IGNORECASE)
# Counters that are ratios of times, kept like times (median, min, max): "a_over_b" (lower is
# better) and speed-ups a benchmark reports itself (higher is better).
RATIO_NAME = re.compile(r"_over_|speedup", re.IGNORECASE)
# Fields of Google Benchmark's JSON entries that are not user counters.
STANDARD = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads", "iterations", "real_time",
            "cpu_time", "time_unit", "family_index", "per_family_instance_index", "aggregate_name", "aggregate_unit",
            "bytes_per_second", "items_per_second", "label", "error_occurred", "error_message"}
UNIT_SECONDS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
THREADS = re.compile(r"(^|/)threads:(\d+)(?=/|$)")


def sig(x: float, digits: int = 4) -> float:
    """x rounded to `digits` significant digits (what the history keeps of times)."""
    return float(f"{x:.{digits}g}") if math.isfinite(x) else x


def counter_value(x: float) -> float | int:
    """A deterministic counter as stored: integers exactly, other values to 10 digits."""
    return int(x) if float(x).is_integer() and abs(x) < 2**53 else sig(x, 10)


def spread(values: list[float]) -> list[float]:
    return [sig(statistics.median(values)), sig(min(values)), sig(max(values))]


# ---------------------------------------------------------------- Google Benchmark JSON

def parse_gbench(path: Path) -> dict:
    """The repetitions of every benchmark of one Google Benchmark JSON file:
    {"context": {...}, "benchmarks": {name: {"times": {rep: seconds}, "counters": {k: {rep: v}},
    "error": str|None}}} (aggregates are left out: medians are computed from the repetitions;
    a file with only aggregates, as report_aggregates_only writes, gives the mean as one value)."""
    text = Path(path).read_text()
    data = json.loads(text) if text.strip() else {}  # empty where no benchmark matched a filter
    out: dict[str, dict] = {}
    entries = data.get("benchmarks", [])
    has_iterations = any(b.get("run_type", "iteration") == "iteration" for b in entries)
    for b in entries:
        kind = b.get("run_type", "iteration")
        if kind == "aggregate" and (has_iterations or b.get("aggregate_name") != "mean"):
            continue
        name = b.get("run_name", b["name"])
        entry = out.setdefault(name, {"times": {}, "counters": {}, "error": None})
        if b.get("error_occurred"):
            entry["error"] = b.get("error_message", "error")
            continue
        rep = int(b.get("repetition_index", 0))
        entry["times"][rep] = float(b["real_time"]) * UNIT_SECONDS[b.get("time_unit", "ns")]
        for k, v in b.items():
            if k not in STANDARD and isinstance(v, (int, float)) and not isinstance(v, bool):
                entry["counters"].setdefault(k, {})[rep] = float(v)
    return {"context": data.get("context", {}), "benchmarks": out}


def thread_pairs(names) -> dict[str, str]:
    """{name of an N-thread variant: name of its 1-thread variant}: the variants that differ only
    in "threads:N" (N > 1) and have a "threads:1" partner."""
    groups: dict[str, dict[int, str]] = {}
    for n in names:
        m = THREADS.search(n)
        if m:
            groups.setdefault(THREADS.sub(r"\1threads:*", n), {})[int(m.group(2))] = n
    pairs = {}
    for variants in groups.values():
        if 1 in variants:
            pairs.update({v: variants[1] for t, v in variants.items() if t > 1})
    return pairs


def speedups(times: dict[str, dict[int, float]]) -> dict[str, dict[int, float]]:
    """Speed-ups t(1 thread) / t(N threads) per repetition (or round) index, paired by index:
    {name of the N-thread variant: {index: speed-up}}."""
    out = {}
    for many, one in thread_pairs(times).items():
        common = sorted(set(times[many]) & set(times[one]))
        if common:
            out[many] = {i: times[one][i] / times[many][i] for i in common if times[many][i] > 0}
    return out


def deterministic_counters(counters: dict[str, dict[int, float]]) -> dict[str, float | int]:
    """The counters that count work: no time, rate or memory name, and equal in every repetition."""
    return {k: counter_value(next(iter(v.values())))
            for k, v in sorted(counters.items()) if not NOISY_NAME.search(k) and v and len(set(v.values())) == 1}


def ratio_counters(counters: dict[str, dict[int, float]]) -> dict[str, dict[int, float]]:
    return {k: v for k, v in sorted(counters.items()) if RATIO_NAME.search(k) and v}


def summarize(parsed: dict, run_repetitions: int | None = None) -> dict:
    """The history entries of one program (see the module doc)."""
    benches = parsed["benchmarks"]
    times = {n: b["times"] for n, b in benches.items() if b["times"]}
    ups = speedups(times)
    out = {}
    for name, b in benches.items():
        if b["error"] is not None and not b["times"]:
            out[name] = {"e": b["error"]}
            continue
        values = list(b["times"].values())
        rec: dict = {"t": spread(values)}
        if len(values) != run_repetitions:
            rec["n"] = len(values)
        if name in ups:
            rec["s"] = spread(list(ups[name].values()))
        ratios = ratio_counters(b["counters"])
        if ratios:
            rec["r"] = {k: spread(list(v.values())) for k, v in ratios.items()}
        det = deterministic_counters(b["counters"])
        if det:
            rec["c"] = det
        out[name] = rec
    return dict(sorted(out.items()))


# ---------------------------------------------------------------- machine and provenance

def machine_key() -> str:
    if os.environ.get("LUMIFLOW_MACHINE_KEY"):
        return os.environ["LUMIFLOW_MACHINE_KEY"]
    return subprocess.run([str(ROOT / "scripts" / "machine-id.sh")], capture_output=True, text=True,
                          check=True).stdout.strip()


def machine_info() -> dict:
    cpuinfo = Path("/proc/cpuinfo").read_text() if Path("/proc/cpuinfo").exists() else ""
    model = re.search(r"^model name\s*:\s*(.*)$", cpuinfo, re.M)
    mem = re.search(r"^MemTotal:\s*(\d+) kB", Path("/proc/meminfo").read_text(), re.M) if Path("/proc/meminfo").exists() else None
    return {"key": machine_key(), "cpu": model.group(1).strip() if model else "unknown", "cores": os.cpu_count(),
            "memory_gib": round(int(mem.group(1)) / 2**20, 1) if mem else None, "kernel": os.uname().release}


def load_average() -> list[float]:
    return [round(x, 2) for x in os.getloadavg()]


def git(*args: str) -> str:
    r = subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True)
    return r.stdout.strip() if r.returncode == 0 else ""


def build_provenance(contexts: list[dict]) -> dict:
    """Commit, dirty flag, compiler and flags of the binaries (their JSON context, written by
    bench/bench_main.cpp), or of the source tree where a binary does not say."""
    ctx = next((c for c in contexts if c.get("lumiflow_commit")), {})
    commit = ctx.get("lumiflow_commit") or git("rev-parse", "HEAD") or "unknown"
    dirty = ctx["lumiflow_dirty"] == "true" if "lumiflow_dirty" in ctx else bool(git("status", "--porcelain", "--untracked-files=no"))
    return {"commit": commit, "dirty": dirty, "compiler": ctx.get("lumiflow_compiler", "").strip(),
            "flags": " ".join(ctx.get("lumiflow_flags", "").split()), "build_type": ctx.get("lumiflow_build_type", "")}


# ---------------------------------------------------------------- records

def program_files(results: Path) -> list[Path]:
    return sorted(p for p in Path(results).glob(f"{PROGRAM_PREFIX}*.json"))


def program_name(path: Path) -> str:
    return path.stem.removeprefix(PROGRAM_PREFIX)


def make_record(results: Path, meta: dict) -> dict:
    parsed = {program_name(p): parse_gbench(p) for p in program_files(results)}
    reps = meta.get("repetitions")
    prov = build_provenance([p["context"] for p in parsed.values()])
    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.strptime(meta["date"], "%Y-%m-%dT%H:%M:%SZ"))
    record = {"format": FORMAT, "run": f"{stamp}-{prov['commit'][:12]}", "date": meta["date"]}
    record.update(prov)
    record.update({k: v for k, v in meta.items() if k != "date"})
    record["benchmarks"] = {prog: summarize(p, reps) for prog, p in sorted(parsed.items()) if p["benchmarks"]}
    return record


def dumps(record: dict) -> str:
    """The record as JSON with one line per benchmark (small, and diffs line by line)."""
    head = {k: v for k, v in record.items() if k != "benchmarks"}
    lines = ["{"]
    for k, v in head.items():
        lines.append(f"{json.dumps(k)}: {json.dumps(v, separators=(',', ':'))},")
    lines.append('"benchmarks": {')
    progs = list(record.get("benchmarks", {}).items())
    for i, (prog, benches) in enumerate(progs):
        lines.append(f"{json.dumps(prog)}: {{")
        items = list(benches.items())
        for j, (name, rec) in enumerate(items):
            comma = "," if j + 1 < len(items) else ""
            lines.append(f"{json.dumps(name)}: {json.dumps(rec, separators=(',', ':'))}{comma}")
        lines.append("}" + ("," if i + 1 < len(progs) else ""))
    lines.append("}}")
    return "\n".join(lines) + "\n"


def read_record(path: Path) -> dict:
    record = json.loads(Path(path).read_text())
    if record.get("format") != FORMAT:
        raise ValueError(f"{path}: history format {record.get('format')!r}, this script reads {FORMAT}")
    return record


def records(machine_dir: Path) -> list[Path]:
    """The run records of one machine's history, oldest first (the names start with the UTC time)."""
    def order(p: Path):  # "<UTC time>-<commit>[-k]", the k-th run of one second
        parts = p.stem.split("-")
        return parts[0], int(parts[2]) if len(parts) > 2 and parts[2].isdigit() else 1, p.name

    d = Path(machine_dir)
    return sorted(d.glob("*.json"), key=order) if d.is_dir() else []


def load_run(path: Path) -> dict:
    """A record from a record file, a results directory (its record.json, or the Google Benchmark
    JSON files in it) or a single Google Benchmark JSON file."""
    path = Path(path)
    if path.is_dir():
        if (path / "record.json").exists():
            return read_record(path / "record.json")
        if not program_files(path):
            raise ValueError(f"{path}: no record.json and no {PROGRAM_PREFIX}*.json")
        return make_record(path, {"date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())})
    data = json.loads(path.read_text())
    if "format" in data:
        return read_record(path)
    parsed = parse_gbench(path)
    return {"format": FORMAT, "run": path.stem, "benchmarks": {program_name(path): summarize(parsed)},
            **build_provenance([parsed["context"]])}


# ---------------------------------------------------------------- command line

def begin(results: Path, options: list[str]) -> None:
    reps = next((int(o.split("=", 1)[1]) for o in options if o.startswith("--benchmark_repetitions=")), 1)
    meta = {"date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "machine": machine_info(),
            "load_before": load_average(), "repetitions": reps,
            "options": [o for o in options if not o.startswith(("--benchmark_out", "--benchmark_repetitions=",
                                                                 "--benchmark_enable_random_interleaving=",
                                                                 "--benchmark_display_aggregates_only="))]}
    Path(results).mkdir(parents=True, exist_ok=True)
    (Path(results) / "run.json").write_text(json.dumps(meta, indent=1) + "\n")


def finish(results: Path, history: Path | None) -> Path:
    results = Path(results)
    meta = json.loads((results / "run.json").read_text())
    meta["load_after"] = load_average()
    seconds = results / "seconds.txt"  # "<program> <wall seconds>" lines, from scripts/bench.sh
    if seconds.exists():
        meta["seconds"] = {program_name(Path(p)): int(s) for p, s in (l.split() for l in seconds.read_text().splitlines() if l.strip())}
    record = make_record(results, meta)
    out = None
    if history is not None:
        machine = Path(history) / record["machine"]["key"]
        base, k = record["run"], 1
        while (machine / f"{record['run']}.json").exists():  # two runs in one second
            k += 1
            record["run"] = f"{base}-{k}"
        out = machine / f"{record['run']}.json"
    text = dumps(record)
    (results / "record.json").write_text(text)
    if out is None:
        return results / "record.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".tmp")
    tmp.write_text(text)
    tmp.replace(out)
    return out


def show(path: Path | None) -> int:
    if path is None:
        found = records(HISTORY / machine_key())
        if not found:
            print(f"no history for {machine_key()} in {HISTORY}", file=sys.stderr)
            return 2
        path = found[-1]
    r = load_run(path)
    print(f"run {r.get('run')}  commit {r.get('commit', '?')[:12]}{'+dirty' if r.get('dirty') else ''}  "
          f"{r.get('date', '')}  load {r.get('load_before', '?')} -> {r.get('load_after', '?')}")
    for prog, benches in r["benchmarks"].items():
        for name, b in benches.items():
            extra = f"  speed-up {b['s'][0]:.3g}" if "s" in b else ""
            print(f"{prog:7s} {name:70s} {b['t'][0]:.4g} s{extra}" if "t" in b else f"{prog:7s} {name:70s} error: {b['e']}")
    return 0


def main(argv: list[str]) -> int:
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    cmd, rest = argv[0], argv[1:]
    if cmd == "begin" and rest:
        begin(Path(rest[0]), rest[2:] if rest[1:2] == ["--"] else rest[1:])
        return 0
    if cmd == "finish" and rest:
        history = Path(rest[rest.index("--history") + 1]) if "--history" in rest else None
        out = finish(Path(rest[0]), history)
        print(f"bench: run recorded in {out.relative_to(ROOT) if out.is_relative_to(ROOT) else out} "
              f"({out.stat().st_size / 1024:.1f} KB)", file=sys.stderr)
        return 0
    if cmd == "show":
        return show(Path(rest[0]) if rest else None)
    print(f"error: unknown command {' '.join(argv)!r}; see --help", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
