"""Russian roulette on the path-traced Cornell box: time, rays, error, bias and efficiency per variant."""
import numpy as np
import pandas as pd


def build(ctx):
    rows = []
    for c in ctx.cases:
        m, t = c.metrics, c.timings
        rows.append({"rr": c.sweep.get("rr", c.params.get("rr")), "time (s)": t.get("render_s", np.nan),
                     "rays": m["rays_total"], "rays saved": m["rays_saved_fraction"], "RMSE": m["rmse"],
                     "RMSE (ref. noise removed)": m["rmse_debiased"], "bias": m["bias"],
                     "bias s.e.": m["bias_standard_error"], "black pixels": m["black_fraction"]})
    df = pd.DataFrame(rows)
    order = ["none", "seed:1e-4", "seed:1e-2", "fixed:0.1", "fixed:0.25", "fixed:0.5", "throughput:1", "throughput:3"]
    df["_o"] = [order.index(r) if r in order else 99 for r in df["rr"]]
    df = df.sort_values("_o").drop(columns="_o")
    base = df[df.rr == "none"]
    if len(base):
        t0, b0 = float(base["time (s)"].iloc[0]), float(base["bias"].iloc[0])
        df["speed-up"] = t0 / df["time (s)"]
        # All cases share one reference, so its own noise cancels in the bias relative to no roulette.
        df["bias vs none"] = df["bias"] - b0
    mse = df["RMSE (ref. noise removed)"] ** 2
    df["efficiency 1/(MSE·t)"] = 1.0 / (mse * df["time (s)"])
    ctx.table(df, "Each roulette setting against a reference without roulette (16× the samples, independent "
                  "streams). Time and speed-up are wall clock on this machine; rays are deterministic counts. All cases "
                  "share the reference, so 'bias vs none' removes its noise. The seed's setting stops only 1e-4 of "
                  "the calls (so it saves about as many rays) and loses that much energy per call; the compensated "
                  "variants are unbiased.")
    fig, axes = ctx.new_figure(ncols=2, size=(11, 4))
    x = np.arange(len(df))
    axes[0].bar(x, df["rays saved"])
    axes[0].set_xticks(x, df["rr"], rotation=45, ha="right", fontsize=8)
    axes[0].set_ylabel("fraction of rays saved vs no roulette")
    axes[1].bar(x, df["efficiency 1/(MSE·t)"] / float(df["efficiency 1/(MSE·t)"].iloc[0]))
    axes[1].axhline(1.0, color="grey", lw=0.8)
    axes[1].set_xticks(x, df["rr"], rotation=45, ha="right", fontsize=8)
    axes[1].set_ylabel("efficiency relative to no roulette")
    ctx.figure(fig, "Rays saved and efficiency 1/(MSE × time) of each roulette setting, relative to no roulette.")
