"""Smoke stability map: Courant number × the velocity's advection scheme; each cell either the
step and phase of its blow-up or, bounded, its density error against the reference."""
import numpy as np
import pandas as pd

PHASES = ["bounded", "sources", "advect_velocity", "buoyancy", "walls", "project", "advect_scalars", "other"]


def _table(ctx):
    rows = []
    for c in ctx.cases:
        m = c.metrics
        rows.append({"scheme": f'{c.sweep["advection.scheme"]} · {c.sweep["advection.backtrace"]}',
                     "cfl": float(c.sweep["cfl"]), "blew_up": bool(m["blew_up"]),
                     "blowup_step": int(m["blowup_step"]), "blowup_phase": PHASES[int(m["blowup_phase"])],
                     "error": m.get("error", np.nan), "max CFL": m["max_cfl"], "steps": int(m["steps"])})
    return pd.DataFrame(rows)


def build(ctx):
    df = _table(ctx)
    schemes = sorted(df.scheme.unique())
    cfls = sorted(df.cfl.unique())
    err = np.full((len(schemes), len(cfls)), np.nan)
    fig, ax = ctx.new_figure(size=(1.0 * len(cfls) + 3.5, 0.55 * len(schemes) + 1.8))
    for _, r in df.iterrows():
        i, j = schemes.index(r.scheme), cfls.index(r.cfl)
        if not r.blew_up:
            err[i, j] = r.error
    finite = err[np.isfinite(err)]
    from matplotlib.colors import LogNorm
    norm = LogNorm(vmin=max(finite.min(), 1e-6), vmax=finite.max()) if finite.size and finite.max() > 0 else None
    im = ax.imshow(np.where(np.isfinite(err), err, np.nan), cmap="viridis", norm=norm, aspect="auto")
    for _, r in df.iterrows():
        i, j = schemes.index(r.scheme), cfls.index(r.cfl)
        if r.blew_up:
            ax.add_patch(__import__("matplotlib.patches", fromlist=["Rectangle"]).Rectangle(
                (j - 0.5, i - 0.5), 1, 1, color="0.15"))
            ax.text(j, i, f"step {r.blowup_step}\n{r.blowup_phase}", ha="center", va="center", fontsize=5, color="w")
        else:
            ax.text(j, i, f"{r.error:.2g}", ha="center", va="center", fontsize=6, color="w")
    seed_scheme = "semi_lagrangian · euler"
    if seed_scheme in schemes and 4.0 in cfls:
        ax.add_patch(__import__("matplotlib.patches", fromlist=["Rectangle"]).Rectangle(
            (cfls.index(4.0) - 0.5, schemes.index(seed_scheme) - 0.5), 1, 1, fill=False, ec="r", lw=2))
    ax.set_xticks(range(len(cfls)), [f"{c:g}" for c in cfls])
    ax.set_yticks(range(len(schemes)), schemes, fontsize=7)
    ax.set_xlabel("Courant number (dt = cfl · h / 200)")
    if norm is not None:
        fig.colorbar(im, ax=ax, label="relative L1 density error")
    blown = df[df.blew_up]
    text = f"{len(blown)} of {len(df)} runs blew up"
    if len(blown):
        first = blown.sort_values("cfl").iloc[0]
        text += (f" (the smallest Courant number that did: {first.cfl:g}, {first.scheme}, at step "
                 f"{first.blowup_step} in {first.blowup_phase})")
    seed = df[(df.scheme == seed_scheme) & (df.cfl == 4.0)]
    if len(seed) and not seed.iloc[0].blew_up:
        text += f"; the seed's setting (red frame) is bounded with error {seed.iloc[0].error:.3g}"
    ctx.figure(fig, "Stability map of the seed's plume: each cell one run of the velocity's advection scheme at one "
                    "Courant number; dark cells blew up (BlowUpError: the step and the phase), the others show the "
                    "relative L1 density difference from the reference (cfl 0.25, MacCormack, RK2). " + text + ".")
    ctx.table(df.sort_values(["scheme", "cfl"])[["scheme", "cfl", "max CFL", "steps", "blew_up", "blowup_step",
                                                 "blowup_phase", "error"]],
              "Every run: the Courant number asked for and the largest one met, and its outcome.")
