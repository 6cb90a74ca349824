"""Largest stable dt against stiffness and pressure kernel; the seed's 3D constants in 2D."""
import numpy as np


def build(ctx):
    df = ctx.metrics_table()
    cols = ["kernel_constants", "pressure_kernel", "stiffness", "sound_speed", "largest_stable_dt", "largest_stable_cfl",
            "smallest_unstable_dt", "blowup_step"]
    ctx.table(df[[c for c in cols if c in df.columns]].sort_values(["kernel_constants", "pressure_kernel", "stiffness"]),
              "Largest time step of the list without a BlowUpError within the run (0: none), its CFL number dt·c0/h, the "
              "smallest unstable dt and the step at which that run blew up. 3d_in_2d (the 3D kernel constants in 2D) "
              "blows up at every dt within the first steps: the density comes out 31× too high.", float_format="{:.4g}")
    fig, axes = ctx.new_figure(ncols=2, size=(10, 3.6))
    for consts, ax in zip(["laplacian_30", "3d_in_2d"], axes):
        sub = df[df.kernel_constants == consts]
        for kern, g in sub.groupby("pressure_kernel"):
            g = g.sort_values("stiffness")
            ax.loglog(g.stiffness, np.maximum(g.largest_stable_dt, 1e-5), "o-", label=f"{kern} gradient")
        ax.set_xlabel("stiffness B (Pa)")
        ax.set_ylabel("largest stable dt (s); 1e-5 = none")
        ax.set_title(f"kernel constants: {consts}", fontsize=9)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    ctx.figure(fig, "Stability map: the largest stable dt falls with the stiffness (dt ∝ h/c0, c0 = √(7B/ρ0)).")
