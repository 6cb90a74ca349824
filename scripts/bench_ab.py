#!/usr/bin/python3
"""A/B comparison of two builds' benchmarks, run alternately in rounds (scripts/bench-ab.sh
builds the two revisions and calls this).

  bench_ab.py run WORK --a-bin DIR --b-bin DIR [--a-rev R --a-commit C [--a-dirty]] [same for b]
                  [--filter REGEX] [--rounds N] [--min-time S] [--gates FILE] [--save FILE] [--seed K]
  bench_ab.py analyse WORK [--gates FILE] [--save FILE]     (again, from WORK's JSON files)
  bench_ab.py sync DEST (--rev COMMIT | --worktree)       export a revision (git archive) or the
                  working tree (tracked and untracked, not ignored) into DEST, writing only the
                  files whose content differs and deleting the others, so that a build in DEST
                  recompiles only what changed

run lists the benchmarks of both sides that match the filter and groups them in units: the
variants of one benchmark that differ only in "threads:N" run together, so that a speed-up pairs
1 and N threads of one round. Each round runs every unit once on each side, the units in random
order and A and B in random order within each unit (A B, B A, ...), each as one process and one
repetition: WORK/round-<r>/<side>-<program>-<unit>.json. Then, per benchmark and metric (time;
speed-up t1/tN; ratio counters), the ratio B/A with its 95 % bootstrap interval over the rounds
and a verdict (scripts/bench_stats.py), and the deterministic counters of A and B compared.

Exit status: 0 no gated metric slower and no counter changed; 1 a gated metric slower beyond
its threshold (bench/gates.json), a deterministic counter changed or a benchmark failed on B;
2 an error.
"""
from __future__ import annotations

import argparse
import json
import random
import re
import statistics
import subprocess
import sys
import tarfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_history as bh  # noqa: E402
import bench_stats as bs  # noqa: E402

SIDES = ("a", "b")
REGEX_SPECIAL = re.compile(r"([.\[\]()*+?{}|^$\\])")


def list_benchmarks(binary: Path, pattern: str) -> list[str]:
    r = subprocess.run([str(binary), "--benchmark_list_tests=true", f"--benchmark_filter={pattern}"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{binary} --benchmark_list_tests failed: {r.stderr.strip()}")
    return [line.strip() for line in r.stdout.splitlines() if line.strip()]


def exact_filter(names: list[str]) -> str:
    return "^(" + "|".join(REGEX_SPECIAL.sub(r"\\\1", n) for n in names) + ")$"


def units_of(names: list[str]) -> list[list[str]]:
    """The names grouped by their thread-variant family (names differing only in threads:N)."""
    groups: dict[str, list[str]] = {}
    for n in names:
        groups.setdefault(bh.THREADS.sub(r"\1threads:*", n), []).append(n)
    return list(groups.values())


def plan(args) -> dict:
    sides = {}
    for s in SIDES:
        bindir = Path(getattr(args, f"{s}_bin"))
        programs = sorted(p for p in bindir.glob(f"{bh.PROGRAM_PREFIX}*") if p.is_file())
        if not programs:
            raise RuntimeError(f"no {bh.PROGRAM_PREFIX}* program in {bindir}")
        sides[s] = {"bin": str(bindir), "rev": getattr(args, f"{s}_rev") or str(bindir),
                    "commit": getattr(args, f"{s}_commit") or "unknown", "dirty": getattr(args, f"{s}_dirty"),
                    "benchmarks": {bh.program_name(p): list_benchmarks(p, args.filter) for p in programs}}
    units = []
    for prog in sorted(set(sides["a"]["benchmarks"]) | set(sides["b"]["benchmarks"])):
        names = sorted(set(sides["a"]["benchmarks"].get(prog, [])) | set(sides["b"]["benchmarks"].get(prog, [])))
        units += [{"program": prog, "names": u} for u in units_of(names)]
    if not units:
        raise RuntimeError(f"no benchmark matches the filter {args.filter!r} on either side")
    return {"sides": sides, "units": units, "filter": args.filter, "rounds": args.rounds, "min_time": args.min_time,
            "machine": bh.machine_info(), "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "load_before": bh.load_average()}


def run_rounds(work: Path, p: dict, seed: int) -> None:
    rng = random.Random(seed)
    log = open(work / "benchmarks.log", "a")
    started = time.monotonic()
    tty = sys.stderr.isatty()
    for r in range(1, p["rounds"] + 1):
        round_dir = work / f"round-{r}"
        round_dir.mkdir(exist_ok=True)
        order = list(range(len(p["units"])))
        rng.shuffle(order)
        t0 = time.monotonic()
        for k, u in enumerate(order):
            unit = p["units"][u]
            sides = list(SIDES)
            rng.shuffle(sides)
            for s in sides:
                side = p["sides"][s]
                names = [n for n in unit["names"] if n in side["benchmarks"].get(unit["program"], [])]
                if not names:
                    continue
                out = round_dir / f"{s}-{unit['program']}-{u}.json"
                cmd = [str(Path(side["bin"]) / f"{bh.PROGRAM_PREFIX}{unit['program']}"), f"--benchmark_filter={exact_filter(names)}",
                       "--benchmark_repetitions=1", f"--benchmark_out={out}", "--benchmark_out_format=json"]
                if p["min_time"]:
                    cmd.append(f"--benchmark_min_time={p['min_time']}")
                if tty:
                    print(f"\rround {r}/{p['rounds']}: unit {k + 1}/{len(order)} {s.upper()} ", end="", file=sys.stderr, flush=True)
                log.write(f"$ {' '.join(cmd)}\n")
                log.flush()
                res = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT)
                if res.returncode != 0:
                    raise RuntimeError(f"{cmd[0]} failed (exit {res.returncode}); see {work / 'benchmarks.log'}")
        took = time.monotonic() - t0
        left = (p["rounds"] - r) * (time.monotonic() - started) / r
        print(f"{chr(13) if tty else ''}round {r}/{p['rounds']} took {took:.0f} s; about {left / 60:.1f} min left          ",
              file=sys.stderr, flush=True)
    p["load_after"] = bh.load_average()
    (work / "plan.json").write_text(json.dumps(p, indent=1) + "\n")


def collect(work: Path, p: dict) -> dict:
    """{side: {program: {name: {"times": {round: s}, "counters": {k: {round: v}}, "error": msg}}}}"""
    data = {s: {} for s in SIDES}
    for r in range(1, p["rounds"] + 1):
        for f in sorted((work / f"round-{r}").glob("*.json")):
            side, prog = f.stem.split("-")[:2]
            for name, b in bh.parse_gbench(f)["benchmarks"].items():
                entry = data[side].setdefault(prog, {}).setdefault(name, {"times": {}, "counters": {}, "error": None})
                if b["error"]:
                    entry["error"] = b["error"]
                for t in b["times"].values():
                    entry["times"][r] = t
                for k, v in b["counters"].items():
                    for x in v.values():
                        entry["counters"].setdefault(k, {})[r] = x
    return data


def metrics(side_data: dict) -> dict:
    """{(program, name, metric): {round: value}} of one side: time, speedup, ratio counters."""
    out = {}
    for prog, benches in side_data.items():
        times = {n: b["times"] for n, b in benches.items() if b["times"]}
        for n, t in times.items():
            out[(prog, n, "time")] = t
        for n, s in bh.speedups(times).items():
            out[(prog, n, "speedup")] = s
        for n, b in benches.items():
            for k, v in bh.ratio_counters(b["counters"]).items():
                out[(prog, n, k)] = v
    return out


def analyse(work: Path, gates: bs.Gates) -> dict:
    p = json.loads((work / "plan.json").read_text())
    data = collect(work, p)
    ma, mb = metrics(data["a"]), metrics(data["b"])
    rows = []
    for key in sorted(set(ma) | set(mb)):
        prog, name, metric = key
        a, b = ma.get(key, {}), mb.get(key, {})
        common = sorted(set(a) & set(b))
        mid = bs.metric_id(prog, name, metric)
        gated, threshold = gates.lookup(mid)
        row = {"program": prog, "benchmark": name, "metric": metric, "gated": gated, "threshold": threshold,
               "a": [bh.sig(a[r]) for r in common], "b": [bh.sig(b[r]) for r in common]}
        if len(common) < 2:
            row["verdict"] = "only in A" if not b else "only in B" if not a else "too few rounds"
        else:
            ratio, lo, hi = bs.paired_ratio([a[r] for r in common], [b[r] for r in common])
            row.update(ratio=bh.sig(ratio), lo=bh.sig(lo), hi=bh.sig(hi),
                       verdict=bs.verdict(ratio, lo, hi, threshold, bs.higher_is_better(metric)))
        rows.append(row)
    changed = []
    for prog in sorted(set(data["a"]) & set(data["b"])):
        for name in sorted(set(data["a"][prog]) & set(data["b"][prog])):
            ca = bh.deterministic_counters(data["a"][prog][name]["counters"])
            cb = bh.deterministic_counters(data["b"][prog][name]["counters"])
            changed += [{"program": prog, "benchmark": name, "counter": k, "a": ca[k], "b": cb[k]}
                        for k in sorted(set(ca) & set(cb)) if ca[k] != cb[k]]
    errors = [{"program": prog, "benchmark": n, "side": s, "error": b["error"]}
              for s in SIDES for prog, benches in data[s].items() for n, b in benches.items() if b["error"]]
    failed = [r for r in rows if r["gated"] and r["verdict"] == "slower"]
    failed += [e for e in errors if e["side"] == "b"]  # a benchmark that fails on B
    return {"format": bh.FORMAT, "date": p["date"], "machine": p["machine"], "filter": p["filter"], "rounds": p["rounds"],
            "min_time": p.get("min_time"), "load_before": p.get("load_before"), "load_after": p.get("load_after"),
            "a": {k: v for k, v in p["sides"]["a"].items() if k in ("rev", "commit", "dirty")},
            "b": {k: v for k, v in p["sides"]["b"].items() if k in ("rev", "commit", "dirty")},
            "rows": rows, "counters_changed": changed, "errors": errors,
            "status": "fail" if failed or changed else "pass"}


def side_label(s: dict) -> str:
    return f"{s['rev']} ({str(s['commit'])[:12]}{'+dirty' if s.get('dirty') else ''})"


def report(result: dict) -> str:
    lines = [f"A = {side_label(result['a'])}, B = {side_label(result['b'])}; {result['rounds']} rounds, "
             f"machine {result['machine']['key']}, load {result.get('load_before')} -> {result.get('load_after')}",
             "B/A: geometric mean of the per-round ratios, 95 % bootstrap interval over the rounds; "
             "speed-up rows: t(1 thread)/t(N threads), higher is better.", ""]
    w = max([len(f"{r['program']} {r['benchmark']}") for r in result["rows"]] + [20])
    mw = max([len(r["metric"]) for r in result["rows"]] + [8])
    lines.append(f"{'benchmark':{w}s}  {'metric':{mw}s} {'A median':>10s} {'B median':>10s} {'B/A':>7s}  {'95% interval':17s} verdict")
    for r in result["rows"]:
        metric = "speed-up" if r["metric"] == "speedup" else r["metric"]
        am = bs.fmt_value(r["metric"], statistics.median(r["a"])) if r["a"] else "-"
        bm = bs.fmt_value(r["metric"], statistics.median(r["b"])) if r["b"] else "-"
        ci = f"[{r['lo']:.3f}, {r['hi']:.3f}]" if "ratio" in r else ""
        ratio = f"{r['ratio']:.3f}" if "ratio" in r else "-"
        gate = f" (gated, {r['threshold']:.0%})" if r["gated"] else ""
        mark = "  << FAIL" if r["gated"] and r["verdict"] == "slower" else ""
        lines.append(f"{r['program'] + ' ' + r['benchmark']:{w}s}  {metric:{mw}s} {am:>10s} {bm:>10s} {ratio:>7s}  {ci:17s} "
                     f"{r['verdict']}{gate}{mark}")
    for c in result["counters_changed"]:
        lines.append(f"COUNTER CHANGED {c['program']} {c['benchmark']} {c['counter']}: A {c['a']} -> B {c['b']}")
    for e in result["errors"]:
        lines.append(f"ERROR {e['side'].upper()} {e['program']} {e['benchmark']}: {e['error']}")
    slower = sum(r["gated"] and r["verdict"] == "slower" for r in result["rows"])
    lines.append(f"\n{len(result['rows'])} metrics compared, {slower} gated slower, "
                 f"{len(result['counters_changed'])} deterministic counter(s) changed: {result['status'].upper()}")
    return "\n".join(lines)


def save(result: dict, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    head = {k: v for k, v in result.items() if k != "rows"}
    body = ",\n".join(json.dumps(r, separators=(",", ":")) for r in result["rows"])
    text = json.dumps(head, separators=(",", ":"))[:-1] + ',\n"rows": [\n' + body + "\n]}\n"
    tmp = path.with_suffix(".tmp")
    tmp.write_text(text)
    tmp.replace(path)


def sync(dest: Path, rev: str | None) -> tuple[int, int]:
    """Makes DEST hold exactly the files of `rev` (or of the working tree): (written, deleted)."""
    dest.mkdir(parents=True, exist_ok=True)
    keep, written = set(), 0

    def put(rel: str, content: bytes, mode: int) -> None:
        nonlocal written
        target = dest / rel
        keep.add(rel)
        if target.is_file() and not target.is_symlink() and target.read_bytes() == content:
            return
        target.parent.mkdir(parents=True, exist_ok=True)
        if target.is_symlink() or target.exists():
            target.unlink()
        target.write_bytes(content)
        target.chmod(mode & 0o777)
        written += 1

    if rev is not None:
        proc = subprocess.Popen(["git", "-C", str(bh.ROOT), "archive", "--format=tar", rev], stdout=subprocess.PIPE)
        with tarfile.open(fileobj=proc.stdout, mode="r|") as tar:
            for m in tar:
                if m.isfile():
                    put(m.name, tar.extractfile(m).read(), m.mode)
        if proc.wait() != 0:
            raise RuntimeError(f"git archive {rev} failed")
    else:
        out = subprocess.run(["git", "-C", str(bh.ROOT), "ls-files", "-z", "-co", "--exclude-standard"],
                             capture_output=True, check=True).stdout
        for rel in filter(None, out.decode().split("\0")):
            src = bh.ROOT / rel
            if src.is_file() and not src.is_symlink():
                put(rel, src.read_bytes(), src.stat().st_mode)
    deleted = 0
    for path in sorted(dest.rglob("*"), reverse=True):
        rel = path.relative_to(dest).as_posix()
        if path.is_file() and rel not in keep:
            path.unlink()
            deleted += 1
        elif path.is_dir() and not any(path.iterdir()):
            path.rmdir()
    return written, deleted


def main(argv: list[str]) -> int:
    if argv[:1] == ["sync"]:
        sp = argparse.ArgumentParser(prog="bench_ab.py sync")
        sp.add_argument("dest", type=Path)
        g = sp.add_mutually_exclusive_group(required=True)
        g.add_argument("--rev")
        g.add_argument("--worktree", action="store_true")
        a = sp.parse_args(argv[1:])
        try:
            written, deleted = sync(a.dest, a.rev)
        except (RuntimeError, OSError, subprocess.CalledProcessError) as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
        print(f"{a.dest}: {written} file(s) written, {deleted} deleted", file=sys.stderr)
        return 0
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("command", choices=["run", "analyse"])
    ap.add_argument("work", type=Path, help="folder of the rounds' JSON files")
    for s in SIDES:
        ap.add_argument(f"--{s}-bin")
        ap.add_argument(f"--{s}-rev")
        ap.add_argument(f"--{s}-commit")
        ap.add_argument(f"--{s}-dirty", action="store_true")
    ap.add_argument("--filter", default=".")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--min-time", type=float, default=None, help="--benchmark_min_time per benchmark run (s)")
    ap.add_argument("--gates", type=Path, default=bh.ROOT / "bench" / "gates.json")
    ap.add_argument("--save", type=Path, help="write the result (JSON) here")
    ap.add_argument("--seed", type=int, default=None, help="of the order within rounds (default: random)")
    args = ap.parse_args(argv)
    try:
        gates = bs.Gates.load(args.gates)
        if args.command == "run":
            if args.rounds < 5:
                raise ValueError("--rounds must be at least 5")
            if not (args.a_bin and args.b_bin):
                raise ValueError("run needs --a-bin and --b-bin")
            args.work.mkdir(parents=True, exist_ok=True)
            p = plan(args)
            (args.work / "plan.json").write_text(json.dumps(p, indent=1) + "\n")
            print(f"A/B: {len(p['units'])} unit(s) of benchmarks, {p['rounds']} rounds; rounds in {args.work}", file=sys.stderr)
            run_rounds(args.work, p, args.seed if args.seed is not None else random.randrange(1 << 30))
        result = analyse(args.work, gates)
    except (RuntimeError, ValueError, OSError, json.JSONDecodeError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(report(result))
    if args.save:
        save(result, args.save)
        print(f"A/B result saved in {args.save}", file=sys.stderr)
    return 1 if result["status"] == "fail" else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
