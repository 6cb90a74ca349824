#!/usr/bin/python3
"""Builds report/out/speed.html: the benchmark history, the latest A/B result and the peer ratios.

For every machine of bench/history/ (newest first), per benchmark program and family (the name
up to the first "/"): the median time of each variant over the recorded runs (commit on the x
axis, min-max of the repetitions as a band) and, where the family has thread variants, the
speed-ups t(1 thread)/t(N threads) and ratio counters the same way; then a table of the latest
run. Then the latest A/B result (bench/history/<machine>/ab/*.json, written by
scripts/bench-ab.sh) and the peer table (bench/peers.json). An empty history gives a page
that says how to fill it.

Usage: /usr/bin/python3 report/speed.py [--history bench/history] [--peers bench/peers.json] [--out report/out]
"""
from __future__ import annotations

import argparse
import html
import json
import re
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import bench_history as bh  # noqa: E402
import bench_stats as bs  # noqa: E402

STYLE = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 2em; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption, .meta { font-size: 0.85em; color: #555; }
table.data { border-collapse: collapse; font-size: 0.8em; margin: 0.5em 0; }
table.data th, table.data td { border: 1px solid #ccc; padding: 2px 6px; text-align: right; }
table.data td.name { text-align: left; font-family: monospace; }
.slower { color: #b00; font-weight: bold; } .faster { color: #070; font-weight: bold; }
code { background: #f3f3f3; padding: 0 0.25em; }
"""


def family(name: str) -> str:
    return name.split("/", 1)[0]


def variant(name: str) -> str:
    return name.split("/", 1)[1] if "/" in name else "(no arguments)"


def run_label(rec: dict) -> str:
    return rec.get("commit", "?")[:7] + ("+" if rec.get("dirty") else "")


def esc(x) -> str:
    return html.escape(str(x))


def plot_family(records: list[dict], prog: str, fam: str, path: Path) -> bool:
    """One figure: time (and speed-up, ratio counters) of every variant of the family per run."""
    names = sorted({n for r in records for n in r["benchmarks"].get(prog, {}) if family(n) == fam})
    meds = [r["benchmarks"].get(prog, {}).get(n, {}).get("t", [0])[0] for r in records for n in names]
    unit, scale = next(((u, k) for u, k in (("s", 1), ("ms", 1e-3), ("µs", 1e-6)) if min(m for m in meds if m > 0) >= k), ("ns", 1e-9)) \
        if any(m > 0 for m in meds) else ("s", 1)
    panels = [("time", "t", f"time ({unit})")]
    if any("s" in r["benchmarks"].get(prog, {}).get(n, {}) for r in records for n in names):
        panels.append(("speedup", "s", "speed-up t1/tN"))
    ratio_names = sorted({k for r in records for n in names for k in r["benchmarks"].get(prog, {}).get(n, {}).get("r", {})})
    panels += [(k, k, k) for k in ratio_names]
    legend_rows = (len(names) + 2) // 3
    height = 3.2 + 0.16 * legend_rows
    fig, axes = plt.subplots(1, len(panels), figsize=(max(5.5 * len(panels), 8), height), squeeze=False)
    x = list(range(len(records)))
    drawn = False
    for ax, (metric, key, ylabel) in zip(axes[0], panels):
        for n in names:
            pts = []
            for i, r in enumerate(records):
                e = r["benchmarks"].get(prog, {}).get(n, {})
                v = e.get("r", {}).get(key) if metric not in ("time", "speedup") else e.get(key)
                if v:
                    pts.append((i, *v))
            if not pts:
                continue
            xs, med, lo, hi = zip(*pts)
            if metric == "time":
                med, lo, hi = ([v / scale for v in seq] for seq in (med, lo, hi))
            line, = ax.plot(xs, med, marker="o", ms=3, lw=1, label=variant(n))
            ax.fill_between(xs, lo, hi, color=line.get_color(), alpha=0.2, lw=0)
            drawn = True
        if metric == "time":
            ax.set_yscale("log")
            ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%.3g"))
            ax.yaxis.set_minor_formatter(matplotlib.ticker.FormatStrFormatter("%.3g"))
            ax.tick_params(axis="y", which="minor", labelsize=6)
        ax.set_ylabel(ylabel)
        ax.set_xticks(x)
        step = max(1, len(x) // 12)
        ax.set_xticklabels([run_label(r) if i % step == 0 else "" for i, r in enumerate(records)], rotation=60, fontsize=7)
        ax.set_xlim(-0.5, len(x) - 0.5)
        ax.grid(alpha=0.3)
    handles, labels = axes[0][0].get_legend_handles_labels()
    bottom = (0.16 * legend_rows + 0.1) / height
    if handles:
        fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=7, frameon=False)
    fig.suptitle(f"{prog}: {fam}", fontsize=10)
    fig.tight_layout(rect=(0, bottom, 1, 1))
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return drawn


def latest_table(rec: dict, prog: str, names: list[str]) -> str:
    rows = []
    for n in names:
        e = rec["benchmarks"].get(prog, {}).get(n)
        if e is None:
            continue
        if "e" in e:
            rows.append(f'<tr><td class="name">{esc(n)}</td><td colspan="3" class="slower">error: {esc(e["e"])}</td></tr>')
            continue
        s = bs.fmt_span("speedup", e["s"]) if "s" in e else ""
        extra = "; ".join(f"{k} {bs.fmt_span(k, v)}" for k, v in e.get("r", {}).items())
        counters = ", ".join(f"{k}={v}" for k, v in e.get("c", {}).items())
        rows.append(f'<tr><td class="name">{esc(n)}</td><td>{esc(bs.fmt_span("time", e["t"]))}</td><td>{esc(s)}{esc(extra)}</td>'
                    f'<td class="name">{esc(counters)}</td></tr>')
    return ('<table class="data"><tr><th>benchmark</th><th>time, median [min-max]</th><th>speed-up / ratio</th>'
            f'<th>deterministic counters</th></tr>{"".join(rows)}</table>')


def machine_section(mdir: Path, out: Path) -> str:
    paths = bh.records(mdir)
    records = []
    for p in paths:
        try:
            records.append(bh.read_record(p))
        except (ValueError, json.JSONDecodeError) as e:
            print(f"speed: skipped {p}: {e}", file=sys.stderr)
    parts = [f'<section><h2>Machine {esc(mdir.name)}</h2>']
    if not records:
        parts.append('<p>No run recorded yet.</p>')
    else:
        last = records[-1]
        m = last.get("machine", {})
        parts.append(f'<p class="meta">{len(records)} run(s), {esc(records[0].get("date", ""))} to {esc(last.get("date", ""))}. '
                     f'Latest: commit <code>{esc(last.get("commit", "?")[:12])}</code>{" (dirty)" if last.get("dirty") else ""}, '
                     f'{esc(m.get("cpu", "?"))}, {esc(m.get("cores", "?"))} cores, {esc(m.get("memory_gib", "?"))} GiB, '
                     f'kernel {esc(m.get("kernel", "?"))}, {esc(last.get("compiler", ""))} <code>{esc(last.get("flags", ""))}</code>, '
                     f'{esc(last.get("repetitions", "?"))} repetitions, load {esc(last.get("load_before"))} → {esc(last.get("load_after"))}'
                     f'{", options " + esc(" ".join(last.get("options", []))) if last.get("options") else ""}. '
                     'Runs at different times differ by the machine\'s drift too: only an A/B run decides.</p>')
        progs = sorted({p for r in records for p in r["benchmarks"]})
        for prog in progs:
            names = sorted({n for r in records for n in r["benchmarks"].get(prog, {})})
            parts.append(f"<h3>{esc(prog)}</h3>")
            for fam in sorted({family(n) for n in names}):
                img = out / "speed" / mdir.name / f"{prog}-{re.sub(r'[^A-Za-z0-9_]+', '_', fam)}.png"
                if plot_family(records, prog, fam, img):
                    parts.append(f'<figure><img src="{esc(img.relative_to(out).as_posix())}" alt="{esc(fam)}">'
                                 f'<figcaption>{esc(fam)}: median of the repetitions per run (commit on the x axis, '
                                 '"+": dirty tree), band: min to max.</figcaption></figure>')
            parts.append(f'<details><summary>latest run, {esc(prog)}</summary>{latest_table(last, prog, names)}</details>')
    ab = sorted(mdir.glob("ab/*.json"), key=lambda p: (json.loads(p.read_text()).get("date", ""), p.name))
    if ab:
        parts.append(ab_section(ab[-1], len(ab)))
    parts.append("</section>")
    return "".join(parts)


def ab_section(path: Path, count: int) -> str:
    r = json.loads(path.read_text())
    side = lambda s: f'{esc(s.get("rev"))} (<code>{esc(str(s.get("commit"))[:12])}</code>{"+dirty" if s.get("dirty") else ""})'
    rows = []
    for x in r.get("rows", []):
        cls = x["verdict"].replace(" ", "") if x["verdict"] in ("slower", "faster") else ""
        ci = f'[{x["lo"]:.3f}, {x["hi"]:.3f}]' if "ratio" in x else ""
        ratio = f'{x["ratio"]:.3f}' if "ratio" in x else "-"
        gate = f' (gated {x["threshold"]:.0%})' if x.get("gated") else ""
        rows.append(f'<tr><td class="name">{esc(x["program"] + " " + x["benchmark"])}</td><td>{esc(x["metric"])}</td>'
                    f'<td>{ratio}</td><td>{ci}</td><td class="{cls}">{esc(x["verdict"])}{esc(gate)}</td></tr>')
    changed = "".join(f'<li class="slower">counter changed: {esc(c["program"])} {esc(c["benchmark"])} {esc(c["counter"])}: '
                      f'{esc(c["a"])} → {esc(c["b"])}</li>' for c in r.get("counters_changed", []))
    return (f'<h3>Latest A/B run ({count} stored)</h3><p class="meta">A = {side(r["a"])}, B = {side(r["b"])}; '
            f'{esc(r.get("rounds"))} rounds, filter <code>{esc(r.get("filter"))}</code>, {esc(r.get("date"))}, '
            f'status <b>{esc(r.get("status", "?"))}</b>; <code>{esc(path.name)}</code>. B/A: geometric mean of the '
            'per-round ratios, 95 % bootstrap interval over the rounds (speed-ups: higher is better).</p>'
            f'<ul>{changed}</ul><table class="data"><tr><th>benchmark</th><th>metric</th><th>B/A</th><th>95 % interval</th>'
            f'<th>verdict</th></tr>{"".join(rows)}</table>')


def peers_section(path: Path) -> str:
    if not path.exists():
        return ""
    data = json.loads(path.read_text())
    rows = []
    for p in data.get("peers", []):
        lum = p["lumiflow"] if p.get("lumiflow") is not None else f'≈ {p["ratio"] * p["peer_value"]:.3g}'
        rows.append(f'<tr><td class="name">{esc(p["what"])}</td><td class="name">{esc(p["peer"])}</td><td>{esc(p["peer_value"])}</td>'
                    f'<td>{esc(lum)}</td><td>{esc(p["unit"])}</td><td><b>{p["ratio"]:.3g}</b></td>'
                    f'<td class="name">{esc(p.get("benchmark") or "")}</td><td class="name">{esc(p.get("note", ""))}</td></tr>')
    return (f'<section><h2>Peers</h2><p class="meta">{esc(data.get("comment", ""))} Machine: <code>{esc(data.get("machine", "?"))}</code>. '
            'Source: <code>bench/peers.json</code>.</p><table class="data"><tr><th>what</th><th>peer</th><th>peer</th>'
            '<th>lumiflow</th><th>unit</th><th>lumiflow / peer</th><th>benchmark</th><th>note</th></tr>'
            f'{"".join(rows)}</table></section>')


def build(history: Path, peers: Path, out: Path) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    for old in (out / "speed").glob("*/*.png"):
        old.unlink()
    machines = [d for d in history.iterdir() if d.is_dir()] if history.is_dir() else []
    machines.sort(key=lambda d: max([p.name for p in bh.records(d)] or [""]), reverse=True)
    body = [machine_section(d, out) for d in machines]
    if not body:
        body.append(f'<p>No benchmark history in <code>{esc(history)}</code> yet: <code>scripts/bench.sh</code> records '
                    'a run there, <code>scripts/bench-ab.sh A B FILTER</code> an A/B comparison.</p>')
    page = (f'<!doctype html><html><head><meta charset="utf-8"><title>lumiflow speed</title><style>{STYLE}</style></head><body>'
            f'<h1>lumiflow speed</h1><p class="meta">Generated {time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())} from '
            f'<code>{esc(history)}</code> by report/speed.py. <a href="index.html">Back to the report</a>.</p>'
            f'{"".join(body)}{peers_section(peers)}</body></html>')
    target = out / "speed.html"
    tmp = out / ".speed.html.tmp"
    tmp.write_text(page)
    tmp.replace(target)
    return target


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--history", type=Path, default=ROOT / "bench" / "history")
    ap.add_argument("--peers", type=Path, default=ROOT / "bench" / "peers.json")
    ap.add_argument("--out", type=Path, default=ROOT / "report" / "out")
    args = ap.parse_args()
    print(f"speed: wrote {build(args.history, args.peers, args.out)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
