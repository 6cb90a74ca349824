"""The seed's Jacobi-50 against real Poisson solvers on the 2D plume."""
import numpy as np
import pandas as pd


def _solver(c):
    return c.sweep.get("projection.solver", c.label)


def build(ctx):
    cases = {_solver(c): c for c in ctx.cases}
    fig, axes = ctx.new_figure(ncols=2, size=(11, 3.8))
    for name, c in cases.items():
        df = c.csv("steps")
        axes[0].semilogy(df["step"], df["max_div_after"], label=name)
        axes[1].semilogy(df["step"], df["iterations"], label=name)
    axes[0].set_xlabel("step"); axes[0].set_ylabel("max |∇·u| after projection (1/s)"); axes[0].legend(fontsize=7)
    axes[1].set_xlabel("step"); axes[1].set_ylabel("iterations per projection"); axes[1].legend(fontsize=7)
    ctx.figure(fig, "Divergence left after each projection and iterations per projection. The seed's Jacobi stops after "
                    "50 sweeps (its update-size test never fires) and leaves most of the divergence; the other solvers "
                    "reach ‖r‖/‖b‖ ≤ 1e-6 and leave only the compression the inflow forces.")
    ref = cases.get("mgpcg")
    if ref is not None:
        last = ref.pfm("density_final")[..., 0]
        names = list(cases)
        fig, axes = ctx.new_figure(ncols=len(names), nrows=2, size=(2.6 * len(names), 5.4))
        for k, name in enumerate(names):
            d = cases[name].pfm("density_final")[..., 0]
            axes[0, k].imshow(d.clip(0, 1), cmap="gray", vmin=0, vmax=1, interpolation="nearest")
            axes[0, k].set_title(name, fontsize=9); axes[0, k].axis("off")
            diff = np.abs(d - last)
            axes[1, k].imshow(diff, cmap="magma", vmin=0, vmax=max(1e-12, diff.max()), interpolation="nearest")
            axes[1, k].set_title(f"|Δρ| vs mgpcg, max {diff.max():.2g}", fontsize=8); axes[1, k].axis("off")
        ctx.figure(fig, "Density at the last step for each solver (top) and its difference from the multigrid-PCG plume "
                        "(bottom). The converged solvers agree to the solver tolerance; the seed's Jacobi gives a visibly "
                        "different plume.")
    rows = []
    for name, c in cases.items():
        m, t = c.metrics, c.timings
        rows.append({"solver": name, "mean iterations": m.get("mean_iterations"), "max iterations": m.get("max_iterations"),
                     "worst ‖r‖/‖b‖": m.get("worst_relative_residual"), "worst max|∇·u|": m.get("worst_max_div"),
                     "final mass": m.get("final_mass"),
                     "projection ms/step": 1e3 * t.get("phase_project_seconds_per_step", float("nan")),
                     "step ms": 1e3 * t.get("step_seconds", float("nan")),
                     "step ms min–max": ctx.spread(c, "step_seconds", 1e3)})
    ctx.table(pd.DataFrame(rows), "Per solver: iterations, residual and divergence (deterministic metrics) and time per "
                                  "step (timings, this machine).")


def headline(ctx):
    by = {_solver(c): c.metrics for c in ctx.cases}
    seed, mg = by.get("jacobi_undamped"), by.get("mgpcg")
    if not seed or not mg:
        return f"{len(ctx.cases)} solvers."
    return (f"The seed's 50 Jacobi sweeps leave max |∇·u| = {seed['worst_max_div']:.2g} /s; multigrid-PCG "
            f"{mg['worst_max_div']:.1g} /s in {mg['mean_iterations']:.1f} iterations a step.")
