"""Viscosity models against Couette and Poiseuille start-up flows: profiles, effective viscosity, cost against accuracy."""
import math

import numpy as np
import pandas as pd

from cost_accuracy import study_columns

MODELS = ["massless", "muller", "monaghan"]
NAMES = {"massless": "seed (massless)", "muller": "Müller", "monaghan": "Monaghan"}
MARK = {"massless": "x", "muller": "o", "monaghan": "^"}
FLOWS = ["couette", "poiseuille"]


def _laplacian_lattice(dim, H):
    """½ Σ_j y_j² ∇²W(r_j) of the viscosity kernel on the unit lattice with support H: ν_eff/ν of the
    Laplacian forms on the fluid's initial lattice."""
    n = int(H) + 1
    r = np.arange(-n, n + 1)
    grids = np.meshgrid(*([r] * dim), indexing="ij")
    d = np.sqrt(sum(g.astype(float) ** 2 for g in grids))
    inside = (d > 0) & (d < H)
    c = 40 / (math.pi * H ** 5) if dim == 2 else 45 / (math.pi * H ** 6)
    return float(np.sum(0.5 * grids[1][inside] ** 2 * c * (H - d[inside])))


def _monaghan_lattice(dim, H, eps=0.01):
    """−(d + 2) Σ_j x_j² y_j² W'(r_j) / (r_j (r_j² + ε H²)) with the spiky gradient: ν_eff / (α h c0 / (2 (d + 2)))."""
    n = int(H) + 1
    r = np.arange(-n, n + 1)
    grids = np.meshgrid(*([r] * dim), indexing="ij")
    d = np.sqrt(sum(g.astype(float) ** 2 for g in grids))
    inside = (d > 0) & (d < H)
    c = -30 / (math.pi * H ** 5) if dim == 2 else -45 / (math.pi * H ** 6)
    x, y, dd = grids[0][inside].astype(float), grids[1][inside].astype(float), d[inside]
    return float(-(dim + 2) * np.sum(x ** 2 * y ** 2 * c * (H - dd) ** 2 / (dd * (dd ** 2 + eps * H ** 2))))


def _table(ctx):
    study = ctx.spec["cost_accuracy"]
    rows = []
    for c in ctx.cases:
        m, s = c.metrics, c.sweep
        rows.append({
            "flow": s["flow"], "model": s["model"], "dim": int(s["dim"]), "cells": int(s["cells"]),
            "h/s": float(s["h_ratio"]), "spacing": m["spacing"], **study_columns(c, study),
            "ν_eff/ν": m["nu_ratio"], "ν_eff/ν_model": m["nu_model_ratio"], "no-slip offset (s)": m["wall_offset"],
            "ν_eff, faces (/ν)": m["nu_effective_faces"] / ctx.spec["params"]["nu"], "steps": int(m["steps"]),
            "setting": f'{NAMES[s["model"]]} · {s["flow"]} · {s["dim"]}D H/{s["cells"]} · h = {s["h_ratio"]} s',
        })
    return pd.DataFrame(rows).sort_values(["flow", "model", "dim", "h/s", "cells"]).reset_index(drop=True)


def _profiles(ctx, df):
    fig, axes = ctx.new_figure(ncols=2, size=(11, 4.2))
    for ax, flow in zip(axes, FLOWS):
        ref = [c for c in ctx.cases if c.sweep["flow"] == flow and int(c.sweep["dim"]) == 2 and int(c.sweep["cells"]) == 20
               and float(c.sweep["h_ratio"]) == 2]
        for c in sorted(ref, key=lambda c: MODELS.index(c.sweep["model"])):
            p = c.csv("profiles")
            model = c.sweep["model"]
            for k, g in p.groupby("sample"):
                color = f"C{int(k)}"
                if model == "muller":  # the analytic profiles at the consistent models' times
                    ax.plot(g["u_exact"], g["y"], "-", color=color, lw=1, label=f"analytic, τ = {g['tau'].iloc[0]:g}")
                ax.plot(g["u"], g["y"], MARK[model], color=color, ms=3.5, mfc="none",
                        label=NAMES[model] if k == 0 else None)
        ax.set_title(f"{flow}: 2D, H/20, h = 2 spacings", fontsize=9)
        ax.set_xlabel("u_x (m/s)")
        ax.set_ylabel("y (m)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
    ctx.figure(fig, "Velocity profiles of the start-up flows at τ = t ν_model / H² (colours) against the series "
                    "solutions of the asked ν = 0.1 m²/s (lines): circles Müller's form, triangles Monaghan's "
                    "artificial viscosity, crosses the seed's massless form (sampled at its own, much shorter "
                    "times: it diffuses ρ0/m times faster, so its profiles are far ahead of the analytic ones).")


def _viscosity_ratio(ctx, df):
    fig, axes = ctx.new_figure(ncols=2, size=(11, 4.2))
    for ax, flow in zip(axes, FLOWS):
        sub = df[df.flow == flow]
        for (model, dim, hs), g in sub.groupby(["model", "dim", "h/s"]):
            g = g.sort_values("spacing")
            y = g["ν_eff/ν_model"] if model == "massless" else g["ν_eff/ν"]
            label = f"{NAMES[model]}{' (÷ ρ0/m)' if model == 'massless' else ''}, {dim}D, h = {hs:g} s"
            ax.plot(g["spacing"], y, MARK[model] + ("-" if dim == 2 else ":"), ms=4, label=label,
                    color=f"C{MODELS.index(model)}", alpha=1.0 if hs == 2 else 0.55)
        for hs in sorted(set(sub["h/s"])):
            ax.axhline(_laplacian_lattice(2, hs), color="C1", lw=0.6, ls="--")
            ax.axhline(_monaghan_lattice(2, hs), color="C2", lw=0.6, ls="--")
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xscale("log")
        ax.set_xlabel("spacing s (m), H = 1 m")
        ax.set_ylabel("ν_eff / ν")
        ax.set_title(f"{flow}: fitted viscosity over the asked one; dashed: 2D lattice sums", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    ctx.figure(fig, "Effective viscosity (least-squares fit of the whole transient over ν and the plates' no-slip "
                    "offset) over the asked ν, per model, resolution and support h/s; the seed's form divided by "
                    "ρ0/m, the factor its 1/m adds. Dashed: the 2D lattice sums that predict the discrete "
                    "operators on the initial lattice (orange the Laplacian forms, green Monaghan's with "
                    "ε = 0.01 h²), for each h/s of the study. At a fixed h/s the ratio stays put under refinement; "
                    "it approaches 1 as h/s grows.")


def _seed_form(ctx, df):
    fig, ax = ctx.new_figure(size=(5.6, 4.0))
    nu = ctx.spec["params"]["nu"]
    for (flow, dim), g in df[(df.model == "massless") & (df["h/s"] == 2)].groupby(["flow", "dim"]):
        g = g.sort_values("spacing")
        ax.plot(g["spacing"], g["ν_eff/ν"] * nu, "x-" if dim == 2 else "x:", label=f"seed form, {flow}, {dim}D")
        rho0 = ctx.spec["params"]["rho0"]
        ax.plot(g["spacing"], nu * rho0 / (rho0 * g["spacing"] ** dim), "k--" if dim == 2 else "k:", lw=0.7,
                label=f"μ / (ρ0 s^{dim}) ({dim}D)" if flow == "couette" else None)
    ax.axhline(nu, color="C1", lw=1, label="the asked ν")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("spacing s (m)")
    ax.set_ylabel("ν_eff (m²/s)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6)
    seed = df[(df.model == "massless") & (df.dim == 2) & (df["h/s"] == 2)].sort_values("spacing")
    slope = np.polyfit(np.log(seed["spacing"]), np.log(seed["ν_eff/ν"]), 1)[0] if len(seed) > 1 else float("nan")
    ctx.figure(fig, f"The seed's massless form asked for ν = {nu:g} m²/s (μ = ρ0 ν): its effective viscosity is "
                    f"μ/m times the Laplacian forms' lattice factor, so it grows as the particles get lighter "
                    f"(2D slope {slope:.2f} against spacing; −2 is ν_eff ∝ 1/m).")


def _convergence(ctx, df):
    rows = []
    for (flow, model, dim, hs), g in df.groupby(["flow", "model", "dim", "h/s"]):
        g = g.sort_values("spacing")
        if len(g) < 2:
            continue
        rate = np.polyfit(np.log(g["spacing"]), np.log(g["error"]), 1)[0]
        nu_rate = np.polyfit(np.log(g["spacing"]), np.log(np.abs(g["ν_eff/ν_model"] - 1) + 1e-300), 1)[0]
        rows.append({"flow": flow, "model": NAMES[model], "dim": dim, "h/s": hs,
                     "spacings": ", ".join(f"H/{c}" for c in g["cells"]),
                     "error": ", ".join(f"{e:.3g}" for e in g["error"]),
                     "order of error": rate,
                     "ν_eff/ν_model": ", ".join(f"{v:.3f}" for v in g["ν_eff/ν_model"]),
                     "order of |ν_eff/ν_model − 1|": nu_rate})
    ctx.table(pd.DataFrame(rows), "Convergence under refinement at a fixed support ratio h/s: the error against the "
                                  "asked ν's profile and the viscosity bias at each spacing, and their observed "
                                  "orders (least-squares slope of log against log spacing; the seed form's error "
                                  "is against the asked ν, which it misses by ρ0/m).")


def build(ctx):
    study = ctx.spec["cost_accuracy"]
    df = _table(ctx)
    _profiles(ctx, df)
    _viscosity_ratio(ctx, df)
    _seed_form(ctx, df)
    _convergence(ctx, df)
    repeat = int(max(c.timing_info.get("repeat", 1) for c in ctx.cases))
    fig, axes = ctx.new_figure(ncols=2, size=(13, 5.0))
    best_text = []
    for ax, flow in zip(axes, FLOWS):
        sub = df[df.flow == flow].reset_index(drop=True)
        ctx.pareto(sub, "", time_min="time min", time_max="time max", seed=list(sub.loc[sub.seed, "setting"]),
                   error_name="relative L2 error of the profile (asked ν)", ax=ax)
        ax.set_title(f"{flow}: every case; the front in red, the seed's viscosity form starred", fontsize=9)
        best = sub[sub.model != "massless"].sort_values("error").head(1)
        if len(best):
            b = best.iloc[0]
            best_text.append(f"{flow}: {b.setting} (error {b.error:.3g}, {b.time:.3g} s)")
    ctx.figure(fig, f"Error against run time, one panel per flow (time: the median of {repeat} timed run(s), bars "
                    f"min–max; error: the relative L2 error of u_x against the series solution of the asked ν "
                    f"over all sampled times). Most accurate: " + "; ".join(best_text) + ".")
    for flow in FLOWS:
        ctx.cheapest(df[df.flow == flow].reset_index(drop=True), study["error_bounds"],
                     f"{flow}: the cheapest case that reaches each error bound (median time); \"none reaches it\" "
                     f"when no case of the study does.")
    # Which models give the viscosity they are asked for, and how closely.
    lines = []
    for model in MODELS:
        g = df[(df.model == model) & (df.dim == 2)]
        for hs, gh in g.groupby("h/s"):
            lines.append(f"{NAMES[model]} at h = {hs:g} s: ν_eff/ν {gh['ν_eff/ν'].min():.3g}–{gh['ν_eff/ν'].max():.3g}")
    offsets = df[df["h/s"] == 2]["no-slip offset (s)"]
    ctx.table(df[["flow", "model", "dim", "cells", "h/s", "error", "ν_eff/ν", "ν_eff/ν_model", "no-slip offset (s)",
                  "ν_eff, faces (/ν)", "steps", "time"]],
              "Every case. " + "; ".join(lines) + f". Müller's form gives the asked viscosity only as h/s grows "
              f"(its 2D lattice factor is {_laplacian_lattice(2, 2):.3f} at the seed's h = 2 s, "
              f"{_laplacian_lattice(2, 4):.3f} at 4 s); Monaghan's ν = α h c0 / (2 (d + 2)) is its continuum limit "
              f"without the 0.01 h² regulator (lattice sums {_monaghan_lattice(2, 2):.3f} and "
              f"{_monaghan_lattice(2, 4):.3f}, limit {_monaghan_lattice(2, 200):.3f}); the seed's form is off by ρ0/m. "
              f"The plates' no-slip acts at their first particle row (fitted offset {offsets.min():.3f}–"
              f"{offsets.max():.3f} spacings at h = 2 s).")
