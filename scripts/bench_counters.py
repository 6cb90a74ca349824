#!/usr/bin/python3
"""Compares a benchmark run with an earlier one: a gate on the deterministic counters, and the
changes of times, speed-ups and ratio counters, in both directions.

  bench_counters.py OLD NEW [--flag F] [--changed-only]
  bench_counters.py --history DIR NEW [--flag F] [--changed-only]
OLD, NEW: a history record, a results folder (bench/results) or a Google Benchmark JSON file;
--history DIR: OLD is the latest record in DIR (one machine's history) other than NEW's run,
and for a benchmark that record lacks (a filtered run), the latest record that has it.

  - Deterministic counters (the work done: rays, pairs, iterations, node tests per ray; see
    bench_history.py) must be equal: a changed one fails the comparison (exit 1), whichever way
    it moved: the same code must do the same work, and a change to the work needs explaining.
  - Times (wall clock), speed-ups t(1 thread)/t(N threads) and ratio counters (lumiflow_over_embree)
    are printed as median [min-max] of each run's repetitions, with new/old; a change beyond F
    (default 0.10) whose ranges do not overlap is flagged "slower" or "faster" (for speed-ups:
    "less/more speed-up"). Runs at different times also differ by the machine's drift, so a
    flag is a hint: only an A/B run (scripts/bench-ab.sh) decides.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_history as bh  # noqa: E402
import bench_stats as bs  # noqa: E402


def reference(history_dir: Path, new_run: str | None) -> tuple[dict, dict]:
    """The comparison base from one machine's history: ({program: {name: entry}}, {program:
    {name: run}}), each benchmark from the latest record (other than new_run) that has it."""
    base: dict = {}
    runs: dict = {}
    for path in reversed(bh.records(history_dir)):
        rec = bh.read_record(path)
        if rec.get("run") == new_run:
            continue
        for prog, benches in rec["benchmarks"].items():
            for name, entry in benches.items():
                if name not in base.setdefault(prog, {}):
                    base[prog][name] = entry
                    runs.setdefault(prog, {})[name] = rec["run"]
    return base, runs


def metrics(entry: dict) -> dict[str, list[float]]:
    """{metric: [median, min, max]} of one history entry."""
    out = {}
    if "t" in entry:
        out["time"] = entry["t"]
    if "s" in entry:
        out["speedup"] = entry["s"]
    out.update(entry.get("r", {}))
    return out


def flag(metric: str, old: list[float], new: list[float], threshold: float) -> str:
    ratio = new[0] / old[0] if old[0] else float("inf")
    up = new[1] > old[2] and ratio > 1 + threshold  # new range wholly above the old one
    down = new[2] < old[1] and ratio < 1 - threshold
    if bs.higher_is_better(metric):
        return "more speed-up" if up else "less speed-up" if down else ""
    return "slower" if up else "faster" if down else ""


def compare(old: dict, new: dict, threshold: float, changed_only: bool = False, old_runs: dict | None = None,
            main_run: str | None = None) -> int:
    rows, changed, compared = [], [], 0
    for prog, benches in new.items():
        for name, entry in benches.items():
            base = old.get(prog, {}).get(name)
            if base is None:
                continue
            other = (old_runs or {}).get(prog, {}).get(name)
            note = f"  (from {other})" if other and other != main_run else ""
            for metric, nv in metrics(entry).items():
                ov = metrics(base).get(metric)
                if ov is None:
                    continue
                f = flag(metric, ov, nv, threshold)
                if f or not changed_only:
                    rows.append((f"{prog} {name}", metric, ov, nv, f, note))
            oc, nc = base.get("c", {}), entry.get("c", {})
            for k in sorted(set(oc) & set(nc)):
                compared += 1
                if oc[k] != nc[k]:
                    changed.append(f"COUNTER CHANGED {prog} {name} {k}: {oc[k]} -> {nc[k]}{note}")
            if "e" in entry:
                print(f"ERROR {prog} {name}: {entry['e']}")
    if rows:
        w = max(len(r[0]) for r in rows)
        mw = max(len(r[1]) for r in rows)
        print(f"{'benchmark':{w}s}  {'metric':{mw}s} {'old median [min-max]':>26s} {'new median [min-max]':>26s} {'new/old':>8s}")
        for name, metric, ov, nv, f, note in rows:
            ratio = nv[0] / ov[0] if ov[0] else float("inf")
            print(f"{name:{w}s}  {metric:{mw}s} {bs.fmt_span(metric, ov):>26s} {bs.fmt_span(metric, nv):>26s} {ratio:8.3f}  {f}{note}")
    for line in changed:
        print(line)
    flagged = sum(1 for r in rows if r[4])
    print(f"\n{flagged} time/speed-up change(s) beyond {threshold:.0%} with apart ranges (a hint: runs at different "
          f"times differ by the machine's drift too; only scripts/bench-ab.sh decides)")
    print(f"deterministic counters: {compared} compared, {len(changed)} changed")
    return 1 if changed else 0


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", type=Path, help="OLD NEW, or NEW with --history")
    ap.add_argument("--history", type=Path, help="one machine's history folder: OLD is its latest record")
    ap.add_argument("--flag", type=float, default=0.10, help="flag changes beyond this fraction (default 0.10)")
    ap.add_argument("--changed-only", action="store_true", help="print only flagged rows")
    args = ap.parse_args(argv)
    try:
        if args.history:
            if len(args.runs) != 1:
                raise ValueError("with --history, give only NEW")
            new = bh.load_run(args.runs[0])
            old, runs = reference(args.history, new.get("run"))
            if not old:
                print(f"error: no earlier record in {args.history} (run scripts/bench.sh first)", file=sys.stderr)
                return 2
            main_run = max(r for p in runs.values() for r in p.values())
            print(f"old: {main_run} (history {args.history})\nnew: {new.get('run')} (commit {new.get('commit', '?')[:12]}"
                  f"{'+dirty' if new.get('dirty') else ''}, load {new.get('load_before')} -> {new.get('load_after')})\n")
            return compare(old, new["benchmarks"], args.flag, args.changed_only, runs, main_run)
        if len(args.runs) != 2:
            raise ValueError("give OLD and NEW (or --history DIR NEW)")
        old, new = (bh.load_run(p) for p in args.runs)
        return compare(old["benchmarks"], new["benchmarks"], args.flag, args.changed_only)
    except (ValueError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
