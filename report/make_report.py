#!/usr/bin/python3
"""Builds report/out/index.html from the run store.

For every shipped experiment (experiments/<family>/<name>.json) it collects the complete
cases of results/<name>/, calls build(ctx) of report/figures/<name>.py, and writes every
figure and table with a caption naming the seed figure it reproduces, the experiment file
and the one command that regenerates it. Nothing is pasted: every figure is drawn here
from the results.

Usage: /usr/bin/python3 report/make_report.py [--results results] [--out report/out]
"""
from __future__ import annotations

import argparse
import hashlib
import html
import importlib.util
import json
import shutil
import sys
import time
import traceback
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import font_manager  # noqa: E402

# Labels may quote the seed report in Chinese: fall back to a CJK font where one is installed
# (scripts/install-deps.sh installs fonts-noto-cjk), so no glyph becomes an empty box.
_CJK = [f.name for f in font_manager.fontManager.ttflist if "CJK" in f.name]
plt.rcParams["font.family"] = ["DejaVu Sans"] + sorted(set(_CJK))[:1]
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "report"))  # cost_accuracy


def read_pfm(path: Path) -> np.ndarray:
    """A PFM image as an array of shape (height, width, channels), row 0 at the top."""
    with open(path, "rb") as f:
        magic = f.readline().strip()
        width, height = map(int, f.readline().split())
        scale = float(f.readline())
        channels = 3 if magic == b"PF" else 1
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    return np.flipud(data.reshape(height, width, channels)).copy()


def read_timings(path: Path) -> tuple[dict, dict]:
    """A case's timings.json as ({name: {"median", "min", "max", "runs"}}, {"repeat", "load_average"}).
    The older flat form ({name: seconds}) reads as one run of each timing."""
    if not path.exists():
        return {}, {"repeat": 0}
    data = json.loads(path.read_text())
    if isinstance(data.get("timings"), dict) and "repeat" in data:
        return data["timings"], {"repeat": data["repeat"], "load_average": data.get("load_average")}
    flat = {k: v for k, v in data.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}
    return {k: {"median": v, "min": v, "max": v, "runs": [v]} for k, v in flat.items()}, {"repeat": 1}


class Case:
    """One complete case of the run store."""

    def __init__(self, directory: Path):
        self.dir = directory
        self.manifest = json.loads((directory / "manifest.json").read_text())
        self.metrics = json.loads((directory / "metrics.json").read_text())
        self.timing_stats, self.timing_info = read_timings(directory / "timings.json")
        # Each timing's median over the repetitions (its only value for a single run).
        self.timings = {k: v["median"] for k, v in self.timing_stats.items()}
        self.label = self.manifest["case"]
        self.sweep = self.manifest.get("sweep", {})
        self.params = self.manifest.get("params", {})

    def timing(self, name: str) -> tuple[float, float, float]:
        """(median, min, max) seconds of a timing over the case's repetitions; NaN when absent."""
        t = self.timing_stats.get(name)
        if t is None:
            return (np.nan, np.nan, np.nan)
        return (float(t["median"]), float(t["min"]), float(t["max"]))

    def csv(self, name: str) -> pd.DataFrame:
        return pd.read_csv(self.dir / f"{name}.csv")

    def png(self, name: str) -> Path:
        return self.dir / f"{name}.png"

    def videos(self) -> dict[str, dict]:
        """The case's animations (spec outputs.animations, full scale) whose video is present:
        name -> the manifest's entry (file, frames, fps, width, height, t_first, t_last, view)."""
        return {name: a for name, a in self.manifest.get("animations", {}).items() if (self.dir / a["file"]).is_file()}

    def pfm(self, name: str) -> np.ndarray:
        return read_pfm(self.dir / f"{name}.pfm")


class Context:
    """What a figure module's build(ctx) works with; collects the report entries."""

    def __init__(self, spec_path: Path, spec: dict, cases: list[Case], out_dir: Path):
        self.spec_path = spec_path
        self.spec = spec
        self.name = spec["name"]
        self.cases = sorted(cases, key=lambda c: c.label)
        self.out_dir = out_dir
        self.entries: list[dict] = []
        self.headlines: list[str] = []
        self._count = 0

    def headline(self, text: str) -> None:
        """The experiment's finding in one line, for the summary at the top of the report
        (from the results: a number, not a claim)."""
        self.headlines.append(text)

    def runs_note(self) -> str:
        """How the timings of the figures were taken: "median of N runs (min–max bars)", or a
        warning that each is one run (noise on a shared machine)."""
        repeats = {c.timing_info.get("repeat", 1) for c in self.cases if c.timing_stats}
        if not repeats:
            return "no timings"
        n = min(repeats)
        return f"median of {n} runs, bars min–max" if n > 1 else "one run each (no spread measured: timings are noise on a shared machine)"

    @staticmethod
    def spread(case: "Case", name: str, scale: float = 1.0, fmt: str = "{:.3g}") -> str:
        """A timing's min–max over the case's repetitions as text, or "one run" when it was timed
        once (the column beside a table's median)."""
        _, lo, hi = case.timing(name)
        if np.isnan(lo):
            return "—"
        if case.timing_info.get("repeat", 1) <= 1:
            return "one run"
        return f"{fmt.format(scale * lo)}–{fmt.format(scale * hi)}"

    def metrics_table(self) -> pd.DataFrame:
        rows = []
        for c in self.cases:
            row = {"case": c.label}
            row.update({k: v for k, v in c.sweep.items()})
            row.update(c.metrics)
            rows.append(row)
        return pd.DataFrame(rows)

    def timings_table(self) -> pd.DataFrame:
        rows = []
        for c in self.cases:
            row = {"case": c.label}
            row.update(c.sweep)
            row.update(c.timings)
            row["wall_seconds"] = c.manifest.get("wall_seconds")
            rows.append(row)
        return pd.DataFrame(rows)

    def new_figure(self, ncols: int = 1, nrows: int = 1, size: tuple[float, float] | None = None):
        size = size or (4.8 * ncols, 3.6 * nrows)
        return plt.subplots(nrows, ncols, figsize=size)

    @staticmethod
    def time_axes(axes, legend: bool = False) -> None:
        """The common finish of plots over simulated time: x label, light grid, optional legend."""
        for ax in axes:
            ax.set_xlabel("t (s)")
            ax.grid(alpha=0.3)
            if legend:
                ax.legend(fontsize=8)

    def _next(self, ext: str) -> Path:
        self._count += 1
        return self.out_dir / "figures" / f"{self.name}_{self._count}.{ext}"

    def figure(self, fig, caption: str) -> None:
        path = self._next("png")
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        self.entries.append({"kind": "figure", "path": path, "caption": caption})

    def frames(self, images: list[Path], titles: list[str], caption: str, width: float = 2.6, height: float = 2.8) -> None:
        """A row of images of the run store (e.g. simulation frames), each with its title."""
        import matplotlib.image as mpimg
        fig, axes = plt.subplots(1, len(images), figsize=(width * len(images), height), squeeze=False)
        for ax, path, title in zip(axes[0], images, titles):
            ax.imshow(mpimg.imread(path))
            ax.set_title(title, fontsize=9)
            ax.axis("off")
        self.figure(fig, caption)

    def image(self, source: Path, caption: str) -> None:
        path = self._next("png")
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(Path(source).read_bytes())
        self.entries.append({"kind": "figure", "path": path, "caption": caption})

    def video(self, source: Path, caption: str, width: int | None = None) -> None:
        """A video of the run store (an animation), copied beside the figures and embedded as a
        muted, looping <video> with controls."""
        path = self._next(Path(source).suffix.lstrip(".") or "mp4")
        path.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source, path)
        self.entries.append({"kind": "video", "path": path, "caption": caption, "width": width, "source": Path(source)})

    def animations(self) -> None:
        """Every case's videos that the figure module did not embed itself, one figure each,
        captioned from the manifest with what they show and over which simulated times."""
        shown = {e["source"].resolve() for e in self.entries if e["kind"] == "video"}
        for c in self.cases:
            for name, a in c.videos().items():
                source = c.dir / a["file"]
                if source.resolve() in shown:
                    continue
                frames, fps = int(a["frames"]), int(a["fps"])
                self.video(source, f"Animation ({name}) of case {c.label}: {a.get('view', 'the run')}; {frames} frames "
                                   f"evenly spaced from t = {a['t_first']:.3g} s to {a['t_last']:.3g} s of simulated "
                                   f"time, played at {fps} frames/s ({frames / fps:.1f} s).", width=int(a["width"]))

    def table(self, df: pd.DataFrame, caption: str, float_format: str = "{:.6g}") -> None:
        table_html = df.to_html(index=False, float_format=lambda v: float_format.format(v), border=0, classes="data")
        self.entries.append({"kind": "table", "html": table_html, "caption": caption})

    def pareto(self, df: pd.DataFrame, caption: str, time: str = "time", error: str = "error",
               label: str = "setting", time_min: str | None = None, time_max: str | None = None, seed=None,
               error_name: str = "error", ax=None) -> list[bool]:
        """Error against run time on log–log axes with the Pareto front, each front point labelled
        with its setting and the seed's setting (a label or list of labels) starred
        (report/cost_accuracy.py). Draws into `ax` when given (the caller then adds the
        figure), else into a figure of its own. Returns the front mask."""
        from cost_accuracy import draw_pareto
        if ax is not None:
            return draw_pareto(ax, df, time, error, label, time_min, time_max, seed, error_name=error_name)
        fig, own = self.new_figure(size=(5.6, 4.2))
        front = draw_pareto(own, df, time, error, label, time_min, time_max, seed, error_name=error_name)
        self.figure(fig, caption)
        return front

    def cheapest(self, df: pd.DataFrame, bounds, caption: str, time: str = "time", error: str = "error",
                 label: str = "setting") -> pd.DataFrame:
        """The table "cheapest setting with error ≤ ε" for each bound ε (report/cost_accuracy.py)."""
        from cost_accuracy import cheapest
        t = cheapest(df, bounds, time, error, label)
        self.table(t, caption)
        return t


def shipped_specs(experiments: Path) -> list[Path]:
    return sorted(p for p in experiments.glob("*/*.json") if p.parent.name not in ("schema", "scenes"))


def swept_values(spec: dict, scale: str) -> dict:
    """Parameter path -> the values the spec sweeps it over at `scale` (zipped axes "a+b" give
    each path its own list; their null entries leave the path unswept in that case)."""
    axes = dict(spec.get("sweep", {}))
    axes.update(spec.get("scales", {}).get(scale, {}).get("sweep", {}))
    values: dict[str, list] = {}
    for key, lists in axes.items():
        paths = key.split("+")
        for value in lists:
            for p, v in zip(paths, value if len(paths) > 1 else [value]):
                if v is not None:
                    values.setdefault(p, []).append(v)
    return values


def in_current_sweep(case: "Case", spec: dict) -> bool:
    """Whether a stored case is one of the spec's cases as it is now: every swept value of the
    case is one the spec still sweeps (a renamed or dropped value leaves old cases behind)."""
    current = swept_values(spec, case.manifest.get("scale", "quick"))
    return set(case.sweep) <= set(current) and all(v in current[k] for k, v in case.sweep.items())


def complete_cases(results: Path, name: str, spec: dict | None = None) -> list[Case]:
    """The complete cases of an experiment, one per case label: a run store keeps the results
    of older solver versions (their case ids differ), and a figure must not mix them with the
    current ones, so each label keeps its newest solver version, then its latest run. With the
    spec, cases of sweep values it no longer has are left out too."""
    newest: dict[str, Case] = {}
    exp_dir = results / name
    if not exp_dir.is_dir():
        return []
    superseded = stale = 0
    for d in sorted(exp_dir.iterdir()):
        if d.name.startswith(".") or not (d / "DONE").exists():
            continue
        case = Case(d)
        if spec is not None and not in_current_sweep(case, spec):
            stale += 1
            continue
        key = (case.manifest.get("solver_version", 0), case.manifest.get("started_utc", ""))
        old = newest.get(case.label)
        if old is not None:
            superseded += 1
            if (old.manifest.get("solver_version", 0), old.manifest.get("started_utc", "")) >= key:
                continue
        newest[case.label] = case
    if superseded:
        print(f"report: {name}: {superseded} superseded case(s) of older solver versions or runs left out", file=sys.stderr)
    if stale:
        print(f"report: {name}: {stale} case(s) of sweep values the spec no longer has left out", file=sys.stderr)
    return list(newest.values())


def load_module(path: Path):
    spec = importlib.util.spec_from_file_location(f"lumiflow_figures_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def stamp_of(results: Path, specs: list[Path]) -> str:
    """A hash of every input of the report: DONE markers, specs and figure modules."""
    h = hashlib.sha256()
    for p in sorted(results.glob("*/*/DONE")):
        h.update(str(p.relative_to(results)).encode())
        h.update(p.read_bytes())
    for p in specs + sorted((ROOT / "report").glob("**/*.py")):
        h.update(str(p).encode())
        h.update(p.read_bytes())
    return h.hexdigest()


STYLE = """
body { font-family: system-ui, "Noto Sans CJK SC", sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 2em; }
figure { margin: 1.5em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figure video { max-width: 100%; height: auto; border: 1px solid #ddd; display: block; }
figcaption, .caption { font-size: 0.92em; color: #444; margin-top: 0.4em; }
code { background: #f3f3f3; padding: 0 0.25em; }
div.table, pre { overflow-x: auto; max-width: 100%; }
table.data { border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0; }
.banner { background: #fff4d6; border: 1px solid #e0c068; padding: 0.5em 0.8em; }
table.data th, table.data td { border: 1px solid #ccc; padding: 2px 6px; text-align: right; }
.missing { color: #a00; } .meta { color: #666; font-size: 0.85em; }
table.data.summary th, table.data.summary td { text-align: left; vertical-align: top; }
"""


def regenerate_command(rel_spec, case_scales: set, kind: str) -> str:
    """The command (HTML-escaped) that regenerates a figure, table or video: the run at the scale
    its cases ran at (quick when they mix scales), then the report. Videos exist at the full
    scale only, so theirs runs that."""
    scale = next(iter(case_scales)) if len(case_scales) == 1 and None not in case_scales else "quick"
    if kind == "video":
        scale = "full"
    return f"build/bin/lumiflow run {rel_spec} --scale {scale} &amp;&amp; /usr/bin/python3 report/make_report.py"


def scale_banner(scales: set[str]) -> str:
    """A warning at the top naming the scale the results come from."""
    if scales == {"full"}:
        return '<p class="banner">Full scale: the seed\'s sizes (<code>./scripts/reproduce.sh full</code>).</p>'
    named = ", ".join(sorted(scales)) or "none"
    return ('<p class="banner"><b>Scale: ' + html.escape(named) + '.</b> Quick-scale results use small grids, few particles '
            'and few samples so that the tests and the main job stay short: their numbers show the trends, not the '
            'seed\'s values. <code>./scripts/reproduce.sh full</code> runs the seed\'s sizes.</p>')


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--results", type=Path, default=ROOT / "results")
    parser.add_argument("--out", type=Path, default=ROOT / "report" / "out")
    parser.add_argument("--experiments", type=Path, default=ROOT / "experiments")
    parser.add_argument("--force", action="store_true", help="rebuild even when no input changed")
    args = parser.parse_args()

    # The speed page (benchmark history, A/B results, peers): rebuilt every time, as its inputs
    # are not in the stamp; a failure there is a warning, not a failed report.
    try:
        load_module(ROOT / "report" / "speed.py").build(ROOT / "bench" / "history", ROOT / "bench" / "peers.json", args.out)
    except Exception:
        print(f"report: warning: report/speed.py failed:\n{traceback.format_exc()}", file=sys.stderr)

    specs = shipped_specs(args.experiments)
    stamp_file = args.out / ".inputs-sha256"
    stamp = stamp_of(args.results, specs)
    if not args.force and stamp_file.exists() and stamp_file.read_text() == stamp and (args.out / "index.html").exists():
        print(f"report: nothing changed, {args.out / 'index.html'} is up to date")
        return 0

    args.out.mkdir(parents=True, exist_ok=True)
    for old in [*(args.out / "figures").glob("*.png"), *(args.out / "figures").glob("*.mp4")]:
        old.unlink()
    sections, problems, summary, scales_seen = [], [], [], set()
    for spec_path in specs:
        spec = json.loads(spec_path.read_text())
        name = spec["name"]
        rel_spec = spec_path.relative_to(ROOT) if spec_path.is_relative_to(ROOT) else spec_path
        command = f"build/bin/lumiflow run {rel_spec} --scale quick &amp;&amp; /usr/bin/python3 report/make_report.py"
        cases = complete_cases(args.results, name, spec)
        module_path = ROOT / "report" / "figures" / f"{name}.py"
        ctx = Context(spec_path, spec, cases, args.out)
        body = []
        if not cases:
            body.append(f'<p class="missing">No complete case in {html.escape(str(args.results / name))}: run <code>{command}</code>.</p>')
            problems.append(f"{name}: no results")
        elif not module_path.exists():
            body.append(f'<p class="missing">No figure module report/figures/{name}.py.</p>')
            problems.append(f"{name}: no figure module")
        else:
            try:
                module = load_module(module_path)
                module.build(ctx)
                if hasattr(module, "headline"):  # the one-line finding of the summary
                    ctx.headline(module.headline(ctx))
                ctx.animations()  # full-scale cases' videos the module did not show itself
            except Exception:  # a broken figure must not hide the others; it is reported
                body.append(f'<pre class="missing">{html.escape(traceback.format_exc())}</pre>')
                problems.append(f"{name}: figure module failed")
        scale = {c.manifest.get("scale") for c in cases}
        scales_seen |= {s for s in scale if s}
        finding = " ".join(ctx.headlines) if ctx.headlines else ("no results" if not cases else f"{len(cases)} case(s); see the section")
        summary.append(f'<tr><td><a href="#{name}">{html.escape(name)}</a></td><td>{html.escape(spec["reproduces"])}</td>'
                       f'<td>{html.escape(finding)}</td></tr>')
        provenance = {c.manifest["build"]["git_commit"][:12] + ("+dirty" if c.manifest["build"]["git_dirty"] else "") for c in cases}
        for entry in ctx.entries:
            regenerate = regenerate_command(rel_spec, scale, entry["kind"])
            caption = (f"{html.escape(entry['caption'])} <br><span class=\"meta\">Reproduces: {html.escape(spec['reproduces'])}. "
                       f"Experiment: <code>{rel_spec}</code>. Regenerate: <code>{regenerate}</code></span>")
            if entry["kind"] == "figure":
                rel = entry["path"].relative_to(args.out)
                body.append(f'<figure><img src="{rel}" alt="{html.escape(entry["caption"])}"><figcaption>{caption}</figcaption></figure>')
            elif entry["kind"] == "video":
                rel = entry["path"].relative_to(args.out)
                width = f' width="{entry["width"]}"' if entry.get("width") else ""
                body.append(f'<figure><video controls muted loop playsinline preload="metadata"{width} src="{rel}" '
                            f'title="{html.escape(entry["caption"])}"></video><figcaption>{caption}</figcaption></figure>')
            else:
                body.append(f'<div class="table">{entry["html"]}<p class="caption">{caption}</p></div>')
        sections.append(
            f'<section id="{name}"><h2>{html.escape(spec["title"])}</h2>'
            f'<p class="meta">{html.escape(spec["reproduces"])} · {len(cases)} case(s) · scale {", ".join(sorted(s for s in scale if s)) or "-"}'
            f' · built from commit {", ".join(sorted(provenance)) or "-"}</p>'
            f'<p>{html.escape(spec.get("description", ""))}</p>{"".join(body)}</section>')

    page = (f"<!doctype html><html><head><meta charset=\"utf-8\"><title>lumiflow report</title><style>{STYLE}</style></head><body>"
            f"<h1>lumiflow report</h1>{scale_banner(scales_seen)}<p class=\"meta\">Generated {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} from "
            f"{html.escape(str(args.results))}. Every figure is drawn from the run store by report/figures/&lt;experiment&gt;.py.</p>"
            f"<p><a href=\"speed.html\">Speed</a>: benchmark history, A/B comparisons and peer ratios.</p>"
            f"<h2>Summary</h2><div class=\"table\"><table class=\"data summary\"><tr><th>experiment</th><th>reproduces</th>"
            f"<th>finding (from these results)</th></tr>{''.join(summary)}</table></div>{''.join(sections)}</body></html>")
    tmp = args.out / ".index.html.tmp"
    tmp.write_text(page)
    tmp.replace(args.out / "index.html")
    stamp_file.write_text(stamp)
    print(f"report: wrote {args.out / 'index.html'} ({len(specs)} experiment(s))")
    for p in problems:
        print(f"report: warning: {p}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
