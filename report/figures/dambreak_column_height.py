"""Dam-break columns of three heights from one scene file: surge fronts, column heights and frames."""
import json
from pathlib import Path

import numpy as np
import pandas as pd

KEY = "scene_overrides.dam_height"


def _scene(c):
    """The scene as the case used it (scene.json, written after the spec's overrides)."""
    return json.loads((c.dir / "scene.json").read_text())


def _shape(c):
    s = _scene(c)
    return float(s["dam_a"]), float(s["dam_height"])


def _n2(c):
    a, height = _shape(c)
    return height / a


def _martin_moyce(ctx) -> pd.DataFrame:
    """Martin & Moyce (1952) Fig. 3, n² = 2, a = 2.25 in: the measured front (experiments/data/)."""
    data = Path(ctx.spec_path).resolve().parents[1] / "data" / "martin_moyce_1952_front_n2_2_a2.25in.csv"
    return pd.read_csv(data, comment="#")


def build(ctx):
    cases = sorted(ctx.cases, key=_n2)
    fig, axes = ctx.new_figure(ncols=2, size=(10, 3.8))
    t_max = 0.0
    wall = float(_scene(cases[0])["tank_length"]) / _shape(cases[0])[0]  # the tank's far wall, in Z
    for c in cases:
        f, col = c.csv("front"), c.csv("column")
        axes[0].plot(f["T"], f["Z"], label=f"n² = {_n2(c):g} ({_shape(c)[1]:g} m)")
        axes[1].plot(col["T"], col["H"], label=f"n² = {_n2(c):g}")
        if abs(_n2(c) - 2) < 1e-9:
            t_max = f["T"].max()
    if t_max > 0:
        mm = _martin_moyce(ctx)
        mm = mm[(mm["T"] <= t_max) & (mm["Z"] <= wall)]
        axes[0].plot(mm["T"], mm["Z"], "ko", ms=4, label="Martin & Moyce (1952), n² = 2, measured")
    axes[0].axhline(wall, color="grey", ls=":", lw=0.8, label="the tank's far wall")
    axes[0].set_xlabel("T = n t √(g/a)")
    axes[0].set_ylabel("Z = front / a")
    axes[1].set_xlabel("T = n t √(g/a)")
    axes[1].set_ylabel("η = column height at the wall / (n² a)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    a = _shape(cases[0])[0]
    ctx.figure(fig, f"Surge front and column height of 2D dam breaks of width a = {a:g} m and heights set from the spec "
                    f"({KEY}), in Martin & Moyce's dimensionless form; one scene file for all, each case's scene.json "
                    "holds the column it ran. The fronts stop at the tank's far wall (Z = tank_length / a). Points: their "
                    "measured front of the a × 2a column (experiments/data/), up to that wall.")
    last = [f"frame{k}" for k in range(8) if (cases[0].dir / f"frame{k}.png").exists()][-1]
    ctx.frames([c.png(last) for c in cases], [f"n² = {_n2(c):g}" for c in cases],
               f"The three columns at the last frame time ({cases[0].params['frames'][-1]:g} s).")
    rows = []
    for c in cases:
        row = {"column height (scene.json, m)": _shape(c)[1], "n²": _n2(c),
               "overridden (manifest)": json.dumps(c.manifest.get("scenes", {}).get("scene", {}).get("overridden", {})),
               "particles": int(c.metrics["particles"])}
        for k, t in enumerate(c.params.get("front_T", [])):
            row[f"Z at T = {t:g}"] = c.metrics.get(f"front_Z_T{k}")
        row["residual η"] = c.metrics["residual_height"]
        rows.append(row)
    ctx.table(pd.DataFrame(rows), "Per column: the height the case ran with (its scene.json and its manifest), the "
                                  "particle count, the front Z at T = 1, 2, 3 (−1: not reached) and the column height "
                                  "at the wall at the end.")


def headline(ctx):
    parts = [f"n² {_n2(c):g}: {int(c.metrics['particles'])} particles, Z(T=2) {c.metrics.get('front_Z_T1', float('nan')):.2f}"
             for c in sorted(ctx.cases, key=_n2)]
    return "One dam-break scene, the column height swept from the spec: " + "; ".join(parts) + "."
