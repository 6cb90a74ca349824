"""The seed's 3D two blocks (Figs. 8-11): side-view frames at the four stages and energy over time."""
import pandas as pd


def build(ctx):
    case = ctx.cases[0]
    frames = case.params.get("frames", [])
    ctx.frames([case.png(f"frame{k}") for k in range(len(frames))], [f"t = {t:g} s" for t in frames],
               f"Two blocks ({int(case.metrics['particles'])} particles) thrown down at 1 m/s: side view (x right, "
               "z up), far particles drawn first, density/5000 colour ramp: hits the floor, splashes, hits again, "
               "comes to rest (seed Figs. 8-11).", width=2.8, height=3.0)
    e = case.csv("energy")
    fig, axes = ctx.new_figure(ncols=2, size=(10, 3.4))
    axes[0].plot(e.t, e.kinetic)
    axes[0].set_ylabel("kinetic energy (J)")
    axes[1].plot(e.t, e.density_max, label="max ρ/ρ0")
    axes[1].plot(e.t, 1 + e.density_error, label="1 + mean |ρ/ρ0 − 1|")
    axes[1].legend(fontsize=8)
    for ax in axes:
        ax.set_xlabel("t (s)")
        ax.grid(alpha=0.3)
    ctx.figure(fig, "Kinetic energy and density over time.")
    m = case.metrics
    ctx.table(pd.DataFrame([{k: m[k] for k in ["particles", "ke_max", "energy_gain", "ke_final", "density_max", "splash_height",
                                                 "time_to_rest"]}]), "Metrics of the 3D run.")
