"""SPH: error of the dam-break front against Martin & Moyce against run time, with the front and the seed's setting.

The helpers here (study_table, draw_study) also draw sph_cost_accuracy_tank: the two studies
sweep the same methods and spacings and differ only in the error measure.
"""
from pathlib import Path

import numpy as np
import pandas as pd

from cost_accuracy import study_columns

METHOD_KEYS = ["solver", "sound_speed", "stiffness", "time_step", "dt", "cfl", "density_tolerance"]


def method_name(sweep: dict) -> str:
    """The setting of one case but its spacing, in words."""
    solver = sweep["solver"]
    if solver != "wcsph":
        return f"{solver.upper()} tol {100 * sweep['density_tolerance']:g} %"
    c0 = f"c0 {sweep['sound_speed']:g}" if "sound_speed" in sweep else f"B {sweep['stiffness']:g} Pa"
    step = f"dt {sweep['dt']:g}" if sweep["time_step"] == "fixed" else f"CFL {sweep['cfl']:g}"
    return f"WCSPH {c0} · {step}"


def study_table(ctx, extra=()) -> pd.DataFrame:
    """One row per case: method, spacing, time (median, min, max), error, whether it is the seed's setting."""
    study = ctx.spec["cost_accuracy"]
    rows = []
    for c in ctx.cases:
        method = method_name(c.sweep)
        row = {"setting": f"{method} · Δx {c.sweep['spacing']:g}", "method": method, "solver": c.sweep["solver"],
               "spacing": c.sweep["spacing"], **study_columns(c, study),
               "particles": c.metrics["particles"], "steps": c.metrics["steps"]}
        for name in extra:
            row[name] = c.metrics[name]
        rows.append(row)
    return pd.DataFrame(rows).sort_values(["method", "spacing"]).reset_index(drop=True)


def draw_study(ctx, df: pd.DataFrame, error_name: str, subject: str) -> str:
    """The Pareto plot and the error of each method over its spacings; returns the caption's findings."""
    repeat = int(max(c.timing_info.get("repeat", 1) for c in ctx.cases))
    seeds = list(df.loc[df.seed, "setting"])
    fig, axes = ctx.new_figure(ncols=2, size=(13, 5.0))
    front = ctx.pareto(df, "", time_min="time min", time_max="time max", seed=seeds, error_name=error_name,
                       ax=axes[0])
    axes[0].set_title("every setting; the front in red, the seed's setting starred", fontsize=9)
    timing = f"median of {repeat}" if repeat > 1 else "one run"
    axes[0].set_xlabel(f"s per simulated s ({timing}" + (", min–max)" if repeat > 1 else ")"))
    for method, g in df.groupby("method"):
        g = g.sort_values("spacing")
        style = "s--" if method.startswith("WCSPH B") else ("^-" if not method.startswith("WCSPH") else "o-")
        axes[1].plot(g["time"], g["error"], style, ms=3, label=method)
    axes[1].set_xscale("log")
    axes[1].set_yscale("log")
    axes[1].set_xlabel(f"s per simulated s ({timing})")
    axes[1].set_ylabel(error_name)
    axes[1].set_title("each method over its spacings (fine spacings cost more)", fontsize=8)
    axes[1].legend(fontsize=6, ncol=2)
    df["front"] = front
    on_front = df[df.front].sort_values("time")
    text = (f"The front ({len(on_front)} of {len(df)} settings), from the cheapest: " +
            "; ".join(f"{r.setting} ({r.error:.3g}, {r.time:.3g} s/s)" for r in on_front.itertuples()) + ".")
    for r in df[df.seed].itertuples():
        better = df[(df.error < r.error) & (df.time <= r.time)]
        text += (f" The seed's setting ({r.setting}) has error {r.error:.3g} at {r.time:.3g} s/s; "
                 f"{len(better)} settings are more accurate for no more time.")
    by_spacing = df[~df.seed & ~df.method.str.startswith("WCSPH B")].groupby("spacing")["error"].median()
    text += (" Median error over the methods (the seed's stiffness apart) per spacing: " +
             ", ".join(f"Δx {dx:g} m: {e:.3g}" for dx, e in by_spacing.items()) + ".")
    ctx.figure(fig, f"{subject} Error against run time (time: the solver's seconds per simulated second, "
                    f"{ctx.runs_note()}). " + text)
    return text


def cheapest_headline(ctx, df: pd.DataFrame, what: str) -> str:
    """The summary line: the cheapest setting within the loosest bound but one, and the seed's error."""
    bounds = sorted(ctx.spec["cost_accuracy"]["error_bounds"], reverse=True)
    bound = bounds[1] if len(bounds) > 1 else bounds[0]
    ok = df[df["error"] <= bound].sort_values("time")
    seed = df[df.seed]
    seed_text = f"; the seed's setting: {seed.iloc[0].error:.3g}" if len(seed) else ""
    if ok.empty:
        return f"No setting reaches {what} ≤ {bound:g}{seed_text}."
    r = ok.iloc[0]
    runs = "" if ctx.cases[0].timing_info.get("repeat", 1) > 1 else ", one timing run"
    return f"Cheapest setting with {what} ≤ {bound:g}: {r.setting} ({r.error:.3g}, {r.time:.3g} s/s{runs}){seed_text}."


def headline(ctx):
    return cheapest_headline(ctx, study_table(ctx), "RMS ΔZ")


def _reference(ctx) -> pd.DataFrame:
    path = Path(ctx.spec_path).parent / ctx.spec["params"]["reference_front"]
    return pd.read_csv(path, comment="#")


def build(ctx):
    study = ctx.spec["cost_accuracy"]
    df = study_table(ctx, extra=["density_error_mean", "front_error_points"])
    draw_study(ctx, df, "RMS ΔZ against Martin & Moyce (1952)",
               "2D dam break a × 2a (n² = 2), surge front Z = z/a against Martin & Moyce's measured front over "
               "T = t√(2g/a) ≤ 4.2.")
    # The fronts of the finest spacing of each method against the measured points.
    ref = _reference(ctx)
    finest = df.spacing.min()
    fig, ax = ctx.new_figure(size=(7, 4.4))
    for c in ctx.cases:
        if c.sweep["spacing"] != finest:
            continue
        front = c.csv("front")
        ax.plot(front["T"], front["Z"], lw=1, label=method_name(c.sweep))
    seed_case = [c for c in ctx.cases if all(c.sweep.get(k) == v for k, v in study.get("seed", {}).items())]
    for c in seed_case:
        front = c.csv("front")
        ax.plot(front["T"], front["Z"], "k--", lw=1.2, label=f"the seed's setting (Δx {c.sweep['spacing']:g})")
    ax.plot(ref["T"], ref["Z"], "ko", ms=4, label="Martin & Moyce (1952), a = 2.25 in")
    ax.set_xlim(0, max(4.5, float(df.get("front_T_end", pd.Series([4.2])).max())))
    ax.set_ylim(0.8, 6.2)
    ax.set_xlabel("T = t √(2g/a)")
    ax.set_ylabel("Z = z/a")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    # The signed ΔZ over the covered points: ahead of (> 0) or behind the measured front.
    def mean_dz(c):
        front = c.csv("front")
        inside = ref[(ref["T"] >= front["T"].min()) & (ref["T"] <= front["T"].max())]
        return float(np.mean(np.interp(inside["T"], front["T"], front["Z"]) - inside["Z"]))
    fine = [mean_dz(c) for c in ctx.cases if c.sweep["spacing"] == finest and c.sweep.get("stiffness") is None]
    seed_dz = [mean_dz(c) for c in seed_case]
    ctx.figure(fig, f"Surge fronts at the finest spacing ({finest:g} m) of every method, and the seed's setting, "
                    "against Martin & Moyce's measured points (experiments/data/). Mean signed ΔZ over the covered "
                    f"points: {min(fine):+.3g} to {max(fine):+.3g} for the methods at Δx {finest:g} m (ahead of the "
                    "measurement when > 0)" + (f", {seed_dz[0]:+.3g} for the seed's setting" if seed_dz else "") + ".")
    cols = ["setting", "particles", "steps", "time", "error", "front_error_points", "density_error_mean"]
    ctx.table(df[cols], "Every setting: its particles and steps, its time (s per simulated s, median), its RMS ΔZ "
                        "over the measured points it covers, and the mean compression (percent).",
              float_format="{:.4g}")
    ctx.cheapest(df, study["error_bounds"], "The cheapest setting whose front is within each RMS ΔZ of the "
                                            "measured one (median time); \"none reaches it\" when no setting does.")
