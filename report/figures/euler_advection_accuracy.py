"""Grid advection on solid-body rotation: L1 error against run time over schemes, back-traces,
interpolations and resolutions, one front per profile, with the seed's setting starred."""
import numpy as np
import pandas as pd

from cost_accuracy import study_columns

SHORT = {"semi_lagrangian": "SL", "maccormack": "MacCormack", "bfecc": "BFECC",
         "linear": "linear", "monotone_cubic": "cubic", "framework_cubic": "framework cubic"}
# The convergence plot: colour the scheme, line the interpolation, marker the back-trace.
COLORS = {"semi_lagrangian": "C0", "maccormack": "C1", "bfecc": "C2"}
LINES = {"linear": ":", "monotone_cubic": "-", "framework_cubic": "--"}
MARKERS = {"euler": "o", "rk2": "s"}


def _table(ctx):
    study = ctx.spec["cost_accuracy"]
    rows = []
    for c in ctx.cases:
        s = c.sweep
        rows.append({"setting": f'{SHORT[s["advection.scheme"]]}·{s["advection.backtrace"]}·{SHORT[s["interpolation"]]}·{s["resolution"]}²',
                     "method": f'{SHORT[s["advection.scheme"]]} · {s["advection.backtrace"]} · {SHORT[s["interpolation"]]}',
                     "profile": s["profile"], "scheme": s["advection.scheme"], "backtrace": s["advection.backtrace"],
                     "interpolation": s["interpolation"], "resolution": s["resolution"],
                     **study_columns(c, study),
                     "linf": c.metrics["linf"], "min": c.metrics["min"], "max": c.metrics["max"]})
    return pd.DataFrame(rows).sort_values(["profile", "method", "resolution"]).reset_index(drop=True)


def _orders(g):
    """Observed order between the two finest resolutions of one method."""
    g = g.sort_values("resolution")
    if len(g) < 2:
        return np.nan
    a, b = g.iloc[-2], g.iloc[-1]
    return float(np.log(a.error / b.error) / np.log(b.resolution / a.resolution))


def build(ctx):
    study = ctx.spec["cost_accuracy"]
    df = _table(ctx)
    profiles = sorted(df.profile.unique())
    fig, axes = ctx.new_figure(ncols=len(profiles), size=(6.2 * len(profiles), 4.8))
    axes = np.atleast_1d(axes)
    notes = []
    for ax, prof in zip(axes, profiles):
        d = df[df.profile == prof].reset_index(drop=True)
        front = ctx.pareto(d, "", time_min="time min", time_max="time max", seed=list(d.loc[d.seed, "setting"]),
                           error_name="L1 error after one turn", ax=ax)
        ax.set_title(f"{prof}: every setting, the front in red, the seed's starred", fontsize=9)
        d["front"] = front
        kinds = sorted(set(d[d.front].method))
        best_seed = d[d.seed].sort_values("resolution").tail(1)
        text = f"{prof}: the front holds {', '.join(kinds)}"
        if len(best_seed):
            s = best_seed.iloc[0]
            better = d[(d.error <= s.error) & (d.time < s.time)]
            text += (f"; the seed's setting at {s.resolution}² reaches L1 {s.error:.3g} in {s.time:.3g} s, and "
                     f"{len(better)} settings are at least as accurate in less time")
        notes.append(text + ".")
    ctx.figure(fig, "Error against run time for every advection scheme, back-trace, interpolation and resolution on "
                    f"solid-body rotation (one turn, Courant number {ctx.spec['params'].get('cfl', 0.5)}; time: the "
                    f"advection steps, {ctx.runs_note()}; error: L1 against the exact solution). " + " ".join(notes))
    # Convergence under refinement, one line per method.
    fig, axes = ctx.new_figure(ncols=len(profiles), size=(6.2 * len(profiles), 4.4))
    axes = np.atleast_1d(axes)
    order_rows = []
    for ax, prof in zip(axes, profiles):
        d = df[df.profile == prof]
        for method, g in d.groupby("method"):
            g = g.sort_values("resolution")
            first = g.iloc[0]
            ax.plot(g.resolution, g.error, MARKERS[first.backtrace] + LINES[first.interpolation], ms=3, lw=1,
                    color=COLORS[first.scheme], label=method)
            order_rows.append({"profile": prof, "method": method, "observed order": _orders(g),
                               "finest L1": g.error.iloc[-1], "overshoot (max − 1)": g["max"].iloc[-1] - 1,
                               "undershoot (min)": g["min"].iloc[-1]})
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("cells per axis")
        ax.set_ylabel("L1 error")
        ax.set_title(prof, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=5, ncol=2)
    ctx.figure(fig, "L1 error after one turn against the resolution, one line per scheme · back-trace · "
                    "interpolation: the slope is the observed order (table below).")
    ctx.table(pd.DataFrame(order_rows).sort_values(["profile", "finest L1"]),
              "Observed order between the two finest resolutions, and the finest run's error and over- and "
              "undershoot (the exact field spans 0 to 1).")
    for prof in profiles:
        d = df[df.profile == prof]
        ctx.cheapest(d, study["error_bounds"], f"{prof}: the cheapest setting that reaches each L1 bound (median "
                                               "time); \"none reaches it\" when no setting does.")
