"""Grid resolution of the seed's plume against a twice finer reference: density error, smoke mass
and plume height against the time per simulated second."""
import numpy as np
import pandas as pd

from cost_accuracy import study_columns


def _table(ctx):
    study = ctx.spec["cost_accuracy"]
    rows = []
    for c in ctx.cases:
        m = c.metrics
        n = int(round(np.sqrt(m["cells"])))
        rows.append({"setting": f"{n}²", "refine": c.sweep["refine"], **study_columns(c, study),
                     "velocity error": m["velocity_error"],
                     "mass": m["mass"], "mass error": m["mass_error"], "plume height": m["plume_height"],
                     "height error": m["height_error"], "max CFL": m["max_cfl"]})
    return pd.DataFrame(rows).sort_values("refine").reset_index(drop=True)


def build(ctx):
    study = ctx.spec["cost_accuracy"]
    df = _table(ctx)
    seeds = list(df.loc[df.seed, "setting"])
    ref = ctx.spec["params"].get("reference_refine", 8)
    fig, axes = ctx.new_figure(ncols=2, size=(11, 4.4))
    ctx.pareto(df, "", time_min="time min", time_max="time max", seed=seeds,
               error_name="relative L1 density error against the reference", ax=axes[0])
    axes[0].set_xlabel("seconds per simulated second (median, min–max)")
    axes[0].set_title("the seed's 100² starred", fontsize=9)
    for col, mark in (("error", "o-"), ("mass error", "s-"), ("height error", "^-"), ("velocity error", "v-")):
        axes[1].plot(df["refine"] * 100, df[col], mark, ms=4, label=col)
    axes[1].set_xscale("log")
    axes[1].set_yscale("log")
    axes[1].set_xlabel("cells per axis")
    axes[1].set_ylabel("relative difference from the reference")
    axes[1].grid(alpha=0.3)
    axes[1].legend(fontsize=7)
    s = df[df.seed].iloc[0] if seeds else None
    text = ""
    if s is not None:
        text = (f" At the seed's 100², the density differs by {s.error:.3g} (relative L1), the smoke mass by "
                f"{s['mass error']:.3g} and the plume height by {s['height error']:.3g} from the reference.")
    ctx.figure(fig, f"The seed's plume at {len(df)} resolutions against one shared reference refined {ref} times "
                    f"(dt 0.01 everywhere; time per simulated second, {ctx.runs_note()})." + text)
    ctx.table(df[["setting", "time", "error", "velocity error", "mass", "mass error", "plume height", "height error",
                  "max CFL"]],
              "Each resolution: errors relative to the reference restricted to its grid, the smoke mass and the "
              "height of its centre of mass, and the largest Courant number met (dt is fixed).")
    ctx.cheapest(df, study["error_bounds"], "The cheapest resolution that reaches each density error (median time "
                                            "per simulated second); \"none reaches it\" when none does.")
