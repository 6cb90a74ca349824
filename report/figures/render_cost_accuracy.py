"""Path tracing: error against run time over estimators, roulette settings and sample counts, with the front."""
import pandas as pd

from cost_accuracy import study_columns


def _table(ctx):
    study = ctx.spec["cost_accuracy"]
    rows = []
    for c in ctx.cases:
        rows.append({"setting": f'{c.sweep["estimator"]} · rr {c.sweep["rr"]} · {c.sweep["spp"]} spp',
                     "estimator": c.sweep["estimator"], "rr": c.sweep["rr"], "spp": c.sweep["spp"],
                     **study_columns(c, study), "rel_mse": c.metrics["rel_mse"], "rays": c.metrics["rays_total"]})
    return pd.DataFrame(rows).sort_values(["estimator", "rr", "spp"]).reset_index(drop=True)


def build(ctx):
    study = ctx.spec["cost_accuracy"]
    df = _table(ctx)
    repeat = int(max(c.timing_info.get("repeat", 1) for c in ctx.cases))
    seeds = list(df.loc[df.seed, "setting"])
    fig, axes = ctx.new_figure(ncols=2, size=(12, 4.6))
    front = ctx.pareto(df, "", time_min="time min", time_max="time max", seed=seeds,
                       error_name="RMSE against the converged reference", ax=axes[0])
    axes[0].set_title("every setting; the front in red, the seed's estimator starred", fontsize=9)
    for (est, rr), g in df[df.rr == "none"].groupby(["estimator", "rr"]):
        axes[1].plot(g["time"], g["error"], "o-", ms=3, label=est)
    axes[1].set_xscale("log")
    axes[1].set_yscale("log")
    axes[1].set_xlabel(f"run time (s, median of {repeat})")
    axes[1].set_ylabel("RMSE")
    axes[1].set_title("no roulette: each estimator from 1 to the most samples", fontsize=9)
    axes[1].legend(fontsize=7)
    df["front"] = front
    on_front = df[df.front]
    kinds = sorted(set(on_front.estimator))
    seed_best = df[df.seed].sort_values("error").head(1)
    seed_text = ""
    if len(seed_best):
        s = seed_best.iloc[0]
        faster = df[(df.error <= s.error) & (df.time < s.time)]
        seed_text = (f" The seed's estimator reaches at best RMSE {s.error:.3g} ({s.spp} spp, {s.time:.3g} s); "
                     f"{len(faster)} other settings are at least as accurate in less time.")
    ctx.figure(fig, f"Error against run time for {len(df)} settings of the path tracer on the Cornell box with its area "
                    f"light (time: the median of {repeat} timed run(s), bars min–max; error: RMSE against one shared "
                    f"converged reference). The Pareto front holds the estimators {', '.join(kinds)}." + seed_text)
    mse = df["error"] ** 2
    df["efficiency 1/(MSE·t)"] = 1.0 / (mse * df["time"])
    top = df.sort_values("spp").groupby(["estimator", "rr"]).tail(1)
    ctx.table(top[["estimator", "rr", "spp", "time", "error", "rel_mse", "efficiency 1/(MSE·t)"]].sort_values(
        "efficiency 1/(MSE·t)", ascending=False),
        "Efficiency 1/(MSE × time), the measure rendering papers compare, of each estimator and roulette setting at "
        "its largest sample count (median time).")
    ctx.cheapest(df, study["error_bounds"], "The cheapest setting that reaches each RMSE bound (median time); "
                                            "\"none reaches it\" when no setting of the study does.")


def headline(ctx):
    df = _table(ctx)
    bound = ctx.spec["cost_accuracy"]["error_bounds"]
    ok = df[df["error"] <= bound[0]].sort_values("time")
    if ok.empty:
        return f"No setting reaches an RMSE of {bound[0]}."
    r = ok.iloc[0]
    runs = "" if ctx.cases[0].timing_info.get("repeat", 1) > 1 else ", one timing run"
    return f"Cheapest setting with RMSE ≤ {bound[0]}: {r['setting']} ({r['time']:.3g} s{runs})."
