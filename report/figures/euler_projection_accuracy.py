"""The pressure projection on the seed's plume: density error against run time for every Poisson
solver and tolerance, with the seed's 50 Jacobi sweeps starred."""
import numpy as np
import pandas as pd

from cost_accuracy import study_columns


def _table(ctx):
    study = ctx.spec["cost_accuracy"]
    rows = []
    for c in ctx.cases:
        setting = c.sweep["poisson_setting"]
        solver, _, tol = setting.partition(":")
        m = c.metrics
        rows.append({"setting": setting, "solver": solver, "tolerance": float(tol) if tol else np.nan,
                     **study_columns(c, study),
                     "velocity error": m["velocity_error"], "mass error": m["mass_error"],
                     "worst divergence": m["worst_max_div"], "mean iterations": m["mean_iterations"]})
    return pd.DataFrame(rows).sort_values(["solver", "tolerance"], ascending=[True, False]).reset_index(drop=True)


def build(ctx):
    study = ctx.spec["cost_accuracy"]
    df = _table(ctx)
    seeds = list(df.loc[df.seed, "setting"])
    fig, axes = ctx.new_figure(ncols=2, size=(12, 4.6))
    front = ctx.pareto(df, "", time_min="time min", time_max="time max", seed=seeds,
                       error_name="relative L1 density error against the 1e-10 reference", ax=axes[0])
    axes[0].set_title("every solver and tolerance; the front in red, the seed's Jacobi-50 starred", fontsize=9)
    for solver, g in df.groupby("solver"):
        g = g.sort_values("tolerance")
        axes[1].plot(g["worst divergence"], g["error"], "o-", ms=3, label=solver)
    axes[1].set_xscale("log")
    axes[1].set_yscale("log")
    axes[1].set_xlabel("largest divergence left after a projection (1/s)")
    axes[1].set_ylabel("relative L1 density error")
    axes[1].set_title("the error follows the divergence the solver leaves", fontsize=9)
    axes[1].grid(alpha=0.3)
    axes[1].legend(fontsize=7)
    df["front"] = front
    kinds = sorted(set(df[df.front].solver))
    seed_text = ""
    if seeds:
        s = df[df.seed].iloc[0]
        better = df[(df.error <= s.error) & (df.time < s.time)]
        seed_text = (f" The seed's Jacobi-50 leaves a density error of {s.error:.3g} (divergence up to "
                     f"{s['worst divergence']:.3g} per second) in {s.time:.3g} s; {len(better)} settings are at least "
                     "as accurate in less time.")
    steps = int(ctx.cases[0].metrics["steps"]) if ctx.cases else 0
    ctx.figure(fig, f"Error against run time for {len(df)} projection settings on the seed's plume ({steps} steps; "
                    f"time: the whole simulation, {ctx.runs_note()}; error: relative L1 difference of the final "
                    f"density from one shared reference projected to 1e-10). The front holds {', '.join(kinds)}."
                    + seed_text)
    ctx.table(df[["setting", "time", "error", "velocity error", "mass error", "worst divergence", "mean iterations"]],
              "Every setting: density and velocity error, mass error and the largest divergence left, against the "
              "reference; mean Poisson iterations per step.")
    ctx.cheapest(df, study["error_bounds"], "The cheapest projection setting that reaches each density error "
                                            "(median time); \"none reaches it\" when no setting does.")
